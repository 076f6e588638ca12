//! Places the whole view, one subsystem instance at a time, innermost first.
//!
//! Each instance is laid out on its own (its blocks and nested instances as boxes, plus
//! one entry point per outside signal that comes in and one exit point per signal that
//! goes out), its box is sized from that, and the box then takes part in the layout of
//! the level above as a single node with ports on its sides: entries on the left edge,
//! exits on the right. Three instances of one subsystem are therefore drawn alike, and
//! nothing of the outer level can overlap an instance's box. A wire that crosses
//! instance borders is drawn as the chain of its segments on every level it crosses.

use super::super::model::View;
use super::geom::{Point, Rect};
use super::instance::{self, Piece, Role};

/// A placed subsystem instance.
#[derive(Debug, Clone, PartialEq)]
pub struct ClusterBox {
    /// Its box, title band included.
    pub rect: Rect,
    /// Hierarchical path of the instance, e.g. `roll`.
    pub path: String,
    /// `roll (subsystems/axis.yaml)`.
    pub title: String,
    /// Nesting depth: 1 for a top-level instance.
    pub depth: usize,
}

/// A placed wire.
#[derive(Debug, Clone, PartialEq)]
pub struct WirePath {
    /// From the source port to the destination port.
    pub points: Vec<Point>,
    /// Whether some segment of it runs right to left.
    pub feedback: bool,
}

/// Everything placed, in absolute coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Width of the drawing.
    pub width: f64,
    /// Height of the drawing.
    pub height: f64,
    /// The box of every block, in block order.
    pub blocks: Vec<Rect>,
    /// Instances, every one before those it holds.
    pub clusters: Vec<ClusterBox>,
    /// Every wire, in [`View::wires`] order.
    pub wires: Vec<WirePath>,
    /// Where wires cross an instance's border.
    pub ports: Vec<Point>,
}

/// Lays out `view`.
pub fn layout(view: &View) -> Scene {
    if view.blocks.is_empty() {
        // Nothing to place: an empty level has no extent to frame.
        return Scene {
            width: 200.0,
            height: 24.0,
            blocks: Vec::new(),
            clusters: Vec::new(),
            wires: Vec::new(),
            ports: Vec::new(),
        };
    }
    let root = instance::place(view, &view.root, 0);
    let mut blocks = vec![
        Rect {
            x: 0.0,
            y: 0.0,
            w: 0.0,
            h: 0.0
        };
        view.blocks.len()
    ];
    for (b, r) in &root.blocks {
        blocks[*b] = *r;
    }
    let mut pieces: Vec<Vec<(Role, Piece)>> = vec![Vec::new(); view.wires.len()];
    for (role, piece) in root.pieces {
        pieces[piece.wire].push((role, piece));
    }
    let wires = pieces
        .into_iter()
        .map(|mut ps| {
            ps.sort_by_key(|(role, _)| *role);
            let mut points: Vec<Point> = Vec::new();
            for (_, p) in &ps {
                for q in &p.points {
                    if points
                        .last()
                        .is_none_or(|l| (l.x - q.x).abs() + (l.y - q.y).abs() > 1e-6)
                    {
                        points.push(*q);
                    }
                }
            }
            WirePath {
                points,
                feedback: ps.iter().any(|(_, p)| p.feedback),
            }
        })
        .collect();
    Scene {
        width: root.size.0,
        height: root.size.1,
        blocks,
        clusters: root.clusters,
        wires,
        ports: root.ports,
    }
}

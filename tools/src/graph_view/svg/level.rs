//! One level of the layout: boxes of known size and the edges between them, placed left
//! to right by dagre's layered (Sugiyama) layout.

use dagre::graph::{Graph, GraphOptions};
use dagre::{EdgeLabel, LayoutOptions, NodeLabel, RankDir};

use super::geom::Point;

/// Space between boxes stacked in one column.
const NODESEP: f64 = 22.0;
/// Space between edges routed side by side.
const EDGESEP: f64 = 6.0;
/// Space between columns (dagre halves it to make room for a bend column between ranks).
const RANKSEP: f64 = 40.0;

/// An edge of a level, between two nodes by index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LevelEdge {
    /// Source node.
    pub from: usize,
    /// Destination node.
    pub to: usize,
    /// Pulls the two ends together when ranking; 0 only constrains the order of columns.
    pub weight: i32,
    /// Feedback: laid out as if it ran from `to` to `from`, so that `to` is left of `from`.
    pub reversed: bool,
}

/// Where the layout put things.
#[derive(Debug, Clone)]
pub struct Placement {
    /// Centre of every node, in node order.
    pub centres: Vec<Point>,
    /// Bend points of every edge (in edge order), between its two ends.
    pub bends: Vec<Vec<Point>>,
}

/// Lays out nodes of size `sizes` joined by `edges`, flowing left to right. Nodes are
/// fed to dagre in the given order, which it keeps wherever it has a free choice, so
/// the result depends only on the input. The edges must not form a cycle once the
/// reversed ones are turned round (dagre would otherwise break cycles its own way).
pub fn place(sizes: &[(f64, f64)], edges: &[LevelEdge]) -> Placement {
    let mut g: Graph<NodeLabel, EdgeLabel> = Graph::with_options(GraphOptions {
        directed: true,
        multigraph: true,
        compound: false,
    });
    for (i, &(w, h)) in sizes.iter().enumerate() {
        g.set_node(
            node_id(i),
            Some(NodeLabel {
                width: w,
                height: h,
                ..NodeLabel::default()
            }),
        );
    }
    for (k, e) in edges.iter().enumerate() {
        let (a, b) = if e.reversed {
            (e.to, e.from)
        } else {
            (e.from, e.to)
        };
        g.set_edge(
            node_id(a),
            node_id(b),
            Some(EdgeLabel {
                weight: e.weight,
                ..EdgeLabel::default()
            }),
            Some(&k.to_string()),
        );
    }
    dagre::layout(
        &mut g,
        Some(LayoutOptions {
            rankdir: RankDir::LR,
            nodesep: NODESEP,
            edgesep: EDGESEP,
            ranksep: RANKSEP,
            ..LayoutOptions::default()
        }),
    );
    let centres = (0..sizes.len())
        .map(|i| {
            let n = g.node(&node_id(i));
            n.map_or(Point::new(0.0, 0.0), |n| {
                Point::new(n.x.unwrap_or(0.0), n.y.unwrap_or(0.0))
            })
        })
        .collect();
    let bends = edges
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let (a, b) = if e.reversed {
                (e.to, e.from)
            } else {
                (e.from, e.to)
            };
            let label = g.edge(&node_id(a), &node_id(b), Some(&k.to_string()));
            let mut pts: Vec<Point> = label
                .map(|l| l.points.iter().map(|p| Point::new(p.x, p.y)).collect())
                .unwrap_or_default();
            if e.reversed {
                pts.reverse();
            }
            // The first and last points are where dagre clipped the edge at the two
            // boxes' outlines; the caller attaches the edge to ports instead.
            if pts.len() >= 2 {
                pts[1..pts.len() - 1].to_vec()
            } else {
                Vec::new()
            }
        })
        .collect();
    Placement { centres, bends }
}

/// An edge between ports, for judging the order of a placement: (from node, port height
/// in it, to node, port height in it).
pub type PortEdge = (usize, f64, usize, f64);

impl Placement {
    /// Mirrors the placement top to bottom if the mirror image agrees better with the
    /// order of ports and nodes. Dagre's crossing reduction sees neither the ports' order
    /// on a box nor the diagram's order of blocks, and is indifferent to the flip; a
    /// reader is not: `x`, `y`, `z` wired into `U_x`, `U_y`, `U_z` should come in that
    /// order, top to bottom, and otherwise blocks in the order the file lists them.
    pub fn keep_order(&mut self, sizes: &[(f64, f64)], members: usize, edges: &[PortEdge]) {
        let mirrored: Vec<Point> = self.centres.iter().map(|p| Point::new(p.x, -p.y)).collect();
        if order_score(&mirrored, sizes, members, edges)
            > order_score(&self.centres, sizes, members, edges)
        {
            for p in self
                .centres
                .iter_mut()
                .chain(self.bends.iter_mut().flatten())
            {
                p.y = -p.y;
            }
        }
    }
}

/// How well `centres` keep the order of ports (first) and of the first `members` nodes
/// within a column (second): agreeing pairs count +1, disagreeing ones -1.
fn order_score(
    centres: &[Point],
    sizes: &[(f64, f64)],
    members: usize,
    edges: &[PortEdge],
) -> (i64, i64) {
    let abs = |n: usize, y: f64| centres[n].y - sizes[n].1 / 2.0 + y;
    let sign = |v: f64| -> i64 {
        if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }
    };
    let mut ports = 0;
    for (i, a) in edges.iter().enumerate() {
        for b in &edges[i + 1..] {
            // Two edges into ports of one node, from different nodes: the sources should
            // be stacked as the ports are. Likewise for two edges out of one node.
            if a.2 == b.2 && a.0 != b.0 {
                ports += sign(a.3 - b.3) * sign(abs(a.0, a.1) - abs(b.0, b.1));
            }
            if a.0 == b.0 && a.2 != b.2 {
                ports += sign(a.1 - b.1) * sign(abs(a.2, a.3) - abs(b.2, b.3));
            }
        }
    }
    let mut nodes = 0;
    for i in 0..members {
        for j in i + 1..members {
            if (centres[i].x - centres[j].x).abs() < 0.5 {
                nodes += sign(centres[j].y - centres[i].y);
            }
        }
    }
    (ports, nodes)
}

/// The dagre id of node `i`.
fn node_id(i: usize) -> String {
    format!("n{i}")
}

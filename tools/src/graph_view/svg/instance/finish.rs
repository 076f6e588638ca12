//! The last step of laying out an instance: its box, sized to hold its members, its
//! entries and exits on the border, and every wire's route, all moved so that the box's
//! top-left corner is the origin.

use super::super::super::model::{Cluster, View};
use super::super::geom::{Point, Rect};
use super::super::layout::ClusterBox;
use super::super::level::Placement;
use super::super::metrics::{self, TITLE_BAND, TITLE_SIZE};
use super::super::route::{self, Column, End, Lanes};
use super::{max_right, min_left, Level, Member, Node, Piece, Placed, CLUSTER_PAD, MARGIN};

impl Level<'_> {
    /// The placed instance: its box, ports, members and wire segments, moved so that the
    /// box's top-left corner is the origin.
    pub(super) fn finish(self, view: &View, c: &Cluster, p: &Placement, rects: &[Rect]) -> Placed {
        let (pad, band) = if self.depth == 0 {
            (MARGIN, 0.0)
        } else {
            (CLUSTER_PAD, TITLE_BAND)
        };
        // The box holds the members, the entries on its left edge, the exits on its right
        // edge, and every wire's detours; its title band on top is as wide as the title.
        let mut frame = Frame {
            left: min_left(rects),
            right: max_right(rects),
            top: rects.iter().map(|r| r.y).fold(f64::INFINITY, f64::min),
            bottom: rects
                .iter()
                .map(Rect::bottom)
                .fold(f64::NEG_INFINITY, f64::max),
        };
        for (n, kind) in self.nodes.iter().enumerate() {
            if *kind != Node::Member {
                frame.take(p.centres[n]);
            }
        }
        let mut routes = self.routes(view, p, rects, &frame);
        for q in routes.iter().flat_map(|(pts, _)| pts) {
            frame.take(*q);
        }
        frame.left -= pad;
        frame.right += pad;
        frame.top -= pad + band;
        frame.bottom += pad;
        if self.depth > 0 {
            let title = metrics::text_width(&c.title, TITLE_SIZE) + 2.0 * pad;
            frame.right = frame.right.max(frame.left + title);
        }
        // Entries and exits now sit on the final border.
        routes = self.routes(view, p, rects, &frame);

        let mut out = Placed {
            size: (frame.right - frame.left, frame.bottom - frame.top),
            entries: Vec::new(),
            exits: Vec::new(),
            blocks: Vec::new(),
            clusters: Vec::new(),
            pieces: Vec::new(),
            ports: Vec::new(),
        };
        for (n, kind) in self.nodes.iter().enumerate() {
            match kind {
                Node::Member => {}
                Node::Entry(sig) => out.entries.push((*sig, p.centres[n].y - frame.top)),
                Node::Exit(sig) => out.exits.push((*sig, p.centres[n].y - frame.top)),
            }
        }
        out.ports.extend(self.border(p, &frame).iter().flatten());
        for &(wire, k, role) in &self.uses {
            let (points, feedback) = routes[k].clone();
            out.pieces.push((
                role,
                Piece {
                    wire,
                    points,
                    feedback,
                },
            ));
        }
        for (i, &(wire, _)) in self.loops.iter().enumerate() {
            out.pieces.push((
                (1, 0),
                Piece {
                    wire,
                    points: routes[self.edges.len() + i].0.clone(),
                    feedback: true,
                },
            ));
        }

        // The members themselves.
        for (m, member) in self.members.into_iter().enumerate() {
            let r = rects[m];
            match member {
                Member::Block(b) => out.blocks.push((b, r)),
                Member::Cluster(sub, mut inner) => {
                    inner.shift(r.x, r.y);
                    out.clusters.push(ClusterBox {
                        rect: r,
                        path: sub.path.clone(),
                        title: sub.title.clone(),
                        depth: self.depth + 1,
                    });
                    out.clusters.append(&mut inner.clusters);
                    out.blocks.append(&mut inner.blocks);
                    out.pieces.append(&mut inner.pieces);
                    out.ports.append(&mut inner.ports);
                }
            }
        }
        out.shift(-frame.left, -frame.top);
        out
    }

    /// The border point of every entry (on the left edge of `frame`) and exit (right).
    fn border(&self, p: &Placement, frame: &Frame) -> Vec<Option<Point>> {
        self.nodes
            .iter()
            .enumerate()
            .map(|(n, kind)| match kind {
                Node::Member => None,
                Node::Entry(_) => Some(Point::new(frame.left, p.centres[n].y)),
                Node::Exit(_) => Some(Point::new(frame.right, p.centres[n].y)),
            })
            .collect()
    }

    /// The points of every edge (with whether it is feedback), then of every loop.
    fn routes(
        &self,
        view: &View,
        p: &Placement,
        rects: &[Rect],
        frame: &Frame,
    ) -> Vec<(Vec<Point>, bool)> {
        let border = self.border(p, frame);
        let mut lanes = Lanes::default();
        let cols = route::columns(rects);
        let mut routes: Vec<(Vec<Point>, bool)> = Vec::with_capacity(self.edges.len());
        for (k, e) in self.edges.iter().enumerate() {
            let from = self.end(e.from, e.from_y, true, rects, &cols, &border);
            let to = self.end(e.to, e.to_y, false, rects, &cols, &border);
            let mut bends = Vec::new();
            // A border point is joined to where the layout put its entry or exit.
            if border[e.from].is_some() {
                bends.push(p.centres[e.from]);
            }
            bends.extend_from_slice(&p.bends[k]);
            if border[e.to].is_some() {
                bends.push(p.centres[e.to]);
            }
            let feedback = route::is_feedback(from.at, to.at);
            let bends = route::through_columns(&bends, &cols, feedback);
            routes.push((route::route(from, to, &bends, &mut lanes), feedback));
        }
        for &(wire, m) in &self.loops {
            let w = view.wires[wire];
            let r = rects[m];
            let from = Point::new(r.right(), r.y + metrics::port_y(w.src_port));
            let to = Point::new(r.x, r.y + metrics::port_y(w.dst_port));
            let span = route::span_of(&r, &cols);
            routes.push((route::self_loop(m, r, span, from, to, &mut lanes), true));
        }
        routes
    }

    /// The end of an edge at node `n`, at port height `y` (`out`: its right side).
    fn end(
        &self,
        n: usize,
        y: f64,
        out: bool,
        rects: &[Rect],
        cols: &[Column],
        border: &[Option<Point>],
    ) -> End {
        match border[n] {
            Some(at) => End {
                at,
                on: None,
                span: (at.x, at.x),
            },
            None => {
                let r = rects[n];
                let x = if out { r.right() } else { r.x };
                End {
                    at: Point::new(x, r.y + y),
                    on: Some((n, r)),
                    span: route::span_of(&r, cols),
                }
            }
        }
    }
}

/// The extent of what an instance's box must hold.
#[derive(Debug, Clone, Copy)]
struct Frame {
    /// Left edge.
    left: f64,
    /// Right edge.
    right: f64,
    /// Top edge.
    top: f64,
    /// Bottom edge.
    bottom: f64,
}

impl Frame {
    /// Grows the frame to hold `q`.
    fn take(&mut self, q: Point) {
        self.left = self.left.min(q.x);
        self.right = self.right.max(q.x);
        self.top = self.top.min(q.y);
        self.bottom = self.bottom.max(q.y);
    }
}

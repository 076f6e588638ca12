//! Lays out one subsystem instance (or the whole diagram) from its members: blocks,
//! nested instances already laid out, and one entry point per outside signal that
//! comes in and one exit point per signal that goes out.

use std::collections::BTreeMap;

mod finish;

use super::super::model::{Cluster, Item, View};
use super::geom::{Point, Rect};
use super::layout::ClusterBox;
use super::level::{self, LevelEdge, Placement};
use super::metrics;
use super::order;

/// Space between an instance's border and what it holds.
const CLUSTER_PAD: f64 = 10.0;
/// Space around the whole drawing.
const MARGIN: f64 = 12.0;
/// Layout passes that may add constraints keeping entries left and exits right.
const PASSES: usize = 4;

/// The output (block, port) a wire carries: what an instance's entry or exit stands for.
type Signal = (usize, usize);

/// Where a segment sits in its wire, for putting a wire's segments in order: inside the
/// source's instances innermost first, then between the two sides, then inside the
/// destination's instances outermost first.
pub type Role = (u8, i64);

/// One segment of one wire, on one level.
#[derive(Debug, Clone)]
pub struct Piece {
    /// Index into [`View::wires`].
    pub wire: usize,
    /// Port to port (or border), in the placed instance's coordinates.
    pub points: Vec<Point>,
    /// Whether it runs right to left.
    pub feedback: bool,
}

/// A laid-out instance (or the whole diagram), with its top-left corner at the origin.
#[derive(Debug)]
pub struct Placed {
    /// Width and height of its box.
    pub size: (f64, f64),
    /// Signals coming in, and the height of their entry on the left edge.
    entries: Vec<(Signal, f64)>,
    /// Signals going out, and the height of their exit on the right edge.
    exits: Vec<(Signal, f64)>,
    /// Boxes of the blocks it holds, at any depth.
    pub blocks: Vec<(usize, Rect)>,
    /// The instances it holds, at any depth, each before those it holds.
    pub clusters: Vec<ClusterBox>,
    /// Wire segments inside it.
    pub pieces: Vec<(Role, Piece)>,
    /// Border crossings inside it and on its own border.
    pub ports: Vec<Point>,
}

impl Placed {
    /// Moves everything by (`dx`, `dy`).
    fn shift(&mut self, dx: f64, dy: f64) {
        for (_, r) in &mut self.blocks {
            *r = r.shifted(dx, dy);
        }
        for c in &mut self.clusters {
            c.rect = c.rect.shifted(dx, dy);
        }
        for (_, p) in &mut self.pieces {
            for q in &mut p.points {
                *q = q.shifted(dx, dy);
            }
        }
        for p in &mut self.ports {
            *p = p.shifted(dx, dy);
        }
    }

    /// The height of the entry of `sig` on the left edge.
    fn entry_y(&self, sig: Signal) -> f64 {
        lookup(&self.entries, sig)
    }

    /// The height of the exit of `sig` on the right edge.
    fn exit_y(&self, sig: Signal) -> f64 {
        lookup(&self.exits, sig)
    }
}

/// The height recorded for `sig` (every signal asked for was recorded when the
/// instance was laid out from the same wires).
fn lookup(list: &[(Signal, f64)], sig: Signal) -> f64 {
    list.iter()
        .find(|(s, _)| *s == sig)
        .map_or(0.0, |(_, y)| *y)
}

/// A member of the level being laid out.
enum Member<'a> {
    /// A block.
    Block(usize),
    /// A nested instance, already laid out.
    Cluster(&'a Cluster, Placed),
}

/// A node of the level: a member, or an entry or exit point of the instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Node {
    /// A member.
    Member,
    /// Where the signal comes in.
    Entry(Signal),
    /// Where the signal goes out.
    Exit(Signal),
}

/// An edge of the level, port to port.
#[derive(Debug, Clone, Copy)]
struct Edge {
    /// Source node.
    from: usize,
    /// Height of the source port below the top of its node.
    from_y: f64,
    /// Destination node.
    to: usize,
    /// Height of the destination port below the top of its node.
    to_y: f64,
    /// How wrong it would look drawn backwards (see [`order`]).
    cost: u32,
}

/// One instance's layout problem.
struct Level<'a> {
    /// Nesting depth: 0 for the whole diagram.
    depth: usize,
    /// Members, in item order; node `i < members.len()` is member `i`.
    members: Vec<Member<'a>>,
    /// Every node: the members, then entries and exits in order of first use.
    nodes: Vec<Node>,
    /// Box size of every node (entries and exits are points).
    sizes: Vec<(f64, f64)>,
    /// The edges, one per distinct pair of ports.
    edges: Vec<Edge>,
    /// (wire, edge, role): the wires drawn along each edge.
    uses: Vec<(usize, usize, Role)>,
    /// (wire, member): wires from a block into itself.
    loops: Vec<(usize, usize)>,
}

/// Lays out cluster `c` at nesting `depth` (0: the diagram), its instances first.
pub fn place(view: &View, c: &Cluster, depth: usize) -> Placed {
    let mut level = Level::new(view, c, depth);
    let (p, rects) = level.arrange();
    level.finish(view, c, &p, &rects)
}

impl<'a> Level<'a> {
    /// The members of `c` and the edges between them, its entries and exits.
    fn new(view: &View, c: &'a Cluster, depth: usize) -> Level<'a> {
        let mut members: Vec<Member> = Vec::new();
        let mut member_of: Vec<Option<usize>> = vec![None; view.blocks.len()];
        for item in &c.items {
            let m = members.len();
            match item {
                Item::Block(b) => {
                    member_of[*b] = Some(m);
                    members.push(Member::Block(*b));
                }
                Item::Cluster(sub) => {
                    mark(sub, m, &mut member_of);
                    members.push(Member::Cluster(sub, place(view, sub, depth + 1)));
                }
            }
        }
        let sizes = members
            .iter()
            .map(|m| match m {
                Member::Block(b) => metrics::block_size(&view.blocks[*b]),
                Member::Cluster(_, p) => p.size,
            })
            .collect();
        let mut level = Level {
            depth,
            nodes: vec![Node::Member; members.len()],
            members,
            sizes,
            edges: Vec::new(),
            uses: Vec::new(),
            loops: Vec::new(),
        };
        level.connect(view, &member_of);
        level
    }

    /// Adds the edge (and entry or exit) of every wire with a segment on this level.
    fn connect(&mut self, view: &View, member_of: &[Option<usize>]) {
        let depth = i64::try_from(self.depth).unwrap_or(i64::MAX);
        let mut pseudo: BTreeMap<Node, usize> = BTreeMap::new();
        let mut edge_of: BTreeMap<(usize, usize, Signal), usize> = BTreeMap::new();
        for (wi, w) in view.wires.iter().enumerate() {
            let sig = (w.src, w.src_port);
            let src = member_of[w.src];
            let dst = member_of[w.dst];
            // (node, port height) at both ends, the destination's port key, and the role.
            let (from, to, to_key, role) = match (src, dst) {
                (Some(a), Some(b)) if a == b => {
                    if w.src == w.dst {
                        self.loops.push((wi, a));
                    }
                    continue;
                }
                (Some(a), Some(b)) => {
                    // A block's input is its own port; an instance's entry is the signal's.
                    let key = match self.members[b] {
                        Member::Block(_) => (w.dst, w.dst_port),
                        Member::Cluster(..) => sig,
                    };
                    (
                        (a, self.out_y(a, sig)),
                        (b, self.in_y(b, w.dst_port, sig)),
                        key,
                        (1, 0),
                    )
                }
                (Some(a), None) => {
                    let x = self.pseudo(&mut pseudo, Node::Exit(sig));
                    ((a, self.out_y(a, sig)), (x, 0.0), sig, (0, -depth))
                }
                (None, Some(b)) => {
                    let e = self.pseudo(&mut pseudo, Node::Entry(sig));
                    (
                        (e, 0.0),
                        (b, self.in_y(b, w.dst_port, sig)),
                        sig,
                        (2, depth),
                    )
                }
                (None, None) => continue,
            };
            let edges = &mut self.edges;
            let k = *edge_of.entry((from.0, to.0, to_key)).or_insert_with(|| {
                edges.push(Edge {
                    from: from.0,
                    from_y: from.1,
                    to: to.0,
                    to_y: to.1,
                    cost: 1,
                });
                edges.len() - 1
            });
            // An edge is cheap to draw backwards only if every wire along it is.
            if !view.delayed(w) {
                self.edges[k].cost = 10;
            }
            self.uses.push((wi, k, role));
        }
    }

    /// The node of entry or exit `n`, added when first asked for.
    fn pseudo(&mut self, known: &mut BTreeMap<Node, usize>, n: Node) -> usize {
        *known.entry(n).or_insert_with(|| {
            self.nodes.push(n);
            self.sizes.push((0.0, 0.0));
            self.nodes.len() - 1
        })
    }

    /// Height of the port that `sig` leaves member `m` by.
    fn out_y(&self, m: usize, sig: Signal) -> f64 {
        match &self.members[m] {
            Member::Block(_) => metrics::port_y(sig.1),
            Member::Cluster(_, p) => p.exit_y(sig),
        }
    }

    /// Height of the port that `sig` enters member `m` by, into input `port` of a block.
    fn in_y(&self, m: usize, port: usize, sig: Signal) -> f64 {
        match &self.members[m] {
            Member::Block(_) => metrics::port_y(port),
            Member::Cluster(_, p) => p.entry_y(sig),
        }
    }

    /// Lays the level out. While an entry is not left of every member (or an exit right
    /// of every member), ties it to the leftmost (rightmost) member with a weightless
    /// edge, which only orders the columns, and lays out again.
    fn arrange(&mut self) -> (Placement, Vec<Rect>) {
        let costed: Vec<order::Costed> =
            self.edges.iter().map(|e| (e.from, e.to, e.cost)).collect();
        let reversed = order::feedback(self.nodes.len(), &costed);
        let mut helpers: Vec<LevelEdge> = Vec::new();
        let mut pass = 0;
        loop {
            let mut all: Vec<LevelEdge> = self
                .edges
                .iter()
                .zip(&reversed)
                .map(|(e, &reversed)| LevelEdge {
                    from: e.from,
                    to: e.to,
                    weight: 1,
                    reversed,
                })
                .collect();
            all.extend_from_slice(&helpers);
            let mut p = level::place(&self.sizes, &all);
            let ports: Vec<level::PortEdge> = self
                .edges
                .iter()
                .map(|e| (e.from, e.from_y, e.to, e.to_y))
                .collect();
            p.keep_order(&self.sizes, self.members.len(), &ports);
            let rects: Vec<Rect> = (0..self.members.len())
                .map(|m| Rect::centred(p.centres[m], self.sizes[m].0, self.sizes[m].1))
                .collect();
            let (first, last) = extremes(&rects);
            let (lo, hi) = (min_left(&rects), max_right(&rects));
            let before = helpers.len();
            for (n, kind) in self.nodes.iter().enumerate() {
                let x = p.centres[n].x;
                let h = match kind {
                    Node::Entry(_) if x >= lo => LevelEdge {
                        from: n,
                        to: first,
                        weight: 0,
                        reversed: false,
                    },
                    Node::Exit(_) if x <= hi => LevelEdge {
                        from: last,
                        to: n,
                        weight: 0,
                        reversed: false,
                    },
                    _ => continue,
                };
                if !helpers.contains(&h) {
                    helpers.push(h);
                }
            }
            pass += 1;
            if helpers.len() == before || pass == PASSES {
                return (p, rects);
            }
        }
    }
}

/// Records member `m` as the member of every block inside `c`.
fn mark(c: &Cluster, m: usize, member_of: &mut [Option<usize>]) {
    for item in &c.items {
        match item {
            Item::Block(b) => member_of[*b] = Some(m),
            Item::Cluster(sub) => mark(sub, m, member_of),
        }
    }
}

/// The leftmost and the rightmost box (the first of equals).
fn extremes(rects: &[Rect]) -> (usize, usize) {
    let mut first = 0;
    let mut last = 0;
    for (i, r) in rects.iter().enumerate() {
        if r.x < rects[first].x {
            first = i;
        }
        if r.right() > rects[last].right() {
            last = i;
        }
    }
    (first, last)
}

/// The leftmost left edge of `rects`.
fn min_left(rects: &[Rect]) -> f64 {
    rects.iter().map(|r| r.x).fold(f64::INFINITY, f64::min)
}

/// The rightmost right edge of `rects`.
fn max_right(rects: &[Rect]) -> f64 {
    rects
        .iter()
        .map(Rect::right)
        .fold(f64::NEG_INFINITY, f64::max)
}

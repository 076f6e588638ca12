//! Pass 4, loops: find algebraic loops on the port-level graph.
//!
//! Nodes are output ports; an edge runs from a source output to every output of the
//! destination block that the receiving input feeds *through* (declared feedthrough).
//! A strongly connected component with a cycle is an algebraic loop. A cycle through a
//! block whose output does not depend on that input now (an integrator, a unit delay, an
//! observer `x̂ = z + L·y` with `z` a state) has no edge there, so it is no loop.

use petgraph::algo::kosaraju_scc;
use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::EdgeRef;
use std::collections::{HashMap, HashSet, VecDeque};

use crate::diag::{Diagnostic, Diagnostics};
use crate::passes::parse::conn_diag;
use crate::passes::wire::{WireOrigin, Wired};
use crate::source::Sources;

/// One edge of the port graph: the destination input it passes through, and the wire.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Through {
    /// The input port of the destination block.
    pub input: usize,
    /// Where the wire was written.
    pub origin: WireOrigin,
}

/// The port-level dependency graph: node weight = (block, output port).
pub type PortGraph = DiGraph<(usize, usize), Through>;

/// Builds the port graph and fails with one error per algebraic loop.
pub fn check_loops(sources: &Sources, w: &Wired) -> Result<PortGraph, Diagnostics> {
    let mut g = PortGraph::new();
    let mut node: HashMap<(usize, usize), NodeIndex> = HashMap::new();
    for (b, inst) in w.blocks.iter().enumerate() {
        for o in 0..inst.block.spec().outputs().len() {
            node.insert((b, o), g.add_node((b, o)));
        }
    }
    for (b, inst) in w.blocks.iter().enumerate() {
        let spec = inst.block.spec();
        for (i, elems) in w.drivers[b].iter().enumerate() {
            // Each source port once, in element order; a set, since a wide input may
            // have thousands.
            let mut seen = HashSet::new();
            for d in elems {
                if !seen.insert((d.block, d.port)) {
                    continue;
                }
                for o in 0..spec.outputs().len() {
                    if spec.has_feedthrough(i, o) {
                        g.add_edge(
                            node[&(d.block, d.port)],
                            node[&(b, o)],
                            Through {
                                input: i,
                                origin: d.origin,
                            },
                        );
                    }
                }
            }
        }
    }
    let mut errors = Vec::new();
    // Kosaraju's algorithm is iterative: petgraph's Tarjan recurses once per node of a
    // path, and a chain of 100 000 feedthrough blocks overflowed the stack. Which
    // algorithm finds them does not show: components are sorted by their smallest node,
    // and a cycle is searched from that node.
    let mut sccs = kosaraju_scc(&g);
    sccs.sort_by_key(|c| c.iter().map(|n| g[*n]).min());
    for scc in sccs {
        let cyclic = scc.len() > 1 || g.edges(scc[0]).any(|e| e.target() == scc[0]);
        if cyclic {
            errors.push(loop_error(sources, w, &g, &scc));
        }
    }
    if errors.is_empty() {
        Ok(g)
    } else {
        Err(Diagnostics(errors))
    }
}

/// The shortest cycle through the smallest node of `scc`, as edges.
fn find_cycle(g: &PortGraph, scc: &[NodeIndex]) -> Vec<petgraph::graph::EdgeIndex> {
    let start = *scc.iter().min_by_key(|n| g[**n]).expect("non-empty");
    let inside: std::collections::HashSet<NodeIndex> = scc.iter().copied().collect();
    let mut prev: HashMap<NodeIndex, petgraph::graph::EdgeIndex> = HashMap::new();
    let mut queue = VecDeque::from([start]);
    while let Some(n) = queue.pop_front() {
        let mut edges: Vec<_> = g
            .edges(n)
            .filter(|e| inside.contains(&e.target()))
            .collect();
        edges.sort_by_key(|e| g[e.target()]);
        for e in edges {
            let t = e.target();
            if t == start {
                let mut path = vec![e.id()];
                let mut cur = n;
                while cur != start {
                    let pe = prev[&cur];
                    path.push(pe);
                    cur = g.edge_endpoints(pe).expect("edge").0;
                }
                path.reverse();
                return path;
            }
            if let std::collections::hash_map::Entry::Vacant(v) = prev.entry(t) {
                v.insert(e.id());
                queue.push_back(t);
            }
        }
    }
    Vec::new()
}

fn loop_error(sources: &Sources, w: &Wired, g: &PortGraph, scc: &[NodeIndex]) -> Diagnostic {
    let cycle = find_cycle(g, scc);
    let out_name = |(b, o): (usize, usize)| {
        format!(
            "{}.{}",
            w.blocks[b].path,
            w.blocks[b].block.spec().outputs()[o].name
        )
    };
    let in_name = |b: usize, i: usize| {
        format!(
            "{}.{}",
            w.blocks[b].path,
            w.blocks[b].block.spec().inputs()[i].name
        )
    };
    let mut chain = Vec::new();
    let mut notes = Vec::new();
    for &e in &cycle {
        let (s, t) = g.edge_endpoints(e).expect("edge");
        let th = g[e];
        let (tb, to) = g[t];
        chain.push(out_name(g[s]));
        chain.push(in_name(tb, th.input));
        let line = conn_diag(sources, th.origin.file, th.origin.conn, 0, 1, "")
            .pos
            .line;
        notes.push(format!(
            "{} -> {} (wire on line {} of {}); `{}` passes `{}` through to `{}` at the same instant",
            out_name(g[s]),
            in_name(tb, th.input),
            line,
            sources.get(th.origin.file).display,
            w.blocks[tb].path,
            w.blocks[tb].block.spec().inputs()[th.input].name,
            w.blocks[tb].block.spec().outputs()[to].name,
        ));
    }
    chain.push(chain.first().cloned().unwrap_or_default());
    let first = g[cycle[0]].origin;
    let text_len = 1;
    let mut d = conn_diag(
        sources,
        first.file,
        first.conn,
        0,
        text_len,
        format!("algebraic loop: {}", chain.join(" -> ")),
    );
    d.span = d.line_text.as_deref().map_or(1, |l| {
        l.trim_end().len().saturating_sub(d.pos.col - 1).max(1)
    });
    for n in notes {
        d = d.note(n);
    }
    d.help("break the loop with a block whose output does not depend on its input at the same instant: a `unit_delay`, or a block with state such as an `integrator` or a `first_order_lag`")
}

//! Pass 6, order: the evaluation order of block outputs.
//!
//! A topological sort of the port graph (outputs that feed through come later), ties
//! broken by file order. Mapped to blocks, it is the schedule. When a block's outputs
//! must interleave with another block's (block A's `o1` feeds B, and B feeds A's `o2`),
//! A appears twice; this is correct because outputs are pure functions of their inputs,
//! and an output recomputed later sees inputs that are at least as fresh.

use std::collections::BTreeSet;

use petgraph::visit::EdgeRef;
use petgraph::Direction;

use crate::passes::loops::PortGraph;

/// The schedule: block indices in evaluation order.
pub fn order(g: &PortGraph) -> Vec<usize> {
    let mut indeg: Vec<usize> = g
        .node_indices()
        .map(|n| g.edges_directed(n, Direction::Incoming).count())
        .collect();
    let mut ready: BTreeSet<((usize, usize), petgraph::graph::NodeIndex)> = g
        .node_indices()
        .filter(|n| indeg[n.index()] == 0)
        .map(|n| (g[n], n))
        .collect();
    let mut schedule: Vec<usize> = Vec::new();
    while let Some(&first) = ready.iter().next() {
        // Prefer another output of the block just scheduled, so it is evaluated once.
        let pick = schedule
            .last()
            .and_then(|&b| {
                ready
                    .range(((b, 0), petgraph::graph::NodeIndex::new(0))..)
                    .next()
                    .copied()
            })
            .filter(|((b, _), _)| Some(b) == schedule.last())
            .unwrap_or(first);
        ready.remove(&pick);
        let ((b, _), n) = pick;
        if schedule.last() != Some(&b) {
            schedule.push(b);
        }
        for e in g.edges(n) {
            let t = e.target();
            indeg[t.index()] -= 1;
            if indeg[t.index()] == 0 {
                ready.insert((g[t], t));
            }
        }
    }
    schedule
}

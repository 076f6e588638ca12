//! Random well-formed diagrams: a few sources, then blocks drawn from the kind pool,
//! every input element wired to an output element of an earlier block or, for
//! feedback, to an output of any block that does not feed through (an integrator, a
//! unit delay, a strictly proper filter, …).
//!
//! Why that has no algebraic loop: a cycle of the compiler's port graph needs a wire
//! back to a block at or before the one it leaves, and every such wire starts at an
//! output with no feedthrough, which has no edge into it. Why the run stays finite:
//! feedback and any input whose bound (see [`Bound`]) exceeds [`LIMIT`] pass through a
//! `saturation` added for the purpose, so every block reads bounded inputs, and every
//! kind is stable on its own.

use std::ops::RangeInclusive;

use proptest::collection::vec;
use proptest::prelude::*;

use super::diagram::{num, Block, Bound, Channel, Diagram, Sim};
use super::draw::Draw;
use super::kinds::{BODY, SOURCES};

/// Random words per block for its kind and parameters, and for its wiring.
const GENE: usize = 16;
const WIRES: usize = 24;

/// Inputs bounded above this go through a saturation first.
pub const LIMIT: f64 = 100.0;

/// The words a diagram is made of.
#[derive(Clone, Debug)]
pub struct Genome {
    /// Simulation settings.
    pub sim: Vec<u32>,
    /// One gene per source.
    pub sources: Vec<Vec<u32>>,
    /// One gene and one wiring per block with inputs.
    pub body: Vec<(Vec<u32>, Vec<u32>)>,
}

/// Genomes of 1 to 3 sources and 1 to `max_body` other blocks.
pub fn genomes(max_body: usize) -> impl Strategy<Value = Genome> {
    let gene = || vec(any::<u32>(), GENE);
    (
        vec(any::<u32>(), 4),
        vec(gene(), 1..=3),
        vec((gene(), vec(any::<u32>(), WIRES)), 1..=max_body),
    )
        .prop_map(|(sim, sources, body)| Genome { sim, sources, body })
}

/// Random well-formed diagrams of up to `max_body` blocks besides the sources, each
/// run for a number of base steps in `steps`.
pub fn diagrams(max_body: usize, steps: RangeInclusive<u64>) -> impl Strategy<Value = Diagram> {
    genomes(max_body).prop_map(move |g| build(&g, &steps))
}

/// The settings: dt of 10, 5 or 2 ms, any solver, any seed.
fn sim(words: &[u32], steps: &RangeInclusive<u64>) -> Sim {
    let mut d = Draw::new(words);
    let span = (steps.end() - steps.start() + 1) as usize;
    Sim {
        dt_us: [10_000, 5_000, 2_000][d.pick(3)],
        steps: steps.start() + d.pick(span) as u64,
        solver: ["rk4", "euler", "dp45"][d.pick(3)],
        seed: d.pick(1000) as u64,
    }
}

/// The diagram a genome describes.
pub fn build(g: &Genome, steps: &RangeInclusive<u64>) -> Diagram {
    let sim = sim(&g.sim, steps);
    let mut blocks: Vec<Block> = Vec::new();
    for words in &g.sources {
        let mut d = Draw::new(words);
        blocks.push(SOURCES[d.pick(SOURCES.len())](&mut d, &sim));
    }
    for (words, _) in &g.body {
        let mut d = Draw::new(words);
        blocks.push(BODY[d.pick(BODY.len())](&mut d, &sim));
    }
    for (i, b) in blocks.iter_mut().enumerate() {
        b.id = format!("{}{i}", b.kind);
    }
    let mut diagram = Diagram {
        title: "A random well-formed diagram (tests/properties/generate.rs).".into(),
        sim,
        blocks,
    };
    let wiring: Vec<&[u32]> = g.body.iter().map(|(_, w)| w.as_slice()).collect();
    wire(&mut diagram, g.sources.len(), &wiring);
    diagram
}

/// Every output element of block `b`.
pub fn channels(blocks: &[Block], b: usize) -> impl Iterator<Item = Channel> + '_ {
    blocks[b]
        .outputs
        .iter()
        .enumerate()
        .flat_map(move |(port, o)| {
            (0..o.port.width).map(move |elem| Channel {
                block: b,
                port,
                elem,
            })
        })
}

/// Drives every input element of the blocks after the first `n_sources`; appends the
/// saturations it puts on feedback and on large signals.
fn wire(diagram: &mut Diagram, n_sources: usize, wiring: &[&[u32]]) {
    let n = diagram.blocks.len();
    let held: Vec<Channel> = (0..n)
        .flat_map(|b| channels(&diagram.blocks, b))
        // Sources hold too, but a wire from one is no feedback.
        .filter(|c| !diagram.blocks[c.block].inputs.is_empty())
        .filter(|c| diagram.blocks[c.block].holds(c.port))
        .collect();
    let mut bounds: Vec<Vec<f64>> = Vec::with_capacity(n);
    let mut limiters: Vec<Block> = Vec::new();
    for i in 0..n {
        let mut d = Draw::new(if i < n_sources {
            &[]
        } else {
            wiring[i - n_sources]
        });
        let earlier: Vec<Channel> = (0..i).flat_map(|b| channels(&diagram.blocks, b)).collect();
        let mut most = 0.0_f64;
        let mut drivers = Vec::new();
        for p in 0..diagram.blocks[i].inputs.len() {
            let mut elems = Vec::new();
            for _ in 0..diagram.blocks[i].inputs[p].width {
                let feedback = d.one_in(5) && !held.is_empty();
                let (c, bound) = if feedback {
                    (held[d.pick(held.len())], f64::INFINITY)
                } else {
                    let c = earlier[d.pick(earlier.len())];
                    (c, bounds[c.block][c.port])
                };
                let c = if bound > LIMIT {
                    let limit = d.grid(0.5, 0.5, 4);
                    most = most.max(limit);
                    limiter(n + limiters.len(), c, limit, &mut limiters)
                } else {
                    most = most.max(bound);
                    c
                };
                elems.push(c);
            }
            drivers.push(elems);
        }
        let b = &mut diagram.blocks[i];
        b.drivers = drivers;
        bounds.push(b.outputs.iter().map(|o| o.bound.eval(most)).collect());
    }
    diagram.blocks.extend(limiters);
}

/// A saturation to ±`limit` at index `at`, driven by `c`; its output.
fn limiter(at: usize, c: Channel, limit: f64, limiters: &mut Vec<Block>) -> Channel {
    let mut b = Block::new("saturation")
        .param("lower", num(-limit))
        .param("upper", num(limit))
        .input("u", 1)
        .output("y", 1, Bound::At(limit))
        .through_all();
    b.id = format!("limit{}", limiters.len());
    b.drivers = vec![vec![c]];
    limiters.push(b);
    Channel {
        block: at,
        port: 0,
        elem: 0,
    }
}

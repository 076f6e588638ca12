//! A cycle of feedthrough blocks put into a random well-formed diagram is one algebraic
//! loop, reported as exactly that cycle (graph/src/passes/loops.rs): the message lists
//! its ports from the block that comes first in the file, the error points at the wire
//! leaving that block, and there is one note per wire with its line.

use proptest::collection::vec;
use proptest::prelude::*;

use ferrolink::graph::compile_str;

use super::config;
use super::diagram::{Channel, Diagram};
use super::draw::Draw;
use super::generate::{build, channels, genomes};
use super::kinds::feedthrough;
use super::well_formed::compile;
use crate::common::root;

/// The members of the cycle, in cycle order: block index, and the (input, output) pair
/// through which the cycle passes it.
struct Cycle {
    members: Vec<(usize, (usize, usize))>,
}

/// Puts a cycle of one block per gene into `base`, at positions and with side inputs
/// drawn from `words`. Side inputs read the base diagram, and the members' outputs
/// drive only the next member, so the cycle is the only loop.
fn with_cycle(base: &mut Diagram, genes: &[Vec<u32>], words: &[u32]) -> Cycle {
    let mut d = Draw::new(words);
    let mut at: Vec<usize> = Vec::new();
    let mut pairs = Vec::new();
    for (k, gene) in genes.iter().enumerate() {
        let mut g = Draw::new(gene);
        let mut b = feedthrough(&mut g, &base.sim);
        b.id = format!("cycle{k}_{}", b.kind);
        pairs.push(b.through[g.pick(b.through.len())]);
        let pos = d.pick(base.blocks.len() + 1);
        for a in &mut at {
            if *a >= pos {
                *a += 1;
            }
        }
        base.insert(pos, b);
        at.push(pos);
    }
    let outside: Vec<Channel> = (0..base.blocks.len())
        .filter(|b| !at.contains(b))
        .flat_map(|b| channels(&base.blocks, b))
        .collect();
    let n = at.len();
    for k in 0..n {
        let (prev, (_, prev_out)) = (at[(k + n - 1) % n], pairs[(k + n - 1) % n]);
        let (input, _) = pairs[k];
        let b = &base.blocks[at[k]];
        let drivers = b
            .inputs
            .iter()
            .enumerate()
            .map(|(i, p)| {
                (0..p.width)
                    .map(|e| {
                        if (i, e) == (input, 0) {
                            Channel {
                                block: prev,
                                port: prev_out,
                                elem: 0,
                            }
                        } else {
                            outside[d.pick(outside.len())]
                        }
                    })
                    .collect()
            })
            .collect();
        base.blocks[at[k]].drivers = drivers;
    }
    Cycle {
        members: at.into_iter().zip(pairs).collect(),
    }
}

/// The 1-based line of the connection `wire` in `text`.
fn line_of(text: &str, wire: &str) -> usize {
    let line = format!("  - {wire}");
    1 + text
        .lines()
        .position(|l| l == line)
        .unwrap_or_else(|| panic!("no line `{line}`"))
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn a_cycle_of_feedthrough_blocks_is_reported_as_that_loop(
        g in genomes(8),
        genes in vec(vec(any::<u32>(), 16), 1..=4),
        words in vec(any::<u32>(), 32),
    ) {
        let mut d = build(&g, &(10..=10));
        // Without the cycle the diagram compiles: the error below is the cycle's.
        compile(&d.to_yaml())?;
        let cycle = with_cycle(&mut d, &genes, &words);
        let text = d.to_yaml();
        let err = match compile_str(&text, "random.yaml", &root().join("tests/fixtures"), &[]) {
            Ok(_) => return Err(TestCaseError::fail(format!("the diagram with a cycle compiled:\n{text}"))),
            Err(e) => e,
        };
        let ds = &err.diagnostics.0;
        prop_assert_eq!(ds.len(), 1, "one loop, one error:\n{}", err);
        // The cycle from its first member in file order.
        let n = cycle.members.len();
        let first = (0..n).min_by_key(|&k| cycle.members[k].0).expect("a member");
        let mut chain = Vec::new();
        let mut wires = Vec::new();
        for j in 0..n {
            let (b, (_, out)) = cycle.members[(first + j) % n];
            let (next, (input, _)) = cycle.members[(first + j + 1) % n];
            let (src, dst) = (&d.blocks[b], &d.blocks[next]);
            let src_port = format!("{}.{}", src.id, src.outputs[out].port.name);
            let dst_port = format!("{}.{}", dst.id, dst.inputs[input].name);
            let wire = d.wire(Channel { block: b, port: out, elem: 0 }, next, input, 0);
            wires.push((format!("{src_port} -> {dst_port}"), line_of(&text, &wire)));
            chain.push(src_port);
            chain.push(dst_port);
        }
        chain.push(chain[0].clone());
        let diag = &ds[0];
        prop_assert_eq!(&diag.message, &format!("algebraic loop: {}", chain.join(" -> ")));
        prop_assert_eq!(diag.pos.line, wires[0].1, "at the first wire of the cycle");
        for (wire, line) in &wires {
            let note = format!("{wire} (wire on line {line} of ");
            prop_assert!(
                diag.notes.iter().filter(|n| n.contains(&note)).count() == 1,
                "no note `{}`: {:?}", note, diag.notes
            );
        }
        prop_assert_eq!(
            diag.notes.iter().filter(|n| n.contains("(wire on line")).count(),
            n,
            "one note per wire: {:?}", diag.notes
        );
    }
}

//! Generated diagrams of a given size, written as YAML text, for the compile bench.
//!
//! Three shapes, each stressing a different way a compiler can go quadratic: a long
//! chain (many blocks, many wires: name look-ups per wire), one subsystem file
//! instantiated many times (scopes, hierarchical names, re-reading the file), and sums
//! with thousands of inputs (port look-ups by name within one block).

use std::fmt::Write;

/// A diagram shape.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// `src -> gain -> integrator -> gain -> ...`.
    Chain,
    /// A chain of instances of one four-block subsystem (gain, integrator, gain, sum).
    Subsystems,
    /// Ten layers, each a fan-out to gains summed by one wide `sum`, then an integrator.
    FanIn,
}

impl Shape {
    /// Every shape, in table order.
    pub const ALL: [Shape; 3] = [Shape::Chain, Shape::Subsystems, Shape::FanIn];

    /// Its name in the table and in `SHAPE=`.
    pub fn name(self) -> &'static str {
        match self {
            Shape::Chain => "chain",
            Shape::Subsystems => "subsystems",
            Shape::FanIn => "fan-in",
        }
    }
}

/// The subsystem file [`Shape::Subsystems`] instantiates (the `pi.yaml` of the
/// diagrams, with its own parameter).
pub const STAGE: &str = "version: 1
params: { kp: 1.0, ki: 0.5 }
inports: { e: 1 }
outports: { u: 1 }
blocks:
  - { id: p, kind: gain, params: { k: $kp } }
  - { id: i, kind: integrator }
  - { id: ki, kind: gain, params: { k: $ki } }
  - { id: sum, kind: sum }
connections:
  - in.e -> p.u, i.u
  - i.y -> ki.u
  - p.y -> sum.u1
  - ki.y -> sum.u2
  - sum.y -> out.u
";

/// Blocks per instance of [`STAGE`].
const STAGE_BLOCKS: usize = 4;

/// Layers of [`Shape::FanIn`].
const LAYERS: usize = 10;

/// The YAML of a diagram of `shape` with about `n` blocks (subsystems expanded), run
/// for `steps` steps of 1 ms. [`Shape::Subsystems`] names its subsystem file
/// `stage.yaml`, next to the diagram.
pub fn yaml(shape: Shape, n: usize, steps: u64) -> String {
    let mut s = format!(
        "version: 1\nsim: {{ dt: 0.001, stop: {} }}\nblocks:\n  - {{ id: src, kind: sine }}\n",
        steps as f64 * 1e-3
    );
    let mut wires = String::from("connections:\n");
    match shape {
        Shape::Chain => {
            let mut prev = "src".to_string();
            for i in 0..n.saturating_sub(1) {
                let (id, kind) = if i % 2 == 0 {
                    (format!("g{i}"), "gain, params: { k: 0.5 }")
                } else {
                    (format!("i{i}"), "integrator")
                };
                writeln!(s, "  - {{ id: {id}, kind: {kind} }}").unwrap();
                writeln!(wires, "  - {prev}.y -> {id}.u").unwrap();
                prev = id;
            }
        }
        Shape::Subsystems => {
            let mut prev = "src.y".to_string();
            for i in 0..(n / STAGE_BLOCKS).max(1) {
                writeln!(
                    s,
                    "  - {{ id: s{i}, kind: subsystem, file: stage.yaml, params: {{ kp: {} }} }}",
                    1.0 + (i % 7) as f64 * 0.125
                )
                .unwrap();
                writeln!(wires, "  - {prev} -> s{i}.e").unwrap();
                prev = format!("s{i}.u");
            }
        }
        Shape::FanIn => {
            let width = (n / LAYERS).saturating_sub(2).max(2);
            let mut prev = "src".to_string();
            for l in 0..LAYERS {
                for j in 1..=width {
                    writeln!(
                        s,
                        "  - {{ id: g{l}_{j}, kind: gain, params: {{ k: 0.25 }} }}"
                    )
                    .unwrap();
                    writeln!(wires, "  - {prev}.y -> g{l}_{j}.u").unwrap();
                    writeln!(wires, "  - g{l}_{j}.y -> sum{l}.u{j}").unwrap();
                }
                let signs = "+".repeat(width);
                writeln!(
                    s,
                    "  - {{ id: sum{l}, kind: sum, params: {{ signs: '{signs}' }} }}"
                )
                .unwrap();
                writeln!(s, "  - {{ id: int{l}, kind: integrator }}").unwrap();
                writeln!(wires, "  - sum{l}.y -> int{l}.u").unwrap();
                prev = format!("int{l}");
            }
        }
    }
    s + &wires
}

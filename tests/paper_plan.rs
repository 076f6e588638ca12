//! The paper loop's plan as the allocation test and the `paper_loop` bench run it: shared
//! by both through `#[path]` (neither is part of the `integration` test binary).

use std::path::Path;

use ferrolink::graph::compile::parse_overrides;
use ferrolink::graph::{compile_file, Plan};

/// `diagrams/paper_lissajous.yaml` with `sim.stop = stop`; with `every_step`, logging
/// what `log: { every: 1, signals: all }` would plan: every port of every block (and the
/// pose) at every step.
pub fn paper_plan(stop: f64, every_step: bool) -> Plan {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let set = parse_overrides(&[format!("sim.stop={stop}")]).expect("override");
    let mut plan = compile_file(&root.join("diagrams/paper_lissajous.yaml"), &set)
        .unwrap_or_else(|e| panic!("{e}"));
    if every_step {
        for b in &mut plan.blocks {
            b.log_every = Some(1);
            b.log_ports.iter_mut().for_each(|p| *p = true);
        }
        if let Some(p) = plan.pose.as_mut() {
            p.every = 1;
        }
    }
    plan
}

//! The cost of writing an element in the diagram instead of in Rust: the PID baseline
//! (`diagrams/baseline_lissajous.yaml`, the attitude PID as the library's `pid`, `gain`
//! and `sum` kinds) against the same diagram with that PID written as an `ode` and an
//! `expression` block (`diagrams/baseline_expression_pid.yaml`), the full 180 s flight at
//! dt = 1 ms with RK4 and no log, on the interpreter and on each diagram's generated
//! kernel. The two flights are the same to the bit (checked here on the final plant
//! state, and at every step by `tests/user_blocks.rs`).
//!
//! `cargo bench --bench expr_pid` prints a Markdown table of medians; `REPEAT=N`
//! (default 7) runs per mode, interleaved; `STOP=S` shortens the flight.

mod common;
/// `ferrolink codegen diagrams/baseline_lissajous.yaml` (committed; `tests/kernels.rs`
/// checks it is current).
mod lib_kernel {
    include!("../tools/src/kernels/baseline_lissajous.rs");
}
/// `ferrolink codegen diagrams/baseline_expression_pid.yaml` (committed; checked by
/// `tests/kernels.rs`).
mod expr_kernel {
    include!("../tests/kernels/baseline_expression_pid.rs");
}

use std::path::Path;

use common::{env, median, timed, Times};
use ferrolink::graph::compile::parse_overrides;
use ferrolink::graph::recorder::NullRecorder;
use ferrolink::graph::sim::Kernel;
use ferrolink::graph::{compile_file, Plan, RunOptions, Simulator, Status};

fn plan(diagram: &str, stop: f64) -> Plan {
    let set = parse_overrides(&[format!("sim.stop={stop}")]).unwrap();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(diagram);
    compile_file(&path, &set).unwrap_or_else(|e| panic!("{e}"))
}

/// One run without a log: its times and the final plant state.
fn run<K: Kernel>(plan: &Plan, mut sim: Simulator<'_, K>) -> (Times, Vec<f64>) {
    let times = timed(|| {
        let out = sim.run(&mut NullRecorder, RunOptions::default());
        assert_eq!(out.status, Status::Completed, "{:?}", out.status);
    });
    let quad = &plan.blocks[plan.block_index("quad").expect("a block `quad`")];
    (times, sim.continuous_state()[quad.xc.clone()].to_vec())
}

const MODES: [&str; 4] = [
    "pid kind, interpreter",
    "ode + expression, interpreter",
    "pid kind, generated kernel",
    "ode + expression, generated kernel",
];

fn main() {
    let stop: f64 = env("STOP", 180.0);
    let repeat: usize = env("REPEAT", 7).max(1);
    let lib = plan("diagrams/baseline_lissajous.yaml", stop);
    let own = plan("diagrams/baseline_expression_pid.yaml", stop);
    let mut wall = vec![Vec::new(); MODES.len()];
    let mut cpu = vec![Vec::new(); MODES.len()];
    let mut finals = vec![Vec::new(); MODES.len()];
    for _ in 0..repeat {
        for (m, _) in MODES.iter().enumerate() {
            let (t, x) = match m {
                0 => run(&lib, Simulator::new(&lib)),
                1 => run(&own, Simulator::new(&own)),
                2 => {
                    let k = lib_kernel::BaselineLissajous::new(&lib).unwrap();
                    run(&lib, Simulator::with_kernel(&lib, k))
                }
                _ => {
                    let k = expr_kernel::BaselineExpressionPid::new(&own).unwrap();
                    run(&own, Simulator::with_kernel(&own, k))
                }
            };
            wall[m].push(t.wall);
            cpu[m].push(t.cpu);
            finals[m] = x;
        }
    }
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for m in 1..MODES.len() {
        assert_eq!(
            bits(&finals[m]),
            bits(&finals[0]),
            "{}: final plant state",
            MODES[m]
        );
    }
    println!(
        "PID baseline, {stop} s at dt 1 ms, RK4, no log; medians of {repeat} interleaved runs"
    );
    println!("(every mode's final plant state is the same to the bit)\n");
    println!("| mode | wall s | CPU s | / pid kind, same evaluation (CPU) |");
    println!("|---|---:|---:|---:|");
    for (m, name) in MODES.iter().enumerate() {
        let (w, c) = (median(wall[m].clone()), median(cpu[m].clone()));
        let base = median(cpu[m & !1].clone());
        println!("| {name} | {w:.3} | {c:.3} | {:.2} |", c / base);
    }
}

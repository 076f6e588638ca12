//! The paper loop at full length: `diagrams/paper_lissajous.yaml`, 180 s at dt = 1 ms
//! with RK4 (180 000 steps, 61 blocks, 104 states), run by the framework (interpreter
//! and generated kernel) without a log, with the diagram's default MCAP log (100 Hz) and
//! with every signal at every step, and by the hand-fused loop of `tests/fused_paper.rs`
//! (the same arithmetic as one function, checked bit-identical by
//! `tests/fused_matches.rs`, and here again on the final plant state after the full
//! flight).
//!
//! `cargo bench --bench paper_loop` prints a Markdown table of medians, and each mode's
//! fastest run. `REPEAT=N` (default 5) sets the runs per mode, `STOP=S` shortens the
//! flight, `ONLY=name` (one of `none`, `default`, `every`, `generated`,
//! `generated-default`, `generated-every`, `fused`) runs one mode once, for a profiler.
//! `generated` is the framework on the kernel `ferrolink codegen` generates for the
//! diagram (`tools/src/kernels/paper_lissajous.rs`).
//!
//! Besides wall time it reports CPU time per thread (Linux `/proc`): the simulation
//! thread's, and the MCAP writer thread's. On a machine shared with other work, wall time
//! measures the machine as much as the code; CPU time does not.

mod common;
#[path = "../tests/fused_paper.rs"]
#[allow(dead_code)]
mod fused_paper;
#[path = "../tests/paper_plan.rs"]
mod paper_plan;
/// The kernel `ferrolink codegen diagrams/paper_lissajous.yaml` generates (committed;
/// `tests/kernels.rs` checks it is current).
mod kernel {
    include!("../tools/src/kernels/paper_lissajous.rs");
}

use std::hint::black_box;

use common::{env, median, timed, Times};
use ferrolink::graph::mcap_log::{McapRecorder, RunInfo};
use ferrolink::graph::recorder::{NullRecorder, Recorder};
use ferrolink::graph::sim::Kernel;
use ferrolink::graph::{Plan, RunOptions, Simulator, Status};
use paper_plan::paper_plan;

/// How a mode logs.
#[derive(Clone, Copy, PartialEq)]
enum Log {
    None,
    Default,
    Everything,
}

/// The plan of a mode that logs as `log` says.
fn plan(stop: f64, log: Log) -> Plan {
    paper_plan(stop, log == Log::Everything)
}

/// One framework run: its times, the log's messages and bytes, the final plant state;
/// with `generated`, evaluated by the generated kernel instead of the interpreter.
fn framework(plan: &Plan, log: Log, generated: bool) -> (Times, u64, u64, Vec<f64>) {
    if generated {
        let k = kernel::PaperLissajous::new(plan).unwrap_or_else(|e| panic!("{e}"));
        framework_with(plan, log, Simulator::with_kernel(plan, k))
    } else {
        framework_with(plan, log, Simulator::new(plan))
    }
}

fn framework_with<K: Kernel>(
    plan: &Plan,
    log: Log,
    mut sim: Simulator<'_, K>,
) -> (Times, u64, u64, Vec<f64>) {
    let path =
        std::env::temp_dir().join(format!("ferrolink-bench-paper-{}.mcap", std::process::id()));
    let mut mcap = McapRecorder::new(&path, RunInfo::default());
    let mut null = NullRecorder;
    let rec: &mut dyn Recorder = if log == Log::None {
        &mut null
    } else {
        &mut mcap
    };
    let times = timed(|| {
        let out = sim.run(rec, RunOptions::default());
        assert_eq!(out.status, Status::Completed, "{:?}", out.status);
    });
    let quad = &plan.blocks[plan.block_index("quad").expect("a block `quad`")];
    let plant = sim.continuous_state()[quad.xc.clone()].to_vec();
    let st = mcap.stats().unwrap_or_default();
    let _ = std::fs::remove_file(&path);
    (times, st.messages, st.bytes, plant)
}

/// One fused run: its times and final plant state. The loop's constants come through
/// `black_box`, so nothing is folded into the code.
fn fused(stop: f64) -> (Times, Vec<f64>) {
    let mut f = black_box(fused_paper::Fused::new(stop, 0));
    let mut last = 0.0;
    let times = timed(|| f.run(|_, x, _| last = x[10]));
    black_box(last);
    (times, f.x[..fused_paper::PLANT].to_vec())
}

/// A mode: how the framework logs and whether it runs the generated kernel, or the
/// fused loop (`None`).
type Mode = Option<(Log, bool)>;

const MODES: [(&str, Mode); 7] = [
    ("framework, no log (NullRecorder)", Some((Log::None, false))),
    (
        "framework, generated kernel, no log",
        Some((Log::None, true)),
    ),
    (
        "framework, default MCAP log (100 Hz)",
        Some((Log::Default, false)),
    ),
    (
        "framework, generated kernel, default MCAP log",
        Some((Log::Default, true)),
    ),
    (
        "framework, MCAP every signal every step",
        Some((Log::Everything, false)),
    ),
    (
        "framework, generated kernel, MCAP every signal every step",
        Some((Log::Everything, true)),
    ),
    ("hand-fused loop", None),
];
const FUSED: usize = MODES.len() - 1;

fn main() {
    let stop: f64 = env("STOP", 180.0);
    if let Ok(only) = std::env::var("ONLY") {
        return run_only(&only, stop);
    }
    let repeat: usize = env("REPEAT", 5).max(1);
    let steps = (stop / 0.001).round();
    println!(
        "paper_lissajous.yaml, {stop} s at dt = 1 ms, rk4 ({steps} steps), median of {repeat} runs\n"
    );
    let plans: Vec<Option<Plan>> = MODES
        .iter()
        .map(|(_, m)| m.map(|(l, _)| plan(stop, l)))
        .collect();
    let mut times: Vec<Vec<Times>> = vec![Vec::new(); MODES.len()];
    let mut logs = vec![(0u64, 0u64); MODES.len()];
    let mut finals: Vec<Vec<f64>> = vec![Vec::new(); MODES.len()];
    // Interleaved, so a slow spell of the machine hits every mode alike.
    for _ in 0..repeat {
        for (i, (_, mode)) in MODES.iter().enumerate() {
            let t = match (mode, &plans[i]) {
                (Some((l, g)), Some(p)) => {
                    let (t, n, b, x) = framework(p, *l, *g);
                    (logs[i], finals[i]) = ((n, b), x);
                    t
                }
                _ => {
                    let (t, x) = fused(stop);
                    finals[i] = x;
                    t
                }
            };
            times[i].push(t);
        }
    }
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (i, (name, _)) in MODES.iter().enumerate() {
        assert_eq!(
            bits(&finals[i]),
            bits(&finals[FUSED]),
            "{name}: final plant state differs from the fused loop's"
        );
    }
    let med = |i: usize, f: fn(&Times) -> f64| median(times[i].iter().map(f).collect());
    let wall: Vec<f64> = (0..MODES.len()).map(|i| med(i, |t| t.wall)).collect();
    let cpu: Vec<f64> = (0..MODES.len()).map(|i| med(i, |t| t.cpu)).collect();
    let other: Vec<f64> = (0..MODES.len()).map(|i| med(i, |t| t.other)).collect();
    // The fastest run of each mode: on a shared machine the least disturbed one.
    let best: Vec<f64> = (0..MODES.len())
        .map(|i| {
            times[i]
                .iter()
                .map(|t| t.wall)
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    println!(
        "| mode | wall s | CPU s, simulation thread | CPU s, log writer | steps/s | real-time factor | / fused (wall; CPU) | / no log (wall; CPU) | best wall s (/ fused best) | log |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    for (i, (name, mode)) in MODES.iter().enumerate() {
        let log = match logs[i] {
            (0, _) => "-".to_string(),
            (n, b) => format!("{n} messages, {:.0} MB", b as f64 / 1e6),
        };
        let (writer, vs_unlogged) = match (mode, logs[i]) {
            (Some((_, generated)), (n, _)) if n > 0 => {
                // Against the unlogged run of the same kernel.
                let u = MODES
                    .iter()
                    .position(|(_, m)| *m == Some((Log::None, *generated)))
                    .expect("an unlogged mode of each kernel");
                (
                    format!("{:.3}", other[i]),
                    format!("{:.2}; {:.2}", wall[i] / wall[u], cpu[i] / cpu[u]),
                )
            }
            _ => ("-".to_string(), "-".to_string()),
        };
        println!(
            "| {name} | {:.3} | {:.3} | {writer} | {:.0} | {:.0} | {:.2}; {:.2} | {vs_unlogged} | {:.3} ({:.2}) | {log} |",
            wall[i],
            cpu[i],
            steps / wall[i],
            stop / wall[i],
            wall[i] / wall[FUSED],
            cpu[i] / cpu[FUSED],
            best[i],
            best[i] / best[FUSED],
        );
    }
    println!(
        "\nsteps/s and real-time factor from wall time; final plant state of every mode \
         bit-identical to the fused loop's."
    );
}

/// One mode once, for `perf record`.
fn run_only(only: &str, stop: f64) {
    let (log, generated) = match only {
        "none" => (Log::None, false),
        "default" => (Log::Default, false),
        "every" => (Log::Everything, false),
        "generated" => (Log::None, true),
        "generated-default" => (Log::Default, true),
        "generated-every" => (Log::Everything, true),
        "fused" => {
            let (t, _) = fused(stop);
            println!("hand-fused: {:.3} s wall, {:.3} s CPU", t.wall, t.cpu);
            return;
        }
        _ => panic!(
            "ONLY must be none, default, every, generated, generated-default, \
             generated-every or fused, got {only}"
        ),
    };
    let (t, n, bytes, _) = framework(&plan(stop, log), log, generated);
    println!(
        "framework ({only}): {:.3} s wall, {:.3} s CPU, {:.3} s CPU in other threads, \
         {n} messages, {:.1} MB",
        t.wall,
        t.cpu,
        t.other,
        bytes as f64 / 1e6
    );
}

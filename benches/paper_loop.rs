//! The paper loop at full length: `diagrams/paper_lissajous.yaml`, 180 s at dt = 1 ms
//! with RK4 (180 000 steps, 61 blocks, 104 states), run by the framework without a log,
//! with the diagram's default MCAP log (100 Hz) and with every signal at every step, and
//! by the hand-fused loop of `tests/fused_paper.rs` (the same arithmetic as one function,
//! checked bit-identical by `tests/fused_matches.rs`).
//!
//! `cargo bench --bench paper_loop` prints a Markdown table of medians. `REPEAT=N`
//! (default 5) sets the runs per mode, `STOP=S` shortens the flight, `ONLY=name` (one of
//! `none`, `default`, `every`, `fused`) runs one mode alone, for a profiler.

#[path = "../tests/fused_paper.rs"]
#[allow(dead_code)]
mod fused_paper;

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use ferrolink::graph::compile::parse_overrides;
use ferrolink::graph::mcap_log::{McapRecorder, RunInfo};
use ferrolink::graph::recorder::{NullRecorder, Recorder};
use ferrolink::graph::{compile_file, Plan, RunOptions, Simulator, Status};

/// How a mode logs.
#[derive(Clone, Copy, PartialEq)]
enum Log {
    None,
    Default,
    Everything,
}

fn plan(stop: f64, log: Log) -> Plan {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let set = parse_overrides(&[format!("sim.stop={stop}")]).expect("override");
    let mut plan =
        compile_file(&root.join("diagrams/paper_lissajous.yaml"), &set).unwrap_or_else(|e| {
            panic!("{e}");
        });
    if log == Log::Everything {
        // What `log: { every: 1, signals: all }` would plan: every port of every block
        // (and the pose) at every step.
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

/// CPU seconds this thread has run (Linux: `/proc/thread-self/schedstat`, in ns), so a
/// loaded machine does not inflate the number the way it inflates wall time.
fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

/// Wall and CPU seconds of this thread.
struct Times {
    wall: f64,
    cpu: f64,
}

/// One framework run; its times, and the log's messages and bytes.
fn framework(plan: &Plan, log: Log) -> (Times, u64, u64) {
    let path =
        std::env::temp_dir().join(format!("ferrolink-bench-paper-{}.mcap", std::process::id()));
    let mut mcap = McapRecorder::new(&path, RunInfo::default());
    let mut null = NullRecorder;
    let rec: &mut dyn Recorder = if log == Log::None {
        &mut null
    } else {
        &mut mcap
    };
    let (t0, c0) = (Instant::now(), thread_cpu());
    let out = Simulator::new(plan).run(rec, RunOptions::default());
    let times = Times {
        wall: t0.elapsed().as_secs_f64(),
        cpu: thread_cpu() - c0,
    };
    assert_eq!(out.status, Status::Completed, "{:?}", out.status);
    let st = mcap.stats().unwrap_or_default();
    let _ = std::fs::remove_file(&path);
    (times, st.messages, st.bytes)
}

/// One fused run; wall seconds. The final state goes through `black_box` so nothing is
/// optimised away, and the constants come through it so nothing is folded in.
fn fused(stop: f64) -> Times {
    let mut f = black_box(fused_paper::Fused::new(stop, 0));
    let (t0, c0) = (Instant::now(), thread_cpu());
    let mut last = 0.0;
    f.run(|_, x, _| last = x[10]);
    let times = Times {
        wall: t0.elapsed().as_secs_f64(),
        cpu: thread_cpu() - c0,
    };
    black_box((last, &f.x));
    times
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    if let Ok(only) = std::env::var("ONLY") {
        return run_only(&only);
    }
    let stop: f64 = std::env::var("STOP")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(180.0);
    let repeat: usize = std::env::var("REPEAT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5)
        .max(1);
    let steps = (stop / 0.001).round();
    println!(
        "paper_lissajous.yaml, {stop} s at dt = 1 ms, rk4 ({steps} steps), median of {repeat} runs\n"
    );
    // Interleave the modes so a machine-wide slowdown hits them all alike.
    let modes = [
        ("framework, no log (NullRecorder)", Some(Log::None)),
        ("framework, default MCAP log (100 Hz)", Some(Log::Default)),
        (
            "framework, MCAP every signal every step",
            Some(Log::Everything),
        ),
        ("hand-fused loop", None),
    ];
    let plans: Vec<Option<Plan>> = modes
        .iter()
        .map(|(_, m)| m.map(|l| plan(stop, l)))
        .collect();
    let mut walls: Vec<Vec<f64>> = vec![Vec::new(); modes.len()];
    let mut cpus: Vec<Vec<f64>> = vec![Vec::new(); modes.len()];
    let mut logs = vec![(0u64, 0u64); modes.len()];
    for _ in 0..repeat {
        for (i, (_, mode)) in modes.iter().enumerate() {
            let times = match (mode, &plans[i]) {
                (Some(l), Some(p)) => {
                    let (t, n, b) = framework(p, *l);
                    logs[i] = (n, b);
                    t
                }
                _ => fused(stop),
            };
            walls[i].push(times.wall);
            cpus[i].push(times.cpu);
        }
    }
    let wall: Vec<f64> = walls.into_iter().map(median).collect();
    let cpu: Vec<f64> = cpus.into_iter().map(median).collect();
    println!(
        "| mode | wall s | CPU s | steps/s | real-time factor | / fused (wall, CPU) | / no log (wall, CPU) | log |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---|");
    for (i, (name, mode)) in modes.iter().enumerate() {
        let log = match logs[i] {
            (0, _) => "-".to_string(),
            (n, b) => format!("{n} messages, {:.1} MB", b as f64 / 1e6),
        };
        let vs_unlogged = if mode.is_some() {
            format!("{:.2}, {:.2}", wall[i] / wall[0], cpu[i] / cpu[0])
        } else {
            "-".into()
        };
        println!(
            "| {name} | {:.3} | {:.3} | {:.0} | {:.0} | {:.2}, {:.2} | {vs_unlogged} | {log} |",
            wall[i],
            cpu[i],
            steps / wall[i],
            stop / wall[i],
            wall[i] / wall[3],
            cpu[i] / cpu[3],
        );
    }
    println!(
        "\nCPU s: CPU time of the simulation thread (the MCAP writer runs on a thread of its \
         own); steps/s and real-time factor from wall time."
    );
}

/// One mode alone, for `perf record`.
fn run_only(only: &str) {
    let stop: f64 = std::env::var("STOP")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(180.0);
    let log = match only {
        "none" => Log::None,
        "default" => Log::Default,
        "every" => Log::Everything,
        "fused" => {
            let t = fused(stop);
            println!("hand-fused: {:.3} s wall, {:.3} s CPU", t.wall, t.cpu);
            return;
        }
        _ => panic!("ONLY must be none, default, every or fused, got {only}"),
    };
    let (t, n, _) = framework(&plan(stop, log), log);
    println!(
        "framework ({only}): {:.3} s wall, {:.3} s CPU, {n} messages",
        t.wall, t.cpu
    );
}

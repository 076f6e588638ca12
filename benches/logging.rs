//! Logging cost: a 50-signal diagram at 1 kHz for 180 s, without a log, with every
//! signal at every step, and at the default decimation. Run with `cargo bench --bench
//! logging`; prints wall time, file size and messages per second. `STOP=S` shortens the
//! flight.
//!
//! The diagram is 50 blocks with one scalar output each (50 channels: the worst case
//! for message count, which dominates MCAP size and write time), integrating sines so
//! the simulation itself is not free.

use std::time::Instant;

use ferrolink::graph::mcap_log::{McapRecorder, RunInfo};
use ferrolink::graph::recorder::{NullRecorder, Recorder};
use ferrolink::graph::{compile_str, RunOptions, Simulator, Status};

fn diagram(every: Option<u64>) -> String {
    let stop: f64 = std::env::var("STOP")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(180.0);
    let mut s = format!("version: 1\nsim: {{ dt: 0.001, stop: {stop} }}\nblocks:\n");
    for i in 0..25 {
        s += &format!(
            "  - {{ id: s{i}, kind: sine, params: {{ frequency: {} }} }}\n",
            0.1 + 0.01 * i as f64
        );
        s += &format!("  - {{ id: x{i}, kind: integrator }}\n");
    }
    s += "connections:\n";
    for i in 0..25 {
        s += &format!("  - s{i}.y -> x{i}.u\n");
    }
    if let Some(n) = every {
        s += &format!("log: {{ every: {n} }}\n");
    }
    s
}

fn run(every: Option<u64>, log: bool) -> (f64, u64, u64) {
    let plan = compile_str(
        &diagram(every),
        "bench.yaml",
        std::path::Path::new("."),
        &[],
    )
    .expect("compiles");
    let path = std::env::temp_dir().join("ferrolink-bench-logging.mcap");
    let mut mcap = McapRecorder::new(&path, RunInfo::default());
    let mut null = NullRecorder;
    let rec: &mut dyn Recorder = if log { &mut mcap } else { &mut null };
    let t0 = Instant::now();
    let out = Simulator::new(&plan).run(rec, RunOptions::default());
    let wall = t0.elapsed().as_secs_f64();
    assert_eq!(out.status, Status::Completed);
    let st = mcap.stats().unwrap_or_default();
    (wall, st.messages, st.bytes)
}

fn main() {
    let stop = std::env::var("STOP").unwrap_or_else(|_| "180".into());
    println!("50 signals (50 blocks, 1 channel each), dt = 1 ms, stop {stop} s, rk4");
    println!(
        "{:<34} {:>8} {:>12} {:>10} {:>14}",
        "case", "wall s", "messages", "MB", "messages/s"
    );
    let cases: [(&str, Option<u64>, bool); 4] = [
        ("no log", None, false),
        ("default log (100 Hz = every 10)", None, true),
        ("every step (every: 1)", Some(1), true),
        ("every: 100 (10 Hz)", Some(100), true),
    ];
    for (name, every, log) in cases {
        let (wall, n, bytes) = run(every, log);
        let rate = if n > 0 {
            format!("{:.0}", n as f64 / wall)
        } else {
            "-".into()
        };
        println!(
            "{name:<34} {wall:>8.3} {n:>12} {:>10.1} {rate:>14}",
            bytes as f64 / 1e6
        );
    }
}

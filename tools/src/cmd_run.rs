//! `ferrolink run FILE`: compile, simulate, summarise.

use std::path::Path;
use std::time::Instant;

use ferrolink_graph::recorder::NullRecorder;
use ferrolink_graph::{RunOptions, Simulator, Status};

use crate::progress::Progress;

/// How many final values the summary prints before eliding the rest.
const MAX_FINAL_LINES: usize = 40;

/// Runs `file`.
pub fn run(file: &Path, mut set: Vec<String>, stop: Option<f64>, quiet: bool) -> u8 {
    if let Some(s) = stop {
        set.push(format!("sim.stop={s}"));
    }
    let plan = match crate::compile(file, &set) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let mut sim = Simulator::new(&plan);
    let mut progress = Progress::new(quiet);
    let mut report = |k, n| progress.update(k, n);
    let started = Instant::now();
    let outcome = sim.run(&mut NullRecorder, RunOptions { progress: Some(&mut report), cancel: None });
    let wall = started.elapsed().as_secs_f64();
    progress.finish();
    match &outcome.status {
        Status::Completed => {
            if !quiet {
                println!(
                    "{}: {} steps, {} s simulated in {:.3} s wall ({:.0}x real time), solver {}",
                    file.display(),
                    outcome.step,
                    outcome.t,
                    wall,
                    outcome.t / wall.max(1e-9),
                    plan.sim.solver
                );
                print_final_values(&plan, sim.signals());
            }
            crate::OK
        }
        Status::Failed(e) => {
            eprintln!("{}: error: simulation failed: {e}", file.display());
            crate::SIM_FAILED
        }
        Status::Cancelled => {
            eprintln!("{}: run cancelled at t = {} s", file.display(), outcome.t);
            crate::SIM_FAILED
        }
    }
}

fn print_final_values(plan: &ferrolink_graph::Plan, signals: &[f64]) {
    let mut lines = Vec::new();
    for (b, pb) in plan.blocks.iter().enumerate() {
        for (p, port) in pb.block.spec().outputs().iter().enumerate() {
            let v = &signals[plan.output_range(b, p)];
            let shown: Vec<String> = v.iter().take(6).map(|x| format!("{x:.6}")).collect();
            let more = if v.len() > 6 { format!(", ... ({} elements)", v.len()) } else { String::new() };
            lines.push(format!("  {}.{} = [{}{}]", pb.path, port.name, shown.join(", "), more));
        }
    }
    println!("final values:");
    for l in lines.iter().take(MAX_FINAL_LINES) {
        println!("{l}");
    }
    if lines.len() > MAX_FINAL_LINES {
        println!("  ... {} more outputs", lines.len() - MAX_FINAL_LINES);
    }
}

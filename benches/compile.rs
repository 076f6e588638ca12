//! Scaling with the size of the diagram: compile time (the path `ferrolink check`
//! takes: read the file, parse, every pass) of generated diagrams of 1k, 10k and 100k
//! blocks, and the run loop's cost per block and step at 100 to 100k blocks.
//!
//! `cargo bench --bench compile` prints two Markdown tables. Both should be flat in the
//! per-block columns: a compile pass that searches a list per block, or a step that
//! does more than a fixed amount of work per block, shows up as a column growing with
//! the size. `MAX_BLOCKS=N` (default 100000) leaves out the larger sizes, for a quick
//! run; `REPEAT=N` (default 3) sets the runs per measurement (the median is shown);
//! `ONLY=compile` or `ONLY=run` runs one table; `SHAPE=chain|subsystems|fan-in` one
//! shape of the compile table and `BLOCKS=N` one size of either (for a profiler).
//!
//! Times are the CPU time of the thread (Linux `/proc`), which a machine shared with
//! other work disturbs less than wall time.

mod common;
#[path = "compile/diagrams.rs"]
mod diagrams;

use std::path::{Path, PathBuf};

use common::{env, median, timed};
use diagrams::Shape;
use ferrolink::graph::recorder::NullRecorder;
use ferrolink::graph::{compile_file, Plan, RunOptions, Simulator, Status};

/// Sizes of the compile table.
const COMPILE_SIZES: [usize; 3] = [1_000, 10_000, 100_000];
/// Sizes of the run table.
const RUN_SIZES: [usize; 4] = [100, 1_000, 10_000, 100_000];
/// Block-steps per run measurement: the step count is this over the block count, so
/// every size runs about as long.
const BLOCK_STEPS: u64 = 4_000_000;

/// A folder of its own for the generated files.
fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ferrolink-bench-compile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    std::fs::write(dir.join("stage.yaml"), diagrams::STAGE).expect("writes stage.yaml");
    dir
}

/// Writes the diagram and compiles it as `ferrolink check` does.
fn compile(dir: &Path, shape: Shape, n: usize, steps: u64) -> Plan {
    let path = dir.join(format!("{}-{n}.yaml", shape.name()));
    std::fs::write(&path, diagrams::yaml(shape, n, steps)).expect("writes the diagram");
    compile_file(&path, &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// The sizes of `sizes` up to `max`, or only `BLOCKS` when it is set.
fn sizes(sizes: &[usize], max: usize) -> Vec<usize> {
    let only: usize = env("BLOCKS", 0);
    sizes
        .iter()
        .copied()
        .filter(|&n| n <= max && (only == 0 || n == only))
        .collect()
}

fn compile_table(dir: &Path, max: usize, repeat: usize) {
    let only: Option<String> = std::env::var("SHAPE").ok();
    println!("| diagram | blocks | compile (s CPU) | µs per block |");
    println!("|---|---:|---:|---:|");
    for shape in Shape::ALL {
        if only.as_deref().is_some_and(|o| o != shape.name()) {
            continue;
        }
        for n in sizes(&COMPILE_SIZES, max) {
            let mut blocks = 0;
            let cpu: Vec<f64> = (0..repeat)
                .map(|_| timed(|| blocks = compile(dir, shape, n, 10).blocks.len()).cpu)
                .collect();
            let cpu = median(cpu);
            println!(
                "| {} | {blocks} | {cpu:.3} | {:.1} |",
                shape.name(),
                cpu * 1e6 / blocks as f64
            );
        }
    }
}

fn run_table(dir: &Path, max: usize, repeat: usize) {
    println!(
        "| chain blocks | steps (rk4) | Simulator::new (s CPU) | run (s CPU) | ns per block-step |"
    );
    println!("|---:|---:|---:|---:|---:|");
    for n in sizes(&RUN_SIZES, max) {
        let steps = (BLOCK_STEPS / n as u64).max(10);
        let plan = compile(dir, Shape::Chain, n, steps);
        let (mut new, mut run) = (Vec::new(), Vec::new());
        for _ in 0..repeat {
            let mut sim = None;
            new.push(timed(|| sim = Some(Simulator::new(&plan))).cpu);
            let mut sim = sim.expect("built");
            run.push(
                timed(|| {
                    let out = sim.run(&mut NullRecorder, RunOptions::default());
                    assert_eq!(out.status, Status::Completed, "{:?}", out.status);
                })
                .cpu,
            );
        }
        let run = median(run);
        // `stop / dt` steps after step 0, and step 0: every block evaluated steps + 1 times.
        let block_steps = plan.blocks.len() as f64 * (plan.stop_steps + 1) as f64;
        println!(
            "| {} | {} | {:.4} | {run:.4} | {:.1} |",
            plan.blocks.len(),
            plan.stop_steps,
            median(new),
            run * 1e9 / block_steps
        );
    }
}

fn main() {
    let max: usize = env("MAX_BLOCKS", 100_000);
    let repeat: usize = env("REPEAT", 3).max(1);
    let only = std::env::var("ONLY").unwrap_or_default();
    let dir = scratch();
    if only != "run" {
        compile_table(&dir, max, repeat);
        println!();
    }
    if only != "compile" {
        run_table(&dir, max, repeat);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

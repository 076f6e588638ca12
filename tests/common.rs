//! Helpers shared by the integration tests.

use std::path::{Path, PathBuf};

use ferrolink::graph::compile::parse_overrides;
use ferrolink::graph::recorder::MemoryRecorder;
use ferrolink::graph::{compile_file, compile_str, Outcome, Plan, RunOptions, Simulator};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Compiles diagram text; panics with the diagnostics on error.
pub fn plan(text: &str) -> Plan {
    compile_str(text, "test.yaml", &root().join("tests/fixtures"), &[])
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Compiles a file with `--set` overrides; panics with the diagnostics on error.
pub fn plan_file(path: &Path, set: &[&str]) -> Plan {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let o = parse_overrides(&set).unwrap_or_else(|e| panic!("{e}"));
    compile_file(path, &o).unwrap_or_else(|e| panic!("{e}"))
}

/// Runs a plan, recording every step.
pub fn run(plan: &Plan) -> (Outcome, MemoryRecorder) {
    let mut rec = MemoryRecorder::new(1);
    let out = Simulator::new(plan).run(&mut rec, RunOptions::default());
    (out, rec)
}

/// The recorded series of `name` (`block.port` or `block.port[i]`).
pub fn series(plan: &Plan, rec: &MemoryRecorder, name: &str) -> Vec<(f64, f64)> {
    rec.named(plan, name)
        .unwrap_or_else(|| panic!("no signal {name}"))
}

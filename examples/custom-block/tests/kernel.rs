//! The compiled kernel of the example's paper diagram: current with the diagram, used by
//! `run`, and the interpreter's results to the bit.

use std::path::{Path, PathBuf};
use std::process::Command;

const DIAGRAM: &str = "examples/custom-block/paper_super_twisting_roll.yaml";
const KERNEL: &str = "examples/custom-block/src/kernels/paper_super_twisting_roll.rs";

/// The repository root: every path in the example is written from there.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tool(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_ferrolink-st"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "ferrolink-st {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn the_committed_kernel_is_what_codegen_writes_now() {
    let now = tool(&["codegen", DIAGRAM, "--name", "PaperSuperTwistingRoll"]).stdout;
    let committed = std::fs::read(root().join(KERNEL)).unwrap();
    assert!(
        now == committed,
        "{KERNEL} is stale: regenerate it with `cargo run --manifest-path \
         examples/custom-block/Cargo.toml -- codegen {DIAGRAM} --name PaperSuperTwistingRoll > {KERNEL}`"
    );
}

#[test]
fn run_uses_the_kernel_and_logs_the_interpreters_bits() {
    let dir = std::env::temp_dir().join(format!("ferrolink-st-kernel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut csv = Vec::new();
    for (name, extra) in [("compiled", None), ("interpreted", Some("--interpreted"))] {
        let log = dir.join(format!("{name}.mcap"));
        let log = log.to_str().unwrap();
        let mut args = vec!["run", DIAGRAM, "--stop", "3", "--out", log];
        args.extend(extra);
        let out = String::from_utf8(tool(&args).stdout).unwrap();
        let says = out.contains("compiled kernel PaperSuperTwistingRoll");
        assert_eq!(says, extra.is_none(), "{name}: {out}");
        let to = dir.join(name);
        tool(&["export", log, "--csv", to.to_str().unwrap()]);
        let mut files: Vec<_> = std::fs::read_dir(&to)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        let texts: Vec<(String, String)> = files
            .iter()
            .map(|f| {
                let name = f.file_name().unwrap().to_string_lossy().into_owned();
                (name, std::fs::read_to_string(f).unwrap())
            })
            .collect();
        csv.push(texts);
    }
    // One CSV per channel: a channel per subsystem instance and per top-level block.
    assert_eq!(
        csv[0].len(),
        20,
        "channels: {:?}",
        csv[0].iter().map(|c| &c.0).collect::<Vec<_>>()
    );
    // Every channel, every sample, every digit: the CSV prints shortest round-trip floats.
    assert_eq!(csv[0], csv[1]);
    let _ = std::fs::remove_dir_all(&dir);
}

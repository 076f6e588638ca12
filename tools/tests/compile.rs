//! `run --compile` and `sweep --compile` end to end: a diagram the tool ships no kernel
//! for (`diagrams/paper_x_pid.yaml`) gets one compiled by cargo into the cache once, and
//! gives the interpreter's log byte for byte.
//!
//! Ignored by default, because it runs cargo on a kernel crate (release): CI runs it once
//! (`.ci/run`), after the release build of `examples/custom-block/`, whose compiled
//! third-party dependencies it reuses through the workspace's target folder. Measured on
//! the shared 2-core VM this was written on: 6 s when the ferrolink crates are compiled
//! for release already, 113 s wall (43 s of CPU) when they are compiled again (after a
//! change to their source), minutes when nothing is.
//!
//! `cargo test -p ferrolink-tools --test compile -- --ignored --nocapture`

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Instant;

use common::{root, text};

/// The workspace's target folder (the test binary is `target/debug/deps/compile-*`).
fn target_dir() -> PathBuf {
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_ferrolink"));
    exe.ancestors()
        .nth(2)
        .expect("target/debug/ferrolink")
        .to_path_buf()
}

/// A fresh folder for this test.
fn fresh(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ferrolink-compile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `ferrolink ARGS` in `dir/sub` with the cache at `cache`, started (not waited for).
fn start(
    dir: &Path,
    sub: &str,
    cache: &Path,
    args: &[&str],
    env: &[(&str, &str)],
) -> std::process::Child {
    let cwd = dir.join(sub);
    std::fs::create_dir_all(&cwd).unwrap();
    Command::new(env!("CARGO_BIN_EXE_ferrolink"))
        .args(args)
        .current_dir(&cwd)
        .env("FERROLINK_CACHE", cache)
        .env("CARGO_TARGET_DIR", target_dir())
        .envs(env.iter().copied())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the ferrolink binary runs")
}

fn finish(child: std::process::Child) -> Output {
    let out = child.wait_with_output().expect("it ends");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    out
}

fn read(p: PathBuf) -> Vec<u8> {
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
#[ignore = "compiles a kernel crate with cargo; CI runs it (.ci/run)"]
fn a_kernel_compiled_on_demand_is_built_once_and_gives_the_interpreters_log() {
    let dir = fresh("run");
    let cache = dir.join("cache");
    let diagram = root()
        .join("diagrams/paper_x_pid.yaml")
        .display()
        .to_string();
    // The same command line everywhere (the log records it; `--out` is relative).
    let run = [
        "run",
        "--compile",
        &diagram,
        "--stop",
        "2",
        "--out",
        "run.mcap",
    ];

    // Two at once on an empty cache: one compiles, the other waits for it.
    let started = Instant::now();
    let (a, b) = (
        start(&dir, "a", &cache, &run, &[]),
        start(&dir, "b", &cache, &run, &[]),
    );
    let (a, b) = (finish(a), finish(b));
    eprintln!(
        "first kernel build, two runs at once: {:.1} s",
        started.elapsed().as_secs_f64()
    );
    let both = text(&a) + &text(&b);
    assert_eq!(
        both.matches("compiling a kernel for this diagram (first time only)...")
            .count(),
        1,
        "{both}"
    );
    assert!(
        both.contains("waiting for another ferrolink compiling the same kernel"),
        "{both}"
    );
    for o in [&a, &b] {
        assert!(text(o).contains("compiled kernel OnDemand"), "{}", text(o));
    }

    // Then from the cache, without compiling.
    let started = Instant::now();
    let c = finish(start(&dir, "c", &cache, &run, &[]));
    eprintln!("from the cache: {:.2} s", started.elapsed().as_secs_f64());
    assert!(!text(&c).contains("compiling"), "{}", text(&c));
    assert!(
        text(&c).contains("compiled kernel OnDemand"),
        "{}",
        text(&c)
    );

    // No toolchain: the interpreter, with a note, and the same log to the byte.
    let none = dir.join("empty-cache");
    let d = finish(start(
        &dir,
        "d",
        &none,
        &run,
        &[("CARGO", "/nonexistent/cargo")],
    ));
    assert!(
        text(&d).contains("note: --compile: no Rust toolchain")
            && text(&d).contains("running on the interpreter"),
        "{}",
        text(&d)
    );
    assert!(text(&d).contains(", interpreted"), "{}", text(&d));
    let interpreted = read(dir.join("d/run.mcap"));
    for sub in ["a", "b", "c"] {
        assert!(
            read(dir.join(sub).join("run.mcap")) == interpreted,
            "{sub}/run.mcap differs from the interpreter's log"
        );
    }

    // A sweep on the cached kernel: the interpreter's summary to the byte.
    let sweep = |sub: &str, compile: bool| {
        let mut args = vec![
            "sweep",
            &diagram,
            "--stop",
            "1",
            "--set",
            "quad.mass=1.8,2.2",
            "--out",
            "s",
        ];
        if compile {
            args.push("--compile");
        }
        let o = finish(start(&dir, sub, &cache, &args, &[]));
        assert!(!text(&o).contains("compiling"), "{}", text(&o));
        read(dir.join(sub).join("s/summary.csv"))
    };
    assert!(
        sweep("e", true) == sweep("f", false),
        "sweep summaries differ"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

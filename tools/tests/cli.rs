//! The `ferrolink` binary end to end: exit codes, logs, inspect, export, rerun, graph.

use std::path::PathBuf;
use std::process::{Command, Output};

fn ferrolink(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ferrolink"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the ferrolink binary runs")
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn tmp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("ferrolink-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).display().to_string()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn exit_codes_say_ok_failed_and_diagram_error() {
    let ok = ferrolink(&["run", "diagrams/demo_servo.yaml", "--stop", "1", "-q"]);
    assert_eq!(ok.status.code(), Some(0), "{}", text(&ok));
    let bad = ferrolink(&["run", "diagrams/demo_servo.yaml", "--set", "kp=x"]);
    assert_eq!(bad.status.code(), Some(2), "{}", text(&bad));
    assert!(
        text(&bad).contains("`$kp` is x, set by `--set kp=x`"),
        "{}",
        text(&bad)
    );
    let nan = ferrolink(&[
        "run",
        "diagrams/demo_servo.yaml",
        "--set",
        "motor.num=[.nan]",
    ]);
    assert_eq!(
        nan.status.code(),
        Some(2),
        "a NaN parameter is rejected at compile time: {}",
        text(&nan)
    );
    let diagram = tmp("div.yaml");
    std::fs::write(
        &diagram,
        "version: 1\nsim: { dt: 0.01, stop: 1 }\nblocks:\n  - { id: z, kind: step, params: { time: 0.5, before: 1, after: 0 } }\n  - { id: inv, kind: product, params: { ops: '/' } }\nconnections:\n  - z.y -> inv.u1\n",
    )
    .unwrap();
    let log = tmp("div.mcap");
    let div = ferrolink(&["run", &diagram, "--out", &log]);
    assert_eq!(div.status.code(), Some(1), "{}", text(&div));
    assert!(
        text(&div).contains("block `inv` output `y`[0] is inf at t = 0.5 s"),
        "{}",
        text(&div)
    );
    let inspect = ferrolink(&["inspect", &log]);
    assert!(
        text(&inspect).contains("status: failed"),
        "the failed run's log is finished: {}",
        text(&inspect)
    );
}

#[test]
fn a_logged_run_can_be_inspected_exported_and_rerun_identically() {
    let log = tmp("demo.mcap");
    let run = ferrolink(&[
        "run",
        "diagrams/demo_servo.yaml",
        "--stop",
        "2",
        "--out",
        &log,
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run));
    assert!(text(&run).contains("messages"), "{}", text(&run));
    let inspect = ferrolink(&["inspect", &log]);
    let t = text(&inspect);
    assert!(
        t.contains("/motor")
            && t.contains("ferrolink/msg/TransferFunction")
            && t.contains("status: completed"),
        "{t}"
    );
    let dir = tmp("csv");
    let export = ferrolink(&["export", &log, "--csv", &dir]);
    assert_eq!(export.status.code(), Some(0), "{}", text(&export));
    let csv = std::fs::read_to_string(PathBuf::from(&dir).join("motor.csv")).unwrap();
    assert_eq!(csv.lines().next(), Some("t,y"));
    assert_eq!(
        csv.lines().count(),
        1 + 201,
        "every 10th of 2000 steps, plus t = 0"
    );
    let rerun = ferrolink(&["rerun", &log]);
    assert_eq!(rerun.status.code(), Some(0), "{}", text(&rerun));
    assert!(text(&rerun).contains("byte-identical"), "{}", text(&rerun));
}

#[test]
fn rerun_notices_a_different_log() {
    let log = tmp("changed.mcap");
    let run = ferrolink(&[
        "run",
        "diagrams/demo_servo.yaml",
        "--stop",
        "1",
        "--out",
        &log,
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run));
    // Flip one byte inside the last chunk's data: the rerun must not call it identical.
    let mut bytes = std::fs::read(&log).unwrap();
    let n = bytes.len();
    bytes[n / 2] ^= 0xff;
    std::fs::write(&log, bytes).unwrap();
    let rerun = ferrolink(&["rerun", &log]);
    assert_ne!(rerun.status.code(), Some(0), "{}", text(&rerun));
}

/// The SVG figures of the docs, with the diagram each is drawn from.
const FIGURES: [(&str, &str); 2] = [
    (
        "diagrams/paper_lissajous.yaml",
        "docs/figures/paper_lissajous.svg",
    ),
    ("diagrams/demo_servo.yaml", "docs/figures/demo_servo.svg"),
];

#[test]
fn the_svg_figures_in_the_docs_are_what_graph_draws() {
    for (diagram, figure) in FIGURES {
        let out = ferrolink(&["graph", diagram, "--format", "svg"]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out));
        let committed = std::fs::read(root().join(figure)).unwrap_or_default();
        assert!(
            out.stdout == committed,
            "{figure} is not what `graph` draws now; regenerate it from the repository root:\n  \
             cargo run -p ferrolink-tools -- graph {diagram} --format svg > {figure}"
        );
    }
}

#[test]
fn graph_svg_has_an_element_per_block_wire_and_instance_of_the_dot_graph() {
    for (diagram, _) in FIGURES {
        let svg = ferrolink(&["graph", diagram, "--format", "svg"]);
        let dot = ferrolink(&["graph", diagram, "--format", "dot"]);
        assert_eq!(svg.status.code(), Some(0), "{}", text(&svg));
        let svg = String::from_utf8(svg.stdout).expect("UTF-8");
        let dot = String::from_utf8(dot.stdout).expect("UTF-8");
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{diagram}: {e}"));
        let count = |class: &str| {
            doc.descendants()
                .filter(|n| {
                    n.attribute("class")
                        .is_some_and(|c| c.split(' ').any(|c| c == class))
                })
                .count()
        };
        // The DOT graph has a `[label=...]` line per node and per edge, the edges being
        // the ones with an arrow, and a `subgraph cluster_` per instance.
        let labelled = dot.lines().filter(|l| l.contains("[label=\"")).count();
        let edges = dot
            .lines()
            .filter(|l| l.contains(" -> ") && l.contains("[label=\""))
            .count();
        let clusters = dot.matches("subgraph cluster_").count();
        assert!(edges > 0, "{dot}");
        assert_eq!(count("block"), labelled - edges, "{diagram}");
        assert_eq!(count("wire"), edges, "{diagram}");
        assert_eq!(count("cluster"), clusters, "{diagram}");
    }
}

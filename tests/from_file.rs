//! `from_file`: playback of a CSV table (beside the diagram, and beside a subsystem's
//! file) and of a channel of an earlier run's log, the files attached to the new log,
//! a rebuild from those attachments alone, and located errors for log inputs (the CSV
//! errors are table cases in tests/cases).

use std::path::{Component, Path, PathBuf};

use approx::assert_relative_eq;
use ferrolink::graph::compile::compile_file_shown_as;
use ferrolink::graph::mcap_log::read::LogReader;
use ferrolink::graph::mcap_log::run_record::SOURCE_PREFIX;
use ferrolink::graph::mcap_log::{McapRecorder, RunInfo};
use ferrolink::graph::passes::parse::Role;
use ferrolink::graph::recorder::MemoryRecorder;
use ferrolink::graph::{compile_str, Plan, RunOptions, Simulator, Status};

use crate::common::{plan_file, root, run, series};

/// A fresh folder of this test process.
fn tmp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir()
        .join(format!("ferrolink-from-file-{}", std::process::id()))
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn fixture() -> Plan {
    plan_file(&root().join("tests/fixtures/from_file.yaml"), &[])
}

/// A straight reading of a fixture CSV: (t, row) pairs.
fn read_csv(path: &str) -> Vec<(f64, Vec<f64>)> {
    std::fs::read_to_string(root().join(path))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            (v[0], v[1..].to_vec())
        })
        .collect()
}

/// Linear interpolation of column `c` at `t`, the first and last values outside.
fn lerp(rows: &[(f64, Vec<f64>)], c: usize, t: f64) -> f64 {
    let i = rows.iter().rposition(|(s, _)| *s <= t).unwrap_or(0);
    if i + 1 == rows.len() || t <= rows[0].0 {
        return rows[i].1[c];
    }
    let ((t0, r0), (t1, r1)) = (&rows[i], &rows[i + 1]);
    r0[c] + (t - t0) / (t1 - t0) * (r1[c] - r0[c])
}

/// Runs `plan` into a log at `path` (and memory).
fn run_logged(plan: &Plan, path: &Path) -> MemoryRecorder {
    let info = RunInfo {
        command_line: "ferrolink run test".into(),
        overrides: vec![],
        tool: "ferrolink test".into(),
    };
    let mut mcap = McapRecorder::new(path, info);
    let mut mem = MemoryRecorder::new(1);
    let out = Simulator::new(plan).run(
        &mut ferrolink::graph::recorder::Tee {
            a: &mut mcap,
            b: &mut mem,
        },
        RunOptions::default(),
    );
    assert_eq!(out.status, Status::Completed);
    mem
}

/// The value of `s` at step `k`.
fn at(s: &[(f64, f64)], k: usize) -> f64 {
    s[k].1
}

#[test]
fn a_csv_plays_back_at_its_samples_between_them_and_after_them() {
    let plan = fixture();
    let (out, rec) = run(&plan);
    assert_eq!(out.status, Status::Completed);
    let rows = read_csv("tests/fixtures/from_file.csv");
    let (a, b) = (
        series(&plan, &rec, "lin.y[0]"),
        series(&plan, &rec, "lin.y[1]"),
    );
    assert_eq!(a.len(), 131);
    for (&(t, ya), &(_, yb)) in a.iter().zip(&b) {
        assert_relative_eq!(ya, lerp(&rows, 0, t), epsilon = 1e-12);
        assert_relative_eq!(yb, lerp(&rows, 1, t), epsilon = 1e-12);
    }
    // At the samples (steps 10, 25, 50, 100), at midpoints, and held after the last.
    for (k, ya, yb) in [
        (0, 0.0, 1.0),
        (5, 0.5, 0.0),
        (10, 1.0, -1.0),
        (25, 4.0, 2.0),
        (50, -2.0, 0.5),
        (75, 0.5, 1.75),
        (100, 3.0, 3.0),
        (130, 3.0, 3.0),
    ] {
        assert_relative_eq!(at(&a, k), ya, epsilon = 1e-12);
        assert_relative_eq!(at(&b, k), yb, epsilon = 1e-12);
    }
    let held = series(&plan, &rec, "held.y");
    assert_eq!(
        plan.blocks[plan.block_index("held").unwrap()]
            .block
            .spec()
            .outputs()[0]
            .labels()
            .collect::<Vec<_>>(),
        ["b"]
    );
    for (k, y) in [
        (0, 1.0),
        (9, 1.0),
        (10, -1.0),
        (24, -1.0),
        (25, 2.0),
        (99, 0.5),
        (100, 3.0),
    ] {
        assert_eq!(at(&held, k), y, "held.y at step {k}");
    }
    // Shifted by 0.2 s, and zero after its last sample (t = 1.2).
    let late = series(&plan, &rec, "late.y");
    for (k, y) in [
        (0, 0.0),
        (20, 0.0),
        (30, 1.0),
        (120, 3.0),
        (121, 0.0),
        (130, 0.0),
    ] {
        assert_relative_eq!(at(&late, k), y, epsilon = 1e-12);
    }
    // Inside a subsystem: subsystems/data/gust.csv, scaled by the instance's k = 2.
    let gust = read_csv("tests/fixtures/subsystems/data/gust.csv");
    for &(t, y) in &series(&plan, &rec, "wind.g.y") {
        assert_relative_eq!(y, 2.0 * lerp(&gust, 0, t), epsilon = 1e-12);
    }
    // Two blocks read one file: it is recorded once, shown relative to the diagram.
    let data: Vec<&str> = plan
        .sources
        .data_files()
        .iter()
        .map(|d| d.display.as_str())
        .collect();
    let top = plan.sources.files()[0].display.clone();
    let dir = Path::new(&top).parent().unwrap();
    assert_eq!(
        data,
        [
            dir.join("from_file.csv").display().to_string(),
            dir.join("subsystems/data/gust.csv").display().to_string()
        ]
    );
}

/// A diagram in `dir` that plays back `log` (in `dir`) channel `/lin` held and block
/// `g` of instance `wind` (field `g.y` of channel `/wind`) interpolated.
const REPLAY: &str = "version: 1
sim: { dt: 0.01, stop: 1.3 }
blocks:
  - { id: lin, kind: from_file, params: { file: first.mcap, channel: /lin, columns: [y], interpolate: hold } }
  - { id: b, kind: from_file, params: { file: first.mcap, channel: lin, columns: [y.b] } }
  - { id: g, kind: from_file, params: { file: first.mcap, channel: wind, columns: [\"g.y\"] } }
";

#[test]
fn a_channel_of_an_earlier_log_plays_back_what_was_logged() {
    let dir = tmp_dir("replay");
    let first = fixture();
    let rec1 = run_logged(&first, &dir.join("first.mcap"));
    let replay_path = dir.join("replay.yaml");
    std::fs::write(&replay_path, REPLAY).unwrap();
    let replay = plan_file(&replay_path, &[]);
    let lin = &replay.blocks[replay.block_index("lin").unwrap()];
    assert_eq!(
        lin.block.spec().outputs()[0].labels().collect::<Vec<_>>(),
        ["y.a", "y.b"],
        "a vector field's elements are named as `export --csv` names its columns"
    );
    let rec2 = run_logged(&replay, &dir.join("replay.mcap"));
    let bits = |s: Vec<(f64, f64)>| s.iter().map(|(_, v)| v.to_bits()).collect::<Vec<_>>();
    // Held at the logged times k·dt: bit for bit what the first run logged.
    for elem in ["lin.y[0]", "lin.y[1]"] {
        assert_eq!(
            bits(series(&first, &rec1, elem)),
            bits(series(&replay, &rec2, elem)),
            "{elem}"
        );
    }
    // Interpolated: the same up to the rounding of k·dt against the logged nanoseconds.
    for (old, new) in [("lin.y[1]", "b.y"), ("wind.g.y", "g.y")] {
        let (s1, s2) = (series(&first, &rec1, old), series(&replay, &rec2, new));
        assert_eq!(s1.len(), s2.len());
        for (&(_, y1), &(_, y2)) in s1.iter().zip(&s2) {
            assert_relative_eq!(y1, y2, epsilon = 1e-12);
        }
    }
    // The log of the replay carries the earlier log, byte for byte.
    let log = LogReader::open(&dir.join("replay.mcap")).unwrap();
    let att = log.attachments().unwrap();
    let mcap = att
        .iter()
        .find(|a| a.name.ends_with("first.mcap"))
        .expect("the input log is attached");
    assert_eq!(mcap.data, std::fs::read(dir.join("first.mcap")).unwrap());
    assert_eq!(mcap.media_type, "application/x-mcap");
}

#[test]
fn a_log_rebuilds_its_run_from_its_attachments_alone() {
    let dir = tmp_dir("original");
    std::fs::copy(
        root().join("tests/fixtures/from_file.yaml"),
        dir.join("d.yaml"),
    )
    .unwrap();
    std::fs::copy(
        root().join("tests/fixtures/from_file.csv"),
        dir.join("from_file.csv"),
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("subsystems/data")).unwrap();
    std::fs::copy(
        root().join("tests/fixtures/subsystems/playback.yaml"),
        dir.join("subsystems/playback.yaml"),
    )
    .unwrap();
    std::fs::copy(
        root().join("tests/fixtures/subsystems/data/gust.csv"),
        dir.join("subsystems/data/gust.csv"),
    )
    .unwrap();
    let top = "d.yaml";
    let (plan, _) = compile_file_shown_as(&dir.join(top), top, &[], Role::Diagram)
        .unwrap_or_else(|e| panic!("{e}"));
    let log_path = dir.join("run.mcap");
    run_logged(&plan, &log_path);
    let old = std::fs::read(&log_path).unwrap();
    // The original folder goes away; only the log is left, in another folder.
    let elsewhere = tmp_dir("elsewhere");
    std::fs::write(elsewhere.join("run.mcap"), &old).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let log = LogReader::open(&elsewhere.join("run.mcap")).unwrap();
    let rebuilt = elsewhere.join("rebuilt");
    let mut names = Vec::new();
    for a in log.attachments().unwrap() {
        let Some(name) = a.name.strip_prefix(SOURCE_PREFIX) else {
            continue;
        };
        assert!(Path::new(name)
            .components()
            .all(|c| matches!(c, Component::Normal(_))));
        let target = rebuilt.join(name);
        std::fs::create_dir_all(target.parent().unwrap()).unwrap();
        std::fs::write(&target, &a.data).unwrap();
        names.push(name.to_string());
    }
    assert_eq!(
        names,
        [
            "d.yaml",
            "subsystems/playback.yaml",
            "from_file.csv",
            "subsystems/data/gust.csv"
        ]
    );
    let (again, _) = compile_file_shown_as(&rebuilt.join(top), top, &[], Role::Diagram)
        .unwrap_or_else(|e| panic!("{e}"));
    run_logged(&again, &elsewhere.join("rerun.mcap"));
    assert!(
        old == std::fs::read(elsewhere.join("rerun.mcap")).unwrap(),
        "the rebuilt run's log is byte-identical"
    );
}

#[test]
fn log_inputs_fail_at_the_parameter_that_names_the_missing_part() {
    let dir = tmp_dir("errors");
    run_logged(&fixture(), &dir.join("first.mcap"));
    std::fs::write(dir.join("t.csv"), "t,a\n0,1\n").unwrap();
    let cases = [
        (
            "{ file: first.mcap, channel: /lni }",
            "/lni",
            "has no channel `/lni`; signal channels: `/lin`, `/held`, `/wind` or `/late`",
            Some("did you mean `/lin`?"),
        ),
        (
            "{ file: first.mcap, channel: lin, columns: [y.a, y.c] }",
            "y.c",
            "channel `/lin` of `first.mcap` has no field `y.c`; fields: `y`, `y.a` or `y.b`",
            Some("did you mean `y.a`?"),
        ),
        (
            "{ file: first.mcap, channel: lin, columns: [\"y[2]\"] }",
            "\"y[2]\"",
            "has no field `y[2]`",
            None,
        ),
        (
            "{ file: first.mcap }",
            "{",
            "`first.mcap` is an MCAP log: `channel` must name the channel to play back",
            None,
        ),
        (
            "{ file: t.csv, columns: [] , interpolate: cubic }",
            "cubic",
            "unknown variant `cubic`, expected `linear` or `hold`",
            None,
        ),
    ];
    // Each error is at the value its needle finds in the `params` line.
    for (params, needle, message, help) in cases {
        let col = "    params: ".len() + params.find(needle).unwrap() + 1;
        let text = format!(
            "version: 1\nsim: {{ dt: 0.01, stop: 1 }}\nblocks:\n  - id: src\n    kind: from_file\n    params: {params}\n"
        );
        let e = match compile_str(&text, "e.yaml", &dir, &[]) {
            Ok(_) => panic!("{params} compiled"),
            Err(e) => e,
        };
        let d = &e.diagnostics.0[0];
        assert_eq!(d.location, format!("e.yaml:6:{col}"), "{params}: {e}");
        assert!(d.message.contains(message), "{params}: {e}");
        if let Some(h) = help {
            assert!(d.notes.iter().any(|n| n.contains(h)), "{params}: {e}");
        }
    }
}

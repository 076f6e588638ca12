//! `from_file` end to end through the binary: a run's log and its `export --csv` tables
//! played back by another diagram, and that run rerun from its log alone, in another
//! folder, after every input file is gone.

mod common;

use std::path::Path;

use common::{ferrolink_in as ferrolink, root, text};

use ferrolink_graph::mcap_log::read::LogReader;

/// The values of every message of `topic`, as bits.
fn channel_bits(log: &Path, topic: &str) -> Vec<(u64, Vec<u64>)> {
    let log = LogReader::open(log).unwrap();
    let id = log
        .channels()
        .iter()
        .find(|c| c.topic == topic)
        .unwrap_or_else(|| panic!("no channel {topic}"))
        .id;
    log.values(id)
        .unwrap()
        .into_iter()
        .map(|(t, v)| (t, v.iter().map(|x| x.to_bits()).collect()))
        .collect()
}

const REPLAY: &str = "version: 1
sim: { dt: 0.01, stop: 1.3 }
blocks:
  - { id: c, kind: from_file, params: { file: csv/lin.csv, columns: [y.a, y.b], interpolate: hold } }
  - { id: m, kind: from_file, params: { file: first.mcap, channel: lin, columns: [y], interpolate: hold } }
";

#[test]
fn a_log_and_its_csv_export_play_back_and_the_replay_reruns_from_its_log_alone() {
    let base = std::env::temp_dir().join(format!("ferrolink-cli-from-file-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let (work, other) = (base.join("work"), base.join("other"));
    std::fs::create_dir_all(&work).unwrap();
    std::fs::create_dir_all(&other).unwrap();
    let first = work.join("first.mcap");
    let run = ferrolink(
        &root(),
        &[
            "run",
            "tests/fixtures/from_file.yaml",
            "--out",
            first.to_str().unwrap(),
        ],
    );
    assert_eq!(run.status.code(), Some(0), "{}", text(&run));
    let export = ferrolink(&work, &["export", "first.mcap", "--csv", "csv"]);
    assert_eq!(export.status.code(), Some(0), "{}", text(&export));
    std::fs::write(work.join("replay.yaml"), REPLAY).unwrap();
    let replay = ferrolink(&work, &["run", "replay.yaml", "--out", "replay.mcap"]);
    assert_eq!(replay.status.code(), Some(0), "{}", text(&replay));
    // Held at the logged times, both inputs give back exactly what the first run logged.
    let logged = channel_bits(&first, "/lin");
    assert_eq!(logged.len(), 131);
    assert_eq!(channel_bits(&work.join("replay.mcap"), "/m"), logged);
    assert_eq!(channel_bits(&work.join("replay.mcap"), "/c"), logged);
    // Only the log is left, in another folder: the rerun rebuilds it byte for byte.
    std::fs::rename(work.join("replay.mcap"), other.join("replay.mcap")).unwrap();
    std::fs::remove_dir_all(&work).unwrap();
    let rerun = ferrolink(&other, &["rerun", "replay.mcap"]);
    assert_eq!(rerun.status.code(), Some(0), "{}", text(&rerun));
    assert!(text(&rerun).contains("byte-identical"), "{}", text(&rerun));
    let _ = std::fs::remove_dir_all(&base);
}

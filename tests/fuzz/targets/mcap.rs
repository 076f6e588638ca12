//! MCAP logs through every read path of `LogReader` and the CSV export. The seed is a
//! small real log written by a run; the mutations know the record layout (length and
//! offset fields set to huge values), since random bytes alone mostly fail the magic or
//! the first record and leave the summary, chunk and message paths untouched.
//!
//! `tools/tests/corrupt_log.rs` runs a fixed set of 3 199 mutations of a log through the
//! same paths; this target adds stacked mutations, the corpus and the long runs.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

use ferrolink_graph::compile::{compile_file, parse_overrides};
use ferrolink_graph::mcap_log::read::LogReader;
use ferrolink_graph::mcap_log::scan::record_at;
use ferrolink_graph::mcap_log::{McapRecorder, RunInfo};
use ferrolink_graph::{RunOptions, Simulator, Status};

use super::first_line;
use crate::fuzz::harness::{root, Target};
use crate::fuzz::mutate::Mutated;
use crate::fuzz::rng::SplitMix64;

/// A fresh file path in this process's fuzz folder.
fn tmp(what: &str) -> std::path::PathBuf {
    static N: AtomicU64 = AtomicU64::new(0);
    let dir = std::env::temp_dir().join(format!("ferrolink-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create the fuzz folder");
    dir.join(format!("{what}-{}", N.fetch_add(1, Ordering::Relaxed)))
}

/// The log of `tests/fixtures/logged.yaml` (vector channels, a subsystem, a pose, a
/// report, attachments) run for 20 steps: a few KB, written once per process.
fn seeds() -> Vec<Vec<u8>> {
    static LOG: OnceLock<Vec<u8>> = OnceLock::new();
    let log = LOG.get_or_init(|| {
        let o = parse_overrides(&["sim.stop=0.02".into()]).expect("a valid override");
        let plan = compile_file(&root().join("tests/fixtures/logged.yaml"), &o)
            .expect("the fixture compiles");
        let path = tmp("seed.mcap");
        let info = RunInfo {
            command_line: "ferrolink run tests/fixtures/logged.yaml".into(),
            overrides: vec![],
            tool: "ferrolink fuzz".into(),
        };
        let mut rec = McapRecorder::new(&path, info);
        let out = Simulator::new(&plan).run(&mut rec, RunOptions::default());
        assert_eq!(out.status, Status::Completed);
        let bytes = std::fs::read(&path).expect("the log was written");
        let _ = std::fs::remove_file(&path);
        bytes
    });
    vec![log.clone()]
}

/// Offsets of the top-level records, as far as they can be walked.
fn record_starts(b: &[u8]) -> Vec<usize> {
    let mut out = Vec::new();
    let mut pos = 8;
    while let Ok((_, _, end)) = record_at(b, pos) {
        out.push(pos);
        if end <= pos || end + 8 >= b.len() {
            break;
        }
        pos = end;
    }
    out
}

/// Lengths and offsets that overflow or exhaust naive code.
const HUGE: [u64; 6] = [u64::MAX, u64::MAX - 8, 1 << 63, 1 << 40, u32::MAX as u64, 0];

/// One mutation of `b` in place; returns its name.
fn mutate_once(b: &mut Vec<u8>, rng: &mut SplitMix64) -> &'static str {
    let starts = record_starts(b);
    let n = b.len();
    match rng.below(7) {
        _ if n < 32 => {
            b.extend((0..1 + rng.below(16)).map(|_| rng.next() as u8));
            "append bytes"
        }
        0 => {
            b[rng.below(n)] ^= 1 << rng.below(8);
            "bit flip"
        }
        1 => {
            b[rng.below(n)] = rng.next() as u8;
            "set byte"
        }
        2 => {
            let at = rng.below(n);
            let ins: Vec<u8> = (0..1 + rng.below(16)).map(|_| rng.next() as u8).collect();
            b.splice(at..at, ins);
            "insert bytes"
        }
        3 => {
            let at = rng.below(n);
            let k = (1 + rng.below(64)).min(n - at);
            b.drain(at..at + k);
            "delete bytes"
        }
        4 => {
            b.truncate(rng.below(n));
            "truncate"
        }
        5 if !starts.is_empty() => {
            // A record's own length field.
            let at = *rng.pick(&starts) + 1;
            b[at..at + 8].copy_from_slice(&rng.pick(&HUGE).to_le_bytes());
            "record length"
        }
        _ => {
            // A length or offset inside a record (string, map, chunk sizes, index
            // offsets): a u32 or a u64 near a record start.
            let s = starts.first().map_or(8, |_| *rng.pick(&starts));
            let at = (s + 9 + rng.below(64)).min(n - 8);
            let v = *rng.pick(&HUGE);
            if rng.below(2) == 0 {
                b[at..at + 4].copy_from_slice(&(v as u32).to_le_bytes());
                "u32 field"
            } else {
                b[at..at + 8].copy_from_slice(&v.to_le_bytes());
                "u64 field"
            }
        }
    }
}

/// Applies 1 to 3 mutations; returns their names.
fn mutate(input: &[u8], rng: &mut SplitMix64) -> Mutated {
    let mut b = input.to_vec();
    let names = (0..1 + rng.below(3))
        .map(|_| mutate_once(&mut b, rng))
        .collect();
    (b, names)
}

fn probe(input: &[u8]) -> String {
    let mut out = match LogReader::from_bytes_recovering(input.to_vec(), "case") {
        Err(e) => format!("refused: {}", first_line(&e)),
        Ok(log) => {
            let channels = log.channels();
            let _ = (log.time_range(), log.metadata_named("run"));
            let meta = log.metadata().err().map(|e| first_line(&e));
            let att = log.attachments().err().map(|e| first_line(&e));
            let ids: Vec<u16> = channels.iter().map(|c| c.id).collect();
            let (read, damage) = log.values_recovering(&ids);
            let _ = log.values_of(&ids);
            if let Some(c) = channels.first() {
                let _ = log.values(c.id);
            }
            let what = match (log.recovery(), &damage) {
                (Some(r), _) => format!("recovered: {}", r.describe()),
                (None, Some(d)) => format!("damaged: {}", log.describe_damage(&read, d)),
                (None, None) => "ok".into(),
            };
            format!("{what}; metadata {meta:?}; attachments {att:?}")
        }
    };
    if let Err(e) = LogReader::from_bytes(input.to_vec(), "case") {
        out.push_str(&format!("; strict: {}", first_line(&e)));
    }
    // The CSV export writes a dozen files: one input in four is enough for its paths.
    if input.len() % 4 == 0 {
        let (file, dir) = (tmp("case.mcap"), tmp("case-csv"));
        std::fs::write(&file, input).expect("write the fuzz log");
        use ferrolink_tools::cmd_export::{write_csvs, Failure};
        match write_csvs(&file, &dir) {
            Ok(_) => {}
            Err(Failure::Damaged(_, e) | Failure::Other(e)) => {
                out.push_str(&format!("; export: {}", first_line(&e)));
            }
        }
        let _ = (std::fs::remove_file(&file), std::fs::remove_dir_all(&dir));
    }
    out
}

/// MCAP logs through `LogReader` (recovering and strict) and the CSV export.
pub const MCAP: Target = Target {
    name: "mcap",
    ext: "mcap",
    seeds,
    mutate,
    probe,
    keep_below: 64 << 10,
};

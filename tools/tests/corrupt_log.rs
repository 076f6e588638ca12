//! A damaged log never panics the reader: a deterministic fuzz loop (SplitMix64) over
//! thousands of mutations of a small real log through every read path, and the CLI's
//! `inspect`, `export` and `rerun` on a truncated and a corrupted log.

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use common::{ferrolink_in, root, text};
use ferrolink_graph::mcap_log::read::LogReader;
use ferrolink_graph::mcap_log::scan::record_at;
use ferrolink_tools::cmd_export::write_csvs;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ferrolink-corrupt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A small real log of `tests/fixtures/logged.yaml`, written by `ferrolink run`.
fn small_log(name: &str) -> Vec<u8> {
    let path = tmp(name);
    let p = path.display().to_string();
    let run = ferrolink_in(
        &root(),
        &[
            "run",
            "tests/fixtures/logged.yaml",
            "--stop",
            "0.05",
            "--out",
            &p,
        ],
    );
    assert_eq!(run.status.code(), Some(0), "{}", text(&run));
    std::fs::read(&path).unwrap()
}

/// SplitMix64: a tiny, well-mixed deterministic generator.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Offsets of the top-level records of a good log (after the magic, up to the footer).
fn record_starts(bytes: &[u8]) -> Vec<usize> {
    let mut out = Vec::new();
    let mut pos = 8;
    while let Ok((_, _, end)) = record_at(bytes, pos) {
        out.push(pos);
        if end + 8 >= bytes.len() {
            break;
        }
        pos = end;
    }
    out
}

const HUGE: [u64; 5] = [u64::MAX, u64::MAX - 8, 1 << 63, 1 << 40, u32::MAX as u64];

/// One mutation of `good` from `rng`, and what it was.
fn mutate(good: &[u8], starts: &[usize], rng: &mut SplitMix64) -> (Vec<u8>, String) {
    let mut b = good.to_vec();
    let n = b.len();
    match rng.below(6) {
        0 => {
            let (at, bit) = (rng.below(n), rng.below(8));
            b[at] ^= 1 << bit;
            (b, format!("flip bit {bit} of byte {at}"))
        }
        1 => {
            let (at, v) = (rng.below(n), rng.next() as u8);
            b[at] = v;
            (b, format!("byte {at} = {v:#04x}"))
        }
        2 => {
            let (at, k) = (rng.below(n), 1 + rng.below(16));
            let ins: Vec<u8> = (0..k).map(|_| rng.next() as u8).collect();
            b.splice(at..at, ins);
            (b, format!("insert {k} bytes at {at}"))
        }
        3 => {
            let at = rng.below(n);
            let k = (1 + rng.below(16)).min(n - at);
            b.drain(at..at + k);
            (b, format!("delete {k} bytes at {at}"))
        }
        4 => {
            // A record's own length field.
            let at = starts[rng.below(starts.len())] + 1;
            let v = HUGE[rng.below(HUGE.len())];
            b[at..at + 8].copy_from_slice(&v.to_le_bytes());
            (b, format!("record length at {at} = {v}"))
        }
        _ => {
            // Any length or offset field inside a record (string, map, chunk sizes, index
            // offsets): a u32 or a u64 somewhere past a record start.
            let s = starts[rng.below(starts.len())];
            let at = (s + 9 + rng.below(64)).min(n - 8);
            let v = HUGE[rng.below(HUGE.len())];
            if rng.below(2) == 0 {
                b[at..at + 4].copy_from_slice(&(v as u32).to_le_bytes());
                (b, format!("u32 at {at} = {}", v as u32))
            } else {
                b[at..at + 8].copy_from_slice(&v.to_le_bytes());
                (b, format!("u64 at {at} = {v}"))
            }
        }
    }
}

/// How a case ended, for the counts.
#[derive(Default, Debug)]
struct Counts {
    intact: usize,
    recovered: usize,
    damaged_messages: usize,
    refused: usize,
}

/// Every read path of `LogReader` on `bytes`, and the CSV export when `csv` is given.
fn read_everything(bytes: &[u8], csv: Option<(&Path, &Path)>, counts: &mut Counts) {
    match LogReader::from_bytes_recovering(bytes.to_vec(), "case") {
        Err(_) => counts.refused += 1,
        Ok(log) => {
            let channels = log.channels();
            let _ = log.time_range();
            let _ = log.metadata();
            let _ = log.metadata_named("run");
            let _ = log.attachments();
            let ids: Vec<u16> = channels.iter().map(|c| c.id).collect();
            let (_, damage) = log.values_recovering(&ids);
            let _ = log.values_of(&ids);
            if let Some(c) = channels.first() {
                let _ = log.values(c.id);
            }
            match log.recovery() {
                Some(r) => {
                    let _ = r.describe();
                    counts.recovered += 1;
                }
                None if damage.is_some() => counts.damaged_messages += 1,
                None => counts.intact += 1,
            }
        }
    }
    let _ = LogReader::from_bytes(bytes.to_vec(), "case").map(|l| l.values_of(&[]));
    if let Some((file, dir)) = csv {
        std::fs::write(file, bytes).unwrap();
        let _ = write_csvs(file, dir);
    }
}

#[test]
fn thousands_of_corrupted_logs_never_panic_the_reader() {
    let good = small_log("fuzz.mcap");
    let starts = record_starts(&good);
    assert!(starts.len() > 5, "{} records", starts.len());
    let (file, dir) = (tmp("case.mcap"), tmp("case-csv"));
    let mut cases: Vec<(Vec<u8>, String)> = (1..200)
        .map(|i| {
            let at = good.len() * i / 200;
            (good[..at].to_vec(), format!("truncate to {at} bytes"))
        })
        .collect();
    let mut rng = SplitMix64(0x5eed_f00d);
    for _ in 0..3000 {
        cases.push(mutate(&good, &starts, &mut rng));
    }
    // The panics are what is asserted: silence the hook and keep the messages.
    std::panic::set_hook(Box::new(|_| {}));
    let mut counts = Counts::default();
    let mut panics = Vec::new();
    for (i, (bytes, what)) in cases.iter().enumerate() {
        // Exporting writes a dozen files: every 8th case is enough to cover its paths.
        let csv = (i % 8 == 0).then_some((file.as_path(), dir.as_path()));
        let r = catch_unwind(AssertUnwindSafe(|| {
            read_everything(bytes, csv, &mut counts)
        }));
        if let Err(e) = r {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panics.push(format!("case {i} (seed 0x5eedf00d): {what}: {msg}"));
        }
    }
    let _ = std::panic::take_hook();
    eprintln!("{} cases: {counts:?}, {} panics", cases.len(), panics.len());
    assert!(panics.is_empty(), "{}", panics.join("\n"));
}

#[test]
fn inspect_export_and_rerun_name_the_damage_and_never_panic() {
    let good = small_log("cli.mcap");
    let truncated = tmp("truncated.mcap");
    std::fs::write(&truncated, &good[..good.len() * 2 / 3]).unwrap();
    // The first chunk's record length set huge: the "capacity overflow" of issue 15.
    let corrupted = tmp("corrupted.mcap");
    let mut b = good.clone();
    let chunk = record_starts(&good)
        .into_iter()
        .find(|&s| good[s] == 0x06)
        .expect("a chunk");
    b[chunk + 1..chunk + 9].copy_from_slice(&(u64::MAX - 8).to_le_bytes());
    std::fs::write(&corrupted, &b).unwrap();
    for (log, says) in [
        (&truncated, "recovered"),
        (&corrupted, &format!("at byte {chunk}")),
    ] {
        let p = log.display().to_string();
        let csv = tmp("cli-csv").display().to_string();
        for args in [
            vec!["inspect", &p],
            vec!["export", &p, "--csv", &csv],
            vec!["rerun", &p],
        ] {
            let out = ferrolink_in(&root(), &args);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {}", text(&out));
            assert!(text(&out).contains(says), "{args:?}: {}", text(&out));
            assert!(!text(&out).contains("panicked"), "{args:?}: {}", text(&out));
        }
    }
    // What was recovered is exported: the truncated log still gives every channel's CSV.
    let csv = tmp("cli-csv");
    assert!(std::fs::read_dir(&csv).unwrap().count() > 3);
}

//! Runs a target on one input: on its own thread under `catch_unwind`, with a wall-clock
//! bound, so a panic or a hang is reported with its seed and input instead of taking
//! the test binary down with it.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Duration;

use super::mutate::Mutated;
use super::rng::SplitMix64;

/// The short passes' hang limit. A case takes milliseconds even in a debug build; a
/// minute leaves room for any slowdown of a loaded, drifting VM (4x has been seen), so
/// only a loop that does not end can trip it and the short pass never flakes.
pub const SHORT_LIMIT: Duration = Duration::from_secs(60);

/// One fuzz target.
pub struct Target {
    /// Its name: the corpus folder, the failure file prefix.
    pub name: &'static str,
    /// The extension of its saved inputs (`yaml`, `txt`, `mcap`).
    pub ext: &'static str,
    /// The valid inputs mutations start from.
    pub seeds: fn() -> Vec<Vec<u8>>,
    /// Mutates one input; returns the result and the mutations' names (for a report).
    pub mutate: fn(&[u8], &mut SplitMix64) -> Mutated,
    /// Feeds one input through; returns what happened (`ok` or the first error line), so
    /// a long run can keep the inputs that reached a new outcome. A panic is a bug.
    pub probe: fn(&[u8]) -> String,
    /// The largest input a long run keeps for the corpus.
    pub keep_below: usize,
}

/// What went wrong on one input.
#[derive(Debug)]
pub enum Failure {
    /// The target panicked with this message.
    Panic(String),
    /// It did not finish within the limit.
    Hang(Duration),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Panic(m) => write!(f, "panic: {m}"),
            Failure::Hang(limit) => write!(f, "hang: not done within {limit:?}"),
        }
    }
}

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The seeds and the committed corpus (`tests/fuzz/corpus/<name>/`) of `t`: the corpus
/// holds inputs that reached new outcomes in long runs and every failure found, so
/// replaying the pool is the regression test.
pub fn pool(t: &Target) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = (t.seeds)()
        .into_iter()
        .enumerate()
        .map(|(i, s)| (format!("seed {i}"), s))
        .collect();
    let dir = root().join("tests/fuzz/corpus").join(t.name);
    if let Ok(entries) = std::fs::read_dir(&dir) {
        let mut files: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
        files.sort();
        for f in files {
            let bytes = std::fs::read(&f).expect("corpus file readable");
            out.push((f.display().to_string(), bytes));
        }
    }
    out
}

/// The input of case `seed`: a pool entry chosen and mutated by SplitMix64(`seed`).
pub fn case(t: &Target, pool: &[(String, Vec<u8>)], seed: u64) -> Mutated {
    let mut rng = SplitMix64(seed);
    let base = &rng.pick(pool).1;
    (t.mutate)(base, &mut rng)
}

/// Runs `t` on `input` on a fresh thread (a hang then does not block the harness; 8 MB
/// of stack as the CLI's main thread has), failing after `limit`.
pub fn run_one(t: &Target, input: &[u8], limit: Duration) -> Result<String, Failure> {
    let (tx, rx) = mpsc::channel();
    let probe = t.probe;
    let input = input.to_vec();
    std::thread::Builder::new()
        .name(format!("fuzz-{}", t.name))
        .stack_size(8 << 20)
        .spawn(move || {
            let r = catch_unwind(AssertUnwindSafe(|| probe(&input)));
            let _ = tx.send(r.map_err(|p| {
                p.downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "non-string panic".into())
            }));
        })
        .expect("spawn a fuzz thread");
    match rx.recv_timeout(limit) {
        Ok(Ok(outcome)) => Ok(outcome),
        Ok(Err(msg)) => Err(Failure::Panic(msg)),
        Err(_) => Err(Failure::Hang(limit)),
    }
}

/// Where failures and in-flight inputs go: `target/fuzz-failures/`.
pub fn failure_dir() -> PathBuf {
    let dir = root().join("target/fuzz-failures");
    let _ = std::fs::create_dir_all(&dir);
    dir
}

/// Prints a failure and writes its input to `target/fuzz-failures/<target>-<seed>.<ext>`
/// (copy it into the corpus once fixed: it is then a regression case).
pub fn report(t: &Target, seed: u64, input: &[u8], ops: &[&str], f: &Failure) {
    let file = failure_dir().join(format!("{}-{seed:016x}.{}", t.name, t.ext));
    let _ = std::fs::write(&file, input);
    let shown = if t.ext == "mcap" {
        format!("({} bytes)", input.len())
    } else {
        String::from_utf8_lossy(input).into_owned()
    };
    eprintln!(
        "FUZZ FAILURE target={} seed={seed:#018x} mutations={ops:?}: {f}\ninput written to {}\n---\n{shown}\n---",
        t.name,
        file.display(),
    );
}

/// A short deterministic pass: `n` cases from `base`; fails on the first panic or hang.
pub fn short_pass(t: &Target, base: u64, n: u64) {
    let pool = pool(t);
    for i in 0..n {
        let seed = base ^ i.wrapping_mul(0x2545_f491_4f6c_dd1d);
        let (input, ops) = case(t, &pool, seed);
        if let Err(f) = run_one(t, &input, SHORT_LIMIT) {
            report(t, seed, &input, &ops, &f);
            panic!("fuzz target {} failed on case {seed:#018x}: {f}", t.name);
        }
    }
}

/// Every pool entry unmutated: seeds and corpus (the regression cases) go through, and
/// at least one seed reaches `ok`.
pub fn replay_pool(t: &Target) {
    let mut ok = 0;
    for (name, input) in pool(t) {
        match run_one(t, &input, SHORT_LIMIT) {
            Ok(o) => ok += usize::from(o.starts_with("ok")),
            Err(f) => panic!("fuzz target {}: {name}: {f}", t.name),
        }
    }
    assert!(ok > 0, "no input of {} reaches `ok`", t.name);
}

//! Long runs (`--ignored`, in release): seeds from the clock for `FUZZ_SECONDS`, the
//! inputs that reach a new kind of outcome kept as corpus candidates, and the in-flight
//! input on disk so that an abort (stack overflow, failed allocation), which no
//! `catch_unwind` sees, still leaves its input behind.

use std::collections::BTreeSet;
use std::time::{Duration, Instant};

use super::harness::{case, failure_dir, pool, report, root, run_one, Failure, Target};
use super::rng::SplitMix64;

/// The most inputs a run keeps: enough to select a corpus from afterwards.
const KEEP: usize = 400;

/// An environment variable as a number, or `default`.
fn env_secs(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// An outcome with quoted text and every word holding a digit (numbers, hex CRCs,
/// offsets) blanked, so `width 3` and `width 4` are one message and a corpus keeps one
/// input per kind of error.
pub fn normalise(outcome: &str) -> String {
    let mut out = String::new();
    let mut quote = None;
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        if word.chars().any(|c| c.is_ascii_digit()) {
            out.push('0');
        } else {
            out.push_str(word);
        }
        word.clear();
    };
    for c in outcome.chars() {
        match c {
            _ if quote == Some(c) => quote = None,
            _ if quote.is_some() => {}
            '`' | '"' => {
                flush(&mut word, &mut out);
                quote = Some(c);
                out.extend([c, '_', c]);
            }
            _ if c.is_alphanumeric() || c == '.' => word.push(c),
            _ => {
                flush(&mut word, &mut out);
                out.push(c);
            }
        }
    }
    flush(&mut word, &mut out);
    out
}

/// Runs `t` for `FUZZ_SECONDS` (default 60) with a hang limit of `FUZZ_HANG_SECONDS`
/// (default 10: release cases take milliseconds); keeps up to [`KEEP`] inputs that reached a
/// new normalised outcome in `target/fuzz-corpus/<name>/`; prints the numbers and fails
/// at the end if any case failed.
pub fn long_run(t: &Target) {
    let secs = env_secs("FUZZ_SECONDS", 60);
    let limit = Duration::from_secs(env_secs("FUZZ_HANG_SECONDS", 10));
    let pool = pool(t);
    let base = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.as_nanos() as u64);
    let keep = root().join("target/fuzz-corpus").join(t.name);
    let _ = std::fs::create_dir_all(&keep);
    let inflight = failure_dir().join(format!("{}-inflight.{}", t.name, t.ext));
    let mut seen: BTreeSet<String> = pool
        .iter()
        .filter_map(|(_, s)| run_one(t, s, limit).ok())
        .map(|o| normalise(&o))
        .collect();
    let (mut kept, mut failures, mut hangs) = (0, Vec::new(), 0);
    // Each kept input with its outcome, to select the committed corpus by.
    let mut index = String::new();
    let start = Instant::now();
    let mut n = 0u64;
    while start.elapsed() < Duration::from_secs(secs) {
        let seed = SplitMix64(base.wrapping_add(n)).next();
        n += 1;
        let (input, ops) = case(t, &pool, seed);
        let _ = std::fs::write(&inflight, &input);
        match run_one(t, &input, limit) {
            Ok(o) => {
                let o = normalise(&o);
                if !seen.contains(&o) && kept < KEEP && input.len() < t.keep_below {
                    kept += 1;
                    let file = format!("{seed:016x}.{}", t.ext);
                    let _ = std::fs::write(keep.join(&file), &input);
                    index.push_str(&format!("{file}\t{o}\n"));
                }
                seen.insert(o);
            }
            Err(f) => {
                report(t, seed, &input, &ops, &f);
                hangs += usize::from(matches!(f, Failure::Hang(_)));
                failures.push(seed);
                // A hung thread keeps its core; a few are enough to report.
                if hangs >= 3 || failures.len() >= 20 {
                    break;
                }
            }
        }
    }
    let _ = std::fs::remove_file(&inflight);
    let el = start.elapsed().as_secs_f64();
    let summary = format!(
        "fuzz {}: {n} cases in {el:.0} s ({:.0} cases/s), {} distinct outcomes, {kept} new inputs kept in {}, {} failures ({hangs} hangs)",
        t.name,
        n as f64 / el,
        seen.len(),
        keep.display(),
        failures.len()
    );
    println!("{summary}");
    let _ = std::fs::write(
        keep.with_extension("summary"),
        format!("{summary}\n{seen:#?}\n"),
    );
    let _ = std::fs::write(keep.with_extension("index"), index);
    assert!(
        failures.is_empty(),
        "fuzz {} failed on seeds {failures:x?}",
        t.name
    );
}

/// Replays one saved input (`FUZZ_INPUT`) through the target named `FUZZ_TARGET` and
/// prints the outcome: the way to debug a failure or an in-flight file after an abort.
pub fn replay(targets: &[&Target]) {
    let (Ok(name), Ok(file)) = (std::env::var("FUZZ_TARGET"), std::env::var("FUZZ_INPUT")) else {
        panic!("set FUZZ_TARGET (a target name) and FUZZ_INPUT (a file)");
    };
    let t = targets
        .iter()
        .find(|t| t.name == name)
        .unwrap_or_else(|| panic!("no fuzz target `{name}`"));
    let input = std::fs::read(&file).expect("FUZZ_INPUT readable");
    let limit = Duration::from_secs(env_secs("FUZZ_HANG_SECONDS", 10));
    match run_one(t, &input, limit) {
        Ok(o) => println!("{name} on {file}: {o}"),
        Err(f) => panic!("{name} on {file}: {f}"),
    }
}

#[test]
fn normalise_blanks_numbers_hex_and_quotes() {
    assert_eq!(
        normalise("main.yaml:3:14: `kp` width 12 (got 0x1F, CRC D0F0E0) \"a b\""),
        "main.yaml:0:0: `_` width 0 (got 0, CRC 0) \"_\""
    );
}

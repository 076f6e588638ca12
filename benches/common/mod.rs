//! Helpers of the benchmarks (each bench includes this module): CPU time per thread
//! and per process from Linux `/proc`, timing one run, medians, settings from the
//! environment.

#![allow(dead_code)]

use std::time::Instant;

/// CPU seconds of this thread (`/proc/thread-self/schedstat`, in ns).
pub fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

/// CPU seconds of the whole process, exited threads included (`/proc/self/stat`, user
/// and system time in clock ticks of 1/100 s).
pub fn process_cpu() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the parenthesised command name; utime and stime are the 12th and 13th.
    let rest = stat.rfind(')').map_or("", |i| &stat[i + 1..]);
    let f: Vec<f64> = rest
        .split_whitespace()
        .map(|s| s.parse().unwrap_or(f64::NAN))
        .collect();
    f.get(11)
        .zip(f.get(12))
        .map_or(f64::NAN, |(u, s)| (u + s) / 100.0)
}

/// Times of one run.
#[derive(Clone, Copy)]
pub struct Times {
    /// Wall-clock seconds.
    pub wall: f64,
    /// The simulation thread.
    pub cpu: f64,
    /// Every other thread (the MCAP writer).
    pub other: f64,
}

/// Runs `f` and measures it.
pub fn timed(f: impl FnOnce()) -> Times {
    let (t0, c0, p0) = (Instant::now(), thread_cpu(), process_cpu());
    f();
    let (wall, cpu) = (t0.elapsed().as_secs_f64(), thread_cpu() - c0);
    Times {
        wall,
        cpu,
        other: (process_cpu() - p0 - cpu).max(0.0),
    }
}

/// The median of `v` (the mean of the middle two for an even count).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The environment variable `name` parsed, or `default`.
pub fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

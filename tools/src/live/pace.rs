//! `--realtime R`: the simulation paced at R times wall-clock speed.
//!
//! The pacer sleeps whenever the simulation is ahead of `t_sim / R` of wall time (counted
//! from the first step), so a run of 10 simulated seconds takes 10/R s when the machine
//! is fast enough and as long as it must when it is not. Sleeps shorter than
//! [`MIN_SLEEP`] are not taken: a step at 1 kHz would otherwise sleep a thousand times a
//! second for less than the scheduler's granularity. A simulation that falls behind by
//! more than [`MAX_LAG`] (a heavy stretch, a stalled machine) is re-anchored there, so
//! it does not then race to catch up and a viewer sees it at R again at once.
//!
//! The clock is a trait, so the pacing is tested against a fake clock, not timed.

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use ferrolink_graph::recorder::{RecordError, Recorder};
use ferrolink_graph::sim::Outcome;
use ferrolink_graph::Plan;

/// The shortest sleep taken.
pub const MIN_SLEEP: Duration = Duration::from_millis(1);
/// How far behind the simulation may fall before the pacer stops trying to catch up.
pub const MAX_LAG: Duration = Duration::from_millis(250);
/// The longest single sleep: a long wait (a slow `--realtime`, a sparse log) is cut into
/// these, with the stop flag looked at in between, so Ctrl-C is heard at once.
pub const MAX_SLEEP: Duration = Duration::from_millis(100);

/// Parses `--realtime R`: a number above 0 (`inf` for unpaced).
pub fn parse_rate(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(r) if r > 0.0 => Ok(r),
        _ => Err(format!(
            "expected a speed-up above 0 (1: real time, 10: ten times faster, 0.5: half \
             speed, inf: unpaced), found `{s}`"
        )),
    }
}

/// Where the pacer reads the time and how it waits.
pub trait Clock {
    /// Time since some fixed origin.
    fn now(&self) -> Duration;
    /// Waits about `d`.
    fn sleep(&mut self, d: Duration);
}

/// The wall clock.
pub struct WallClock(Instant);

impl Default for WallClock {
    fn default() -> Self {
        WallClock(Instant::now())
    }
}

impl Clock for WallClock {
    fn now(&self) -> Duration {
        self.0.elapsed()
    }

    fn sleep(&mut self, d: Duration) {
        std::thread::sleep(d);
    }
}

/// Paces simulated time at `rate` times the clock's.
pub struct Pacer<C: Clock> {
    clock: C,
    rate: f64,
    /// (simulated time, clock time) that pacing counts from: the first call, or the
    /// last re-anchoring.
    anchor: Option<(f64, Duration)>,
    stop: Option<Arc<AtomicBool>>,
}

impl<C: Clock> Pacer<C> {
    /// A pacer at `rate` (> 0; infinite: never waits).
    pub fn new(clock: C, rate: f64) -> Self {
        Pacer {
            clock,
            rate,
            anchor: None,
            stop: None,
        }
    }

    /// Stops waiting as soon as `stop` is set (the CLI's Ctrl-C flag).
    pub fn with_stop(mut self, stop: Arc<AtomicBool>) -> Self {
        self.stop = Some(stop);
        self
    }

    /// Waits until simulated time `t` is due: `t / rate` after the anchor.
    pub fn wait_until(&mut self, t: f64) {
        if !self.rate.is_finite() {
            return;
        }
        let now = self.clock.now();
        let (t0, w0) = *self.anchor.get_or_insert((t, now));
        // In seconds as f64: a tiny rate's wait would overflow a Duration.
        let ahead = (t - t0) / self.rate - (now - w0).as_secs_f64();
        if ahead >= MIN_SLEEP.as_secs_f64() {
            let mut left = Duration::try_from_secs_f64(ahead).unwrap_or(Duration::MAX);
            let stop = self.stop.clone();
            while !left.is_zero() {
                if stop.as_ref().is_some_and(|s| s.load(Ordering::Relaxed)) {
                    return;
                }
                let d = left.min(MAX_SLEEP);
                self.clock.sleep(d);
                left -= d;
            }
        } else if -ahead > MAX_LAG.as_secs_f64() {
            self.anchor = Some((t, now));
        }
    }
}

/// A recorder that hands every call on, then paces the step it was given (`record` is
/// called at every logged step, so the pace is kept at the log's rate; the progress
/// callback paces too, for a diagram that logs little or nothing).
pub struct Paced<'a, C: Clock> {
    /// The recorder paced.
    pub inner: &'a mut dyn Recorder,
    /// The pacer, shared with the progress callback.
    pub pacer: &'a RefCell<Pacer<C>>,
}

impl<C: Clock> Recorder for Paced<'_, C> {
    fn begin(&mut self, plan: &Plan) -> Result<(), RecordError> {
        self.inner.begin(plan)
    }

    fn every(&self) -> Option<u64> {
        self.inner.every()
    }

    fn record(&mut self, plan: &Plan, step: u64, signals: &[f64]) -> Result<(), RecordError> {
        self.inner.record(plan, step, signals)?;
        self.pacer
            .borrow_mut()
            .wait_until(step as f64 * plan.sim.dt);
        Ok(())
    }

    fn end(&mut self, plan: &Plan, outcome: &Outcome) -> Result<(), RecordError> {
        self.inner.end(plan, outcome)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A clock that only moves when the code under test sleeps or the test says the
    /// simulation spent time.
    struct FakeClock {
        now: Duration,
        sleeps: usize,
    }

    impl Clock for FakeClock {
        fn now(&self) -> Duration {
            self.now
        }
        fn sleep(&mut self, d: Duration) {
            self.now += d;
            self.sleeps += 1;
        }
    }

    fn pacer(rate: f64) -> Pacer<FakeClock> {
        Pacer::new(
            FakeClock {
                now: Duration::from_secs(100),
                sleeps: 0,
            },
            rate,
        )
    }

    /// Steps `n` times by `dt` of simulated time, each costing `cost` on the clock.
    fn run(p: &mut Pacer<FakeClock>, n: u64, dt: f64, cost: Duration) {
        for k in 0..=n {
            p.wait_until(k as f64 * dt);
            p.clock.now += cost;
        }
    }

    #[test]
    fn a_fast_simulation_takes_simulated_time_over_rate() {
        for rate in [1.0, 2.0, 0.5, 10.0] {
            let mut p = pacer(rate);
            // 10 s at 100 Hz, each step 0.1 ms of work: far faster than real time.
            run(&mut p, 1000, 0.01, Duration::from_micros(100));
            let elapsed = (p.clock.now - Duration::from_secs(100)).as_secs_f64();
            let expected = 10.0 / rate;
            // The last step's work (0.1 ms) and a sleep not taken (< 1 ms) at most.
            assert!(
                (elapsed - expected).abs() <= 0.0012,
                "rate {rate}: {elapsed} s for {expected} s"
            );
        }
    }

    #[test]
    fn short_waits_are_gathered_into_sleeps_of_at_least_a_millisecond() {
        let mut p = pacer(1.0);
        // 1 kHz steps of 0.2 ms work: 0.8 ms ahead each step.
        run(&mut p, 1000, 0.001, Duration::from_micros(200));
        assert!(p.clock.sleeps > 0);
        assert!(
            p.clock.sleeps <= 1000 / 2,
            "{} sleeps for 1000 steps",
            p.clock.sleeps
        );
        let elapsed = (p.clock.now - Duration::from_secs(100)).as_secs_f64();
        assert!((elapsed - 1.0).abs() <= 0.0012, "{elapsed}");
    }

    #[test]
    fn a_slow_simulation_never_sleeps() {
        let mut p = pacer(1.0);
        // Each 10 ms step costs 20 ms: half real time.
        run(&mut p, 100, 0.01, Duration::from_millis(20));
        assert_eq!(p.clock.sleeps, 0);
        assert_eq!(
            p.clock.now,
            Duration::from_secs(100) + 101 * Duration::from_millis(20)
        );
    }

    #[test]
    fn after_a_stall_the_pace_resumes_without_a_burst() {
        let mut p = pacer(1.0);
        run(&mut p, 100, 0.01, Duration::ZERO);
        // A stall of 2 s, then fast steps again: from the re-anchoring on, 1 s of
        // simulated time takes 1 s, not 0 (catching up the 2 s).
        p.clock.now += Duration::from_secs(2);
        p.wait_until(1.01);
        let resumed = p.clock.now;
        for k in 2..=101 {
            p.wait_until(1.0 + k as f64 * 0.01);
        }
        let d = (p.clock.now - resumed).as_secs_f64();
        assert!((d - 1.0).abs() < 0.0011, "{d}");
    }

    #[test]
    fn a_small_lag_is_caught_up() {
        let mut p = pacer(1.0);
        p.wait_until(0.0);
        // 100 ms behind (under MAX_LAG): the next steps run without sleeping until
        // they are due again, then the pace is back on the original anchor.
        p.clock.now += Duration::from_millis(100);
        for k in 1..=100 {
            p.wait_until(k as f64 * 0.01);
        }
        let elapsed = (p.clock.now - Duration::from_secs(100)).as_secs_f64();
        assert!((elapsed - 1.0).abs() < 0.0011, "{elapsed}");
    }

    #[test]
    fn rates_above_zero_parse() {
        assert_eq!(parse_rate("2.5"), Ok(2.5));
        assert_eq!(parse_rate("inf"), Ok(f64::INFINITY));
        for bad in ["0", "-1", "NaN", "fast", ""] {
            assert!(parse_rate(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_long_wait_is_cut_into_short_sleeps_and_ends_on_stop() {
        let stop = Arc::new(AtomicBool::new(false));
        let mut p = pacer(1e-6).with_stop(stop.clone());
        p.wait_until(0.0);
        // 1 ms simulated at 1e-6: 1000 s, as sleeps of at most MAX_SLEEP.
        p.wait_until(0.001);
        let elapsed = p.clock.now - Duration::from_secs(100);
        assert!((elapsed.as_secs_f64() - 1000.0).abs() < 1e-6, "{elapsed:?}");
        assert_eq!(p.clock.sleeps, 10_000);
        // A rate whose wait would overflow a Duration, and the stop flag already set:
        // no sleep at all, no panic.
        stop.store(true, Ordering::Relaxed);
        let before = p.clock.sleeps;
        p.wait_until(1e300);
        assert_eq!(p.clock.sleeps, before);
    }

    #[test]
    fn an_infinite_rate_never_waits() {
        let mut p = pacer(f64::INFINITY);
        run(&mut p, 1000, 0.01, Duration::ZERO);
        assert_eq!(p.clock.sleeps, 0);
    }
}

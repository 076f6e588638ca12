//! The recorder interface: what the run loop hands to a log, and two recorders that keep
//! nothing or keep everything in memory. The MCAP recorder implements the same trait.

use crate::passes::plan::Plan;
use crate::sim::Outcome;

/// An error from a recorder (disk full, writer thread gone, ...).
pub type RecordError = Box<dyn std::error::Error + Send + Sync>;

/// Receives the signals of every logged step.
pub trait Recorder {
    /// Called once before the first step.
    fn begin(&mut self, _plan: &Plan) -> Result<(), RecordError> {
        Ok(())
    }

    /// Called at step `step` (time `step·dt`) when at least one block is due; `signals`
    /// is the whole signal buffer, laid out as [`Plan`] says. Blocks decide by
    /// `log_every` themselves.
    fn record(&mut self, plan: &Plan, step: u64, signals: &[f64]) -> Result<(), RecordError>;

    /// A sampling period (in steps) of the recorder's own, on top of the blocks' log
    /// rates: the run loop calls [`Recorder::record`] at these steps too (and the
    /// adaptive solver lands on them). `None`: only the plan's log rates.
    fn every(&self) -> Option<u64> {
        None
    }

    /// Called once at the end, whether the run completed or failed.
    fn end(&mut self, _plan: &Plan, _outcome: &Outcome) -> Result<(), RecordError> {
        Ok(())
    }
}

/// Keeps nothing.
#[derive(Debug, Default, Clone, Copy)]
pub struct NullRecorder;

impl Recorder for NullRecorder {
    fn record(&mut self, _: &Plan, _: u64, _: &[f64]) -> Result<(), RecordError> {
        Ok(())
    }
}

/// Keeps the whole signal buffer of every `every`-th step in memory, preallocated for
/// the planned run so recording does not reallocate.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MemoryRecorder {
    every: u64,
    width: usize,
    /// Steps recorded.
    pub steps: Vec<u64>,
    /// Signal buffers, concatenated (`steps.len() × width`).
    pub data: Vec<f64>,
}

impl MemoryRecorder {
    /// Records every `every`-th step (≥ 1).
    pub fn new(every: u64) -> Self {
        MemoryRecorder {
            every: every.max(1),
            ..Default::default()
        }
    }

    /// The signal buffer at the `i`-th recorded step.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.width..(i + 1) * self.width]
    }

    /// The time series of output `port` of block `block` (element `elem`), with times.
    pub fn series(&self, plan: &Plan, block: usize, port: usize, elem: usize) -> Vec<(f64, f64)> {
        let idx = plan.output_range(block, port).start + elem;
        self.steps
            .iter()
            .enumerate()
            .map(|(i, &k)| (k as f64 * plan.sim.dt, self.row(i)[idx]))
            .collect()
    }

    /// The series of a signal named `block.port` or `block.port[i]`.
    pub fn named(&self, plan: &Plan, name: &str) -> Option<Vec<(f64, f64)>> {
        let (base, elem) = match name.strip_suffix(']').and_then(|n| n.rsplit_once('[')) {
            Some((b, e)) => (b, e.parse().ok()?),
            None => (name, 0),
        };
        let (b, p) = plan.find_signal(base)?;
        let width = plan.blocks[b].block.spec().outputs()[p].width;
        (elem < width).then(|| self.series(plan, b, p, elem))
    }
}

impl Recorder for MemoryRecorder {
    fn every(&self) -> Option<u64> {
        Some(self.every)
    }

    fn begin(&mut self, plan: &Plan) -> Result<(), RecordError> {
        self.width = plan.n_signals;
        // A hint only: capped so a long run grows the log as it goes instead of asking
        // for all of it up front (stop_steps may reach spec::MAX_STEPS).
        let n = (plan.stop_steps / self.every + 1).min(1 << 16) as usize;
        self.steps.reserve(n);
        self.data.reserve(n.saturating_mul(self.width).min(1 << 24));
        Ok(())
    }

    fn record(&mut self, _: &Plan, step: u64, signals: &[f64]) -> Result<(), RecordError> {
        if step % self.every == 0 {
            self.steps.push(step);
            self.data.extend_from_slice(signals);
        }
        Ok(())
    }
}

/// Hands every call to two recorders (an MCAP file and memory, say).
pub struct Tee<'a> {
    /// The first recorder.
    pub a: &'a mut dyn Recorder,
    /// The second recorder.
    pub b: &'a mut dyn Recorder,
}

impl Recorder for Tee<'_> {
    fn begin(&mut self, plan: &Plan) -> Result<(), RecordError> {
        self.a.begin(plan)?;
        self.b.begin(plan)
    }

    fn every(&self) -> Option<u64> {
        match (self.a.every(), self.b.every()) {
            (Some(x), Some(y)) => Some(gcd(x, y)),
            (x, y) => x.or(y),
        }
    }

    fn record(&mut self, plan: &Plan, step: u64, signals: &[f64]) -> Result<(), RecordError> {
        self.a.record(plan, step, signals)?;
        self.b.record(plan, step, signals)
    }

    fn end(&mut self, plan: &Plan, outcome: &Outcome) -> Result<(), RecordError> {
        // Both must finish, even when the first fails.
        let ra = self.a.end(plan, outcome);
        let rb = self.b.end(plan, outcome);
        ra.and(rb)
    }
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

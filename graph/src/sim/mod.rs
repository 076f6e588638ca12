//! The run loop: an integer step counter, outputs in schedule order, discrete updates
//! from one snapshot, recording, then one solver step of the continuous state.
//!
//! At major step `k` (time `t = k·dt`, never a float sum):
//! 1. outputs of every block in schedule order; a discrete block only at its sample hits
//!    (and once at `k = 0`), otherwise its output buffer holds the last value;
//! 2. a finiteness check of every output (the run stops naming block, port and time);
//! 3. the recorder, when a log sample is due;
//! 4. discrete updates of the blocks hitting at `k`, all computed from the same snapshot
//!    and then committed together;
//! 5. the continuous state from `t_k` to `t_{k+1}` (RK4, Euler), or to the next step at
//!    which anything is due (Dormand-Prince, which lands exactly on it); during solver
//!    stages only continuous blocks are evaluated, discrete outputs held (zero-order hold).
//!
//! This is Simulink's ordering: a unit delay's output at `t_k` is its input at
//! `t_{k−1}`, and what is recorded at `t_k` is exactly what every block saw at `t_k`.
//! All buffers are allocated in [`Simulator::new`]; a step allocates nothing.
//!
//! What keeps a step cheap is decided once, in `exec.rs`: the schedule becomes flat
//! arrays of calls with every range resolved; each input element is copied from the
//! signal buffer once per pass, at the first call where its source is final; a block
//! whose inputs are all final by its last call computes its derivative in that same
//! call ([`ferrolink_blocks::Block::outputs_and_derivatives`]); solver stages skip
//! the discrete blocks, the copies of their held outputs, and every block whose outputs
//! reach no derivative; the first RK4 stage reuses the major step's evaluation. None
//! of this changes a bit of the result (a test runs the naive schedule beside it).

pub mod codegen;
mod exec;
pub mod kernel;
pub mod solver;

use std::ops::Not;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};

use ferrolink_blocks::{Context, Inputs, State};

use crate::passes::plan::Plan;
use crate::passes::rates::Rate;
use crate::recorder::Recorder;
use crate::spec::SolverKind;
use exec::Exec;
use kernel::fetch;
pub use kernel::{Frame, Interpreted, Kernel, KernelError};
use solver::{Adaptive, Workspace};

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// A block produced NaN or infinity on an output.
    NonFiniteOutput {
        /// Block path.
        block: String,
        /// Output port.
        port: String,
        /// Element of the port.
        elem: usize,
        /// The value.
        value: f64,
        /// Simulated time, seconds.
        t: f64,
    },
    /// A continuous state became NaN or infinite (its derivative was not finite).
    NonFiniteState {
        /// Block path.
        block: String,
        /// Index of the state within the block.
        index: usize,
        /// Time at the start of the failing step.
        t: f64,
    },
    /// Dormand-Prince could not meet the tolerance with a positive step.
    StepSizeUnderflow {
        /// Time where it failed.
        t: f64,
        /// The step it had reached.
        h: f64,
    },
    /// A block panicked.
    Panic {
        /// Block path (or `` if outside any block).
        block: String,
        /// The panic message.
        message: String,
        /// Simulated time.
        t: f64,
    },
    /// The recorder failed (the run stops so nothing is lost silently).
    Record(String),
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::NonFiniteOutput { block, port, elem, value, t } => {
                write!(f, "block `{block}` output `{port}`[{elem}] is {value} at t = {t} s")
            }
            SimError::NonFiniteState { block, index, t } => write!(
                f,
                "block `{block}` continuous state {index} became non-finite in the step from t = {t} s (its derivative is not finite)"
            ),
            SimError::StepSizeUnderflow { t, h } => {
                write!(f, "dp45 step size fell to {h:e} s at t = {t} s: the system is too stiff or discontinuous for the tolerance")
            }
            SimError::Panic { block, message, t } if block.is_empty() => write!(f, "panic at t = {t} s: {message}"),
            SimError::Panic { block, message, t } => write!(f, "block `{block}` panicked at t = {t} s: {message}"),
            SimError::Record(e) => write!(f, "recording failed: {e}"),
        }
    }
}

impl std::error::Error for SimError {}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Reached the stop time.
    Completed,
    /// Stopped by an error.
    Failed(SimError),
    /// Stopped by the cancel flag (Ctrl-C).
    Cancelled,
}

/// The result of [`Simulator::run`].
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Last major step processed.
    pub step: u64,
    /// Its time, `step·dt`.
    pub t: f64,
    /// How the run ended.
    pub status: Status,
    /// Accepted and rejected adaptive steps (dp45 only).
    pub adaptive_steps: (u64, u64),
}

/// Options of one run.
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Called every 1024 steps and at the end with (step, stop step).
    pub progress: Option<&'a mut dyn FnMut(u64, u64)>,
    /// Checked every 1024 steps; set it to stop the run (status Cancelled).
    pub cancel: Option<&'a AtomicBool>,
}

struct Buffers {
    signals: Vec<f64>,
    inputs: Vec<f64>,
    xd: Vec<f64>,
    xd_next: Vec<f64>,
    /// The derivative at the major step's (t, x) for the blocks that computed it during
    /// the major step's outputs (the solver's first stage copies it).
    dx_major: Vec<f64>,
    /// Block being evaluated, for panic reports.
    current: usize,
}

/// A plan being simulated: all buffers, allocated once.
///
/// `K` evaluates the blocks: [`Interpreted`] for any plan, or a kernel generated for the
/// plan's structure by `ferrolink codegen` ([`Simulator::with_kernel`]).
pub struct Simulator<'p, K: Kernel = Interpreted<'p>> {
    plan: &'p Plan,
    /// The resolved schedule, for discrete updates and event times.
    exec: Exec<'p>,
    kernel: K,
    buf: Buffers,
    xc: Vec<f64>,
    ws: Workspace,
    ad: Adaptive,
    step: u64,
    log_periods: Vec<u64>,
}

impl<'p> Simulator<'p> {
    /// Allocates every buffer and writes the initial states; evaluates through `dyn Block`.
    pub fn new(plan: &'p Plan) -> Self {
        Self::with_kernel(plan, Interpreted::new(plan))
    }

    /// A simulator on the unanalysed schedule (see `Exec::naive`).
    #[cfg(test)]
    fn naive(plan: &'p Plan) -> Self {
        Self::with_kernel(plan, Interpreted::naive(plan))
    }
}

impl<'p, K: Kernel> Simulator<'p, K> {
    /// Allocates every buffer and writes the initial states; `kernel` evaluates the
    /// blocks (a generated kernel, built for `plan`).
    pub fn with_kernel(plan: &'p Plan, kernel: K) -> Self {
        let exec = Exec::new(plan);
        let mut xc = vec![0.0; plan.n_xc];
        let mut xd = vec![0.0; plan.n_xd];
        for b in &plan.blocks {
            b.block
                .initial_state(&mut xc[b.xc.clone()], &mut xd[b.xd.clone()]);
        }
        let mut log_periods: Vec<u64> = plan.blocks.iter().filter_map(|b| b.log_every).collect();
        log_periods.sort_unstable();
        log_periods.dedup();
        Simulator {
            plan,
            exec,
            kernel,
            buf: Buffers {
                signals: vec![0.0; plan.n_signals],
                inputs: vec![0.0; plan.n_inputs],
                xd_next: xd.clone(),
                xd,
                dx_major: vec![0.0; plan.n_xc],
                current: usize::MAX,
            },
            ws: Workspace::new(plan.n_xc),
            ad: Adaptive {
                rtol: plan.sim.rtol,
                atol: plan.sim.atol,
                h: plan.sim.dt,
                accepted: 0,
                rejected: 0,
            },
            xc,
            step: 0,
            log_periods,
        }
    }

    /// The signal buffer (outputs of the last evaluation).
    pub fn signals(&self) -> &[f64] {
        &self.buf.signals
    }

    /// The continuous state.
    pub fn continuous_state(&self) -> &[f64] {
        &self.xc
    }

    /// The discrete state.
    pub fn discrete_state(&self) -> &[f64] {
        &self.buf.xd
    }

    /// Runs from the current step to the plan's stop step.
    pub fn run(&mut self, rec: &mut dyn Recorder, opts: RunOptions) -> Outcome {
        let plan = self.plan;
        let mut status = match rec.begin(plan) {
            Ok(()) => None,
            Err(e) => Some(Status::Failed(SimError::Record(e.to_string()))),
        };
        let RunOptions {
            mut progress,
            cancel,
        } = opts;
        if let Some(e) = rec
            .every()
            .filter(|&e| e >= 1 && !self.log_periods.contains(&e))
        {
            self.log_periods.push(e);
        }
        while status.is_none() {
            let k = self.step;
            if k % 1024 == 0 {
                if let Some(p) = progress.as_mut() {
                    p(k, plan.stop_steps);
                }
                if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                    status = Some(Status::Cancelled);
                    break;
                }
            }
            let result = catch_unwind(AssertUnwindSafe(|| self.major_step(rec)));
            match result {
                Ok(Ok(true)) => status = Some(Status::Completed),
                Ok(Ok(false)) => {}
                Ok(Err(e)) => status = Some(Status::Failed(e)),
                Err(payload) => {
                    let message = payload
                        .downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| payload.downcast_ref::<String>().cloned())
                        .unwrap_or_else(|| "unknown panic".into());
                    let block = plan
                        .blocks
                        .get(self.buf.current)
                        .map_or(String::new(), |b| b.path.clone());
                    status = Some(Status::Failed(SimError::Panic {
                        block,
                        message,
                        t: self.time(),
                    }));
                }
            }
        }
        if let Some(p) = progress.as_mut() {
            p(self.step, plan.stop_steps);
        }
        let mut outcome = Outcome {
            step: self.step,
            t: self.time(),
            status: status.unwrap_or(Status::Completed),
            adaptive_steps: (self.ad.accepted, self.ad.rejected),
        };
        if let Err(e) = rec.end(plan, &outcome) {
            if outcome.status == Status::Completed {
                outcome.status = Status::Failed(SimError::Record(e.to_string()));
            }
        }
        outcome
    }

    fn time(&self) -> f64 {
        self.step as f64 * self.plan.sim.dt
    }

    /// One major step; `Ok(true)` when the stop step has been processed.
    fn major_step(&mut self, rec: &mut dyn Recorder) -> Result<bool, SimError> {
        let plan = self.plan;
        let k = self.step;
        let t = k as f64 * plan.sim.dt;
        {
            let Simulator {
                kernel, buf, xc, ..
            } = self;
            let Buffers {
                signals,
                inputs,
                xd,
                dx_major,
                current,
                ..
            } = buf;
            let mut f = Frame {
                signals,
                inputs,
                xd,
                current,
            };
            kernel.major(k, t, xc, &mut f, dx_major);
        }
        self.check_outputs(t)?;
        if self.log_periods.iter().any(|&e| k % e == 0) {
            rec.record(plan, k, &self.buf.signals)
                .map_err(|e| SimError::Record(e.to_string()))?;
        }
        if k >= plan.stop_steps {
            return Ok(true);
        }
        self.discrete_updates(k, t);
        let next = match plan.sim.solver {
            SolverKind::Dp45 => self.next_event(k),
            _ => k + 1,
        };
        if !self.xc.is_empty() {
            self.integrate(k, next)?;
        }
        self.step = next;
        Ok(false)
    }

    fn discrete_updates(&mut self, k: u64, t: f64) {
        let Simulator { exec, buf, xc, .. } = self;
        let mut any = false;
        for up in &exec.updates {
            let Some(hit) = up.rate.hit(k) else { continue };
            any = true;
            fetch(
                &exec.fetches[up.fetch.range()],
                &buf.signals,
                &mut buf.inputs,
            );
            buf.current = up.slot;
            let xd = up.xd.range();
            buf.xd_next[xd.clone()].copy_from_slice(&buf.xd[xd.clone()]);
            let x = State {
                xc: &xc[up.xc.range()],
                xd: &buf.xd[xd.clone()],
            };
            let u = Inputs::new(&buf.inputs[up.inputs.range()], up.in_offsets);
            let cx = Context {
                t,
                step: k,
                hit,
                key: up.key,
            };
            up.block.update(&cx, &x, &u, &mut buf.xd_next[xd]);
        }
        if any {
            // Commit together: every update above read the same snapshot of xd.
            for up in &exec.updates {
                if up.rate.hit(k).is_some() {
                    let xd = up.xd.range();
                    buf.xd[xd.clone()].copy_from_slice(&buf.xd_next[xd]);
                }
            }
        }
    }

    /// The next step after `k` at which a discrete block hits, a log sample is due, or
    /// the run stops.
    fn next_event(&self, k: u64) -> u64 {
        let plan = self.plan;
        let mut next = plan.stop_steps;
        for rate in &self.exec.discrete {
            if let Rate::Discrete { period, offset } = *rate {
                let n = if k < offset {
                    offset
                } else {
                    offset + (k + 1 - offset).div_ceil(period) * period
                };
                next = next.min(n);
            }
        }
        for &e in &self.log_periods {
            next = next.min((k + 1).div_ceil(e) * e);
        }
        next.max(k + 1)
    }

    fn integrate(&mut self, k: u64, next: u64) -> Result<(), SimError> {
        let plan = self.plan;
        let dt = plan.sim.dt;
        let (t0, t1) = (k as f64 * dt, next as f64 * dt);
        let Simulator {
            kernel,
            buf,
            xc,
            ws,
            ad,
            ..
        } = self;
        let mut first = true;
        let mut f = |t: f64, x: &[f64], dx: &mut [f64]| {
            let Buffers {
                signals,
                inputs,
                xd,
                dx_major,
                current,
                ..
            } = &mut *buf;
            let mut f = Frame {
                signals,
                inputs,
                xd,
                current,
            };
            if first && t == t0 {
                // The first evaluation is at (t_k, x_k), where the major step already
                // computed every output, and the derivatives it could.
                dx.copy_from_slice(dx_major);
            } else {
                kernel.stage(k, t, x, &mut f, dx);
            }
            first = false;
            kernel.late(k, t, x, &mut f, dx);
        };
        match plan.sim.solver {
            SolverKind::Rk4 => solver::rk4(&mut f, t0, dt, xc, ws),
            SolverKind::Euler => solver::euler(&mut f, t0, dt, xc, ws),
            SolverKind::Dp45 => solver::dp45(&mut f, t0, t1, xc, ws, ad)
                .map_err(|e| SimError::StepSizeUnderflow { t: e.t, h: e.h })?,
        }
        if let Some(i) = all_finite(xc)
            .not()
            .then(|| xc.iter().position(|v| !v.is_finite()))
            .flatten()
        {
            let b = plan
                .blocks
                .iter()
                .find(|b| b.xc.contains(&i))
                .expect("every state has an owner");
            return Err(SimError::NonFiniteState {
                block: b.path.clone(),
                index: i - b.xc.start,
                t: t0,
            });
        }
        Ok(())
    }

    fn check_outputs(&self, t: f64) -> Result<(), SimError> {
        if all_finite(&self.buf.signals) {
            return Ok(());
        }
        // Blame the first block in evaluation order: its inputs were finite.
        let plan = self.plan;
        for &b in &plan.schedule {
            let pb = &plan.blocks[b];
            let y = &self.buf.signals[pb.outputs.clone()];
            if let Some(i) = y.iter().position(|v| !v.is_finite()) {
                let offs = pb.block.spec().output_offsets();
                let port = offs.iter().rposition(|&o| o <= i).unwrap_or(0);
                return Err(SimError::NonFiniteOutput {
                    block: pb.path.clone(),
                    port: pb.block.spec().outputs()[port].name.clone(),
                    elem: i - offs[port],
                    value: y[i],
                    t,
                });
            }
        }
        Ok(())
    }
}

/// Whether every value is finite. Without an early exit, so it vectorises: this runs
/// over every signal and state at every step, and almost always finds nothing.
#[inline]
fn all_finite(v: &[f64]) -> bool {
    !v.iter().fold(false, |bad, x| bad | !x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::parse_overrides;
    use crate::recorder::MemoryRecorder;

    fn record(sim: &mut Simulator) -> (Outcome, Vec<u64>) {
        let mut rec = MemoryRecorder::new(1);
        let out = sim.run(&mut rec, RunOptions::default());
        (out, rec.data.iter().map(|v| v.to_bits()).collect())
    }

    /// The analysed schedule (fetch once per pass, combined calls, held inputs, blocks
    /// skipped in stages) changes no bit of any signal at any step, with every solver.
    #[test]
    fn the_analysed_schedule_equals_the_naive_one_bit_for_bit() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        for file in [
            "diagrams/paper_lissajous.yaml",
            "diagrams/baseline_helix.yaml",
            "diagrams/demo_servo.yaml",
            "tests/fixtures/logged.yaml",
        ] {
            for solver in ["rk4", "euler", "dp45"] {
                let set =
                    parse_overrides(&["sim.stop=2".to_string(), format!("sim.solver={solver}")])
                        .unwrap();
                let plan =
                    crate::compile_file(&root.join(file), &set).unwrap_or_else(|e| panic!("{e}"));
                let (o1, a) = record(&mut Simulator::new(&plan));
                let (o2, b) = record(&mut Simulator::naive(&plan));
                assert_eq!(o1.status, Status::Completed, "{file} {solver}");
                assert_eq!(o1, o2, "{file} {solver}");
                assert!(a.len() > 1000);
                assert!(a == b, "{file} {solver}: the signals differ");
            }
        }
    }
}

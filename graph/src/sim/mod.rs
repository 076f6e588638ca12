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

pub mod solver;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};

use ferrolink_blocks::{Context, Inputs, Outputs, State};

use crate::passes::plan::Plan;
use crate::passes::rates::Rate;
use crate::recorder::Recorder;
use crate::spec::SolverKind;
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
    /// Hit index of each discrete block's last hit.
    hits: Vec<u64>,
    /// Block being evaluated, for panic reports.
    current: usize,
}

/// A plan being simulated: all buffers, allocated once.
pub struct Simulator<'p> {
    plan: &'p Plan,
    buf: Buffers,
    xc: Vec<f64>,
    ws: Workspace,
    ad: Adaptive,
    step: u64,
    continuous: Vec<usize>,
    stateful: Vec<usize>,
    discrete: Vec<usize>,
    log_periods: Vec<u64>,
}

impl<'p> Simulator<'p> {
    /// Allocates every buffer and writes the initial states.
    pub fn new(plan: &'p Plan) -> Self {
        let mut xc = vec![0.0; plan.n_xc];
        let mut xd = vec![0.0; plan.n_xd];
        for b in &plan.blocks {
            b.block
                .initial_state(&mut xc[b.xc.clone()], &mut xd[b.xd.clone()]);
        }
        let continuous = plan
            .schedule
            .iter()
            .copied()
            .filter(|&b| plan.blocks[b].rate == Rate::Continuous)
            .collect();
        let stateful = (0..plan.blocks.len())
            .filter(|&b| !plan.blocks[b].xc.is_empty())
            .collect();
        let discrete = (0..plan.blocks.len())
            .filter(|&b| plan.blocks[b].rate != Rate::Continuous)
            .collect();
        let mut log_periods: Vec<u64> = plan.blocks.iter().filter_map(|b| b.log_every).collect();
        log_periods.sort_unstable();
        log_periods.dedup();
        Simulator {
            plan,
            buf: Buffers {
                signals: vec![0.0; plan.n_signals],
                inputs: vec![0.0; plan.n_inputs],
                xd_next: xd.clone(),
                xd,
                hits: vec![0; plan.blocks.len()],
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
            continuous,
            stateful,
            discrete,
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
        for &b in &plan.schedule {
            let pb = &plan.blocks[b];
            let hit = match pb.rate {
                Rate::Continuous => Some(0),
                r => r.hit(k).or(if k == 0 { Some(0) } else { None }),
            };
            if let Some(hit) = hit {
                self.buf.hits[b] = hit;
                let cx = Context {
                    t,
                    step: k,
                    hit,
                    key: pb.key,
                };
                eval_outputs(plan, b, &cx, &self.xc, &mut self.buf);
            }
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
        let plan = self.plan;
        let mut any = false;
        for &b in &self.discrete {
            let pb = &plan.blocks[b];
            if pb.xd.is_empty() {
                continue;
            }
            let Some(hit) = pb.rate.hit(k) else { continue };
            any = true;
            gather(plan, b, &mut self.buf);
            let buf = &mut self.buf;
            buf.current = b;
            let spec = pb.block.spec();
            buf.xd_next[pb.xd.clone()].copy_from_slice(&buf.xd[pb.xd.clone()]);
            let x = State {
                xc: &self.xc[pb.xc.clone()],
                xd: &buf.xd[pb.xd.clone()],
            };
            let u = Inputs::new(&buf.inputs[pb.inputs.clone()], spec.input_offsets());
            let cx = Context {
                t,
                step: k,
                hit,
                key: pb.key,
            };
            pb.block
                .update(&cx, &x, &u, &mut buf.xd_next[pb.xd.clone()]);
        }
        if any {
            // Commit together: every update above read the same snapshot of xd.
            for &b in &self.discrete {
                let pb = &plan.blocks[b];
                if pb.rate.hit(k).is_some() {
                    self.buf.xd[pb.xd.clone()].copy_from_slice(&self.buf.xd_next[pb.xd.clone()]);
                }
            }
        }
    }

    /// The next step after `k` at which a discrete block hits, a log sample is due, or
    /// the run stops.
    fn next_event(&self, k: u64) -> u64 {
        let plan = self.plan;
        let mut next = plan.stop_steps;
        for &b in &self.discrete {
            if let Rate::Discrete { period, offset } = plan.blocks[b].rate {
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
            buf,
            xc,
            ws,
            ad,
            continuous,
            stateful,
            ..
        } = self;
        let mut first = true;
        let mut f = |t: f64, x: &[f64], dx: &mut [f64]| {
            // The first evaluation is at (t_k, x_k), where step 1 already computed every
            // continuous output.
            if !(first && t == t0) {
                for &b in continuous.iter() {
                    let pb = &plan.blocks[b];
                    let cx = Context {
                        t,
                        step: k,
                        hit: 0,
                        key: pb.key,
                    };
                    eval_outputs(plan, b, &cx, x, buf);
                }
            }
            first = false;
            for &b in stateful.iter() {
                let pb = &plan.blocks[b];
                gather(plan, b, buf);
                buf.current = b;
                let spec = pb.block.spec();
                let st = State {
                    xc: &x[pb.xc.clone()],
                    xd: &buf.xd[pb.xd.clone()],
                };
                let u = Inputs::new(&buf.inputs[pb.inputs.clone()], spec.input_offsets());
                let cx = Context {
                    t,
                    step: k,
                    hit: 0,
                    key: pb.key,
                };
                pb.block.derivatives(&cx, &st, &u, &mut dx[pb.xc.clone()]);
            }
        };
        match plan.sim.solver {
            SolverKind::Rk4 => solver::rk4(&mut f, t0, dt, xc, ws),
            SolverKind::Euler => solver::euler(&mut f, t0, dt, xc, ws),
            SolverKind::Dp45 => solver::dp45(&mut f, t0, t1, xc, ws, ad)
                .map_err(|e| SimError::StepSizeUnderflow { t: e.t, h: e.h })?,
        }
        if let Some(i) = xc.iter().position(|v| !v.is_finite()) {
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
        if self.buf.signals.iter().all(|v| v.is_finite()) {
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

#[inline]
fn gather(plan: &Plan, b: usize, buf: &mut Buffers) {
    for g in &plan.gathers[plan.blocks[b].gathers.clone()] {
        buf.inputs[g.dst..g.dst + g.len].copy_from_slice(&buf.signals[g.src..g.src + g.len]);
    }
}

#[inline]
fn eval_outputs(plan: &Plan, b: usize, cx: &Context, xc: &[f64], buf: &mut Buffers) {
    let pb = &plan.blocks[b];
    gather(plan, b, buf);
    buf.current = b;
    let spec = pb.block.spec();
    let x = State {
        xc: &xc[pb.xc.clone()],
        xd: &buf.xd[pb.xd.clone()],
    };
    let u = Inputs::new(&buf.inputs[pb.inputs.clone()], spec.input_offsets());
    let mut y = Outputs::new(&mut buf.signals[pb.outputs.clone()], spec.output_offsets());
    pb.block.outputs(cx, &x, &u, &mut y);
}

//! Evaluating a generation: every candidate on every seed, all at once through the
//! sweep's worker pool (`sweep::run`, which compiles each run and uses a compiled
//! kernel when the tool has one for the diagram's structure), then one [`Evaluation`]
//! per candidate.
//!
//! Run `c·seeds + r` is candidate `c` on seed `r`; results come back in that order
//! whatever the job count, so the evaluations depend on the inputs only.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use super::history::Evaluation;
use super::objective::{Aggregate, Objective};
use super::param::Param;
use crate::sweep::run::{self, Job};

/// What every run of a tuning shares.
pub struct Runner<'a> {
    /// The diagram.
    pub file: &'a Path,
    /// The tuned parameters.
    pub params: &'a [Param],
    /// Fixed overrides, before the parameters' own.
    pub fixed: &'a [String],
    /// The seed of each replicate (the training seeds).
    pub seeds: &'a [u64],
    /// The objective.
    pub objective: &'a Objective,
    /// Per-seed scores to one value.
    pub aggregate: Aggregate,
    /// Worker threads.
    pub jobs: usize,
    /// Ctrl-C.
    pub cancel: &'a AtomicBool,
}

/// A generation's evaluations and what they cost.
pub struct Evaluated {
    /// One per candidate, in candidate order.
    pub evaluations: Vec<Evaluation>,
    /// Sum of the runs' wall times (compile and simulate), s: the CPU time spent.
    pub run_seconds: f64,
}

impl Runner<'_> {
    /// Runs `candidates` (each the parameters' value texts) of `generation`, calling
    /// `progress(done, total)` as runs finish; `None` when Ctrl-C stopped it (the
    /// generation is then incomplete and must not be ranked).
    pub fn evaluate(
        &self,
        generation: u64,
        candidates: &[Vec<String>],
        mut progress: impl FnMut(u64, u64),
    ) -> Option<Evaluated> {
        let n_seeds = self.seeds.len();
        let jobs: Vec<Job> = candidates
            .iter()
            .enumerate()
            .flat_map(|(c, values)| {
                self.seeds.iter().enumerate().map(move |(r, seed)| {
                    let mut sets = self.fixed.to_vec();
                    sets.extend(
                        self.params
                            .iter()
                            .zip(values)
                            .map(|(p, v)| format!("{}={v}", p.name)),
                    );
                    sets.push(format!("sim.seed={seed}"));
                    Job {
                        index: c * n_seeds + r,
                        sets,
                    }
                })
            })
            .collect();
        let opts = run::Options {
            file: self.file,
            registry: crate::registry(),
            jobs: self.jobs,
            mcap_dir: None,
            cancel: self.cancel,
            interpreted: false,
        };
        let total = jobs.len() as u64;
        let mut done = 0;
        let results = run::run_all(&jobs, &opts, |_| {
            done += 1;
            progress(done, total);
        });
        // A run cut short by Ctrl-C reads as diverged: the whole generation is dropped.
        if self.cancel.load(Ordering::Relaxed) || results.len() != jobs.len() {
            return None;
        }
        let run_seconds = results.iter().map(|r| r.seconds).sum();
        let evaluations = candidates
            .iter()
            .enumerate()
            .map(|(c, values)| {
                let scores: Vec<_> = results[c * n_seeds..(c + 1) * n_seeds]
                    .iter()
                    .map(|r| self.objective.score(r))
                    .collect();
                Evaluation::from_runs(generation, c, values.clone(), &scores, self.aggregate)
            })
            .collect();
        Some(Evaluated {
            evaluations,
            run_seconds,
        })
    }
}

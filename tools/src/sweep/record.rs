//! A recorder that keeps only the report's signals, each at its block's log rate.
//!
//! A sweep runs many cases at once; keeping the whole signal buffer of every step (a
//! `MemoryRecorder`) would hold 195 signals where the metrics read about 20, and fill
//! tens of MB per case. This one keeps each report element as its log would sample it,
//! preallocated for the planned run, so recording does not allocate.

use std::collections::BTreeMap;

use ferrolink_graph::recorder::{RecordError, Recorder};
use ferrolink_graph::report_spec::ReportPlan;
use ferrolink_graph::{Outcome, Plan};

use crate::report::data::{RunData, Trace};
use crate::report::from_memory::{status_text, step_time};

/// The report elements of a plan, recorded as logged.
pub struct ReportRecorder {
    report: ReportPlan,
    /// One trace per element of `report.elements()`, in that order.
    traces: Vec<Trace>,
    dt: f64,
    every: u64,
}

impl ReportRecorder {
    /// A recorder of `plan`'s report signals; an error when it has no `report:` section.
    pub fn new(plan: &Plan) -> Result<ReportRecorder, String> {
        let report = plan
            .report
            .clone()
            .ok_or("the diagram has no `report:` section: a sweep tabulates its metrics")?;
        let traces = report
            .elements()
            .map(|(_, e)| Trace {
                name: e.name.clone(),
                label: e.label.clone(),
                unit: e.unit.clone(),
                t: Vec::new(),
                v: Vec::new(),
            })
            .collect();
        let every = report
            .elements()
            .map(|(_, e)| e.every.max(1))
            .reduce(gcd)
            .unwrap_or(1);
        Ok(ReportRecorder {
            report,
            traces,
            dt: plan.sim.dt,
            every,
        })
    }

    /// The recorded run as [`RunData`], named `name`, with the outcome's status.
    pub fn into_run_data(self, plan: &Plan, name: &str, outcome: &Outcome) -> RunData {
        let stop = self
            .traces
            .iter()
            .filter_map(|t| t.t.last().copied())
            .fold(0.0, f64::max);
        let mut traces = self.traces.into_iter();
        let roles: BTreeMap<_, Vec<Trace>> = self
            .report
            .roles
            .iter()
            .map(|(role, elements)| (*role, traces.by_ref().take(elements.len()).collect()))
            .collect();
        RunData {
            name: name.to_string(),
            diagram: plan.sources.files()[0].display.clone(),
            status: status_text(&outcome.status),
            stop,
            ascent: self.report.ascent,
            roles,
        }
    }
}

impl Recorder for ReportRecorder {
    fn begin(&mut self, plan: &Plan) -> Result<(), RecordError> {
        for ((_, e), tr) in self.report.elements().zip(&mut self.traces) {
            let n = (plan.stop_steps / e.every.max(1) + 1) as usize;
            tr.t.reserve(n);
            tr.v.reserve(n);
        }
        Ok(())
    }

    fn every(&self) -> Option<u64> {
        Some(self.every)
    }

    fn record(&mut self, _: &Plan, step: u64, signals: &[f64]) -> Result<(), RecordError> {
        for ((_, e), tr) in self.report.elements().zip(&mut self.traces) {
            if step % e.every.max(1) == 0 {
                tr.t.push(step_time(step, self.dt));
                tr.v.push(signals[e.signal]);
            }
        }
        Ok(())
    }
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

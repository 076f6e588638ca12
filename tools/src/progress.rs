//! A progress bar for runs that last more than about a second, on a terminal only.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// Runs of more base steps than this announce their step count before they start: ten
/// million steps is seconds to minutes of a typical diagram, where a silent wait begins
/// to look like a hang.
pub const LONG_RUN_STEPS: u64 = 10_000_000;

/// Shows nothing for the first second, then a bar (only when stderr is a terminal).
pub struct Progress {
    start: Instant,
    bar: Option<ProgressBar>,
    enabled: bool,
    unit: &'static str,
}

impl Progress {
    /// A progress reporter; silent when `quiet` or when stderr is not a terminal.
    pub fn new(quiet: bool) -> Self {
        Self::counting(quiet, "steps")
    }

    /// A progress reporter counting `unit` (`steps`, `cases`) instead of steps.
    pub fn counting(quiet: bool, unit: &'static str) -> Self {
        Progress {
            start: Instant::now(),
            bar: None,
            enabled: !quiet && std::io::stderr().is_terminal(),
            unit,
        }
    }

    /// Reports `step` of `total`.
    pub fn update(&mut self, step: u64, total: u64) {
        if !self.enabled {
            return;
        }
        if self.bar.is_none() && self.start.elapsed() > Duration::from_secs(1) {
            let bar = ProgressBar::new(total);
            bar.set_style(
                ProgressStyle::with_template(&format!(
                    "{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} {}, eta {{eta}}",
                    self.unit
                ))
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            bar.set_position(step);
        }
    }

    /// Removes the bar.
    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

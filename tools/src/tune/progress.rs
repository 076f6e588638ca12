//! The tuning's progress: a bar per generation over its runs, with the best objective
//! so far, on a terminal's stderr; and one line per generation on stdout.
//!
//! A generation of the paper loop is a minute or more of runs, so the bar shows from
//! its start (unlike `run`'s, which waits a second to skip short runs).

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};

/// Progress of a tuning.
pub struct TuneProgress {
    quiet: bool,
    terminal: bool,
    bar: Option<ProgressBar>,
}

impl TuneProgress {
    /// Silent when `quiet`; the bar only when stderr is a terminal.
    pub fn new(quiet: bool) -> Self {
        TuneProgress {
            quiet,
            terminal: !quiet && std::io::stderr().is_terminal(),
            bar: None,
        }
    }

    /// Starts the bar of `generation` (of `generations`), `runs` runs long.
    pub fn start(&mut self, generation: u64, generations: u64, runs: u64, best: Option<f64>) {
        self.finish();
        if !self.terminal {
            return;
        }
        let bar = ProgressBar::new(runs);
        bar.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} generation {prefix} [{bar:30}] {pos}/{len} runs, eta {eta}, {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_prefix(format!("{generation}/{generations}"));
        bar.set_message(match best {
            Some(b) => format!("best so far {}", crate::sweep::summary::sig4(b)),
            None => "no candidate yet".into(),
        });
        self.bar = Some(bar);
    }

    /// `done` runs of the generation have finished.
    pub fn update(&mut self, done: u64) {
        if let Some(b) = &self.bar {
            b.set_position(done);
        }
    }

    /// Removes the bar.
    pub fn finish(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }

    /// Prints a line on stdout (unless quiet), above the bar when one is shown.
    pub fn line(&self, text: &str) {
        if self.quiet {
            return;
        }
        match &self.bar {
            Some(b) => b.suspend(|| println!("{text}")),
            None => println!("{text}"),
        }
    }
}

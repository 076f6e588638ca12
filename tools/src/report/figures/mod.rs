//! The report's PNG figures, in the spirit of the paper's Figures 4-17.
//!
//! Each figure is drawn only when the roles it needs are present (the PID baseline has
//! no estimates, so its report has no disturbance-estimate figures); the comparison
//! run, when given, is overlaid in red with the run's name in the legend. Long traces
//! are decimated (see [`series`]) so a full report renders in well under a second
//! per figure.

mod actuation;
pub(crate) mod canvas;
mod disturbance;
pub mod lines;
mod panel;
mod phase;
mod rmse;
mod series;
mod stroke;
#[cfg(test)]
pub(in crate::report) mod synthetic;
mod tracking;
mod trajectory;

use std::path::Path;

use super::data::RunData;
use super::metrics::Metrics;

/// One written figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name inside the report folder, e.g. `fig04_trajectory_3d.png`.
    pub file: String,
    /// Short title.
    pub title: String,
    /// What the figure shows, for the HTML page.
    pub caption: String,
}

/// What every figure is drawn from.
struct Ctx<'a> {
    run: &'a RunData,
    vs: Option<&'a RunData>,
    m: &'a Metrics,
    vs_m: Option<&'a Metrics>,
    dir: &'a Path,
}

impl Ctx<'_> {
    /// `, compared with <vs> (red)` for captions, or nothing without a comparison run.
    fn vs_note(&self) -> String {
        self.vs
            .map(|v| format!(", compared with {} (red)", v.name))
            .unwrap_or_default()
    }
}

/// A figure family: draws its figure into `ctx.dir`, or returns `None` when the roles
/// it needs are absent.
type Draw = fn(&Ctx) -> Result<Option<Figure>, String>;

/// In the paper's order; file names carry the paper's figure numbers.
const FIGURES: [Draw; 11] = [
    trajectory::trajectory_3d,
    phase::phase_portraits,
    tracking::position,
    tracking::attitude,
    rmse::rmse_bars,
    disturbance::position_axes,
    disturbance::attitude_axes,
    actuation::control_inputs,
    actuation::rotor_thrust_torque,
    actuation::power,
    actuation::rotor_speeds,
];

/// Writes every figure whose roles are present into `dir` (which must exist) and
/// returns them in the paper's order.
pub fn write_all(
    run: &RunData,
    vs: Option<&RunData>,
    m: &Metrics,
    vs_m: Option<&Metrics>,
    dir: &Path,
) -> Result<Vec<Figure>, String> {
    canvas::register_bundled_font()?;
    let ctx = Ctx {
        run,
        vs,
        m,
        vs_m,
        dir,
    };
    let mut out = Vec::new();
    for draw in FIGURES {
        if let Some(fig) = draw(&ctx)? {
            out.push(fig);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests;

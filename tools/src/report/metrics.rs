//! The report's numbers, computed from [`RunData`](super::data::RunData).
//!
//! INTERFACE shared by `report`, its figures and `sweep`: change it only additively.

/// RMSE of one quantity per axis, over the whole run and after the ascent.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AxisRmse {
    /// Axis labels (`x`, `y`, `z` or `roll`, `pitch`, `yaw`, ...).
    pub labels: Vec<String>,
    /// RMSE over the whole run, per axis.
    pub whole: Vec<f64>,
    /// RMSE over t >= ascent, per axis.
    pub after_ascent: Vec<f64>,
}

/// The metrics of one run. A field is `None` when the roles it needs are absent.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Run name.
    pub name: String,
    /// How the run ended.
    pub status: String,
    /// True when the run did not complete or a tracked signal left any sane bound.
    pub diverged: bool,
    /// Ascent excluded from the `after_ascent` figures (s).
    pub ascent: f64,
    /// Position vs reference (m).
    pub position: Option<AxisRmse>,
    /// Attitude vs attitude reference (rad).
    pub attitude: Option<AxisRmse>,
    /// Estimated vs real position (m).
    pub position_estimate: Option<AxisRmse>,
    /// Estimated vs real velocity (m/s).
    pub velocity_estimate: Option<AxisRmse>,
    /// Estimated vs real attitude (rad).
    pub attitude_estimate: Option<AxisRmse>,
    /// Disturbance estimate vs disturbance.
    pub disturbance_estimate: Option<AxisRmse>,
    /// Largest rotor speed over the run (rad/s).
    pub peak_rotor_speed: Option<f64>,
    /// Total time with an actuator clamped (s).
    pub saturation_time: Option<f64>,
    /// Control effort per input: RMS of each control input over the run.
    pub control_rms: Option<AxisRmse>,
    /// Energy: integral of the total power over the run (J).
    pub energy: Option<f64>,
    /// Largest |roll| or |pitch| (rad).
    pub max_tilt: Option<f64>,
}

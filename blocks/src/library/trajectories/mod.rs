//! Reference trajectories with analytic derivatives (section 4.1.1 and more).
//!
//! Every trajectory has no inputs and three outputs of width 3: `pos` (m), `vel` (m/s)
//! and `acc` (m/s²), elements labelled `x`, `y`, `z`, with `vel` and `acc` the exact
//! first and second time derivatives of `pos`.

use crate::check;
use crate::contract::{BlockSpec, SampleTime};
use crate::params::{BuildContext, ParamError};
use crate::registry::KindInfo;

pub mod figure_eight;
pub mod helix;
pub mod lissajous;
pub mod waypoints;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[
    lissajous::KIND,
    helix::KIND,
    waypoints::KIND,
    figure_eight::KIND,
];

/// The declaration shared by every trajectory: outputs `pos`, `vel`, `acc` (3 each), no
/// inputs, continuous unless the diagram gives a `sample_time`.
pub(crate) fn trajectory_spec(cx: &BuildContext) -> BlockSpec {
    const XYZ: [&str; 3] = ["x", "y", "z"];
    BlockSpec::new()
        .output_with("pos", 3, &XYZ, "m")
        .output_with("vel", 3, &XYZ, "m/s")
        .output_with("acc", 3, &XYZ, "m/s^2")
        .sample_time(cx.sample_time_or(SampleTime::Continuous))
}

/// A 3-vector parameter: exactly three finite elements; errors name `field`.
pub(crate) fn vec3(field: &str, v: &[f64]) -> Result<[f64; 3], ParamError> {
    check::length(field, v, 3)?;
    check::all_finite(field, v)?;
    Ok([v[0], v[1], v[2]])
}

/// `(pos, vel, acc)` of a trajectory harness at time `t`.
#[cfg(test)]
pub(crate) fn eval(h: &mut crate::harness::Harness, t: f64) -> [Vec<f64>; 3] {
    h.set_time(t);
    [h.output("pos"), h.output("vel"), h.output("acc")]
}

/// Checks `vel` and `acc` against central differences of `pos` and `vel` at each of
/// `times`, with step `dt`: |error| ≤ `tol` per element.
#[cfg(test)]
pub(crate) fn check_derivatives(h: &mut crate::harness::Harness, times: &[f64], dt: f64, tol: f64) {
    for &t in times {
        let [_, v, a] = eval(h, t);
        let [p_plus, v_plus, _] = eval(h, t + dt);
        let [p_minus, v_minus, _] = eval(h, t - dt);
        for i in 0..3 {
            let v_fd = (p_plus[i] - p_minus[i]) / (2.0 * dt);
            let a_fd = (v_plus[i] - v_minus[i]) / (2.0 * dt);
            assert!(
                (v[i] - v_fd).abs() <= tol,
                "vel[{i}] at t = {t}: {} vs finite difference {v_fd}",
                v[i]
            );
            assert!(
                (a[i] - a_fd).abs() <= tol,
                "acc[{i}] at t = {t}: {} vs finite difference {a_fd}",
                a[i]
            );
        }
    }
}

//! The quadrotor plants and the rotor mixer (Ahmed & Alrasheedi 2025, section 2).
//!
//! - [`quadrotor`]: the paper's 12-state model, eq. (6), read as ERRATA E2 says;
//! - [`quadrotor_rigid_body`]: eq. (1) with a rotation matrix, body rates, full Euler
//!   equations, motor lag and rotor-speed limits (beyond the paper);
//! - [`mixer`]: eq. (4) inverted, with rotor-speed limits;
//! - [`rotor_forces`]: eq. (4) forward, per-rotor thrust and aerodynamic power.
//!
//! The helpers below are the one place eq. (4) and Ω_r are written down, so the four
//! kinds cannot disagree about them.

use crate::check;
use crate::contract::BlockSpec;
use crate::params::ParamError;
use crate::registry::KindInfo;

pub mod mixer;
pub mod quadrotor;
pub mod quadrotor_rigid_body;
pub mod rotor_forces;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[
    quadrotor::KIND,
    quadrotor_rigid_body::KIND,
    mixer::KIND,
    rotor_forces::KIND,
];

/// Labels of the 4-element rotor-speed ports.
pub(crate) const OMEGA_LABELS: [&str; 4] = ["w1", "w2", "w3", "w4"];
/// Labels of the 4-element control port `u`.
pub(crate) const U_LABELS: [&str; 4] = ["Up", "Uphi", "Utheta", "Upsi"];
/// Labels of the 12-state vector in the paper's order x1..x12.
pub(crate) const X_LABELS: [&str; 12] = [
    "phi", "dphi", "theta", "dtheta", "psi", "dpsi", "x", "dx", "y", "dy", "z", "dz",
];
/// Labels of the 6-element disturbance port `d`.
pub(crate) const D_LABELS: [&str; 6] = ["phi", "theta", "psi", "x", "y", "z"];

/// The airframe of Table 1 that both plants take as parameters, validated once here so
/// the two kinds check their shared fields alike.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Airframe {
    /// Mass m (kg).
    pub m: f64,
    /// Arm length l (m).
    pub l: f64,
    /// Thrust coefficient b (N s²).
    pub b: f64,
    /// Drag coefficient d (N m s²).
    pub d: f64,
    /// Rotor inertia J_r (kg m²).
    pub jr: f64,
    /// Airframe inertias I_x, I_y, I_z (kg m²).
    pub inertia: [f64; 3],
    /// Gravity g (m/s²).
    pub g: f64,
}

impl Airframe {
    /// The fields as given, each checked under its parameter name: mass, arm,
    /// thrust_coeff, drag_coeff, ix, iy, iz positive; rotor_inertia and g non-negative.
    pub(crate) fn checked(self) -> Result<Self, ParamError> {
        let [ix, iy, iz] = self.inertia;
        Ok(Airframe {
            m: check::positive("mass", self.m)?,
            l: check::positive("arm", self.l)?,
            b: check::positive("thrust_coeff", self.b)?,
            d: check::positive("drag_coeff", self.d)?,
            jr: check::non_negative("rotor_inertia", self.jr)?,
            inertia: [
                check::positive("ix", ix)?,
                check::positive("iy", iy)?,
                check::positive("iz", iz)?,
            ],
            g: check::non_negative("g", self.g)?,
        })
    }
}

/// The ports both plants share, in order: inputs `omega` (4), `d` (6); outputs `pos`,
/// `att`, `vel`, `rates` (3 each), `x` (12), `u` (4). Each kind adds its own after.
pub(crate) fn plant_ports() -> BlockSpec {
    BlockSpec::new()
        .input_with("omega", 4, &OMEGA_LABELS, "rad/s")
        .input_with("d", 6, &D_LABELS, "rad/s^2, m/s^2")
        .output_with("pos", 3, &["x", "y", "z"], "m")
        .output_with("att", 3, &["phi", "theta", "psi"], "rad")
        .output_with("vel", 3, &["vx", "vy", "vz"], "m/s")
        .output_with("rates", 3, &["dphi", "dtheta", "dpsi"], "rad/s")
        .output_with("x", 12, &X_LABELS, "rad, rad/s, m, m/s")
        .output_with("u", 4, &U_LABELS, "N, N m")
}

/// Eq. (4): `[U_p, U_φ, U_θ, U_ψ]` from the four squared rotor speeds `w2`.
///
/// ```text
/// U_p = b (w1² + w2² + w3² + w4²)
/// U_φ = b l (w4² − w2²)
/// U_θ = b l (w3² − w1²)
/// U_ψ = d (w2² + w4² − w1² − w3²)
/// ```
#[inline]
pub(crate) fn eq4_from_squares(b: f64, d: f64, l: f64, w2: &[f64; 4]) -> [f64; 4] {
    [
        b * (w2[0] + w2[1] + w2[2] + w2[3]),
        b * l * (w2[3] - w2[1]),
        b * l * (w2[2] - w2[0]),
        d * (w2[1] + w2[3] - w2[0] - w2[2]),
    ]
}

/// Eq. (4) from rotor speeds: squares them (`ω·ω`, so the sign of ω does not matter).
#[inline]
pub(crate) fn eq4(b: f64, d: f64, l: f64, omega: &[f64]) -> [f64; 4] {
    let w2 = [
        omega[0] * omega[0],
        omega[1] * omega[1],
        omega[2] * omega[2],
        omega[3] * omega[3],
    ];
    eq4_from_squares(b, d, l, &w2)
}

/// Eq. (5)-(6), after eq. (6): the net rotor speed `Ω_r = ω1 − ω2 + ω3 − ω4`.
#[inline]
pub(crate) fn omega_r(omega: &[f64]) -> f64 {
    omega[0] - omega[1] + omega[2] - omega[3]
}

/// Checks a pair of rotor-speed limits: `0 ≤ omega_min < omega_max`, both finite.
pub(crate) fn rotor_limits(omega_min: f64, omega_max: f64) -> Result<(f64, f64), ParamError> {
    let lo = check::non_negative("omega_min", omega_min)?;
    let hi = check::positive("omega_max", omega_max)?;
    if hi <= lo {
        return Err(ParamError::new(
            "omega_max",
            format!("must be greater than omega_min = {lo}, got {hi}"),
        ));
    }
    Ok((lo, hi))
}

/// A fixed-length list parameter turned into an array; errors name `field`.
pub(crate) fn array<const N: usize>(field: &str, v: &[f64]) -> Result<[f64; N], ParamError> {
    check::length(field, v, N)?;
    check::all_finite(field, v)?;
    let mut a = [0.0; N];
    a.copy_from_slice(v);
    Ok(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq4_matches_the_printed_matrix() {
        let (b, d, l) = (2.0, 3.0, 0.5);
        let w = [1.0, 2.0, 3.0, 4.0];
        // Rows of eq. (4) times [1, 4, 9, 16].
        assert_eq!(
            eq4(b, d, l, &w),
            [
                2.0 * 30.0,
                0.5 * 2.0 * (16.0 - 4.0),
                0.5 * 2.0 * (9.0 - 1.0),
                3.0 * (4.0 + 16.0 - 1.0 - 9.0)
            ]
        );
        assert_eq!(omega_r(&w), 1.0 - 2.0 + 3.0 - 4.0);
    }

    #[test]
    fn limits_and_arrays_name_the_field() {
        use crate::params::PathSeg;
        assert!(rotor_limits(0.0, 1000.0).is_ok());
        let e = rotor_limits(-1.0, 1000.0).unwrap_err();
        assert_eq!(e.field, vec![PathSeg::Key("omega_min".into())]);
        let e = rotor_limits(100.0, 100.0).unwrap_err();
        assert_eq!(e.field, vec![PathSeg::Key("omega_max".into())]);
        let e = array::<3>("x0", &[1.0, 2.0]).unwrap_err();
        assert_eq!(e.field, vec![PathSeg::Key("x0".into())]);
        assert_eq!(array::<2>("x0", &[1.0, 2.0]).unwrap(), [1.0, 2.0]);
    }
}

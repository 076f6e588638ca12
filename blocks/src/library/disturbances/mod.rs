//! Disturbance generators of section 4.1.2, each seeded and deterministic.
//!
//! The three position disturbances (`harmonic_disturbance`, `step_disturbance`,
//! `chirp_disturbance`) are functions of time; the three attitude disturbances
//! (`gaussian_disturbance`, `uniform_disturbance`, `band_limited_noise`) are discrete,
//! held for their `period`, and drawn from [`crate::rng`] as a pure function of the
//! block's random key and the sample-hit index, so a run is reproducible.

use crate::check;
use crate::contract::SampleTime;
use crate::params::{BuildContext, ParamError};
use crate::registry::KindInfo;

pub mod band_limited_noise;
pub mod chirp_disturbance;
pub mod gaussian_disturbance;
pub mod harmonic_disturbance;
pub mod step_disturbance;
pub mod uniform_disturbance;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[
    harmonic_disturbance::KIND,
    step_disturbance::KIND,
    chirp_disturbance::KIND,
    gaussian_disturbance::KIND,
    uniform_disturbance::KIND,
    band_limited_noise::KIND,
];

/// The sample time of a random disturbance held for `period` seconds (the parameter
/// field `period`, > 0): `Discrete { period, offset: 0 }`. A `sample_time` written on
/// the block in the diagram is accepted only if it is that same sample time; anything
/// else is an error, because the block's rate is its `period` parameter.
pub(crate) fn held_for(
    cx: &BuildContext,
    kind: &str,
    period: f64,
) -> Result<SampleTime, ParamError> {
    let period = check::positive("period", period)?;
    let st = SampleTime::Discrete {
        period,
        offset: 0.0,
    };
    match cx.sample_time {
        None => Ok(st),
        Some(given) if given == st => Ok(st),
        Some(given) => Err(ParamError::sample_time(format!(
            "`{kind}` takes its rate from its `period` parameter ({period} s); remove \
             `sample_time` (got {given}) or set `period` instead"
        ))),
    }
}

/// Mean and population variance of `xs`, for the statistics tests.
#[cfg(test)]
pub(crate) fn moments(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
    (mean, var)
}

/// The outputs `d` of a discrete random disturbance at hits `0..n` (time `hit·period`),
/// evaluated the way the simulator does: at each hit, with the block's key.
#[cfg(test)]
pub(crate) fn sample_hits(
    h: &mut crate::harness::Harness,
    key: u64,
    period: f64,
    n: u64,
) -> Vec<f64> {
    h.set_key(key);
    (0..n)
        .map(|k| {
            h.set_hit(k).set_time(k as f64 * period);
            h.output("d")[0]
        })
        .collect()
}

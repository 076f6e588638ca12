//! Continuous-time dynamic blocks (with continuous state).

use crate::check;
use crate::contract::SampleTime;
use crate::library::values::ScalarOrVector;
use crate::params::{BuildContext, ParamError};
use crate::registry::KindInfo;

pub mod first_order_lag;
pub mod integrator;
pub mod pid;
pub mod state_space;
pub mod transfer_function;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[
    integrator::KIND,
    state_space::KIND,
    transfer_function::KIND,
    first_order_lag::KIND,
    pid::KIND,
];

/// The sample time of a block with continuous state: always continuous. A discrete
/// `sample_time` written on the block in the diagram is an error (its state would be
/// integrated by the solver but its outputs held between hits, which means nothing).
pub(crate) fn continuous_only(cx: &BuildContext, kind: &str) -> Result<SampleTime, ParamError> {
    match cx.sample_time {
        Some(st) if st.is_discrete() => Err(ParamError::sample_time(format!(
            "`{kind}` has continuous state and cannot be given a discrete sample_time \
                 (got {st}); remove `sample_time` from this block"
        ))),
        _ => Ok(SampleTime::Continuous),
    }
}

/// Resolves a per-element value `field` against the width `width` (already checked
/// ≥ 1): a number is repeated `width` times; a list must have `width` elements, except
/// that `width` left at its default 1 takes the list's length. Every element must be
/// finite. Errors name `field`.
pub(crate) fn broadcast(
    field: &str,
    v: &ScalarOrVector,
    width: usize,
) -> Result<Vec<f64>, ParamError> {
    match v {
        ScalarOrVector::Scalar(x) => Ok(vec![check::finite(field, *x)?; width]),
        ScalarOrVector::Vector(xs) => {
            if xs.is_empty() {
                return Err(ParamError::new(field, "must have at least one element"));
            }
            if width != 1 && xs.len() != width {
                return Err(ParamError::new(
                    field,
                    format!(
                        "has {} elements but `width` is {width}; give a number (repeated \
                         `width` times) or a list of `width` numbers",
                        xs.len()
                    ),
                ));
            }
            check::all_finite(field, xs)?;
            Ok(xs.clone())
        }
    }
}

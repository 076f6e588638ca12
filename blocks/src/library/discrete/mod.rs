//! Discrete-time blocks (with discrete state or a sample time).

use crate::contract::SampleTime;
use crate::params::{BuildContext, ParamError};
use crate::registry::KindInfo;

pub mod unit_delay;
pub mod zero_order_hold;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[unit_delay::KIND, zero_order_hold::KIND];

/// The sample time of an inherently discrete block: the diagram's `sample_time` if
/// given, else the base step dt. A continuous `sample_time` is an error.
pub(crate) fn discrete_only(cx: &BuildContext, kind: &str) -> Result<SampleTime, ParamError> {
    match cx.sample_time {
        None => Ok(SampleTime::BaseRate),
        Some(SampleTime::Continuous) => Err(ParamError::sample_time(format!(
            "`{kind}` is a discrete block and cannot have a continuous sample_time; give \
                 a period, or omit `sample_time` to run at the base step dt"
        ))),
        Some(st) => Ok(st),
    }
}

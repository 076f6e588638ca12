//! Signal sources: functions of time only.

use crate::registry::KindInfo;

pub mod clock;
pub mod constant;
pub mod ramp;
pub mod sine;
pub mod step;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[
    constant::KIND,
    step::KIND,
    ramp::KIND,
    sine::KIND,
    clock::KIND,
];

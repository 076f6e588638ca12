//! Signal sources: functions of time only (`from_file`: of time and a data file).

use crate::registry::KindInfo;

pub mod clock;
pub mod constant;
pub mod from_file;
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
    from_file::KIND,
];

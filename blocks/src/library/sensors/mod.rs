//! Sensors: noise, bias, sample rate and faults.

use crate::registry::KindInfo;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[];

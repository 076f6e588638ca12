//! Sensors: noise, bias, sample rate and faults.

use crate::registry::KindInfo;

pub mod sensor;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[sensor::KIND];

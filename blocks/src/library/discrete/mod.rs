//! Discrete-time blocks (with discrete state or a sample time).

use crate::registry::KindInfo;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[];

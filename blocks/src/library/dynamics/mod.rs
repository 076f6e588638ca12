//! Continuous-time dynamic blocks (with continuous state).

use crate::registry::KindInfo;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[];

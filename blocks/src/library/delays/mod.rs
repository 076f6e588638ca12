//! Time delays of a continuous signal: `transport_delay` and `variable_delay`.

use crate::registry::KindInfo;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[];

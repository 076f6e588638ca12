//! Lookup tables: outputs interpolated from breakpoints.

use crate::registry::KindInfo;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[];

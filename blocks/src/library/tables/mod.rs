//! Lookup tables: outputs interpolated from breakpoints.

use crate::registry::KindInfo;

pub mod lookup_table;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[lookup_table::KIND];

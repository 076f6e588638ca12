//! Static (stateless) arithmetic blocks.

use crate::registry::KindInfo;

pub mod gain;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[gain::KIND];

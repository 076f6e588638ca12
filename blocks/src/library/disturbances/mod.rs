//! Disturbance generators of section 4.1.2, each seeded and deterministic.

use crate::registry::KindInfo;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[];

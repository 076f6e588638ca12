//! The quadrotor plants and the rotor mixer (Ahmed & Alrasheedi 2025, section 2).

use crate::registry::KindInfo;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[];

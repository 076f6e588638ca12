//! Reference trajectories with analytic derivatives (section 4.1.1 and more).

use crate::registry::KindInfo;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[];

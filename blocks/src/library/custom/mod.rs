//! Blocks the user writes in the diagram: `expression` and `ode`, formulas compiled once at load.

use crate::registry::KindInfo;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[];

//! Static and hysteretic nonlinearities of signals: switches, limits, quantisers, relays.

use crate::registry::KindInfo;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[];

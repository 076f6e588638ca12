//! Signal routing: combining and splitting vectors.

use crate::registry::KindInfo;

pub mod demux;
pub mod mux;
pub mod select;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[mux::KIND, demux::KIND, select::KIND];

//! The elements of the paper's controller (section 3), one block each, generic over the axis they serve.

use crate::registry::KindInfo;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[];

//! Static (stateless) arithmetic blocks.

use crate::registry::KindInfo;

pub mod dead_zone;
pub mod gain;
pub mod product;
pub mod saturation;
pub mod sign;
pub mod sum;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[
    gain::KIND,
    sum::KIND,
    product::KIND,
    sign::KIND,
    saturation::KIND,
    dead_zone::KIND,
];

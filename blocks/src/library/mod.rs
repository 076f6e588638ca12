//! The block library, one block per file, grouped by what they do.

use crate::registry::KindInfo;

pub mod math;
pub mod subsystem;
pub mod values;

/// Every kind, in the order `ferrolink blocks` lists them.
pub(crate) static KINDS: &[KindInfo] = &[
    math::gain::KIND,
    subsystem::KIND,
];

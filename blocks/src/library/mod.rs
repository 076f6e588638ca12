//! The block library, one block per file, grouped by what they do. Each group's
//! `mod.rs` lists its kinds in `KINDS`; the registry concatenates the groups.

use crate::registry::KindInfo;

pub mod discrete;
pub mod dynamics;
pub mod math;
pub mod routing;
pub mod sources;
pub mod subsystem;
pub mod values;

/// Every kind, in the order `ferrolink blocks` lists them.
pub(crate) fn all_kinds() -> Vec<KindInfo> {
    [
        sources::KINDS,
        math::KINDS,
        routing::KINDS,
        dynamics::KINDS,
        discrete::KINDS,
        &[subsystem::KIND],
    ]
    .concat()
}

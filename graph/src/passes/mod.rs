//! The compile passes, one file each, in the order they run.

pub mod parse;
pub mod instantiate;
pub mod wire;
pub mod loops;
pub mod rates;
pub mod order;
pub mod plan;

//! A user's own ferrolink block kinds, in a crate of their own.
//!
//! [`super_twisting::SuperTwisting`] is a second-order sliding-mode law that flies the
//! paper's loop in place of the adaptive `sliding_mode` block on one axis. Its binary
//! (`src/main.rs`) is the ferrolink CLI with [`KINDS`] added; nothing in ferrolink was
//! edited to add it.

pub mod super_twisting;

/// The kinds this crate adds to ferrolink's.
pub const KINDS: &[ferrolink_blocks::KindInfo] = &[super_twisting::KIND];

#![doc = include_str!("../README.md")]
//!
//! ferrolink: block-diagram dataflow simulation.
//!
//! This facade re-exports the two library crates: [`blocks`] (the block contract, the
//! registry and the block library) and [`graph`] (diagram files, the compiler, solvers
//! and the run loop). The `ferrolink` command-line tool lives in `tools/`.

pub use ferrolink_blocks as blocks;
pub use ferrolink_graph as graph;

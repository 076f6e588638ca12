//! `ferrolink report`: metrics, tables and figures of a run, read from its MCAP log
//! (or, for `sweep`, from memory).
//!
//! The diagram's `report:` section says which signal plays which [`data::Role`]; the
//! run records that mapping in the log, so a log is reported without its diagram.

pub mod data;
pub mod figures;
pub mod format;
pub mod from_log;
pub mod from_memory;
pub mod html;
pub mod json;
pub mod markdown;
pub mod metrics;
pub mod recorder;
pub mod summary;

#[cfg(test)]
mod tests;

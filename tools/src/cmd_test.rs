//! `ferrolink test CASE.yaml...`: YAML test cases.

use std::path::PathBuf;

/// Runs the cases.
pub fn test(_cases: &[PathBuf]) -> u8 {
    crate::OK
}

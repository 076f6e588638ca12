//! The integration tests: one binary (ripgrep's layout), one module per concern.

mod common;
mod docs;
mod invalid_cases;
mod runs;
mod solvers;

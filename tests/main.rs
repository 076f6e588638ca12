//! The integration tests: one binary (ripgrep's layout), one module per concern.

mod baseline;
mod common;
mod docs;
mod fused_matches;
mod fused_paper;
mod invalid_cases;
mod mcap_log;
mod paper_loop;
mod runs;
mod solvers;

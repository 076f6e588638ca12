//! Property tests (issue 15), with proptest:
//!
//! - random well-formed diagrams compile, run without error, and run the same bits
//!   twice ([`well_formed`]);
//! - a cycle of feedthrough blocks put into a random diagram is reported as one
//!   algebraic loop whose path is exactly that cycle ([`loops`]);
//! - the interpreter equals the generated kernel bit for bit ([`sampled`]). A kernel
//!   is Rust source that has to be compiled into the test binary, so arbitrary random
//!   diagrams cannot be checked in-test: this is the sampled version, a fixed set of
//!   diagrams from the same generator and a fixed seed, committed with their kernels,
//!   and checked to be what the generator and `codegen` give today;
//! - the solvers converge at their order on ODEs with closed-form solutions, for
//!   random parameters ([`convergence`]).
//!
//! Every property runs a fixed number of cases from a fixed seed, so CI sees the same
//! cases on every run; failure persistence is off, since a fixed seed finds a failure
//! again by itself (and proptest's regression files would land next to the sources).

mod convergence;
mod diagram;
mod draw;
mod generate;
mod kinds;
mod loops;
mod sampled;
mod well_formed;

use proptest::test_runner::{Config, RngAlgorithm, RngSeed};

/// The seed of every property.
const SEED: u64 = 15;

/// `cases` cases from [`SEED`], no persistence, and shrinking capped so that a failure
/// is reported within a minute or so. `PROPTEST_CASES` overrides `cases`, for a deeper
/// search by hand (`PROPTEST_CASES=5000 cargo test --test integration properties`).
pub fn config(cases: u32) -> Config {
    let default = Config::default();
    Config {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            default.cases
        } else {
            cases
        },
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(SEED),
        max_shrink_iters: 2048,
        ..default
    }
}

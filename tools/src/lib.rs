#![warn(missing_docs)]
//! The `ferrolink` command line as a library: compile, run, check, draw and test block
//! diagrams, with the library's block kinds and a user's own.
//!
//! A user's crate gets the whole CLI (`run`, `check`, `test`, `blocks`, `sweep`,
//! `report`, `codegen`, ...) with its kinds beside ours from a `main.rs` of three lines:
//!
//! ```no_run
//! fn main() -> std::process::ExitCode {
//!     ferrolink_tools::main_with(&[/* my_blocks::SUPER_TWISTING, ... */])
//! }
//! ```
//!
//! `examples/custom-block/` in the repository is such a crate.
//!
//! Exit codes: 0 ok, 1 simulation (or test) failed, 2 diagram error or bad usage (a
//! kind of the user's that reuses a taken name is a usage error at start-up).

mod cmd_blocks;
mod cmd_check;
mod cmd_codegen;
pub mod cmd_export;
mod cmd_graph;
mod cmd_inspect;
mod cmd_report;
mod cmd_rerun;
mod cmd_run;
mod cmd_sweep;
mod cmd_test;
mod escape;
mod graph_view;
mod kernels;
mod progress;
mod report;
mod sweep;
mod test_expect;

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::RwLock;

use clap::{Parser, Subcommand};
use ferrolink_blocks::{KindInfo, Registry};

pub use cmd_test::run_test_case;
/// The graph crate, for the expansion of [`kernel!`] in a user's crate.
#[doc(hidden)]
pub use ferrolink_graph as __graph;
pub use kernels::{run_on, Simulated, UserKernel};

/// Block-diagram simulation from YAML files.
#[derive(Parser)]
#[command(name = "ferrolink", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Compile and simulate a diagram.
    Run {
        /// The diagram file.
        file: PathBuf,
        /// Override a parameter before validation: `param=value`, `block.param=value`
        /// or `sim.field=value` (the value is YAML). Repeatable.
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Stop time in seconds (same as `--set sim.stop=S`).
        #[arg(long, value_name = "S")]
        stop: Option<f64>,
        /// Write the log to this MCAP file (every logged signal, as the diagram's `log`
        /// section says).
        #[arg(long, short, value_name = "FILE.mcap")]
        out: Option<PathBuf>,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
        /// Evaluate the blocks through the interpreter even when the tool has a
        /// compiled kernel for the diagram's structure (the results are the same).
        #[arg(long)]
        interpreted: bool,
    },
    /// Summarise an MCAP log: channels, counts, time range, run metadata.
    Inspect {
        /// The log.
        file: PathBuf,
    },
    /// Export an MCAP log as one CSV file per channel.
    Export {
        /// The log.
        file: PathBuf,
        /// The folder to write the CSV files to.
        #[arg(long, value_name = "DIR")]
        csv: PathBuf,
    },
    /// Tabulate a logged run's metrics (tracking and estimation RMSE, effort, rotors) as
    /// DIR/report.md and DIR/report.json, optionally side by side with another run.
    Report {
        /// The log (its diagram must have a `report:` section).
        file: PathBuf,
        /// A second log to compare with.
        #[arg(long, value_name = "OTHER.mcap")]
        vs: Option<PathBuf>,
        /// The folder to write the report to.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Rebuild a run from its log's attachments, run it again, and compare the logs.
    Rerun {
        /// The log of the original run.
        file: PathBuf,
        /// Keep the new log here (default: a temporary file, removed afterwards).
        #[arg(long, short, value_name = "FILE.mcap")]
        out: Option<PathBuf>,
    },
    /// Compile diagrams without running them.
    Check {
        /// Diagram files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Overrides, as for `run`.
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Print the schedule, rates, states and buffer sizes.
        #[arg(long, short)]
        verbose: bool,
    },
    /// Print the block graph of a diagram.
    Graph {
        /// The diagram file.
        file: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value_t = cmd_graph::Format::Dot)]
        format: cmd_graph::Format,
        /// Overrides, as for `run`.
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
    },
    /// Print the Rust source of the diagram's evaluation kernel: every block call static,
    /// every buffer index a constant. Build it into your program with `include!` and
    /// `Simulator::with_kernel`; it gives the interpreter's results bit for bit.
    Codegen {
        /// The diagram file.
        file: PathBuf,
        /// The kernel's type name (default: the file stem in UpperCamelCase).
        #[arg(long)]
        name: Option<String>,
        /// Overrides, as for `run` (only structural ones change the kernel).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
    },
    /// List the block kinds, or document one.
    Blocks {
        /// A kind to document in full.
        kind: Option<String>,
    },
    /// Run a diagram over a grid of parameter values and seeds, in parallel, and
    /// tabulate each case's report metrics (summary.csv, summary.md).
    ///
    /// Cases: the product of the `--set` axes, the first varying slowest, times
    /// `--seeds` replicates innermost. Replicate 0 runs with the diagram's seed, replicate
    /// r with SplitMix64(seed, r); every grid point gets the same seeds.
    Sweep {
        /// The diagram file (not with `--collect`).
        #[arg(required_unless_present = "collect")]
        file: Option<PathBuf>,
        /// `NAME=a,b,c` (a list; brackets and quotes keep `[1, 2]` one value),
        /// `NAME=lo:hi:n` (n evenly spaced values, ends included), or `NAME=VALUE` (fixed).
        /// Repeatable; NAME as for `run`.
        #[arg(long = "set", value_name = "NAME=SPEC")]
        set: Vec<String>,
        /// Stop time in seconds (same as `--set sim.stop=S`).
        #[arg(long, value_name = "S")]
        stop: Option<f64>,
        /// Monte Carlo: run every grid point with N seeds.
        #[arg(long, value_name = "N", default_value_t = 1)]
        seeds: u64,
        /// Cases run at once (default: one per core).
        #[arg(long, short, value_name = "J")]
        jobs: Option<usize>,
        /// Output folder (summary.csv, summary.md, shard files, case logs).
        #[arg(long, short, value_name = "DIR", default_value = "sweep")]
        out: PathBuf,
        /// Also log every case to DIR/case-NNNN.mcap.
        #[arg(long)]
        mcap: bool,
        /// Run only the cases with index % N == I (I from 0 to N-1) and write
        /// DIR/summary.shard-I-of-N.csv.
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Merge DIR/summary.shard-*-of-N.csv into DIR/summary.csv and summary.md.
        #[arg(long, value_name = "DIR", conflicts_with_all = ["file", "set", "stop", "jobs", "mcap", "shard"])]
        collect: Option<PathBuf>,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
        /// Evaluate through the interpreter, not a compiled kernel (as for `run`).
        #[arg(long)]
        interpreted: bool,
    },
    /// Run YAML test cases: a diagram plus `expect` assertions on its signals.
    Test {
        /// Test case files.
        #[arg(required = true)]
        cases: Vec<PathBuf>,
    },
}

/// The `ferrolink` tool with the library's kinds: what the shipped binary runs.
pub fn main() -> ExitCode {
    main_with_registry(Registry::library().clone())
}

/// The `ferrolink` tool with the library's kinds and `kinds` of the caller's own. A
/// kind whose name is already taken stops it at start-up with exit code 2.
pub fn main_with(kinds: &[KindInfo]) -> ExitCode {
    match Registry::library().clone().with(kinds) {
        Ok(r) => main_with_registry(r),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(DIAGRAM_ERROR)
        }
    }
}

/// The `ferrolink` tool with the library's kinds, `kinds` of the caller's own, and
/// compiled kernels of the caller's diagrams (made with [`kernel!`] from `codegen`
/// output): `run`, `sweep` and `rerun` of a diagram of one of their structures use it.
pub fn main_with_kernels(kinds: &[KindInfo], kernels: &[UserKernel]) -> ExitCode {
    *USER_KERNELS.write().unwrap_or_else(|e| e.into_inner()) =
        Box::leak(kernels.to_vec().into_boxed_slice());
    main_with(kinds)
}

/// The `ferrolink` tool with the kinds of `registry`, parsing the process's arguments.
pub fn main_with_registry(registry: Registry) -> ExitCode {
    default_sigpipe();
    set_registry(registry);
    let cli = Cli::parse();
    let code = match cli.command {
        Command::Run {
            file,
            set,
            stop,
            out,
            quiet,
            interpreted,
        } => cmd_run::run(&file, set, stop, out.as_deref(), quiet, interpreted),
        Command::Inspect { file } => cmd_inspect::inspect(&file),
        Command::Export { file, csv } => cmd_export::export(&file, &csv),
        Command::Rerun { file, out } => cmd_rerun::rerun(&file, out.as_deref()),
        Command::Report { file, vs, out } => cmd_report::report(&file, vs.as_deref(), &out),
        Command::Check {
            files,
            set,
            verbose,
        } => cmd_check::check(&files, &set, verbose),
        Command::Graph { file, format, set } => cmd_graph::graph(&file, format, &set),
        Command::Codegen { file, name, set } => cmd_codegen::codegen(&file, name.as_deref(), &set),
        Command::Blocks { kind } => cmd_blocks::blocks(kind.as_deref()),
        Command::Test { cases } => cmd_test::test(&cases),
        Command::Sweep {
            file,
            set,
            stop,
            seeds,
            jobs,
            out,
            mcap,
            shard,
            collect,
            quiet,
            interpreted,
        } => cmd_sweep::sweep(cmd_sweep::Args {
            file,
            set,
            stop,
            seeds,
            jobs,
            out,
            mcap,
            shard,
            collect,
            quiet,
            interpreted,
        }),
    };
    ExitCode::from(code)
}

/// Exit code: success.
pub const OK: u8 = 0;
/// Exit code: the simulation (or a test) failed.
pub const SIM_FAILED: u8 = 1;
/// Exit code: the diagram (or the command line) has an error.
pub const DIAGRAM_ERROR: u8 = 2;

/// `ferrolink <version>`, as recorded in logs.
pub fn tool_name() -> String {
    format!("ferrolink {}", env!("CARGO_PKG_VERSION"))
}

/// The command line as typed, with arguments quoted where a shell would need it.
pub fn command_line() -> String {
    std::env::args()
        .map(|a| shell_word(&a))
        .collect::<Vec<_>>()
        .join(" ")
}

/// `word` as a shell reads it back: as it is when safe, else in single quotes.
pub fn shell_word(word: &str) -> String {
    if !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+".contains(c))
    {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

/// The kinds this process's commands compile diagrams with: the library's unless
/// [`main_with`] added the caller's. One tool run is one process, so the registry is
/// chosen once at its start and every command and sweep worker reads the same one.
static REGISTRY: RwLock<Option<&'static Registry>> = RwLock::new(None);

fn set_registry(registry: Registry) {
    let leaked: &'static Registry = Box::leak(Box::new(registry));
    *REGISTRY.write().unwrap_or_else(|e| e.into_inner()) = Some(leaked);
}

/// The user's compiled kernels (see [`main_with_kernels`]).
static USER_KERNELS: RwLock<&'static [UserKernel]> = RwLock::new(&[]);

fn user_kernels() -> &'static [UserKernel] {
    *USER_KERNELS.read().unwrap_or_else(|e| e.into_inner())
}

/// The kinds the commands know (see [`main_with`]).
pub fn registry() -> &'static Registry {
    REGISTRY
        .read()
        .unwrap_or_else(|e| e.into_inner())
        .unwrap_or_else(Registry::library)
}

/// A compiler with the kinds the commands know.
pub fn compiler() -> ferrolink_graph::Compiler<'static> {
    ferrolink_graph::Compiler::new(registry())
}

/// Compiles `file` with `--set` arguments, printing errors to stderr.
pub fn compile(file: &std::path::Path, set: &[String]) -> Result<ferrolink_graph::Plan, u8> {
    let overrides = ferrolink_graph::compile::parse_overrides(set).map_err(|d| {
        eprintln!("{d}");
        DIAGRAM_ERROR
    })?;
    compiler().file(file, &overrides).map_err(|e| {
        eprintln!("{e}");
        DIAGRAM_ERROR
    })
}

/// Restores the default action for SIGPIPE: `ferrolink run d.yaml | head` then ends
/// quietly when `head` has read enough, as a Unix tool does, instead of panicking at
/// the next `println!` (Rust ignores SIGPIPE and reports the write error).
fn default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in `main`, before any other thread exists; `signal`
    // with `SIG_DFL` installs no handler code.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

#[cfg(test)]
mod registry_tests {
    use super::*;

    #[test]
    fn a_taken_kind_name_stops_the_tool_at_start_up() {
        let gain = *Registry::library().find("gain").unwrap();
        let code = main_with(&[gain]);
        assert_eq!(
            format!("{code:?}"),
            format!("{:?}", ExitCode::from(DIAGRAM_ERROR))
        );
    }
}

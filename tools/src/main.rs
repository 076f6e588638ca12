//! `ferrolink`: compile, run, check, draw and test block diagrams.
//!
//! Exit codes: 0 ok, 1 simulation (or test) failed, 2 diagram error or bad usage.

mod cmd_blocks;
mod cmd_check;
mod cmd_graph;
mod cmd_run;
mod cmd_test;
mod progress;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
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
    /// List the block kinds, or document one.
    Blocks {
        /// A kind to document in full.
        kind: Option<String>,
    },
    /// Run YAML test cases: a diagram plus `expect` assertions on its signals.
    Test {
        /// Test case files.
        #[arg(required = true)]
        cases: Vec<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let code = match cli.command {
        Command::Run { file, set, stop, quiet } => cmd_run::run(&file, set, stop, quiet),
        Command::Check { files, set, verbose } => cmd_check::check(&files, &set, verbose),
        Command::Graph { file, format, set } => cmd_graph::graph(&file, format, &set),
        Command::Blocks { kind } => cmd_blocks::blocks(kind.as_deref()),
        Command::Test { cases } => cmd_test::test(&cases),
    };
    ExitCode::from(code)
}

/// Exit code: success.
pub const OK: u8 = 0;
/// Exit code: the simulation (or a test) failed.
pub const SIM_FAILED: u8 = 1;
/// Exit code: the diagram (or the command line) has an error.
pub const DIAGRAM_ERROR: u8 = 2;

/// Compiles `file` with `--set` arguments, printing errors to stderr.
pub fn compile(file: &std::path::Path, set: &[String]) -> Result<ferrolink_graph::Plan, u8> {
    let overrides = ferrolink_graph::compile::parse_overrides(set).map_err(|d| {
        eprintln!("{d}");
        DIAGRAM_ERROR
    })?;
    ferrolink_graph::compile_file(file, &overrides).map_err(|e| {
        eprintln!("{e}");
        DIAGRAM_ERROR
    })
}

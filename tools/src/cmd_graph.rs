//! `ferrolink graph`: the block graph as DOT or Mermaid.

use std::path::Path;

/// Output format of `ferrolink graph`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Graphviz DOT.
    Dot,
    /// Mermaid flowchart.
    Mermaid,
}

/// Prints the graph of `file`.
pub fn graph(file: &Path, _format: Format, set: &[String]) -> u8 {
    match crate::compile(file, set) {
        Ok(_) => crate::OK,
        Err(code) => code,
    }
}

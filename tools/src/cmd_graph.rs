//! `ferrolink graph`: the block graph as DOT, Mermaid or an SVG picture.
//!
//! The drawings themselves live in [`crate::graph_view`]; this is the command.

use std::io::Write as _;
use std::path::Path;

use ferrolink_graph::Plan;

use crate::graph_view::{dot, mermaid, model::View, svg};

/// Output format of `ferrolink graph`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Graphviz DOT.
    Dot,
    /// Mermaid flowchart.
    Mermaid,
    /// An SVG picture, laid out by ferrolink itself (no Graphviz needed).
    Svg,
}

/// Prints the graph of `file`.
pub fn graph(file: &Path, format: Format, set: &[String]) -> u8 {
    match crate::compile(file, set) {
        Ok(plan) => {
            let text = render(&plan, format);
            // A closed pipe (`ferrolink graph d.yaml | head`) is not an error.
            let _ = std::io::stdout().lock().write_all(text.as_bytes());
            crate::OK
        }
        Err(code) => code,
    }
}

/// The drawing of `plan` in `format`.
fn render(plan: &Plan, format: Format) -> String {
    let view = View::new(plan);
    match format {
        Format::Dot => dot::render(&view),
        Format::Mermaid => mermaid::render(&view),
        Format::Svg => svg::render(&view),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph_view::fixtures::{flat, nested};

    #[test]
    fn every_format_renders_the_same_view() {
        for plan in [flat(), nested()] {
            let view = View::new(&plan);
            assert_eq!(render(&plan, Format::Dot), dot::render(&view));
            assert_eq!(render(&plan, Format::Mermaid), mermaid::render(&view));
            assert_eq!(render(&plan, Format::Svg), svg::render(&view));
        }
    }
}

//! The view as an SVG picture, laid out here (no Graphviz needed).

mod geom;
mod instance;
mod layout;
mod level;
mod metrics;
mod order;
mod route;
mod write;

use super::model::View;

/// The view as a standalone SVG document.
pub fn render(view: &View) -> String {
    write::svg(view, &layout::layout(view))
}

#[cfg(test)]
mod tests;

//! Line charts for other commands (`tune`'s convergence figure): panels of named
//! series drawn with the report's canvas, font and panel layout, so every figure the
//! tool writes looks alike and renders the same on any machine.

use plotters::style::RGBColor;

use super::canvas;
use super::panel::{self, Line, Panel};

/// One line of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Colour, as RGB.
    pub color: (u8, u8, u8),
    /// Dashed instead of solid.
    pub dashed: bool,
    /// Points in data coordinates, in drawing order.
    pub points: Vec<(f64, f64)>,
}

/// One panel of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Caption above the panel.
    pub title: String,
    /// x axis description.
    pub x_desc: String,
    /// y axis description.
    pub y_desc: String,
    /// The lines.
    pub series: Vec<Series>,
}

/// Colours for series told apart by colour alone (matplotlib's tab10).
pub const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// Draws `charts` one above the other under `title` into `dir/file` (PNG, `width` px
/// wide, 420 px per chart). Same input, same bytes.
pub fn write(
    dir: &std::path::Path,
    file: &str,
    title: &str,
    charts: &[Chart],
    width: u32,
) -> Result<(), String> {
    canvas::register_bundled_font()?;
    let panels: Vec<Panel> = charts
        .iter()
        .map(|c| Panel {
            title: c.title.clone(),
            x_desc: c.x_desc.clone(),
            y_desc: c.y_desc.clone(),
            lines: c
                .series
                .iter()
                .map(|s| {
                    let (r, g, b) = s.color;
                    Line::new(
                        s.label.clone(),
                        RGBColor(r, g, b),
                        s.dashed,
                        s.points.clone(),
                    )
                })
                .collect(),
            shade: Vec::new(),
            shade_label: None,
        })
        .collect();
    let height = 80 + 420 * charts.len().max(1) as u32;
    canvas::render(dir, file, (width, height), |root| {
        panel::draw(root, title, &panels, 1)
    })
}

//! A grid of 2D line panels under a shared title and legend: the layout of every
//! figure except the 3D trajectory and the RMSE bars.

use plotters::prelude::*;

use super::canvas::{self, Area, DrawResult, LegendEntry, Swatch, FONT};
use super::{series, stroke};

/// Tick label size (px).
const TICK_PX: f64 = 15.0;
/// Axis description size (px).
const DESC_PX: f64 = 17.0;
/// Panel caption size (px).
const CAPTION_PX: f64 = 19.0;

/// One line of a panel.
pub(super) struct Line {
    /// Legend text; lines with the same label, colour and dash share one entry.
    pub label: String,
    /// Line colour.
    pub color: RGBColor,
    /// Dashed (references, estimates) or solid.
    pub dashed: bool,
    /// Stroke width (px).
    pub width: u32,
    /// Points in data coordinates.
    pub points: Vec<(f64, f64)>,
}

impl Line {
    /// A line of width 2.
    pub fn new(
        label: impl Into<String>,
        color: RGBColor,
        dashed: bool,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Line {
            label: label.into(),
            color,
            dashed,
            width: 2,
            points,
        }
    }
}

/// One panel: axes, lines and optional shaded x spans.
pub(super) struct Panel {
    /// Caption above the panel.
    pub title: String,
    /// x axis description with unit.
    pub x_desc: String,
    /// y axis description with unit.
    pub y_desc: String,
    /// Drawn in order: later lines on top.
    pub lines: Vec<Line>,
    /// x spans shaded across the whole height (e.g. saturation).
    pub shade: Vec<(f64, f64)>,
    /// Legend entry for the shading, when there is any.
    pub shade_label: Option<String>,
}

impl Panel {
    /// A panel of time series: x is `t (s)`.
    pub fn time(title: impl Into<String>, y_desc: impl Into<String>) -> Self {
        Panel {
            title: title.into(),
            x_desc: "t (s)".into(),
            y_desc: y_desc.into(),
            lines: Vec::new(),
            shade: Vec::new(),
            shade_label: None,
        }
    }
}

/// The legend of a set of panels: each distinct line (label, colour, dash) once, in
/// order of first appearance, then the shading.
pub(super) fn legend(panels: &[Panel]) -> Vec<LegendEntry> {
    let mut out: Vec<LegendEntry> = Vec::new();
    let mut push = |e: LegendEntry| {
        if !out.contains(&e) {
            out.push(e);
        }
    };
    for line in panels.iter().flat_map(|p| &p.lines) {
        push(canvas::line_entry(
            line.label.clone(),
            line.color,
            line.dashed,
        ));
    }
    for p in panels.iter().filter(|p| !p.shade.is_empty()) {
        if let Some(label) = &p.shade_label {
            push(LegendEntry {
                label: label.clone(),
                color: canvas::SATURATION,
                swatch: Swatch::Patch,
            });
        }
    }
    out
}

/// Draws `title`, the legend and `panels` in a grid of `cols` columns (row-major).
pub(super) fn draw(root: &Area, title: &str, panels: &[Panel], cols: usize) -> DrawResult {
    let body = canvas::header(root, title, &legend(panels))?;
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    for (panel, area) in panels.iter().zip(body.split_evenly((rows, cols))) {
        draw_panel(&area, panel)?;
    }
    Ok(())
}

fn draw_panel(area: &Area, panel: &Panel) -> DrawResult {
    let xs = panel
        .lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.0));
    let (x0, x1) = tight(series::bounds(xs), panel);
    let ys = panel
        .lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.1));
    let (y0, y1) = series::bounds(ys);

    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .margin_right(18)
        .caption(&panel.title, (FONT, CAPTION_PX))
        .x_label_area_size(44)
        .y_label_area_size(78)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let (x_fmt, y_fmt) = (
        series::tick_format(x0, x1, 10),
        series::tick_format(y0, y1, 6),
    );
    chart
        .configure_mesh()
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_desc(&panel.x_desc)
        .y_desc(&panel.y_desc)
        .label_style((FONT, TICK_PX))
        .axis_desc_style((FONT, DESC_PX))
        .x_labels(10)
        .y_labels(6)
        .max_light_lines(4)
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()?;

    for &(a, b) in &panel.shade {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(a, y0), (b, y1)],
            canvas::SATURATION.filled(),
        )))?;
    }
    let plot = chart.plotting_area().strip_coord_spec();
    for line in &panel.lines {
        let pixels = line.points.iter().map(|p| chart.backend_coord(p));
        stroke::polyline(&plot, pixels, line.color, line.width, line.dashed)?;
    }
    Ok(())
}

/// Time axes end at the data, without padding; other axes keep the padding.
fn tight((lo, hi): (f64, f64), panel: &Panel) -> (f64, f64) {
    if panel.x_desc != "t (s)" {
        return (lo, hi);
    }
    let xs = || {
        panel
            .lines
            .iter()
            .flat_map(|l| l.points.iter().map(|p| p.0))
    };
    let min = xs().fold(f64::INFINITY, f64::min);
    let max = xs().fold(f64::NEG_INFINITY, f64::max);
    if min.is_finite() && max > min {
        (min, max)
    } else {
        (lo, hi)
    }
}

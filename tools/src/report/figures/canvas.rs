//! Where every figure is drawn: an RGB buffer encoded as PNG, the bundled font, the
//! palette, and the title-and-legend header shared by all figures.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle, RGBAColor};

/// The drawing area of one figure.
pub(crate) type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
/// What drawing code returns; turned into a `String` naming the file by [`render`].
pub(crate) type DrawResult<T = ()> = Result<T, Box<dyn std::error::Error>>;

/// The run being reported.
pub(crate) const RUN: RGBColor = RGBColor(31, 119, 180);
/// The comparison run (`--vs`).
pub(crate) const VS: RGBColor = RGBColor(214, 39, 40);
/// Desired signals (references).
pub(super) const REFERENCE: RGBColor = RGBColor(0, 0, 0);
/// The run's estimates (observers).
pub(super) const RUN_ESTIMATE: RGBColor = RGBColor(44, 160, 44);
/// The comparison run's estimates.
pub(super) const VS_ESTIMATE: RGBColor = RGBColor(148, 103, 189);
/// The true disturbance, drawn wide and light under its estimates.
pub(super) const DISTURBANCE: RGBColor = RGBColor(150, 150, 150);
/// Time spans with an actuator clamped.
pub(super) const SATURATION: RGBAColor = RGBAColor(255, 160, 0, 0.25);

/// Font family every text of the figures uses (plotters' default family name).
pub(crate) const FONT: &str = "sans-serif";
/// Figure title size (px).
const TITLE_PX: f64 = 26.0;
/// Legend text size (px).
const LEGEND_PX: f64 = 18.0;
/// Height of the header: title plus one legend row (px).
const HEADER_PX: u32 = 78;

/// DejaVu Sans cut down to the characters the figures use (see `font/README.md`).
static FONT_TTF: &[u8] = include_bytes!("font/DejaVuSans-subset.ttf");

/// Registers the bundled font with plotters once, so text renders the same on any
/// machine, without fontconfig or system fonts.
pub(crate) fn register_bundled_font() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        // plotters asks for these families by name; all map to the one bundled face.
        for family in [FONT, "serif", "monospace"] {
            register_font(family, FontStyle::Normal, FONT_TTF).map_err(|_| {
                "the bundled font DejaVuSans-subset.ttf is not a valid TrueType font".to_string()
            })?;
        }
        Ok(())
    })
    .clone()
}

/// One legend entry: a short line (solid or dashed) or a filled patch.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct LegendEntry {
    /// Text after the swatch.
    pub label: String,
    /// Swatch colour.
    pub color: RGBAColor,
    /// What the swatch looks like.
    pub swatch: Swatch,
}

/// How a legend entry's swatch is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Swatch {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// A filled rectangle (shaded spans).
    Patch,
}

/// Draws a figure of `size` pixels with `draw` and writes it to `dir/file` as PNG.
pub(crate) fn render(
    dir: &Path,
    file: &str,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> DrawResult,
) -> Result<(), String> {
    let path = dir.join(file);
    let mut rgb = vec![255u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        draw(&root).map_err(|e| format!("{}: drawing failed: {e}", path.display()))?;
        root.present()
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    write_png(&path, size, &rgb)
}

/// Encodes an 8-bit RGB buffer as PNG. Same pixels give the same bytes.
fn write_png(path: &Path, (w, h): (u32, u32), rgb: &[u8]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let file = File::create(path).map_err(|e| err(&e))?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // Measured on the 180 s preview: half the bytes of `Fast` (1.9 MB instead of
    // 3.4 MB for all figures, which the HTML page embeds) for 0.4 s more in total.
    encoder.set_compression(png::Compression::Balanced);
    let mut writer = encoder.write_header().map_err(|e| err(&e))?;
    writer.write_image_data(rgb).map_err(|e| err(&e))?;
    writer.finish().map_err(|e| err(&e))
}

/// Draws the title and a one-row legend at the top of `root`; returns the area below.
pub(super) fn header<'a>(
    root: &Area<'a>,
    title: &str,
    legend: &[LegendEntry],
) -> DrawResult<Area<'a>> {
    let (head, body) = root.split_vertically(HEADER_PX);
    let (w, _) = head.dim_in_pixel();
    let title_style = TextStyle::from((FONT, TITLE_PX).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Top));
    head.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, 8),
        title_style,
    ))?;

    let text = TextStyle::from((FONT, LEGEND_PX).into_font()).color(&BLACK);
    const SWATCH: i32 = 34;
    const GAP: i32 = 24;
    let widths: Vec<i32> = legend
        .iter()
        .map(|e| {
            head.estimate_text_size(&e.label, &text)
                .map(|(tw, _)| SWATCH + 8 + tw as i32)
        })
        .collect::<Result<_, _>>()?;
    let total: i32 = widths.iter().sum::<i32>() + GAP * (widths.len() as i32 - 1).max(0);
    let mut x = ((w as i32 - total) / 2).max(10);
    let y = 56;
    for (entry, width) in legend.iter().zip(widths) {
        let style = ShapeStyle::from(entry.color).stroke_width(3);
        match entry.swatch {
            Swatch::Line => head.draw(&PathElement::new(vec![(x, y), (x + SWATCH, y)], style))?,
            Swatch::Dashed => {
                for k in (0..SWATCH).step_by(12) {
                    let end = (k + 7).min(SWATCH);
                    head.draw(&PathElement::new(vec![(x + k, y), (x + end, y)], style))?;
                }
            }
            Swatch::Patch => head.draw(&Rectangle::new(
                [(x, y - 8), (x + SWATCH, y + 8)],
                style.filled(),
            ))?,
        }
        let label_style = text.clone().pos(Pos::new(HPos::Left, VPos::Center));
        head.draw(&Text::new(
            entry.label.clone(),
            (x + SWATCH + 8, y),
            label_style,
        ))?;
        x += width + GAP;
    }
    Ok(body)
}

/// Legend entry for a line.
pub(super) fn line_entry(label: impl Into<String>, color: RGBColor, dashed: bool) -> LegendEntry {
    LegendEntry {
        label: label.into(),
        color: color.to_rgba(),
        swatch: if dashed { Swatch::Dashed } else { Swatch::Line },
    }
}

//! The 3D trajectory: position against the reference (paper Figures 4 and 6).

use plotters::coord::CoordTranslate;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::{self, Area, DrawResult, FONT, REFERENCE, RUN, VS};
use super::series::{bounds, triples, unit, MAX_CURVE_POINTS};
use super::stroke;
use super::{Ctx, Figure};
use crate::report::data::{Role, RunData, Trace};

const FILE: &str = "fig04_trajectory_3d.png";

/// One 3D curve.
struct Curve {
    label: String,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64, f64)>,
}

/// Needs the run's three position axes; the reference and the comparison run are
/// drawn when present.
pub(super) fn trajectory_3d(ctx: &Ctx) -> Result<Option<Figure>, String> {
    let Some(pos) = xyz(ctx.run, Role::Position) else {
        return Ok(None);
    };
    let mut curves = Vec::new();
    if let Some(r) = xyz(ctx.run, Role::Reference) {
        curves.push(Curve {
            label: "reference".into(),
            color: REFERENCE,
            dashed: true,
            points: thin(r),
        });
    }
    if let Some(v) = ctx.vs.and_then(|v| xyz(v, Role::Position).map(|p| (v, p))) {
        curves.push(Curve {
            label: v.0.name.clone(),
            color: VS,
            dashed: false,
            points: thin(v.1),
        });
    }
    curves.push(Curve {
        label: ctx.run.name.clone(),
        color: RUN,
        dashed: false,
        points: thin(pos),
    });
    let units: Vec<String> = pos.iter().map(|t| unit(t, "m")).collect();
    canvas::render(ctx.dir, FILE, (1000, 860), |root| {
        draw(root, ctx, &curves, &units)
    })?;
    let reference = if curves.iter().any(|c| c.label == "reference") {
        " against the reference (dashed black)"
    } else {
        ""
    };
    Ok(Some(Figure {
        file: FILE.into(),
        title: "3D trajectory".into(),
        caption: format!(
            "Flown path of {} (blue){reference}{}. As in the paper's Figures 4 and 6.",
            ctx.run.name,
            ctx.vs_note()
        ),
    }))
}

/// The three elements of `role` when there are at least three.
fn xyz(run: &RunData, role: Role) -> Option<&[Trace]> {
    let t = run.get(role);
    (t.len() >= 3).then(|| &t[..3])
}

fn thin(t: &[Trace]) -> Vec<(f64, f64, f64)> {
    triples(&t[0], &t[1], &t[2], MAX_CURVE_POINTS)
}

fn draw(root: &Area, ctx: &Ctx, curves: &[Curve], units: &[String]) -> DrawResult {
    let legend: Vec<_> = curves
        .iter()
        .map(|c| canvas::line_entry(c.label.clone(), c.color, c.dashed))
        .collect();
    let body = canvas::header(root, &format!("3D trajectory — {}", ctx.run.name), &legend)?;
    let axis = |k: usize| {
        bounds(
            curves
                .iter()
                .flat_map(|c| c.points.iter().map(move |p| [p.0, p.1, p.2][k])),
        )
    };
    let (x, y, z) = (axis(0), axis(1), axis(2));
    // plotters' vertical 3D axis is its second one. Its axes are right-handed, so the
    // data go in as (y, z, x): a cyclic permutation, not a mirror image.
    let mut chart =
        ChartBuilder::on(&body)
            .margin(30)
            .build_cartesian_3d(y.0..y.1, z.0..z.1, x.0..x.1)?;
    chart.with_projection(|mut p| {
        // x towards the viewer along the front-left edge, y away along the
        // front-right one, z up: like MATLAB's default view.
        p.yaw = -0.85;
        p.pitch = 0.35;
        p.scale = 0.82;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style((FONT, 14))
        .axis_panel_style(RGBColor(246, 246, 246))
        .light_grid_style(RGBColor(235, 235, 235))
        .bold_grid_style(RGBColor(200, 200, 200))
        .max_light_lines(3)
        .draw()?;
    let plot = chart.plotting_area().strip_coord_spec();
    for c in curves {
        let spec = chart.as_coord_spec();
        let pixels = c
            .points
            .iter()
            .map(|&(px, py, pz)| spec.translate(&(py, pz, px)));
        stroke::polyline(&plot, pixels, c.color, 2, c.dashed)?;
    }
    // 3D axes have no descriptions in plotters: name each axis beside its tick labels,
    // which this view puts on the edges through the nearest corner (x.1, y.0), and the
    // vertical one through the leftmost corner (x.0, y.0). Points are (y, z, x).
    let desc = TextStyle::from((FONT, 18).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    let mid = |r: (f64, f64)| (r.0 + r.1) / 2.0;
    let out = |r: (f64, f64), k: f64| k * (r.1 - r.0);
    let names = [
        (
            format!("x ({})", units[0]),
            (y.0 - out(y, 0.3), z.0, mid(x)),
        ),
        (
            format!("y ({})", units[1]),
            (mid(y), z.0, x.1 + out(x, 0.3)),
        ),
        (format!("z ({})", units[2]), (y.0, z.1 + out(z, 0.08), x.0)),
    ];
    for (text, at) in names {
        chart.draw_series(std::iter::once(Text::new(text, at, desc.clone())))?;
    }
    Ok(())
}

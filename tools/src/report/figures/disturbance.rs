//! Disturbances and their observers' estimates (paper Figures 13 and 14).
//!
//! `Role::Disturbance` and `Role::DisturbanceEstimate` hold six elements in the
//! order φ̈, θ̈, ψ̈, ẍ, ÿ, z̈: the first three act on the attitude model, the last three
//! on the position model.

use std::ops::Range;

use super::canvas::{self, DISTURBANCE, RUN, VS};
use super::panel::{self, Line, Panel};
use super::series::{axis_desc, decimate, pretty, unit, window, MAX_LINE_POINTS};
use super::{Ctx, Figure};
use crate::report::data::{Role, Trace};

/// One of the two figures.
struct Model {
    elements: Range<usize>,
    unit: &'static str,
    file: &'static str,
    title: &'static str,
    paper: &'static str,
}

/// Paper Figure 13: elements ẍ, ÿ, z̈.
pub(super) fn position_axes(ctx: &Ctx) -> Result<Option<Figure>, String> {
    figure(
        ctx,
        &Model {
            elements: 3..6,
            unit: "m/s^2",
            file: "fig13_disturbance_position.png",
            title: "Disturbance estimation, position model",
            paper: "Figure 13",
        },
    )
}

/// Paper Figure 14: elements φ̈, θ̈, ψ̈.
pub(super) fn attitude_axes(ctx: &Ctx) -> Result<Option<Figure>, String> {
    figure(
        ctx,
        &Model {
            elements: 0..3,
            unit: "rad/s^2",
            file: "fig14_disturbance_attitude.png",
            title: "Disturbance estimation, attitude model",
            paper: "Figure 14",
        },
    )
}

/// Needs the disturbance (of the run, else of the comparison: both runs normally see
/// the same one) and an estimate from at least one run.
fn figure(ctx: &Ctx, model: &Model) -> Result<Option<Figure>, String> {
    let dist = match ctx.run.get(Role::Disturbance) {
        [] => ctx.vs.map(|v| v.get(Role::Disturbance)).unwrap_or(&[]),
        d => d,
    };
    let run_est = ctx.run.get(Role::DisturbanceEstimate);
    let vs_est = ctx
        .vs
        .map(|v| v.get(Role::DisturbanceEstimate))
        .unwrap_or(&[]);
    let in_range = |t: &[Trace]| model.elements.clone().any(|i| i < t.len());
    if !in_range(dist) || !(in_range(run_est) || in_range(vs_est)) {
        return Ok(None);
    }
    // The paper zooms in to show the estimate's lag; noise disturbances are a solid
    // band over the whole run, so a few seconds in the middle of the flight too.
    let (z0, z1) = zoom(ctx);
    let mut panels = Vec::new();
    for i in model.elements.clone().filter(|&i| i < dist.len()) {
        let label = pretty(&dist[i].label);
        let y_desc = axis_desc("disturbance", &unit(&dist[i], model.unit));
        for zoomed in [None, Some((z0, z1))] {
            let points = |t: &Trace| match zoomed {
                None => decimate(t, MAX_LINE_POINTS),
                Some((a, b)) => decimate(&window(t, a, b), MAX_LINE_POINTS),
            };
            let title = match zoomed {
                None => format!("{label} axis"),
                Some((a, b)) => format!("{label} axis, t = {a:.1} to {b:.1} s"),
            };
            let mut p = Panel::time(title, y_desc.clone());
            let mut truth = Line::new("disturbance", DISTURBANCE, false, points(&dist[i]));
            truth.width = 4;
            p.lines.push(truth);
            if let Some(e) = run_est.get(i) {
                p.lines.push(Line::new(
                    format!("{} estimate", ctx.run.name),
                    RUN,
                    false,
                    points(e),
                ));
            }
            // On top and thinner: the two estimates are often close.
            if let (Some(v), Some(e)) = (ctx.vs, vs_est.get(i)) {
                let mut line = Line::new(format!("{} estimate", v.name), VS, false, points(e));
                line.width = 1;
                p.lines.push(line);
            }
            panels.push(p);
        }
    }
    let height = 78 + 300 * (panels.len() as u32 / 2);
    canvas::render(ctx.dir, model.file, (1600, height), |root| {
        panel::draw(
            root,
            &format!("{} — {}", model.title, ctx.run.name),
            &panels,
            2,
        )
    })?;
    let mut who = Vec::new();
    if in_range(run_est) {
        who.push(format!("{} (blue)", ctx.run.name));
    }
    if let (Some(v), true) = (ctx.vs, in_range(vs_est)) {
        who.push(format!("{} (red)", v.name));
    }
    Ok(Some(Figure {
        file: model.file.into(),
        title: model.title.into(),
        caption: format!(
            "Disturbance acting on the {} (wide grey) and the disturbance observer's estimate of {}; right: t = {z0:.1} to {z1:.1} s. As in the paper's {}.",
            model.title.trim_start_matches("Disturbance estimation, "),
            who.join(" and "),
            model.paper
        ),
    }))
}

/// The zoom window: 1/60 of the flight after the ascent (1 to 5 s), in its middle.
fn zoom(ctx: &Ctx) -> (f64, f64) {
    let (start, stop) = (ctx.run.ascent.max(0.0), ctx.run.stop);
    let span = (stop - start).max(0.0);
    let width = (span / 60.0).clamp(1.0, 5.0).min(span);
    let t0 = start + (span - width) / 2.0;
    (t0, t0 + width)
}

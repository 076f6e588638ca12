//! Phase portraits: velocity against position per axis (paper Figures 5 and 7).

use super::canvas::{self, RUN, VS};
use super::panel::{self, Line, Panel};
use super::series::{axis_desc, pairs, pretty, unit, MAX_CURVE_POINTS};
use super::{Ctx, Figure};
use crate::report::data::{Role, RunData};

const FILE: &str = "fig05_phase_portraits.png";

/// Velocity against position for x, y, z; needs both roles.
pub(super) fn phase_portraits(ctx: &Ctx) -> Result<Option<Figure>, String> {
    let n = axes(ctx.run);
    if n == 0 {
        return Ok(None);
    }
    let pos = ctx.run.get(Role::Position);
    let vel = ctx.run.get(Role::Velocity);
    let vs = ctx.vs.filter(|v| axes(v) > 0);
    let mut panels = Vec::new();
    for i in 0..n {
        let label = pretty(&pos[i].label);
        let vlabel = pretty(&vel[i].label);
        let mut p = Panel {
            title: label.clone(),
            x_desc: axis_desc(&label, &unit(&pos[i], "m")),
            y_desc: axis_desc(&vlabel, &unit(&vel[i], "m/s")),
            lines: Vec::new(),
            shade: Vec::new(),
            shade_label: None,
        };
        if let Some(v) = vs.filter(|v| axes(v) > i) {
            let points = pairs(
                &v.get(Role::Position)[i],
                &v.get(Role::Velocity)[i],
                MAX_CURVE_POINTS,
            );
            p.lines.push(Line::new(v.name.clone(), VS, false, points));
        }
        let points = pairs(&pos[i], &vel[i], MAX_CURVE_POINTS);
        p.lines
            .push(Line::new(ctx.run.name.clone(), RUN, false, points));
        panels.push(p);
    }
    let width = 80 + 480 * n as u32;
    canvas::render(ctx.dir, FILE, (width, 78 + 470), |root| {
        panel::draw(
            root,
            &format!("Phase portraits — {}", ctx.run.name),
            &panels,
            n,
        )
    })?;
    Ok(Some(Figure {
        file: FILE.into(),
        title: "Phase portraits".into(),
        caption: format!(
            "Velocity against position per axis for {} (blue){}. As in the paper's Figures 5 and 7.",
            ctx.run.name,
            ctx.vs_note()
        ),
    }))
}

/// How many axes have both a position and a velocity.
fn axes(run: &RunData) -> usize {
    run.get(Role::Position)
        .len()
        .min(run.get(Role::Velocity).len())
}

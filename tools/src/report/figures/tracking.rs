//! Position and attitude against time: reference, real, estimated, and the comparison
//! run (paper Figures 8 and 9).

use super::canvas::{self, REFERENCE, RUN, RUN_ESTIMATE, VS, VS_ESTIMATE};
use super::panel::{self, Line, Panel};
use super::series::{axis_desc, decimate, pretty, unit, MAX_LINE_POINTS};
use super::{Ctx, Figure};
use crate::report::data::Role;

/// The roles of one tracked quantity.
struct Quantity {
    real: Role,
    reference: Role,
    estimate: Role,
    unit: &'static str,
    file: &'static str,
    title: &'static str,
    paper: &'static str,
}

/// Paper Figure 8: x, y, z.
pub(super) fn position(ctx: &Ctx) -> Result<Option<Figure>, String> {
    tracking(
        ctx,
        &Quantity {
            real: Role::Position,
            reference: Role::Reference,
            estimate: Role::PositionEstimate,
            unit: "m",
            file: "fig08_position_tracking.png",
            title: "Position tracking",
            paper: "Figure 8",
        },
    )
}

/// Paper Figure 9: roll, pitch, yaw.
pub(super) fn attitude(ctx: &Ctx) -> Result<Option<Figure>, String> {
    tracking(
        ctx,
        &Quantity {
            real: Role::Attitude,
            reference: Role::AttitudeReference,
            estimate: Role::AttitudeEstimate,
            unit: "rad",
            file: "fig09_attitude_tracking.png",
            title: "Attitude tracking",
            paper: "Figure 9",
        },
    )
}

fn tracking(ctx: &Ctx, q: &Quantity) -> Result<Option<Figure>, String> {
    let real = ctx.run.get(q.real);
    if real.is_empty() {
        return Ok(None);
    }
    let run_name = &ctx.run.name;
    let mut panels = Vec::new();
    // Which dashed lines were drawn, for the caption.
    let (mut has_ref, mut has_est, mut has_vs_est) = (false, false, false);
    for (i, trace) in real.iter().enumerate() {
        let label = pretty(&trace.label);
        let mut p = Panel::time(label.clone(), axis_desc(&label, &unit(trace, q.unit)));
        if let Some(r) = ctx.run.get(q.reference).get(i) {
            p.lines.push(Line::new(
                "reference",
                REFERENCE,
                true,
                decimate(r, MAX_LINE_POINTS),
            ));
            has_ref = true;
        }
        if let Some(vs) = ctx.vs {
            if let Some(v) = vs.get(q.real).get(i) {
                p.lines.push(Line::new(
                    vs.name.clone(),
                    VS,
                    false,
                    decimate(v, MAX_LINE_POINTS),
                ));
            }
        }
        p.lines.push(Line::new(
            run_name.clone(),
            RUN,
            false,
            decimate(trace, MAX_LINE_POINTS),
        ));
        if let Some(e) = ctx.run.get(q.estimate).get(i) {
            let points = decimate(e, MAX_LINE_POINTS);
            p.lines.push(Line::new(
                format!("{run_name} estimate"),
                RUN_ESTIMATE,
                true,
                points,
            ));
            has_est = true;
        }
        if let Some(vs) = ctx.vs {
            if let Some(e) = vs.get(q.estimate).get(i) {
                let points = decimate(e, MAX_LINE_POINTS);
                p.lines.push(Line::new(
                    format!("{} estimate", vs.name),
                    VS_ESTIMATE,
                    true,
                    points,
                ));
                has_vs_est = true;
            }
        }
        panels.push(p);
    }
    let height = 78 + 300 * panels.len() as u32;
    canvas::render(ctx.dir, q.file, (1200, height), |root| {
        panel::draw(root, &format!("{} — {run_name}", q.title), &panels, 1)
    })?;
    let mut caption = format!(
        "{} of {run_name} (blue) against time{}",
        q.title.replace(" tracking", ""),
        ctx.vs_note()
    );
    if has_ref {
        caption.push_str("; the reference is dashed black");
    }
    if has_est {
        caption.push_str("; the run's estimate dashed green");
    }
    if has_vs_est {
        caption.push_str("; the comparison's estimate dashed purple");
    }
    caption.push_str(&format!(". As in the paper's {}.", q.paper));
    Ok(Some(Figure {
        file: q.file.into(),
        title: q.title.into(),
        caption,
    }))
}

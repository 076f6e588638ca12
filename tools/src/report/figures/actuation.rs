//! What the controller asks for and what the rotors do: control inputs (paper
//! Figure 15), rotor thrust and drag torque (Figure 16), total power (Figure 17) and
//! rotor speeds with the saturated spans shaded (not in the paper).

use super::canvas::{self, RUN, VS};
use super::panel::{self, Line, Panel};
use super::series::{axis_desc, decimate, pretty, spans, unit, MAX_LINE_POINTS};
use super::{Ctx, Figure};
use crate::report::data::Role;

/// Panel of element `i` of `role`: the comparison run (red) under the run (blue).
/// `fallback` is the unit when the port's is missing or names several units.
fn overlay(ctx: &Ctx, role: Role, i: usize, title: String, fallback: &str) -> Panel {
    let trace = &ctx.run.get(role)[i];
    let mut p = Panel::time(
        title,
        axis_desc(&pretty(&trace.label), &unit(trace, fallback)),
    );
    if let Some(v) = ctx.vs {
        if let Some(t) = v.get(role).get(i) {
            p.lines.push(Line::new(
                v.name.clone(),
                VS,
                false,
                decimate(t, MAX_LINE_POINTS),
            ));
        }
    }
    p.lines.push(Line::new(
        ctx.run.name.clone(),
        RUN,
        false,
        decimate(trace, MAX_LINE_POINTS),
    ));
    p
}

/// Draws `panels` in `cols` columns, `panel_h` px each, under `title`.
fn write(
    ctx: &Ctx,
    file: &str,
    title: &str,
    panels: &[Panel],
    cols: usize,
    panel_h: u32,
) -> Result<(), String> {
    let rows = panels.len().div_ceil(cols) as u32;
    let width = if cols == 1 { 1200 } else { 700 * cols as u32 };
    canvas::render(ctx.dir, file, (width, 78 + panel_h * rows), |root| {
        panel::draw(root, &format!("{title} — {}", ctx.run.name), panels, cols)
    })
}

/// Paper Figure 15: U1 (total thrust) and U2..U4 (torques).
pub(super) fn control_inputs(ctx: &Ctx) -> Result<Option<Figure>, String> {
    const FILE: &str = "fig15_control_inputs.png";
    let n = ctx.run.get(Role::Control).len();
    if n == 0 {
        return Ok(None);
    }
    let panels: Vec<Panel> = (0..n)
        .map(|i| {
            let fallback = if i == 0 { "N" } else { "N m" };
            overlay(ctx, Role::Control, i, format!("U{}", i + 1), fallback)
        })
        .collect();
    write(ctx, FILE, "Control inputs", &panels, 2, 330)?;
    Ok(Some(Figure {
        file: FILE.into(),
        title: "Control inputs".into(),
        caption: format!(
            "Control inputs of {} (blue){}: U1 the total thrust, U2..U4 the roll, pitch and yaw torques. As in the paper's Figure 15.",
            ctx.run.name,
            ctx.vs_note()
        ),
    }))
}

/// Paper Figure 16: one row per rotor, thrust left and drag torque right.
pub(super) fn rotor_thrust_torque(ctx: &Ctx) -> Result<Option<Figure>, String> {
    const FILE: &str = "fig16_rotor_thrust_torque.png";
    let thrust = ctx.run.get(Role::RotorThrust).len();
    let torque = ctx.run.get(Role::RotorTorque).len();
    if thrust + torque == 0 {
        return Ok(None);
    }
    let cols = if thrust > 0 && torque > 0 { 2 } else { 1 };
    let mut panels = Vec::new();
    for i in 0..thrust.max(torque) {
        // Keep the columns aligned when one role has fewer elements: skip the panel
        // only when its whole column is absent.
        if i < thrust {
            panels.push(overlay(
                ctx,
                Role::RotorThrust,
                i,
                format!("rotor {} thrust", i + 1),
                "N",
            ));
        } else if thrust > 0 {
            panels.push(Panel::time(
                format!("rotor {} thrust: not logged", i + 1),
                "N",
            ));
        }
        if i < torque {
            panels.push(overlay(
                ctx,
                Role::RotorTorque,
                i,
                format!("rotor {} drag torque", i + 1),
                "N m",
            ));
        } else if torque > 0 {
            panels.push(Panel::time(
                format!("rotor {} drag torque: not logged", i + 1),
                "N m",
            ));
        }
    }
    write(
        ctx,
        FILE,
        "Rotor thrust and drag torque",
        &panels,
        cols,
        250,
    )?;
    Ok(Some(Figure {
        file: FILE.into(),
        title: "Rotor thrust and drag torque".into(),
        caption: format!(
            "Thrust and drag torque of each rotor of {} (blue){}. As in the paper's Figure 16.",
            ctx.run.name,
            ctx.vs_note()
        ),
    }))
}

/// Paper Figure 17.
pub(super) fn power(ctx: &Ctx) -> Result<Option<Figure>, String> {
    const FILE: &str = "fig17_power.png";
    if ctx.run.get(Role::Power).is_empty() {
        return Ok(None);
    }
    let mut panels = [overlay(ctx, Role::Power, 0, "total power".into(), "W")];
    // A single-element port's label is its name; the axis says what it is.
    panels[0].y_desc = axis_desc("power", &unit(&ctx.run.get(Role::Power)[0], "W"));
    write(ctx, FILE, "Total power", &panels, 1, 420)?;
    Ok(Some(Figure {
        file: FILE.into(),
        title: "Total power".into(),
        caption: format!(
            "Total power drawn by the rotors of {} (blue){}. As in the paper's Figure 17.",
            ctx.run.name,
            ctx.vs_note()
        ),
    }))
}

/// Rotor speeds; spans where any actuator of the run is clamped are shaded.
pub(super) fn rotor_speeds(ctx: &Ctx) -> Result<Option<Figure>, String> {
    const FILE: &str = "fig18_rotor_speeds.png";
    let n = ctx.run.get(Role::RotorSpeed).len();
    if n == 0 {
        return Ok(None);
    }
    let shade = match ctx.run.get(Role::Saturated).first() {
        // Gaps under 1/1000 of the run are merged: invisible at this width anyway.
        Some(flag) => spans(flag, ctx.run.stop.abs() / 1000.0),
        None => Vec::new(),
    };
    let shade_label = format!("{} saturated", ctx.run.name);
    let panels: Vec<Panel> = (0..n)
        .map(|i| {
            let mut p = overlay(
                ctx,
                Role::RotorSpeed,
                i,
                format!("rotor {}", i + 1),
                "rad/s",
            );
            p.shade = shade.clone();
            p.shade_label = Some(shade_label.clone());
            p
        })
        .collect();
    write(ctx, FILE, "Rotor speeds", &panels, 2, 330)?;
    let shaded = if shade.is_empty() {
        ""
    } else {
        "; orange spans: an actuator of the run is clamped"
    };
    Ok(Some(Figure {
        file: FILE.into(),
        title: "Rotor speeds".into(),
        caption: format!(
            "Speed of each rotor of {} (blue){}{shaded}. Not in the paper.",
            ctx.run.name,
            ctx.vs_note()
        ),
    }))
}

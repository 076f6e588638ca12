//! `log.pose` resolved (part of the plan pass): each entry's position and attitude
//! signals to signal-buffer indices, one frame per entry, or one per instance when the
//! signals name every instance of a counted entry (`vehicle[*].pos`).

use std::collections::{HashMap, HashSet};

use ferrolink_blocks::params::PathSeg;

use crate::diag::Diagnostic;
use crate::passes::replicate::instance_id;
use crate::passes::wire::Wired;
use crate::report_spec::parse_signal_path;
use crate::source::{FileId, Sources};
use crate::spec::{PoseSpec, DEFAULT_FRAME};

/// One transform of the `/tf` message: a body frame and the signals that place it.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseFrame {
    /// Child frame (the body), e.g. `base_link` or `vehicle_7`.
    pub frame: String,
    /// Parent frame (the world).
    pub parent: String,
    /// Signal-buffer indices of x, y, z.
    pub position: [usize; 3],
    /// Signal-buffer indices of roll, pitch, yaw, or of a quaternion w, x, y, z.
    pub attitude: Vec<usize>,
    /// Arm length of the drawn body, m.
    pub arm: f64,
}

/// The resolved `log.pose`: every frame, in one `/tf` message per logged step.
#[derive(Debug, Clone, PartialEq)]
pub struct PosePlan {
    /// The frames, in `log.pose` order, instances in index order.
    pub frames: Vec<PoseFrame>,
    /// Every N-th step.
    pub every: u64,
}

impl PosePlan {
    /// Values the pose takes from the signal buffer at a logged step.
    pub fn n_values(&self) -> usize {
        self.frames.iter().map(|f| 3 + f.attitude.len()).sum()
    }

    /// The signal indices of every frame, position then attitude, frame after frame:
    /// the order [`PosePlan::n_values`] counts and the `/tf` encoder reads.
    pub fn indices(&self) -> impl Iterator<Item = usize> + '_ {
        self.frames
            .iter()
            .flat_map(|f| f.position.iter().chain(&f.attitude).copied())
    }
}

/// Path and index lookups for signal names, built once.
struct Names<'a> {
    w: &'a Wired,
    port_start: &'a [Vec<usize>],
    blocks: HashMap<&'a str, usize>,
    subs: HashMap<&'a str, usize>,
}

impl Names<'_> {
    /// The signal indices behind `text` (`block.port`, `sub.block.port`, a subsystem
    /// outport, with an optional selection), which must be one of `widths` wide.
    fn signal(&self, text: &str, widths: &[usize]) -> Result<Vec<usize>, String> {
        let sp = parse_signal_path(text)?;
        let full = format!("{}.{}", sp.block, sp.port);
        let elems: Vec<Option<usize>> = if let Some(&b) = self.blocks.get(sp.block.as_str()) {
            let spec = self.w.blocks[b].block.spec();
            let Some(p) = spec.output_index(&sp.port) else {
                return Err(format!("no output `{full}`"));
            };
            (0..spec.outputs()[p].width)
                .map(|e| Some(self.port_start[b][p] + e))
                .collect()
        } else if let Some(&s) = self.subs.get(sp.block.as_str()) {
            let sub = &self.w.subs[s];
            let Some(o) = sub.outports.iter().position(|p| p.name == sp.port) else {
                return Err(format!(
                    "subsystem `{}` has no outport `{}`",
                    sp.block, sp.port
                ));
            };
            self.w.sub_outputs[s][o]
                .iter()
                .map(|d| d.map(|(b, p, e)| self.port_start[b][p] + e))
                .collect()
        } else {
            return Err(format!("no block or subsystem `{}` for `{full}`", sp.block));
        };
        let width = elems.len();
        let (a, z) = sp.sel.map_or((0, width), |s| (s.start, s.end));
        if z > width || !widths.contains(&(z - a)) {
            let want: Vec<String> = widths.iter().map(|n| n.to_string()).collect();
            return Err(format!(
                "must select {} elements, `{text}` selects {} (the port has {width})",
                want.join(" or "),
                z.saturating_sub(a)
            ));
        }
        elems[a..z]
            .iter()
            .map(|e| e.ok_or_else(|| format!("`{full}` is not driven inside its subsystem")))
            .collect()
    }
}

/// `text` split at its `[*]`: (the counted entry's path, the rest after `]`).
fn star(text: &str) -> Option<(&str, &str)> {
    let t = text.trim();
    let at = t.find("[*]")?;
    Some((&t[..at], &t[at + 3..]))
}

/// `text` with every instance index `name[k].` written as the instance id `name_k.`.
fn fixed_instances(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text.trim();
    while let Some(open) = rest.find('[') {
        let Some(close) = rest[open..].find(']').map(|c| open + c) else {
            break;
        };
        let inner = &rest[open + 1..close];
        let followed_by_dot = rest[close + 1..].starts_with('.');
        if followed_by_dot && !inner.is_empty() && inner.bytes().all(|b| b.is_ascii_digit()) {
            out.push_str(&rest[..open]);
            out.push('_');
            out.push_str(inner);
        } else {
            out.push_str(&rest[..=close]);
        }
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    out
}

/// Resolves every entry of `log.pose`, pushing located errors to `errors`.
pub fn resolve(
    sources: &Sources,
    w: &Wired,
    port_start: &[Vec<usize>],
    errors: &mut Vec<Diagnostic>,
) -> Option<PosePlan> {
    if w.log.pose.is_empty() {
        return None;
    }
    let names = Names {
        w,
        port_start,
        blocks: w
            .blocks
            .iter()
            .enumerate()
            .map(|(i, b)| (b.path.as_str(), i))
            .collect(),
        subs: w
            .subs
            .iter()
            .enumerate()
            .map(|(i, s)| (s.path.as_str(), i))
            .collect(),
    };
    let before = errors.len();
    let default_every = w
        .log
        .every
        .unwrap_or_else(|| crate::spec::default_log_every(w.sim.dt));
    let mut frames = Vec::new();
    let mut every: Option<u64> = None;
    let mut seen: HashSet<String> = HashSet::new();
    for (n, spec) in w.log.pose.iter().enumerate() {
        let mut path = vec![PathSeg::Key("log".into()), PathSeg::Key("pose".into())];
        if w.log.pose_list {
            path.push(PathSeg::Index(n));
        }
        let fail = |field: &str, msg: String| {
            let mut p = path.clone();
            if !field.is_empty() {
                p.push(PathSeg::Key(field.into()));
            }
            Diagnostic::at(sources, FileId(0), &p, false, msg)
        };
        let e = spec.every.unwrap_or(default_every);
        match every {
            None => every = Some(e),
            Some(first) if first != e => {
                errors.push(
                    fail(
                        "every",
                        format!(
                            "this pose is logged every {e} steps but the first every {first}: \
                             all frames share one `/tf` message per logged step"
                        ),
                    )
                    .help("give every entry of `log.pose` the same `every`"),
                );
                continue;
            }
            Some(_) => {}
        }
        match instances(w, spec) {
            Err((field, msg)) => errors.push(fail(field, msg)),
            Ok(list) => {
                for (frame, position, attitude) in list {
                    let p = names.signal(&position, &[3]);
                    let a = names.signal(&attitude, &[3, 4]);
                    let (p, a) = match (p, a) {
                        (Ok(p), Ok(a)) => (p, a),
                        (p, a) => {
                            if let Err(m) = p {
                                errors.push(fail("position", format!("`position`: {m}")));
                            }
                            if let Err(m) = a {
                                errors.push(fail("attitude", format!("`attitude`: {m}")));
                            }
                            break;
                        }
                    };
                    if !seen.insert(frame.clone()) {
                        errors.push(fail(
                            "frame",
                            format!("frame `{frame}` is already published by another pose"),
                        ));
                        break;
                    }
                    frames.push(PoseFrame {
                        frame,
                        parent: spec.parent.clone(),
                        position: [p[0], p[1], p[2]],
                        attitude: a,
                        arm: spec.arm,
                    });
                }
            }
        }
    }
    (errors.len() == before).then(|| PosePlan {
        frames,
        every: every.unwrap_or(default_every),
    })
}

/// A pose entry's frames as (frame, position text, attitude text): one, or one per
/// instance for `[*]`. The error names the field at fault.
type Instances = Vec<(String, String, String)>;

fn instances(w: &Wired, spec: &PoseSpec) -> Result<Instances, (&'static str, String)> {
    let (pos, att) = (
        fixed_instances(&spec.position),
        fixed_instances(&spec.attitude),
    );
    let count = |field: &'static str, base: &str| match w.counts.get(base) {
        Some(&n) => Ok(n),
        None => Err((
            field,
            format!("`{base}[*]`: `{base}` is not an entry with `count: N`"),
        )),
    };
    let (ps, at) = (star(&pos), star(&att));
    let (base, n) = match (ps, at) {
        (None, None) => {
            let frame = spec.frame.clone().unwrap_or_else(|| DEFAULT_FRAME.into());
            return Ok(vec![(frame, pos, att)]);
        }
        (Some((b, _)), None) => (b, count("position", b)?),
        (None, Some((b, _))) => (b, count("attitude", b)?),
        (Some((b, _)), Some((c, _))) => {
            let (n, m) = (count("position", b)?, count("attitude", c)?);
            if n != m {
                return Err((
                    "attitude",
                    format!(
                        "`{c}[*]` has {m} instances but the position's `{b}[*]` has {n}: one \
                         frame per instance needs as many of each"
                    ),
                ));
            }
            (b, n)
        }
    };
    let at_instance = |text: &str, s: Option<(&str, &str)>, i: usize| match s {
        Some((b, rest)) => format!("{}{rest}", instance_id(b, i)),
        None => text.to_string(),
    };
    Ok((0..n)
        .map(|i| {
            let frame = match &spec.frame {
                Some(f) => instance_id(f, i),
                None => instance_id(base, i),
            };
            (frame, at_instance(&pos, ps, i), at_instance(&att, at, i))
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instance_indices_become_ids() {
        assert_eq!(fixed_instances("v[3].quad.pos"), "v_3.quad.pos");
        assert_eq!(fixed_instances(" v[3].x[0..3] "), "v_3.x[0..3]");
        assert_eq!(fixed_instances("q.x[2]"), "q.x[2]");
        assert_eq!(star("v[*].pos[0..3]"), Some(("v", ".pos[0..3]")));
        assert_eq!(star("v.pos"), None);
    }
}

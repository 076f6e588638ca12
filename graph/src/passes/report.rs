//! Part of pass 7, plan: resolve the `report:` section to signal-buffer elements.
//!
//! Each signal names a block output (`x.hgo.x1_hat`) or a subsystem outport
//! (`x.x1_hat`, followed through the subsystem to the block output behind it). Checked
//! here, each error located at the signal: the name exists, the selection is in range,
//! paired roles have equal widths (reference vs position, an estimate vs what it
//! estimates), and the log records the signal, so that a report read from the log has
//! everything the diagram named.

use std::collections::{BTreeMap, BTreeSet};

use ferrolink_blocks::params::PathSeg;

use crate::diag::{one_of, Diagnostic};
use crate::passes::instantiate::SubInst;
use crate::passes::plan::PlannedBlock;
use crate::passes::wire::{OutputElem, SubOutputs};
use crate::report_spec::{parse_signal_path, ReportElement, ReportPlan, ReportSpec, RoleSpec};
use crate::source::{FileId, Sources};

/// What the resolver needs to know about the compiled diagram.
pub struct ReportCx<'a> {
    /// Every file read.
    pub sources: &'a Sources,
    /// The planned blocks.
    pub blocks: &'a [PlannedBlock],
    /// Whether each block has `log: false`.
    pub log_off: &'a [bool],
    /// Subsystem instances.
    pub subs: &'a [SubInst],
    /// The block outputs behind every subsystem outport element (see the wire pass).
    pub sub_outputs: &'a SubOutputs,
}

/// Resolves `spec`, pushing every error to `errors`; `None` when there was one.
pub fn resolve(
    cx: &ReportCx,
    spec: &ReportSpec,
    errors: &mut Vec<Diagnostic>,
) -> Option<ReportPlan> {
    let before = errors.len();
    let mut roles = BTreeMap::new();
    let mut failed = BTreeSet::new();
    for rs in &spec.roles {
        let mut elements = Vec::new();
        for (i, text) in rs.signals.iter().enumerate() {
            match cx.elements(rs, i, text) {
                Ok(mut e) => elements.append(&mut e),
                Err(d) => {
                    errors.push(d);
                    failed.insert(rs.role);
                }
            }
        }
        // Labels tell elements apart in tables and legends: when the ports' labels do
        // not (six disturbance blocks each label their output `d`), use the names.
        let unique: BTreeSet<&str> = elements.iter().map(|e| e.label.as_str()).collect();
        if unique.len() < elements.len() {
            for e in &mut elements {
                e.label = e.name.clone();
            }
        }
        roles.insert(rs.role, elements);
    }
    for rs in &spec.roles {
        let Some(other) = rs.role.paired() else {
            continue;
        };
        if failed.contains(&rs.role) || failed.contains(&other) {
            continue;
        }
        let (Some(mine), Some(theirs)) = (roles.get(&rs.role), roles.get(&other)) else {
            continue;
        };
        if mine.len() != theirs.len() {
            let path = [
                PathSeg::Key("report".into()),
                PathSeg::Key(rs.role.key().into()),
            ];
            errors.push(
                Diagnostic::at(
                    cx.sources,
                    FileId(0),
                    &path,
                    false,
                    format!(
                        "width mismatch: `report.{}` has {} element{} but `report.{other}` has {}",
                        rs.role,
                        mine.len(),
                        plural(mine.len()),
                        theirs.len()
                    ),
                )
                .note(format!(
                    "`{}` is compared with `{other}` element for element",
                    rs.role
                ))
                .help("select elements with `[i]` or `[a..b]`, or list the signals one by one"),
            );
        }
    }
    (errors.len() == before).then_some(ReportPlan {
        ascent: spec.ascent,
        roles,
    })
}

impl ReportCx<'_> {
    fn fail(&self, rs: &RoleSpec, i: usize, msg: String) -> Diagnostic {
        Diagnostic::at(self.sources, FileId(0), &rs.path(i), false, msg)
    }

    /// The elements of signal `i` of role `rs`, written `text`.
    fn elements(
        &self,
        rs: &RoleSpec,
        i: usize,
        text: &str,
    ) -> Result<Vec<ReportElement>, Diagnostic> {
        let role = rs.role;
        let sp = parse_signal_path(text).map_err(|m| self.fail(rs, i, m))?;
        let base = format!("{}.{}", sp.block, sp.port);
        // (block, port, elem) of every element of the named port.
        let (width, sources): (usize, Vec<Option<OutputElem>>) =
            if let Some(b) = self.blocks.iter().position(|b| b.path == sp.block) {
                let spec = self.blocks[b].block.spec();
                let Some(p) = spec.output_index(&sp.port) else {
                    let names: Vec<&str> = spec.outputs().iter().map(|p| p.name.as_str()).collect();
                    return Err(self
                        .fail(
                            rs,
                            i,
                            format!(
                                "block `{}` (kind `{}`) has no output `{}` for `report.{role}`",
                                sp.block, self.blocks[b].kind, sp.port
                            ),
                        )
                        .suggest(&sp.port, names.iter().copied())
                        .note(format!("outputs of `{}`: {}", sp.block, one_of(&names))));
                };
                let w = spec.outputs()[p].width;
                (w, (0..w).map(|e| Some((b, p, e))).collect())
            } else if let Some(s) = self.subs.iter().position(|s| s.path == sp.block) {
                let sub = &self.subs[s];
                let Some(o) = sub.outports.iter().position(|p| p.name == sp.port) else {
                    let names: Vec<&str> = sub.outports.iter().map(|p| p.name.as_str()).collect();
                    return Err(self
                        .fail(
                            rs,
                            i,
                            format!(
                                "subsystem `{}` has no outport `{}` for `report.{role}`",
                                sp.block, sp.port
                            ),
                        )
                        .suggest(&sp.port, names.iter().copied())
                        .note(format!("outports of `{}`: {}", sp.block, one_of(&names))));
                };
                (sub.outports[o].width, self.sub_outputs[s][o].clone())
            } else {
                let mut ids: Vec<&str> = self.blocks.iter().map(|b| b.path.as_str()).collect();
                ids.extend(self.subs.iter().map(|s| s.path.as_str()));
                let d = self.fail(
                    rs,
                    i,
                    format!(
                        "unknown block `{}` in `report.{role}` signal `{text}`",
                        sp.block
                    ),
                );
                // A block inside a subsystem named without the subsystem's path.
                let suffix = format!(".{}", sp.block);
                let d = match ids.iter().find(|id| id.ends_with(&suffix)) {
                    Some(inner) => d.help(format!("did you mean `{inner}`?")),
                    None => d.suggest(&sp.block, ids.iter().copied()),
                };
                return Err(d.note_if(
                    !self.subs.is_empty(),
                    "a signal inside a subsystem is `subsystem.block.port`, e.g. `x.hgo.x1_hat`",
                ));
            };
        let (a, z) = match sp.sel {
            None => (0, width),
            Some(s) if s.end <= width => (s.start, s.end),
            Some(s) => {
                return Err(self.fail(
                    rs,
                    i,
                    format!(
                        "element {} is out of range: `{base}` has {width} element{} (indices 0..{width})",
                        s.end - 1,
                        plural(width)
                    ),
                ))
            }
        };
        let mut out = Vec::with_capacity(z - a);
        for (e, src) in sources.iter().enumerate().take(z).skip(a) {
            let Some((b, p, pe)) = *src else {
                return Err(self.fail(
                    rs,
                    i,
                    format!(
                        "outport `{}` of subsystem `{}` is not driven inside it",
                        sp.port, sp.block
                    ),
                ));
            };
            let pb = &self.blocks[b];
            let port = &pb.block.spec().outputs()[p];
            let inner = format!("{}.{}", pb.path, port.name);
            if pb.log_every.is_none() || !pb.log_ports[p] {
                let why = if self.log_off[b] {
                    format!("block `{}` has `log: false`", pb.path)
                } else {
                    format!("`log.signals` does not list `{inner}` (or `{}`)", pb.path)
                };
                let mut d = self
                    .fail(
                        rs,
                        i,
                        format!("`report.{role}` names `{text}`, which the log does not record"),
                    )
                    .note(why);
                if inner != base {
                    d = d.note(format!("`{base}` is `{inner}`"));
                }
                return Err(d.help(
                    "the report is read from the log: log every signal the `report` section names",
                ));
            }
            let name = if width == 1 {
                base.clone()
            } else {
                format!("{base}[{e}]")
            };
            let label = Some(port.label(pe))
                .filter(|l| !l.is_empty())
                .map_or_else(|| name.clone(), |l| l.into_owned());
            out.push(ReportElement {
                name,
                block: b,
                port: p,
                elem: pe,
                signal: pb.outputs.start + pb.block.spec().output_offsets()[p] + pe,
                label,
                unit: port.unit.clone(),
                every: pb.log_every.unwrap_or(1),
            });
        }
        Ok(out)
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

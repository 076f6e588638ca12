//! The diagram's `report:` section: which signal plays which [`Role`] for
//! `ferrolink report` (and `run`'s summary), and the initial ascent the "after ascent"
//! metrics leave out.
//!
//! ```yaml
//! report:
//!   ascent: 20                  # s, default 0
//!   position: quad.pos          # one signal (`block.port`, optional `[i]` / `[a..b]`)
//!   reference: traj.pos
//!   position_estimate: [x.hgo.x1_hat, y.hgo.x1_hat, z.hgo.x1_hat]   # or several, concatenated
//! ```
//!
//! The parse pass checks the shape ([`parse_report`]); the plan pass resolves the
//! signals to signal-buffer elements ([`ReportPlan`], see `passes::report`), checks the
//! widths of paired roles and that the log records every one of them.

use std::collections::BTreeMap;

use serde_yaml::Value;

use ferrolink_blocks::params::PathSeg;

use crate::diag::{one_of, Diagnostic};
use crate::passes::parse::is_ident;
use crate::source::{FileId, Sources};
use crate::spec::Selection;

/// What a signal means to the report: the keys of a diagram's `report:` section.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Real position x, y, z (m), world frame.
    Position,
    /// Desired position x, y, z (m).
    Reference,
    /// Real velocity (m/s), for the phase portraits.
    Velocity,
    /// Real attitude roll, pitch, yaw (rad).
    Attitude,
    /// Desired attitude (rad).
    AttitudeReference,
    /// Estimated position (m), e.g. the high-gain observers' x1_hat.
    PositionEstimate,
    /// Estimated velocity (m/s).
    VelocityEstimate,
    /// Estimated attitude (rad).
    AttitudeEstimate,
    /// Disturbances acting on the plant, in the order of `DisturbanceEstimate`.
    Disturbance,
    /// The disturbance observers' estimates, element for element with `Disturbance`.
    DisturbanceEstimate,
    /// Control inputs U1..U4 (N, N m).
    Control,
    /// Rotor speeds (rad/s).
    RotorSpeed,
    /// Thrust of each rotor (N).
    RotorThrust,
    /// Drag torque of each rotor (N m).
    RotorTorque,
    /// Total power (W).
    Power,
    /// 1 while any actuator is clamped, else 0.
    Saturated,
}

impl Role {
    /// Every role, in declaration (and report) order.
    pub const ALL: [Role; 16] = [
        Role::Position,
        Role::Reference,
        Role::Velocity,
        Role::Attitude,
        Role::AttitudeReference,
        Role::PositionEstimate,
        Role::VelocityEstimate,
        Role::AttitudeEstimate,
        Role::Disturbance,
        Role::DisturbanceEstimate,
        Role::Control,
        Role::RotorSpeed,
        Role::RotorThrust,
        Role::RotorTorque,
        Role::Power,
        Role::Saturated,
    ];

    /// The key in the `report:` section (snake_case, as serde names it).
    pub fn key(self) -> &'static str {
        match self {
            Role::Position => "position",
            Role::Reference => "reference",
            Role::Velocity => "velocity",
            Role::Attitude => "attitude",
            Role::AttitudeReference => "attitude_reference",
            Role::PositionEstimate => "position_estimate",
            Role::VelocityEstimate => "velocity_estimate",
            Role::AttitudeEstimate => "attitude_estimate",
            Role::Disturbance => "disturbance",
            Role::DisturbanceEstimate => "disturbance_estimate",
            Role::Control => "control",
            Role::RotorSpeed => "rotor_speed",
            Role::RotorThrust => "rotor_thrust",
            Role::RotorTorque => "rotor_torque",
            Role::Power => "power",
            Role::Saturated => "saturated",
        }
    }

    /// The role with this key.
    pub fn from_key(key: &str) -> Option<Role> {
        Role::ALL.into_iter().find(|r| r.key() == key)
    }

    /// The role this one is compared with element for element (a reference with the
    /// real signal, an estimate with what it estimates), so their widths must match.
    pub fn paired(self) -> Option<Role> {
        match self {
            Role::Reference | Role::PositionEstimate => Some(Role::Position),
            Role::AttitudeReference | Role::AttitudeEstimate => Some(Role::Attitude),
            Role::VelocityEstimate => Some(Role::Velocity),
            Role::DisturbanceEstimate => Some(Role::Disturbance),
            _ => None,
        }
    }
}

impl std::fmt::Display for Role {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// The `report:` section as written.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportSpec {
    /// Initial ascent left out of the "after ascent" metrics (s).
    pub ascent: f64,
    /// The roles given, in file order.
    pub roles: Vec<RoleSpec>,
}

/// One role of the `report:` section.
#[derive(Debug, Clone, PartialEq)]
pub struct RoleSpec {
    /// The role.
    pub role: Role,
    /// The signals named, in order; their elements are concatenated.
    pub signals: Vec<String>,
    /// Whether they were written as a YAML list (for locating errors at an item).
    pub list: bool,
}

impl RoleSpec {
    /// The YAML path of signal `i` of this role, for located errors.
    pub fn path(&self, i: usize) -> Vec<PathSeg> {
        let mut p = vec![
            PathSeg::Key("report".into()),
            PathSeg::Key(self.role.key().into()),
        ];
        if self.list {
            p.push(PathSeg::Index(i));
        }
        p
    }
}

/// The key of the initial ascent in the `report:` section.
pub const ASCENT_KEY: &str = "ascent";

/// Parses the `report:` section `v` of `file`, returning it and its errors.
pub fn parse_report(
    sources: &Sources,
    file: FileId,
    v: &Value,
) -> (Option<ReportSpec>, Vec<Diagnostic>) {
    let mut errors = Vec::new();
    let top = [PathSeg::Key("report".into())];
    let err =
        |path: &[PathSeg], key: bool, msg: String| Diagnostic::at(sources, file, path, key, msg);
    let m = match v {
        Value::Null => return (None, errors),
        Value::Mapping(m) => m,
        _ => {
            errors.push(err(
                &top,
                false,
                "`report` must be a mapping of roles to signals: `{ position: quad.pos, reference: traj.pos }`".into(),
            ));
            return (None, errors);
        }
    };
    let mut valid: Vec<&str> = vec![ASCENT_KEY];
    valid.extend(Role::ALL.iter().map(|r| r.key()));
    let mut spec = ReportSpec {
        ascent: 0.0,
        roles: Vec::new(),
    };
    for (k, value) in m {
        let name = match k.as_str() {
            Some(s) => s.to_string(),
            None => format!("{k:?}"),
        };
        let path = [top[0].clone(), PathSeg::Key(name.clone())];
        if name == ASCENT_KEY {
            match value.as_f64() {
                Some(a) if a.is_finite() && a >= 0.0 => spec.ascent = a,
                _ => errors.push(err(
                    &path,
                    false,
                    "`ascent` must be a number of seconds >= 0 (the initial climb left out of the \"after ascent\" metrics)".into(),
                )),
            }
            continue;
        }
        let Some(role) = Role::from_key(&name) else {
            errors.push(
                err(&path, true, format!("unknown key `{name}` in `report`"))
                    .suggest(&name, valid.iter().copied())
                    .note(format!("valid keys: {}", one_of(&valid))),
            );
            continue;
        };
        let shape = "a report role is one signal `block.port` (with an optional `[i]` or `[a..b]`) or a list of them";
        let (items, list): (Vec<(Vec<PathSeg>, &Value)>, bool) = match value {
            Value::Sequence(s) if !s.is_empty() => (
                s.iter()
                    .enumerate()
                    .map(|(i, it)| {
                        let mut p = path.to_vec();
                        p.push(PathSeg::Index(i));
                        (p, it)
                    })
                    .collect(),
                true,
            ),
            Value::String(_) => (vec![(path.to_vec(), value)], false),
            _ => {
                errors.push(err(&path, false, shape.into()));
                continue;
            }
        };
        let mut signals = Vec::new();
        for (p, it) in items {
            let Some(text) = it.as_str() else {
                errors.push(err(&p, false, shape.into()));
                continue;
            };
            match parse_signal_path(text) {
                Ok(_) => signals.push(text.trim().to_string()),
                Err(msg) => errors.push(err(&p, false, format!("`report.{name}`: {msg}"))),
            }
        }
        spec.roles.push(RoleSpec {
            role,
            signals,
            list,
        });
    }
    (Some(spec), errors)
}

/// A signal named by its hierarchical path: `x.hgo.x1_hat[0]` is block `x.hgo`, port
/// `x1_hat`, element 0.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SignalPath {
    /// Block (or subsystem) path, `x.hgo`.
    pub block: String,
    /// Output (or outport) name.
    pub port: String,
    /// Element selection.
    pub sel: Option<Selection>,
}

/// Parses `block.port`, `sub.block.port`, with an optional `[i]`, `[a..b]`, `[a..=b]`.
pub fn parse_signal_path(text: &str) -> Result<SignalPath, String> {
    let s = text.trim();
    let (name, sel) = match s.find('[') {
        None => (s, None),
        Some(b) => {
            let inner = s[b..]
                .strip_prefix('[')
                .and_then(|r| r.strip_suffix(']'))
                .ok_or_else(|| {
                    format!("bad element selection in `{s}`: expected `[i]`, `[a..b]` or `[a..=b]`")
                })?;
            let sel = crate::passes::parse::parse_selection(inner)?;
            (&s[..b], Some(sel))
        }
    };
    match name.rsplit_once('.') {
        Some((block, port)) if block.split('.').all(is_ident) && is_ident(port) => Ok(SignalPath {
            block: block.into(),
            port: port.into(),
            sel,
        }),
        _ => Err(format!(
            "expected `block.port` (or `subsystem.block.port`) with identifiers, got `{s}`"
        )),
    }
}

/// One resolved element of a report role: a block output element.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportElement {
    /// The element as named in the diagram: `quad.pos[0]`, or `x.hgo.x1_hat` for a
    /// port of width 1 (a subsystem outport keeps its outer name, `x.x1_hat`).
    pub name: String,
    /// The block producing it (index in the plan).
    pub block: usize,
    /// Its output port.
    pub port: usize,
    /// Element of that port.
    pub elem: usize,
    /// Index in the signal buffer.
    pub signal: usize,
    /// The port's element label (`x`, `T1`); `name` when the port has none, or when
    /// the labels of the role's elements are not all different.
    pub label: String,
    /// Unit of the port (may be empty).
    pub unit: String,
    /// The block's log rate: logged every N-th step.
    pub every: u64,
}

/// The resolved `report:` section.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportPlan {
    /// Initial ascent left out of the "after ascent" metrics (s).
    pub ascent: f64,
    /// The elements of each role given, in order.
    pub roles: BTreeMap<Role, Vec<ReportElement>>,
}

impl ReportPlan {
    /// Every element of every role, role by role.
    pub fn elements(&self) -> impl Iterator<Item = (Role, &ReportElement)> {
        self.roles
            .iter()
            .flat_map(|(r, els)| els.iter().map(move |e| (*r, e)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_match_serde_and_round_trip() {
        for r in Role::ALL {
            assert_eq!(Role::from_key(r.key()), Some(r));
            let yaml = serde_yaml::to_string(&r).unwrap();
            assert_eq!(yaml.trim(), r.key());
        }
        assert_eq!(Role::from_key("positon"), None);
        assert_eq!(Role::Reference.paired(), Some(Role::Position));
        assert_eq!(Role::DisturbanceEstimate.paired(), Some(Role::Disturbance));
        assert_eq!(Role::Power.paired(), None);
    }

    #[test]
    fn signal_paths_split_at_the_last_dot() {
        let p = parse_signal_path("x.hgo.x1_hat[0..=1]").unwrap();
        assert_eq!((p.block.as_str(), p.port.as_str()), ("x.hgo", "x1_hat"));
        assert_eq!(p.sel, Some(Selection { start: 0, end: 2 }));
        assert_eq!(parse_signal_path("quad.pos").unwrap().sel, None);
        for bad in [
            "quad",
            "quad.",
            ".pos",
            "a..b",
            "q.pos[2..1]",
            "q.pos[x]",
            "q.1p",
        ] {
            assert!(parse_signal_path(bad).is_err(), "{bad}");
        }
    }

    fn parse(text: &str) -> (Option<ReportSpec>, Vec<Diagnostic>) {
        let mut s = Sources::new();
        let f = s.add("d.yaml".as_ref(), "d.yaml".into(), text.into());
        let v: Value = serde_yaml::from_str(text).unwrap();
        parse_report(&s, f, &v["report"])
    }

    #[test]
    fn a_section_parses_with_single_signals_and_lists() {
        let (spec, errors) =
            parse("report:\n  ascent: 20\n  position: quad.pos\n  position_estimate: [a.y, \"b.y[0]\", c.y]\n");
        assert!(errors.is_empty(), "{errors:?}");
        let spec = spec.unwrap();
        assert_eq!(spec.ascent, 20.0);
        assert_eq!(spec.roles.len(), 2);
        assert_eq!(spec.roles[0].role, Role::Position);
        assert_eq!(spec.roles[0].signals, ["quad.pos"]);
        assert!(!spec.roles[0].list);
        assert_eq!(spec.roles[1].signals, ["a.y", "b.y[0]", "c.y"]);
        assert_eq!(spec.roles[1].path(1).len(), 3);
    }

    #[test]
    fn bad_keys_values_and_signals_are_located() {
        let (_, errors) =
            parse("report:\n  ascent: -1\n  positon: quad.pos\n  reference: [traj]\n  power: 3\n");
        let got: Vec<(usize, usize, &str)> = errors
            .iter()
            .map(|d| (d.pos.line, d.pos.col, d.message.as_str()))
            .collect();
        assert_eq!(got.len(), 4, "{got:?}");
        assert_eq!((got[0].0, got[0].1), (2, 11));
        assert!(got[0].2.contains("`ascent` must be"));
        assert_eq!((got[1].0, got[1].1), (3, 3));
        assert!(got[1].2.contains("unknown key `positon`"));
        assert!(errors[1]
            .notes
            .iter()
            .any(|n| n.contains("did you mean `position`")));
        assert_eq!((got[2].0, got[2].1), (4, 15));
        assert!(got[2].2.contains("expected `block.port`"), "{}", got[2].2);
        assert_eq!((got[3].0, got[3].1), (5, 10));
    }
}

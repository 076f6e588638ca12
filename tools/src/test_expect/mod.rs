//! The `expect` section of a test case: parsing it into [`Expectation`]s, checking
//! their times against the run's grid, and evaluating them on recorded series.
//!
//! Everything here is pure: the input is YAML values and `(t, value)` samples, the
//! output is expectations, located [`Problem`]s and [`Verdict`]s. The driver
//! (`cmd_test`) compiles, simulates, resolves signal names and prints.
//!
//! An entry is `signal: block.port` (or `block.port[i]`), an optional `name`, and
//! exactly one assertion form:
//!
//! ```yaml
//! expect:
//!   - { signal: lag.y, at: 0.5, value: 0.6321205588, tol: 1e-6 }   # value at a grid time
//!   - { signal: sat.y, min: -1, max: 1, from: 0, to: 2 }             # bounds over a window
//!   - { signal: tf.y, rmse: { reference: lag.y, max: 1e-9 } }        # RMSE against a signal
//! ```

mod eval;
mod grid;
#[cfg(test)]
mod tests;

pub use eval::{evaluate, fmt_time};
pub use grid::{check_times, Grid};

use ferrolink_blocks::params::PathSeg;
use ferrolink_graph::diag::{did_you_mean, one_of};
use serde_yaml::{Mapping, Value};

/// Tolerance of `value` when `tol` is not given.
pub const DEFAULT_TOL: f64 = 1e-9;

/// Relative tolerance within which a time counts as lying on the grid `k·dt` (and a
/// sample time as lying on a window edge).
pub const GRID_RTOL: f64 = 1e-9;

/// Every key an `expect` entry may have.
pub const ENTRY_KEYS: &[&str] = &[
    "signal", "name", "at", "value", "tol", "min", "max", "from", "to", "rmse",
];

/// Keys of a value-at-a-time entry.
const AT_KEYS: &[&str] = &["signal", "name", "at", "value", "tol"];
/// Keys of a bounds entry.
const BOUNDS_KEYS: &[&str] = &["signal", "name", "min", "max", "from", "to"];
/// Keys of an RMSE entry.
const RMSE_ENTRY_KEYS: &[&str] = &["signal", "name", "rmse", "from", "to"];
/// Keys of the `rmse` mapping.
pub const RMSE_KEYS: &[&str] = &["reference", "max"];

/// The three assertion forms, for messages.
const FORMS: &str = "an entry makes exactly one check: `at: T, value: V` (optional `tol`), \
`min: A` and/or `max: B` (optional `from`/`to`), or `rmse: { reference: block.port, max: E }` \
(optional `from`/`to`)";

/// A problem in the `expect` section (or with a signal it names), located by its YAML
/// path from the top of the case file.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Path of the offending node, e.g. `expect[2].tol`.
    pub path: Vec<PathSeg>,
    /// Point at the key of the last path segment rather than at its value.
    pub key: bool,
    /// What is wrong.
    pub message: String,
    /// Extra lines, already prefixed (`help: ...`, `note: ...`).
    pub notes: Vec<String>,
}

impl Problem {
    /// A problem at `path` with no notes.
    pub fn new(path: Vec<PathSeg>, key: bool, message: impl Into<String>) -> Self {
        Problem {
            path,
            key,
            message: message.into(),
            notes: Vec::new(),
        }
    }

    /// Adds a `note:` line.
    pub fn note(mut self, text: impl Into<String>) -> Self {
        self.notes.push(format!("note: {}", text.into()));
        self
    }

    /// Adds a `help:` line.
    pub fn help(mut self, text: impl Into<String>) -> Self {
        self.notes.push(format!("help: {}", text.into()));
        self
    }
}

/// An inclusive time window; a missing end is the start (0) or the end of the run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Window {
    /// First time included, seconds.
    pub from: Option<f64>,
    /// Last time included, seconds.
    pub to: Option<f64>,
}

impl Window {
    /// Both ends, defaulting to `0` and `end`.
    pub fn resolve(&self, end: f64) -> (f64, f64) {
        (self.from.unwrap_or(0.0), self.to.unwrap_or(end))
    }
}

/// One assertion form.
#[derive(Debug, Clone, PartialEq)]
pub enum Check {
    /// The sample at time `t` is `value ± tol`.
    At {
        /// Time, on the grid `k·dt`.
        t: f64,
        /// Expected value.
        value: f64,
        /// Allowed absolute error (inclusive).
        tol: f64,
    },
    /// Every sample in the window lies in `[min, max]` (either end may be open).
    Bounds {
        /// Lower bound, inclusive.
        min: Option<f64>,
        /// Upper bound, inclusive.
        max: Option<f64>,
        /// Where the bounds apply.
        window: Window,
    },
    /// The root-mean-square difference to `reference` over the window is at most `max`.
    Rmse {
        /// The reference signal, `block.port` or `block.port[i]`.
        reference: String,
        /// Largest RMSE allowed (inclusive).
        max: f64,
        /// Where the RMSE is computed.
        window: Window,
    },
}

/// One entry of `expect`.
#[derive(Debug, Clone, PartialEq)]
pub struct Expectation {
    /// Index of the entry in the `expect` list.
    pub index: usize,
    /// The readable label, if given.
    pub name: Option<String>,
    /// The signal checked, `block.port` or `block.port[i]`.
    pub signal: String,
    /// What is asserted.
    pub check: Check,
}

/// The result of evaluating one expectation.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Whether the assertion holds.
    pub pass: bool,
    /// `signal at t=0.5: 0.632120 (expected 0.632121 ± 1e-3)` and the like.
    pub text: String,
}

/// A mapping-key path segment.
fn key(s: &str) -> PathSeg {
    PathSeg::Key(s.to_string())
}

/// The path of entry `index` of `expect`.
fn entry_path(index: usize) -> Vec<PathSeg> {
    vec![key("expect"), PathSeg::Index(index)]
}

/// The path of key `field` of entry `index`.
fn field_path(index: usize, field: &str) -> Vec<PathSeg> {
    let mut p = entry_path(index);
    p.push(key(field));
    p
}

/// Splits `block.port[i]` into `("block.port", i)`; `block.port` is element 0. The
/// block part may be a subsystem path (`sub.inner`).
pub fn split_signal(name: &str) -> Result<(&str, usize), String> {
    let (base, elem) = match name.strip_suffix(']') {
        Some(rest) => {
            let Some((base, inner)) = rest.rsplit_once('[') else {
                return Err(format!(
                    "bad signal `{name}`: expected `block.port` or `block.port[i]`"
                ));
            };
            match inner.trim().parse::<usize>() {
                Ok(i) => (base, i),
                Err(_) => {
                    return Err(format!(
                        "bad element `[{inner}]` in `{name}`: a signal is one element, `block.port[i]` with an integer i >= 0"
                    ))
                }
            }
        }
        None => (name, 0),
    };
    let ident = |s: &str| {
        let mut c = s.chars();
        matches!(c.next(), Some(ch) if ch.is_ascii_alphabetic() || ch == '_')
            && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
    };
    let good = base.contains('.') && base.split('.').all(ident);
    if good {
        Ok((base, elem))
    } else {
        Err(format!(
            "bad signal `{name}`: expected `block.port` or `block.port[i]`"
        ))
    }
}

/// Parses the raw `expect` section. `params` are the case's top-level parameters, so a
/// number may be written `$name`. Returns the entries that parsed and every problem of
/// every other entry, so that the good ones can be checked further and all problems
/// reported at once.
pub fn parse_partial(
    expect: Option<&Value>,
    params: &[(String, Value)],
) -> (Vec<Expectation>, Vec<Problem>) {
    let example = "add `expect: [{ signal: block.port, at: 1.0, value: 0.5, tol: 1e-6 }]`";
    let empty = || {
        Problem::new(
            vec![key("expect")],
            false,
            "`expect` is empty: a test case must assert something",
        )
    };
    let items = match expect {
        None => {
            let p = Problem::new(
                Vec::new(),
                false,
                "a test case must assert something: it has no `expect` list",
            );
            return (Vec::new(), vec![p.help(example)]);
        }
        Some(Value::Null) => return (Vec::new(), vec![empty().help(example)]),
        Some(Value::Sequence(s)) if s.is_empty() => {
            return (Vec::new(), vec![empty().help(example)])
        }
        Some(Value::Sequence(s)) => s,
        Some(_) => {
            let p = Problem::new(
                vec![key("expect")],
                false,
                "`expect` must be a list of assertions",
            );
            return (Vec::new(), vec![p.help(example)]);
        }
    };
    let mut out = Vec::new();
    let mut problems = Vec::new();
    for (index, item) in items.iter().enumerate() {
        let mut p = EntryParser {
            index,
            params,
            problems: Vec::new(),
        };
        let e = p.entry(item);
        problems.extend(p.problems);
        out.extend(e);
    }
    (out, problems)
}

/// Parses one entry, collecting its problems.
struct EntryParser<'a> {
    /// Index of the entry in `expect`.
    index: usize,
    /// The case's top-level parameters, for `$name` numbers.
    params: &'a [(String, Value)],
    /// What is wrong with the entry so far.
    problems: Vec<Problem>,
}

impl EntryParser<'_> {
    /// Records a problem.
    fn err(&mut self, p: Problem) {
        self.problems.push(p);
    }

    /// The whole entry: keys, `signal`, `name` and the check.
    fn entry(&mut self, item: &Value) -> Option<Expectation> {
        let index = self.index;
        let Some(m) = item.as_mapping() else {
            self.err(
                Problem::new(
                    entry_path(index),
                    false,
                    "an `expect` entry must be a mapping with `signal` and one check",
                )
                .note(FORMS),
            );
            return None;
        };
        let before = self.problems.len();
        // Unknown keys.
        for k in m.keys() {
            let name = k.as_str().map_or_else(|| format!("{k:?}"), str::to_string);
            if !ENTRY_KEYS.contains(&name.as_str()) {
                let mut p = Problem::new(
                    field_path(index, &name),
                    true,
                    format!("unknown key `{name}` in an `expect` entry"),
                );
                if let Some(s) = did_you_mean(&name, ENTRY_KEYS.iter().copied()) {
                    p = p.help(format!("did you mean `{s}`?"));
                }
                self.err(p.note(format!("valid keys: {}", one_of(ENTRY_KEYS))));
            }
        }
        let signal = match m.get("signal") {
            None => {
                self.err(Problem::new(
                    entry_path(index),
                    false,
                    "this `expect` entry has no `signal: block.port`",
                ));
                None
            }
            Some(Value::String(s)) => match split_signal(s) {
                Ok(_) => Some(s.clone()),
                Err(msg) => {
                    self.err(Problem::new(field_path(index, "signal"), false, msg));
                    None
                }
            },
            Some(_) => {
                self.err(Problem::new(
                    field_path(index, "signal"),
                    false,
                    "`signal` must be `block.port` or `block.port[i]`",
                ));
                None
            }
        };
        let name = match m.get("name") {
            None => None,
            Some(Value::String(s)) => Some(s.clone()),
            Some(_) => {
                self.err(Problem::new(
                    field_path(index, "name"),
                    false,
                    "`name` must be a string (a readable label)",
                ));
                None
            }
        };
        // A misspelt key would also show up as a missing one: report the spelling only.
        let check = if self.problems.len() > before {
            None
        } else {
            self.check(m)
        };
        if self.problems.len() > before {
            return None;
        }
        Some(Expectation {
            index,
            name,
            signal: signal?,
            check: check?,
        })
    }

    /// Which form the entry takes, rejecting mixes and keys of another form.
    fn check(&mut self, m: &Mapping) -> Option<Check> {
        let index = self.index;
        let has = |k: &str| m.contains_key(k);
        let forms: Vec<(&str, &[&str], &str)> = [
            ("at", AT_KEYS, "a value-at-a-time check"),
            (
                if has("min") { "min" } else { "max" },
                BOUNDS_KEYS,
                "a bounds check",
            ),
            ("rmse", RMSE_ENTRY_KEYS, "an RMSE check"),
        ]
        .into_iter()
        .filter(|(k, _, _)| has(k))
        .collect();
        let (form, allowed, what) = match forms.as_slice() {
            [] => {
                let msg = if has("value") || has("tol") {
                    "`value` needs `at: T`: this entry has a value but no time".to_string()
                } else {
                    "this `expect` entry asserts nothing: it needs `at`, `min`/`max` or `rmse`"
                        .to_string()
                };
                let path = if has("value") {
                    field_path(index, "value")
                } else {
                    entry_path(index)
                };
                let key = has("value");
                self.err(Problem::new(path, key, msg).note(FORMS));
                return None;
            }
            [one] => *one,
            [first, second, ..] => {
                self.err(
                    Problem::new(
                        field_path(index, second.0),
                        true,
                        format!(
                            "ambiguous `expect` entry: `{}` and `{}` are different checks",
                            first.0, second.0
                        ),
                    )
                    .help("split it into two entries")
                    .note(FORMS),
                );
                return None;
            }
        };
        // Keys of other forms (`value` with `min`, `from` with `at`, ...).
        let mut ok = true;
        for k in m.keys().filter_map(Value::as_str) {
            if ENTRY_KEYS.contains(&k) && !allowed.contains(&k) {
                self.err(
                    Problem::new(
                        field_path(index, k),
                        true,
                        format!("`{k}` does not go with `{form}` ({what})"),
                    )
                    .note(format!("valid keys for {what}: {}", one_of(allowed))),
                );
                ok = false;
            }
        }
        match form {
            "at" => {
                let t = self.number(m, "at", true);
                let value = if has("value") {
                    self.number(m, "value", true)
                } else {
                    self.err(Problem::new(
                        field_path(index, "at"),
                        true,
                        "`at` needs `value: V` (the expected value)",
                    ));
                    None
                };
                let tol = if has("tol") {
                    self.number(m, "tol", true)
                } else {
                    Some(DEFAULT_TOL)
                };
                if let Some(tol) = tol.filter(|t| *t < 0.0) {
                    self.err(Problem::new(
                        field_path(index, "tol"),
                        false,
                        format!("`tol` must be >= 0, got {tol}"),
                    ));
                    ok = false;
                }
                Some(Check::At {
                    t: t?,
                    value: value?,
                    tol: tol?,
                })
                .filter(|_| ok)
            }
            "min" | "max" => {
                let min = if has("min") {
                    Some(self.number(m, "min", true)?)
                } else {
                    None
                };
                let max = if has("max") {
                    Some(self.number(m, "max", true)?)
                } else {
                    None
                };
                let window = self.window(m)?;
                if let (Some(a), Some(b)) = (min, max) {
                    if a > b {
                        self.err(Problem::new(
                            field_path(index, "min"),
                            false,
                            format!("`min` ({a}) is above `max` ({b})"),
                        ));
                        return None;
                    }
                }
                Some(Check::Bounds { min, max, window }).filter(|_| ok)
            }
            _ => {
                let rmse = self.rmse(m);
                let window = self.window(m);
                let (reference, max) = rmse?;
                Some(Check::Rmse {
                    reference,
                    max,
                    window: window?,
                })
                .filter(|_| ok)
            }
        }
    }

    /// The `rmse: { reference, max }` mapping.
    fn rmse(&mut self, m: &Mapping) -> Option<(String, f64)> {
        let index = self.index;
        let path = field_path(index, "rmse");
        let Some(r) = m.get("rmse").and_then(Value::as_mapping) else {
            self.err(Problem::new(
                path,
                false,
                "`rmse` must be a mapping: `{ reference: block.port, max: E }`",
            ));
            return None;
        };
        let mut ok = true;
        for k in r.keys() {
            let name = k.as_str().map_or_else(|| format!("{k:?}"), str::to_string);
            if !RMSE_KEYS.contains(&name.as_str()) {
                let mut p = path.clone();
                p.push(key(&name));
                let mut pr = Problem::new(p, true, format!("unknown key `{name}` in `rmse`"));
                if let Some(s) = did_you_mean(&name, RMSE_KEYS.iter().copied()) {
                    pr = pr.help(format!("did you mean `{s}`?"));
                }
                self.err(pr.note(format!("valid keys: {}", one_of(RMSE_KEYS))));
                ok = false;
            }
        }
        let mut sub = path.clone();
        sub.push(key("reference"));
        let reference = match r.get("reference") {
            None => {
                self.err(Problem::new(
                    path.clone(),
                    false,
                    "`rmse` needs `reference: block.port` (the signal to compare with)",
                ));
                None
            }
            Some(Value::String(s)) => match split_signal(s) {
                Ok(_) => Some(s.clone()),
                Err(msg) => {
                    self.err(Problem::new(sub, false, msg));
                    None
                }
            },
            Some(_) => {
                self.err(Problem::new(
                    sub,
                    false,
                    "`reference` must be `block.port` or `block.port[i]`",
                ));
                None
            }
        };
        let mut sub = path.clone();
        sub.push(key("max"));
        let max = match r.get("max") {
            None => {
                self.err(Problem::new(
                    path,
                    false,
                    "`rmse` needs `max: E` (the largest RMSE allowed)",
                ));
                None
            }
            Some(v) => match number(v, self.params) {
                Ok(x) if x >= 0.0 => Some(x),
                Ok(x) => {
                    self.err(Problem::new(
                        sub,
                        false,
                        format!("`max` of `rmse` must be >= 0, got {x}"),
                    ));
                    None
                }
                Err(msg) => {
                    self.err(Problem::new(sub, false, format!("`max` of `rmse`: {msg}")));
                    None
                }
            },
        };
        Some((reference?, max?)).filter(|_| ok)
    }

    /// The optional `from`/`to` of a bounds or RMSE check.
    fn window(&mut self, m: &Mapping) -> Option<Window> {
        let from = if m.contains_key("from") {
            Some(self.number(m, "from", true)?)
        } else {
            None
        };
        let to = if m.contains_key("to") {
            Some(self.number(m, "to", true)?)
        } else {
            None
        };
        if let (Some(a), Some(b)) = (from, to) {
            if a > b {
                self.err(Problem::new(
                    field_path(self.index, "to"),
                    false,
                    format!("`to` ({b}) is before `from` ({a})"),
                ));
                return None;
            }
        }
        Some(Window { from, to })
    }

    /// The number under `k` (reporting a missing one when `required`).
    fn number(&mut self, m: &Mapping, k: &str, required: bool) -> Option<f64> {
        match m.get(k) {
            None => {
                if required {
                    self.err(Problem::new(
                        entry_path(self.index),
                        false,
                        format!("missing `{k}`"),
                    ));
                }
                None
            }
            Some(v) => match number(v, self.params) {
                Ok(x) => Some(x),
                Err(msg) => {
                    self.err(Problem::new(
                        field_path(self.index, k),
                        false,
                        format!("`{k}`: {msg}"),
                    ));
                    None
                }
            },
        }
    }
}

/// A finite number, or `$name` naming a numeric top-level parameter.
fn number(v: &Value, params: &[(String, Value)]) -> Result<f64, String> {
    let x = match v {
        Value::Number(n) => n.as_f64().ok_or_else(|| format!("{n} is not a number"))?,
        Value::String(s) if s.starts_with('$') => {
            let name = &s[1..];
            match params.iter().find(|(n, _)| n == name) {
                Some((_, Value::Number(n))) => {
                    n.as_f64().ok_or_else(|| format!("`{s}` is not a number"))?
                }
                Some(_) => return Err(format!("parameter `{s}` is not a number")),
                None => {
                    let mut msg = format!("unknown parameter `{s}`");
                    if let Some(c) = did_you_mean(name, params.iter().map(|(n, _)| n.as_str())) {
                        msg.push_str(&format!(" (did you mean `${c}`?)"));
                    }
                    return Err(msg);
                }
            }
        }
        Value::String(s) => return Err(format!("expected a number, got the string `{s}`")),
        _ => return Err("expected a number".into()),
    };
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("must be finite, got {x}"))
    }
}

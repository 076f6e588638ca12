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

/// The run's time grid: steps `0..=stop_steps` at `k·dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Base step, seconds.
    pub dt: f64,
    /// Last step of the run.
    pub stop_steps: u64,
}

impl Grid {
    /// The time of step `k`, computed as the simulator does.
    pub fn time(&self, k: u64) -> f64 {
        k as f64 * self.dt
    }

    /// The end of the run, seconds.
    pub fn end(&self) -> f64 {
        self.time(self.stop_steps)
    }

    /// The step at time `t`, which must be a grid time inside the run.
    pub fn step_at(&self, t: f64) -> Result<u64, String> {
        if t < 0.0 {
            return Err(format!(
                "t = {} is before the start of the run (t = 0)",
                fmt_time(t)
            ));
        }
        let after = || {
            format!(
                "t = {} is after the end of the run (stop = {})",
                fmt_time(t),
                fmt_time(self.end())
            )
        };
        let k = (t / self.dt).round();
        if k > self.stop_steps as f64 {
            return Err(after());
        }
        let k = k as u64;
        if (self.time(k) - t).abs() <= GRID_RTOL * t.abs().max(self.dt) {
            return Ok(k);
        }
        if t > self.end() {
            return Err(after());
        }
        let lo = (t / self.dt).floor() as u64;
        let hi = (lo + 1).min(self.stop_steps);
        Err(format!(
            "t = {} is not on the time grid (dt = {}): the nearest grid times are {} and {}",
            fmt_time(t),
            fmt_time(self.dt),
            fmt_time(self.time(lo)),
            fmt_time(self.time(hi))
        ))
    }

    /// Checks that `window` lies inside the run and holds at least one grid time;
    /// returns which end is wrong (`"from"` or `"to"`) and why.
    pub fn check_window(&self, window: &Window) -> Result<(), (&'static str, String)> {
        let (from, to) = window.resolve(self.end());
        if from < 0.0 {
            return Err((
                "from",
                format!(
                    "`from` = {} is before the start of the run (t = 0)",
                    fmt_time(from)
                ),
            ));
        }
        let end = self.end();
        if from > end * (1.0 + GRID_RTOL) {
            return Err((
                "from",
                format!(
                    "`from` = {} is after the end of the run (stop = {})",
                    fmt_time(from),
                    fmt_time(end)
                ),
            ));
        }
        if to > end * (1.0 + GRID_RTOL) {
            return Err((
                "to",
                format!(
                    "`to` = {} is after the end of the run (stop = {})",
                    fmt_time(to),
                    fmt_time(end)
                ),
            ));
        }
        let first = (from / self.dt * (1.0 - GRID_RTOL)).ceil();
        let last = (to / self.dt * (1.0 + GRID_RTOL)).floor();
        if first > last {
            let which = if window.to.is_some() { "to" } else { "from" };
            return Err((
                which,
                format!(
                    "the window t = {}..{} holds no grid time (dt = {})",
                    fmt_time(from),
                    fmt_time(to),
                    fmt_time(self.dt)
                ),
            ));
        }
        Ok(())
    }
}

/// Checks every time of `expectations` against `grid`.
pub fn check_times(expectations: &[Expectation], grid: &Grid) -> Vec<Problem> {
    let mut out = Vec::new();
    for e in expectations {
        match &e.check {
            Check::At { t, .. } => {
                if let Err(msg) = grid.step_at(*t) {
                    out.push(Problem::new(field_path(e.index, "at"), false, msg));
                }
            }
            Check::Bounds { window, .. } | Check::Rmse { window, .. } => {
                if let Err((which, msg)) = grid.check_window(window) {
                    let given = |end: &str| {
                        if end == "from" {
                            window.from.is_some()
                        } else {
                            window.to.is_some()
                        }
                    };
                    let path = if given(which) {
                        field_path(e.index, which)
                    } else if let Some(other) = ["from", "to"].into_iter().find(|end| given(end)) {
                        field_path(e.index, other)
                    } else {
                        entry_path(e.index)
                    };
                    out.push(Problem::new(path, false, msg));
                }
            }
        }
    }
    out
}

/// Whether sample time `s` is (within [`GRID_RTOL`]) the time `t`.
fn same_time(s: f64, t: f64) -> bool {
    s == t || (s - t).abs() <= GRID_RTOL * s.abs().max(t.abs())
}

/// Whether sample time `s` lies in `[from, to]`, the edges within [`GRID_RTOL`].
fn in_window(s: f64, from: f64, to: f64) -> bool {
    (s >= from || same_time(s, from)) && (s <= to || same_time(s, to))
}

/// The sample at time `t` (samples sorted by time), if one was recorded there.
pub fn sample_at(series: &[(f64, f64)], t: f64) -> Option<f64> {
    let i = series.partition_point(|&(s, _)| s < t);
    [i.checked_sub(1), Some(i)]
        .into_iter()
        .flatten()
        .filter_map(|j| series.get(j))
        .filter(|(s, _)| same_time(*s, t))
        .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
        .map(|&(_, v)| v)
}

/// The smallest and largest sample of a window, with their times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremes {
    /// (time, value) of the smallest sample (the first NaN, if any).
    pub min: (f64, f64),
    /// (time, value) of the largest sample (the first NaN, if any).
    pub max: (f64, f64),
    /// Number of samples in the window.
    pub count: usize,
}

/// The extremes of the samples in `[from, to]`; `None` when the window is empty. A NaN
/// sample becomes both extremes, so no bound holds.
pub fn extremes(series: &[(f64, f64)], from: f64, to: f64) -> Option<Extremes> {
    let mut it = series
        .iter()
        .copied()
        .filter(|&(t, _)| in_window(t, from, to));
    let first = it.next()?;
    let mut e = Extremes {
        min: first,
        max: first,
        count: 1,
    };
    for (t, v) in it {
        e.count += 1;
        if e.min.1.is_nan() {
            continue;
        }
        if v.is_nan() {
            e.min = (t, v);
            e.max = (t, v);
            continue;
        }
        if v < e.min.1 {
            e.min = (t, v);
        }
        if v > e.max.1 {
            e.max = (t, v);
        }
    }
    Some(e)
}

/// The root-mean-square of `a − b` over the samples in `[from, to]`, matched by time;
/// `None` when no sample of `a` in the window has a sample of `b` at the same time.
pub fn rmse(a: &[(f64, f64)], b: &[(f64, f64)], from: f64, to: f64) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for &(t, x) in a.iter().filter(|&&(t, _)| in_window(t, from, to)) {
        let y = sample_at(b, t)?;
        sum += (x - y) * (x - y);
        n += 1;
    }
    (n > 0).then(|| (sum / n as f64).sqrt())
}

/// Evaluates `e` on the recorded `series` of its signal. `reference` is the series of
/// the RMSE reference (ignored by the other forms); `end` is the run's last time.
pub fn evaluate(
    e: &Expectation,
    series: &[(f64, f64)],
    reference: Option<&[(f64, f64)]>,
    end: f64,
) -> Verdict {
    let label = match &e.name {
        Some(n) => format!("{n}: {}", e.signal),
        None => e.signal.clone(),
    };
    match &e.check {
        Check::At { t, value, tol } => match sample_at(series, *t) {
            Some(v) => Verdict {
                pass: (v - value).abs() <= *tol,
                text: format!(
                    "{label} at t={}: {} (expected {} ± {tol:e})",
                    fmt_time(*t),
                    fmt_value(v),
                    fmt_value(*value)
                ),
            },
            None => Verdict {
                pass: false,
                text: format!("{label} at t={}: no sample recorded there", fmt_time(*t)),
            },
        },
        Check::Bounds { min, max, window } => {
            let (from, to) = window.resolve(end);
            let bound = match (min, max) {
                (Some(a), Some(b)) => format!("in [{a}, {b}]"),
                (Some(a), None) => format!(">= {a}"),
                (None, Some(b)) => format!("<= {b}"),
                (None, None) => "bounded".into(),
            };
            let head = format!(
                "{label} {bound} over t={}..{}",
                fmt_time(from),
                fmt_time(to)
            );
            let Some(x) = extremes(series, from, to) else {
                return Verdict {
                    pass: false,
                    text: format!("{head}: no samples in the window"),
                };
            };
            let low = min.is_none_or(|a| x.min.1 >= a);
            let high = max.is_none_or(|b| x.max.1 <= b);
            let show = |(t, v): (f64, f64), what: &str| {
                format!("{what} {} at t={}", fmt_value(v), fmt_time(t))
            };
            let measured = match (min, max) {
                (Some(_), None) => show(x.min, "min"),
                (None, Some(_)) => show(x.max, "max"),
                _ => format!("{}, {}", show(x.min, "min"), show(x.max, "max")),
            };
            Verdict {
                pass: low && high,
                text: format!("{head}: {measured}"),
            }
        }
        Check::Rmse {
            reference: r,
            max,
            window,
        } => {
            let (from, to) = window.resolve(end);
            let head = format!(
                "{label} rmse vs {r} over t={}..{}",
                fmt_time(from),
                fmt_time(to)
            );
            match reference.and_then(|b| rmse(series, b, from, to)) {
                Some(v) => Verdict {
                    pass: v <= *max,
                    text: format!("{head}: {} (max {max:e})", fmt_value(v)),
                },
                None => Verdict {
                    pass: false,
                    text: format!("{head}: no common samples in the window"),
                },
            }
        }
    }
}

/// A measured value: six decimals, or scientific notation when very small or large.
pub fn fmt_value(v: f64) -> String {
    if v == 0.0 || (1e-3..1e7).contains(&v.abs()) || !v.is_finite() {
        format!("{v:.6}")
    } else {
        format!("{v:.6e}")
    }
}

/// A time: up to nine decimals, trailing zeros dropped (`0.5`, `10`, `0.001`).
pub fn fmt_time(t: f64) -> String {
    if t != 0.0 && t.abs() < 1e-6 {
        return format!("{t:e}");
    }
    let s = format!("{t:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// All entries, or every problem.
    fn parse(
        expect: Option<&Value>,
        params: &[(String, Value)],
    ) -> Result<Vec<Expectation>, Vec<Problem>> {
        let (good, problems) = parse_partial(expect, params);
        if problems.is_empty() {
            Ok(good)
        } else {
            Err(problems)
        }
    }

    /// YAML text to a value.
    fn yaml(s: &str) -> Value {
        serde_yaml::from_str(s).unwrap()
    }

    /// Parses one flow-mapping entry (with `$tau = 0.5` and a string `$name`).
    fn parse_one(s: &str) -> Result<Expectation, Vec<Problem>> {
        let v = yaml(&format!("[{s}]"));
        parse(
            Some(&v),
            &[("tau".into(), yaml("0.5")), ("name".into(), yaml("lag"))],
        )
        .map(|mut v| v.remove(0))
    }

    /// The problems of an entry that must not parse.
    fn errors(s: &str) -> Vec<Problem> {
        parse_one(s).expect_err(s)
    }

    /// `y = t` sampled at `k·dt` for k = 0..=n.
    fn ramp(dt: f64, n: u64) -> Vec<(f64, f64)> {
        (0..=n).map(|k| (k as f64 * dt, k as f64 * dt)).collect()
    }

    /// Parses the three forms.
    #[test]
    fn parses_the_three_forms() {
        let e = parse_one("{ signal: lag.y, at: $tau, value: 0.63, tol: 1e-3, name: one tau }")
            .unwrap();
        assert_eq!(
            e.check,
            Check::At {
                t: 0.5,
                value: 0.63,
                tol: 1e-3
            }
        );
        assert_eq!(e.name.as_deref(), Some("one tau"));
        let e = parse_one("{ signal: 'q.x[2]', at: 1, value: 2 }").unwrap();
        assert_eq!(
            e.check,
            Check::At {
                t: 1.0,
                value: 2.0,
                tol: DEFAULT_TOL
            }
        );
        assert_eq!(e.signal, "q.x[2]");
        let e = parse_one("{ signal: s.y, max: 1, from: 2 }").unwrap();
        assert_eq!(
            e.check,
            Check::Bounds {
                min: None,
                max: Some(1.0),
                window: Window {
                    from: Some(2.0),
                    to: None
                }
            }
        );
        let e = parse_one("{ signal: s.y, min: -1, max: 1 }").unwrap();
        assert_eq!(
            e.check,
            Check::Bounds {
                min: Some(-1.0),
                max: Some(1.0),
                window: Window::default()
            }
        );
        let e =
            parse_one("{ signal: tf.y, rmse: { reference: lag.y, max: 1e-9 }, to: 3 }").unwrap();
        assert_eq!(
            e.check,
            Check::Rmse {
                reference: "lag.y".into(),
                max: 1e-9,
                window: Window {
                    from: None,
                    to: Some(3.0)
                }
            }
        );
    }

    /// Unknown keys are located and suggest.
    #[test]
    fn unknown_keys_are_located_and_suggest() {
        let p = errors("{ signal: lag.y, at: 1, value: 1, tolerance: 1e-3 }");
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].path, field_path(0, "tolerance"));
        assert!(p[0].key);
        assert!(
            p[0].message.contains("unknown key `tolerance`"),
            "{:?}",
            p[0]
        );
        assert!(
            p[0].notes
                .iter()
                .any(|n| n.contains("valid keys: `signal`, `name`, `at`")),
            "{:?}",
            p[0]
        );
        let p = errors("{ signal: tf.y, rmse: { refrence: lag.y, max: 1 } }");
        assert_eq!(
            p[0].path,
            vec![
                key("expect"),
                PathSeg::Index(0),
                key("rmse"),
                key("refrence")
            ]
        );
        assert!(
            p[0].notes
                .iter()
                .any(|n| n == "help: did you mean `reference`?"),
            "{:?}",
            p[0]
        );
    }

    /// Mixes and missing checks are rejected.
    #[test]
    fn mixes_and_missing_checks_are_rejected() {
        let p = errors("{ signal: a.y, at: 1, value: 1, max: 2 }");
        assert!(p[0].message.contains("ambiguous"), "{p:?}");
        assert_eq!(p[0].path, field_path(0, "max"));
        let p = errors("{ signal: a.y, min: 0, rmse: { reference: b.y, max: 1 } }");
        assert!(p[0].message.contains("`min` and `rmse`"), "{p:?}");
        let p = errors("{ signal: a.y, at: 1, value: 1, from: 0 }");
        assert!(
            p[0].message.contains("`from` does not go with `at`"),
            "{p:?}"
        );
        assert!(p[0].notes[0].contains("`tol`"), "{p:?}");
        let p = errors("{ signal: a.y, min: 0, tol: 1 }");
        assert!(
            p[0].message.contains("`tol` does not go with `min`"),
            "{p:?}"
        );
        let p = errors("{ signal: a.y, value: 1 }");
        assert!(p[0].message.contains("needs `at"), "{p:?}");
        let p = errors("{ signal: a.y }");
        assert!(p[0].message.contains("asserts nothing"), "{p:?}");
        let p = errors("{ signal: a.y, at: 1 }");
        assert!(p[0].message.contains("needs `value"), "{p:?}");
        let p = errors("{ at: 1, value: 2 }");
        assert!(p[0].message.contains("no `signal"), "{p:?}");
    }

    /// Bad values are located.
    #[test]
    fn bad_values_are_located() {
        let p = errors("{ signal: a.y, at: 1, value: x }");
        assert_eq!(p[0].path, field_path(0, "value"));
        let p = errors("{ signal: a.y, at: 1, value: 1, tol: -1 }");
        assert!(p[0].message.contains(">= 0"), "{p:?}");
        let p = errors("{ signal: a.y, min: 2, max: 1 }");
        assert!(p[0].message.contains("above"), "{p:?}");
        let p = errors("{ signal: a.y, min: 0, from: 3, to: 1 }");
        assert!(p[0].message.contains("before"), "{p:?}");
        let p = errors("{ signal: a.y, at: $tua, value: 1 }");
        assert!(p[0].message.contains("did you mean `$tau`"), "{p:?}");
        let p = errors("{ signal: a.y, at: $name, value: 1 }");
        assert!(p[0].message.contains("not a number"), "{p:?}");
        let p = errors("{ signal: ay, min: 0 }");
        assert_eq!(p[0].path, field_path(0, "signal"));
        let p = errors("{ signal: 'a.y[0..2]', min: 0 }");
        assert!(p[0].message.contains("one element"), "{p:?}");
        let p = errors("{ signal: a.y, at: .inf, value: 0 }");
        assert!(p[0].message.contains("finite"), "{p:?}");
    }

    /// A case must assert something.
    #[test]
    fn a_case_must_assert_something() {
        let p = parse(None, &[]).unwrap_err();
        assert!(p[0].path.is_empty() && p[0].message.contains("no `expect`"));
        for text in ["[]", "~"] {
            let p = parse(Some(&yaml(text)), &[]).unwrap_err();
            assert_eq!(p[0].path, vec![key("expect")]);
            assert!(p[0].message.contains("empty"));
        }
        let p = parse(Some(&yaml("{ signal: a.y }")), &[]).unwrap_err();
        assert!(p[0].message.contains("list"));
    }

    /// Every entry reports its problems.
    #[test]
    fn every_entry_reports_its_problems() {
        let v = yaml("[{ signal: a.y, at: 1 }, { signal: b.y, min: 0 }, { signal: c.y, mx: 1 }]");
        let p = parse(Some(&v), &[]).unwrap_err();
        assert_eq!(p.len(), 2, "{p:?}");
        assert_eq!(p[0].path[1], PathSeg::Index(0));
        assert_eq!(p[1].path[1], PathSeg::Index(2));
    }

    /// `split_signal` reads elements and subsystem paths.
    #[test]
    fn split_signal_reads_elements_and_subsystem_paths() {
        assert_eq!(split_signal("lag.y"), Ok(("lag.y", 0)));
        assert_eq!(split_signal("q.x[3]"), Ok(("q.x", 3)));
        assert_eq!(split_signal("sub.inner.y[1]"), Ok(("sub.inner.y", 1)));
        assert!(split_signal("lag").is_err());
        assert!(split_signal("lag.y[-1]").is_err());
        assert!(split_signal("lag.y[").is_err());
        assert!(split_signal("1a.y").is_err());
    }

    /// Grid times must be on the grid and in the run.
    #[test]
    fn grid_times_must_be_on_the_grid_and_in_the_run() {
        let g = Grid {
            dt: 0.001,
            stop_steps: 1000,
        };
        assert_eq!(g.step_at(0.0), Ok(0));
        assert_eq!(g.step_at(0.5), Ok(500));
        assert_eq!(g.step_at(0.3), Ok(300));
        assert_eq!(g.step_at(1.0), Ok(1000));
        let e = g.step_at(0.0005).unwrap_err();
        assert!(e.contains("nearest grid times are 0 and 0.001"), "{e}");
        let e = g.step_at(0.1234).unwrap_err();
        assert!(e.contains("0.123 and 0.124"), "{e}");
        assert!(g.step_at(1.001).unwrap_err().contains("after the end"));
        assert!(g.step_at(1.0004).unwrap_err().contains("after the end"));
        assert!(g.step_at(-0.1).unwrap_err().contains("before the start"));
        // Within 1e-9 relative counts as on the grid.
        assert_eq!(g.step_at(0.5 * (1.0 + 1e-12)), Ok(500));
    }

    /// Windows must hold a grid time inside the run.
    #[test]
    fn windows_must_hold_a_grid_time_inside_the_run() {
        let g = Grid {
            dt: 0.01,
            stop_steps: 100,
        };
        let w = |from, to| Window { from, to };
        assert!(g.check_window(&w(None, None)).is_ok());
        assert!(g.check_window(&w(Some(0.5), Some(0.5))).is_ok());
        assert!(g.check_window(&w(Some(0.3), Some(1.0))).is_ok());
        assert_eq!(
            g.check_window(&w(Some(0.501), Some(0.509))).unwrap_err().0,
            "to"
        );
        assert_eq!(g.check_window(&w(Some(-1.0), None)).unwrap_err().0, "from");
        assert_eq!(g.check_window(&w(None, Some(2.0))).unwrap_err().0, "to");
        assert_eq!(g.check_window(&w(Some(2.0), None)).unwrap_err().0, "from");
    }

    /// `check_times` locates the bad field.
    #[test]
    fn check_times_locates_the_bad_field() {
        let v = yaml("[{ signal: a.y, at: 0.0005, value: 0 }, { signal: a.y, min: 0, to: 5 }, { signal: a.y, min: 0 }]");
        let e = parse(Some(&v), &[]).unwrap();
        let p = check_times(
            &e,
            &Grid {
                dt: 0.001,
                stop_steps: 1000,
            },
        );
        assert_eq!(p.len(), 2);
        assert_eq!(p[0].path, field_path(0, "at"));
        assert_eq!(p[1].path, field_path(1, "to"));
    }

    /// `sample_at` finds grid samples only.
    #[test]
    fn sample_at_finds_grid_samples_only() {
        let s = ramp(0.001, 1000);
        assert_eq!(sample_at(&s, 0.0), Some(0.0));
        assert_eq!(sample_at(&s, 0.3), Some(300.0 * 0.001));
        assert_eq!(sample_at(&s, 1.0), Some(1.0));
        assert_eq!(sample_at(&s, 0.0005), None);
        assert_eq!(sample_at(&s, 2.0), None);
        assert_eq!(sample_at(&[], 0.0), None);
    }

    /// Extremes are inclusive and nan poisons.
    #[test]
    fn extremes_are_inclusive_and_nan_poisons() {
        let s: Vec<(f64, f64)> = (0..=100)
            .map(|k| (k as f64 * 0.01, (k as f64 * 0.1).sin()))
            .collect();
        let x = extremes(&s, 0.0, 1.0).unwrap();
        assert_eq!(x.count, 101);
        assert_eq!(x.max.1, (1.6f64).sin()); // k = 16, nearest to π/2
        assert!((x.max.0 - 0.16).abs() < 1e-12);
        assert_eq!(x.min.1, (4.7f64).sin()); // k = 47, nearest to 3π/2
                                             // Inclusive at both ends, with window edges that are not bit-equal to k·dt.
        let x = extremes(&s, 0.3, 0.3).unwrap();
        assert_eq!(x.count, 1);
        assert_eq!(x.min.1, (3.0f64).sin());
        assert_eq!(extremes(&s, 0.301, 0.309), None);
        let mut s = s;
        s[50].1 = f64::NAN;
        let x = extremes(&s, 0.0, 1.0).unwrap();
        assert!(x.min.1.is_nan() && x.max.1.is_nan());
        assert!((x.min.0 - 0.5).abs() < 1e-12);
    }

    /// `rmse` matches samples by time within the window.
    #[test]
    fn rmse_matches_samples_by_time_within_the_window() {
        let a = ramp(0.1, 10);
        let b: Vec<(f64, f64)> = a.iter().map(|&(t, v)| (t, v + 0.5)).collect();
        assert!((rmse(&a, &b, 0.0, 1.0).unwrap() - 0.5).abs() < 1e-15);
        let c: Vec<(f64, f64)> = a
            .iter()
            .map(|&(t, v)| (t, if t > 0.55 { v + 2.0 } else { v }))
            .collect();
        assert_eq!(rmse(&a, &c, 0.0, 0.5), Some(0.0));
        // Five of eleven samples (t = 0.6..1) differ by 2: sqrt(5·4/11).
        assert!((rmse(&a, &c, 0.0, 1.0).unwrap() - (20.0f64 / 11.0).sqrt()).abs() < 1e-12);
        assert_eq!(rmse(&a, &b, 2.0, 3.0), None);
        assert_eq!(rmse(&a, &[], 0.0, 1.0), None);
    }

    /// Evaluate prints the measurement.
    #[test]
    fn evaluate_prints_the_measurement() {
        let s: Vec<(f64, f64)> = (0..=1000)
            .map(|k| (k as f64 * 0.001, 1.0 - (-(k as f64) * 0.002).exp()))
            .collect();
        let e = |check| Expectation {
            index: 0,
            name: None,
            signal: "lag.y".into(),
            check,
        };
        let v = evaluate(
            &e(Check::At {
                t: 0.5,
                value: 0.632121,
                tol: 1e-3,
            }),
            &s,
            None,
            1.0,
        );
        assert!(v.pass);
        assert_eq!(
            v.text,
            "lag.y at t=0.5: 0.632121 (expected 0.632121 ± 1e-3)"
        );
        let v = evaluate(
            &e(Check::At {
                t: 0.5,
                value: 0.5,
                tol: 1e-3,
            }),
            &s,
            None,
            1.0,
        );
        assert!(!v.pass);
        let v = evaluate(
            &e(Check::At {
                t: 1.0,
                value: 0.864,
                tol: 1e-3,
            }),
            &s,
            None,
            1.0,
        );
        assert!(v.pass, "{v:?}");
        let v = evaluate(
            &e(Check::Bounds {
                min: Some(0.0),
                max: Some(1.0),
                window: Window::default(),
            }),
            &s,
            None,
            1.0,
        );
        assert!(v.pass);
        assert_eq!(
            v.text,
            "lag.y in [0, 1] over t=0..1: min 0.000000 at t=0, max 0.864665 at t=1"
        );
        let w = Window {
            from: Some(0.5),
            to: None,
        };
        let v = evaluate(
            &e(Check::Bounds {
                min: Some(0.7),
                max: None,
                window: w,
            }),
            &s,
            None,
            1.0,
        );
        assert!(!v.pass);
        assert_eq!(v.text, "lag.y >= 0.7 over t=0.5..1: min 0.632121 at t=0.5");
        let v = evaluate(
            &e(Check::Bounds {
                min: None,
                max: Some(0.8),
                window: Window::default(),
            }),
            &s,
            None,
            1.0,
        );
        assert!(!v.pass);
        let r = Check::Rmse {
            reference: "ref.y".into(),
            max: 1e-9,
            window: Window::default(),
        };
        let v = evaluate(&e(r.clone()), &s, Some(&s), 1.0);
        assert!(v.pass);
        assert_eq!(
            v.text,
            "lag.y rmse vs ref.y over t=0..1: 0.000000 (max 1e-9)"
        );
        let shifted: Vec<(f64, f64)> = s.iter().map(|&(t, v)| (t, v + 1e-3)).collect();
        let v = evaluate(&e(r), &s, Some(&shifted), 1.0);
        assert!(!v.pass);
        assert!(v.text.ends_with(": 0.001000 (max 1e-9)"), "{}", v.text);
        let named = Expectation {
            name: Some("settles".into()),
            ..e(Check::At {
                t: 2.0,
                value: 1.0,
                tol: 1.0,
            })
        };
        let v = evaluate(&named, &s, None, 1.0);
        assert!(!v.pass);
        assert_eq!(v.text, "settles: lag.y at t=2: no sample recorded there");
    }

    /// Numbers format readably.
    #[test]
    fn numbers_format_readably() {
        assert_eq!(fmt_value(0.6321205588), "0.632121");
        assert_eq!(fmt_value(0.0), "0.000000");
        assert_eq!(fmt_value(-1.5), "-1.500000");
        assert_eq!(fmt_value(1.2e-12), "1.200000e-12");
        assert_eq!(fmt_time(0.5), "0.5");
        assert_eq!(fmt_time(10.0), "10");
        assert_eq!(fmt_time(0.0), "0");
        assert_eq!(fmt_time(300.0 * 0.001), "0.3");
        assert_eq!(fmt_time(2e-9), "2e-9");
    }
}

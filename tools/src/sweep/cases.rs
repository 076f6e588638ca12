//! The cases of a sweep: `--set NAME=SPEC` axes expanded into a grid, times the seeds.
//!
//! A SPEC is one of
//! - `lo:hi:n`: `n` ≥ 2 evenly spaced numbers from `lo` to `hi`, both included
//!   (`1.4:2.8:8` is 1.4, 1.6, ..., 2.8); each is rounded to 12 significant digits and
//!   written in its shortest form, so the value a case runs with is the one its row shows;
//! - `a,b,c`: a list, split at the commas outside brackets and quotes, so
//!   `[1, 2],[3, 4]` is two values and `[1, 2]` is one;
//! - anything else: one YAML value, the same in every case (a fixed override).
//!
//! Order: the cases are the Cartesian product of the axes in the order given on the
//! command line, the first axis varying slowest (nested loops, the last `--set`
//! innermost), with the seeds innermost of all. Case `i` is grid point `i / seeds`,
//! replicate `i % seeds`.

/// One `--set NAME=SPEC`: a parameter and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The override target, `quad.mass` or `sim.stop`.
    pub name: String,
    /// The values, as YAML text; one value for a fixed override.
    pub values: Vec<String>,
}

impl Axis {
    /// Parses `NAME=SPEC` (see the module documentation).
    pub fn parse(arg: &str) -> Result<Axis, String> {
        let (name, spec) = arg.split_once('=').ok_or_else(|| {
            format!("`--set {arg}`: expected NAME=VALUE, NAME=a,b,c or NAME=lo:hi:n")
        })?;
        let name = name.trim().to_string();
        if name.is_empty() {
            return Err(format!("`--set {arg}`: the name before `=` is empty"));
        }
        let values = match linspace(spec) {
            Some(r) => r.map_err(|e| format!("`--set {arg}`: {e}"))?,
            None => split_list(spec).map_err(|e| format!("`--set {arg}`: {e}"))?,
        };
        Ok(Axis { name, values })
    }

    /// True when the axis has more than one value: it gets a column in the summary.
    pub fn is_swept(&self) -> bool {
        self.values.len() > 1
    }
}

/// `lo:hi:n` as values; `None` when `spec` is not of that shape (three numbers).
fn linspace(spec: &str) -> Option<Result<Vec<String>, String>> {
    let parts: Vec<&str> = spec.split(':').map(str::trim).collect();
    let [lo, hi, n] = parts.as_slice() else {
        return None;
    };
    let (Ok(lo), Ok(hi)) = (lo.parse::<f64>(), hi.parse::<f64>()) else {
        return None;
    };
    let Ok(n) = n.parse::<u64>() else {
        return Some(Err(format!(
            "in `lo:hi:n`, n must be a whole number of values, got `{n}`"
        )));
    };
    if !lo.is_finite() || !hi.is_finite() {
        return Some(Err("in `lo:hi:n`, lo and hi must be finite".into()));
    }
    if n < 2 {
        return Some(Err(format!(
            "in `lo:hi:n`, n must be at least 2 (got {n}); give a single value for one"
        )));
    }
    let last = (n - 1) as f64;
    Some(Ok((0..n)
        .map(|i| {
            // The end points exactly; the rest rounded so that 1.4:2.8:8 reads 1.6,
            // not 1.5999999999999999.
            let v = if i == n - 1 {
                hi
            } else {
                lo + (hi - lo) * (i as f64 / last)
            };
            number(v)
        })
        .collect()))
}

/// `v` rounded to 12 significant digits, in the shortest text that reads back as that.
pub fn number(v: f64) -> String {
    let rounded: f64 = format!("{v:.11e}").parse().unwrap_or(v);
    // `-0` would read back as an integer 0 anyway; write it as 0.
    if rounded == 0.0 {
        return "0".into();
    }
    format!("{rounded}")
}

/// Splits at commas outside `[]`, `{}` and quotes; trims each value.
fn split_list(spec: &str) -> Result<Vec<String>, String> {
    let mut values = Vec::new();
    let mut depth = 0i32;
    let mut quote: Option<char> = None;
    let mut current = String::new();
    for c in spec.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '\'' | '"') => quote = Some(c),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') => depth -= 1,
            (None, ',') if depth == 0 => {
                values.push(std::mem::take(&mut current));
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    values.push(current);
    let values: Vec<String> = values.into_iter().map(|v| v.trim().to_string()).collect();
    if values.len() > 1 && values.iter().any(String::is_empty) {
        return Err(format!(
            "an empty value in the list `{spec}` (a stray comma?)"
        ));
    }
    Ok(values)
}

/// One case: a grid point and a replicate (seed index).
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Position in the sweep's order, from 0.
    pub index: usize,
    /// Grid point, from 0: `index / seeds`.
    pub point: usize,
    /// Replicate of the grid point, from 0: `index % seeds`.
    pub replicate: u64,
    /// The value of every axis (fixed ones too), in axis order.
    pub values: Vec<String>,
}

impl Case {
    /// The `--set` arguments of this case, in axis order.
    pub fn sets(&self, axes: &[Axis]) -> Vec<String> {
        axes.iter()
            .zip(&self.values)
            .map(|(a, v)| format!("{}={v}", a.name))
            .collect()
    }

    /// What this case runs with: its `--set`s (the swept `sim.seed`, or `base_seed`,
    /// replaced by the replicate's derived seed, appended last), the values of its swept
    /// axes (its row's parameter cells) and that seed. Err: a swept `sim.seed` value
    /// that is not a seed, with the reason.
    pub fn run_overrides(
        &self,
        axes: &[Axis],
        base_seed: u64,
    ) -> Result<(Vec<String>, Vec<String>, u64), String> {
        let seed_axis = axes
            .iter()
            .position(|a| a.name == "sim.seed" && a.is_swept());
        let base_seed = match seed_axis {
            Some(k) => self.values[k].parse::<u64>().map_err(|_| {
                format!(
                    "`{}` is not a seed (a whole number from 0 to 2^64-1)",
                    self.values[k]
                )
            })?,
            None => base_seed,
        };
        let seed = super::seed::derive(base_seed, self.replicate);
        let mut sets: Vec<String> = axes
            .iter()
            .zip(self.sets(axes))
            .filter(|(a, _)| a.name != "sim.seed")
            .map(|(_, s)| s)
            .collect();
        sets.push(format!("sim.seed={seed}"));
        let params = axes
            .iter()
            .zip(&self.values)
            .filter(|(a, _)| a.is_swept())
            .map(|(_, v)| v.clone())
            .collect();
        Ok((sets, params, seed))
    }
}

/// The axes of a sweep: checks that no name is given twice.
pub fn parse_axes(args: &[String]) -> Result<Vec<Axis>, String> {
    let mut axes: Vec<Axis> = Vec::new();
    for a in args {
        let axis = Axis::parse(a)?;
        if axes.iter().any(|x| x.name == axis.name) {
            return Err(format!(
                "`{}` is set twice; give all its values in one `--set`",
                axis.name
            ));
        }
        axes.push(axis);
    }
    Ok(axes)
}

/// Number of cases: the product of the axes' lengths times `seeds`.
pub fn count(axes: &[Axis], seeds: u64) -> Result<usize, String> {
    axes.iter()
        .try_fold(seeds as usize, |n, a| n.checked_mul(a.values.len()))
        .filter(|&n| n <= MAX_CASES)
        .ok_or_else(|| format!("the sweep has more than {MAX_CASES} cases"))
}

/// More cases than a sweep table can sensibly hold (and a guard against typos).
pub const MAX_CASES: usize = 100_000_000;

/// Every case of the sweep, in order (see the module documentation).
pub fn expand(axes: &[Axis], seeds: u64) -> Result<Vec<Case>, String> {
    let n = count(axes, seeds)?;
    let seeds = seeds.max(1);
    Ok((0..n)
        .map(|index| {
            let point = index / seeds as usize;
            // Mixed radix, the last axis least significant.
            let mut rest = point;
            let mut values = vec![String::new(); axes.len()];
            for (k, a) in axes.iter().enumerate().rev() {
                values[k] = a.values[rest % a.values.len()].clone();
                rest /= a.values.len();
            }
            Case {
                index,
                point,
                replicate: (index % seeds as usize) as u64,
                values,
            }
        })
        .collect())
}

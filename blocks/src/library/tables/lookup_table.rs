//! The `lookup_table` block: 1-D linear or 2-D bilinear interpolation in a table.

use serde::{Deserialize, Serialize};

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, SampleTime, State};
use crate::library::values::ListOrRows;
use crate::params::{BuildContext, FromParams, ParamError, PathSeg};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks lookup_table`) share one text.
macro_rules! doc {
    () => {
        r#"Interpolates its input in a 1-D table (linear) or its two inputs in a 2-D table (bilinear).

```text
1-D   breakpoints: [x0, x1, …],          values: [y0, y1, …]
      y = (1 − s)·y_i + s·y_i+1,          s = (u − x_i)/(x_i+1 − x_i),  x_i ≤ u ≤ x_i+1

2-D   breakpoints: [[r0, r1, …], [c0, c1, …]],   values: [[v00, v01, …], [v10, …], …]
      (rows indexed by u on the r breakpoints, columns by v on the c breakpoints)
      y = (1−s)(1−t)·v_ij + s(1−t)·v_i+1,j + (1−s)t·v_i,j+1 + s·t·v_i+1,j+1
      s from u on the rows, t from v on the columns, as in 1-D

outside the breakpoints:  extrapolate: clip    -> s, t clamped to [0, 1] (the end value)
                          extrapolate: linear  -> the end segment (cell) continued
```

| port | dir | width   | meaning                             |
|------|-----|---------|-------------------------------------|
| u    | in  | `width` | input (the row coordinate in 2-D)   |
| v    | in  | `width` | column coordinate (2-D tables only) |
| y    | out | `width` | interpolated value                  |

A table is 1-D when `breakpoints` is a list of numbers and 2-D when it is a list of two
lists. Each list of breakpoints has at least two elements, strictly increasing. In 1-D
`values` has one number per breakpoint; in 2-D one row per row breakpoint, each with
one number per column breakpoint. The table is applied element-wise to vector inputs.
At a breakpoint the output is exactly the table's value; a NaN input gives NaN.

Feedthrough: u -> y (and v -> y). Sample time: continuous (or the diagram's
`sample_time`)."#
    };
}

#[doc = doc!()]
pub struct LookupTable {
    spec: BlockSpec,
    /// Breakpoints of u (the rows, in 2-D).
    rows: Vec<f64>,
    /// Breakpoints of v (the columns); empty for a 1-D table.
    cols: Vec<f64>,
    /// The values, row-major in 2-D.
    values: Vec<f64>,
    clip: bool,
}

/// Registry entry of `lookup_table`.
pub const KIND: KindInfo = KindInfo::of::<LookupTable>("lookup_table", doc!());

/// What a [`LookupTable`] outputs for an input outside its breakpoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Extrapolation {
    /// The value at the nearest end (the input clamped to the breakpoints).
    Clip,
    /// The end segment (or cell) continued linearly.
    Linear,
}

crate::block_params! {
    /// Parameters of [`LookupTable`].
    pub struct LookupTableParams {
        /// 1-D: a list of strictly increasing numbers; 2-D: two such lists, `[[rows], [cols]]`.
        breakpoints: ListOrRows = ListOrRows::List(vec![0.0, 1.0]); "",
        /// 1-D: one value per breakpoint; 2-D: one row per row breakpoint, each with one
        /// value per column breakpoint.
        values: ListOrRows = ListOrRows::List(vec![0.0, 1.0]); "",
        /// Outside the breakpoints: `clip` (hold the end value) or `linear`.
        extrapolate: Extrapolation = Extrapolation::Clip; "",
        /// Width of u (and v) and y.
        width: usize = 1; "",
    }
}

/// One list of breakpoints, at `path`: at least two, finite, strictly increasing.
fn breakpoints_at(path: &[PathSeg], bp: &[f64]) -> Result<(), ParamError> {
    if bp.len() < 2 {
        return Err(ParamError {
            field: path.to_vec(),
            message: format!("must have at least two breakpoints, got {}", bp.len()),
            ..Default::default()
        });
    }
    check::strictly_increasing_at(path, bp)
}

impl FromParams for LookupTable {
    type Params = LookupTableParams;

    fn from_params(p: LookupTableParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let key = |k: &str| PathSeg::Key(k.into());
        let (rows, cols, values) = match (p.breakpoints, p.values) {
            (ListOrRows::List(bp), ListOrRows::List(values)) => {
                breakpoints_at(&[key("breakpoints")], &bp)?;
                check::length("values", &values, bp.len()).map_err(|e| ParamError {
                    message: format!("{} (one value per breakpoint)", e.message),
                    ..e
                })?;
                check::all_finite("values", &values)?;
                (bp, Vec::new(), values)
            }
            (ListOrRows::List(_), ListOrRows::Rows(_)) => {
                return Err(ParamError::new(
                    "values",
                    "must be a list of numbers: `breakpoints` is a list of numbers, so the \
                     table is 1-D (for 2-D give breakpoints as [[rows], [columns]])",
                ))
            }
            (ListOrRows::Rows(bps), values) => {
                if bps.len() != 2 {
                    return Err(ParamError::new(
                        "breakpoints",
                        format!(
                            "a 2-D table has two lists of breakpoints, [[rows], [columns]], \
                             got {} list(s)",
                            bps.len()
                        ),
                    ));
                }
                for (d, bp) in bps.iter().enumerate() {
                    breakpoints_at(&[key("breakpoints"), PathSeg::Index(d)], bp)?;
                }
                let (r, c) = (bps[0].len(), bps[1].len());
                let ListOrRows::Rows(table) = values else {
                    return Err(ParamError::new(
                        "values",
                        format!(
                            "must be {r} rows of {c} values (a 2-D table: one row per row \
                             breakpoint), got a list of numbers"
                        ),
                    ));
                };
                let m = check::matrix("values", &table)?;
                check::shape(
                    "values",
                    &m,
                    r,
                    c,
                    "one row per row breakpoint, one column per column breakpoint",
                )?;
                let [rows, cols]: [Vec<f64>; 2] = bps.try_into().expect("two lists");
                (rows, cols, table.concat())
            }
        };
        let width = check::width("width", p.width)?;
        let mut spec = BlockSpec::new().input("u", width);
        if !cols.is_empty() {
            spec = spec.input("v", width);
        }
        let spec = spec
            .output("y", width)
            .feedthrough_all()
            .time_invariant()
            .sample_time(cx.sample_time_or(SampleTime::Continuous));
        Ok(LookupTable {
            spec,
            rows,
            cols,
            values,
            clip: p.extrapolate == Extrapolation::Clip,
        })
    }
}

/// The segment of `bp` (≥ 2 breakpoints) that `x` falls in, `i` with
/// `bp[i] ≤ x ≤ bp[i+1]` (the first or last outside them), and the fraction `s` of
/// the way along it: clamped to [0, 1] when clipping, NaN for a NaN `x`.
#[inline]
fn locate(bp: &[f64], x: f64, clip: bool) -> (usize, f64) {
    let i = bp
        .partition_point(|&b| b <= x)
        .saturating_sub(1)
        .min(bp.len() - 2);
    let s = (x - bp[i]) / (bp[i + 1] - bp[i]);
    (i, if clip { s.clamp(0.0, 1.0) } else { s })
}

impl Block for LookupTable {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, _cx: &Context, _x: &State, u: &Inputs, y: &mut Outputs) {
        let v = &self.values;
        if self.cols.is_empty() {
            for (y, &u) in y.port(0).iter_mut().zip(u.port(0)) {
                let (i, s) = locate(&self.rows, u, self.clip);
                *y = (1.0 - s) * v[i] + s * v[i + 1];
            }
        } else {
            let nc = self.cols.len();
            let (us, vs) = (u.port(0), u.port(1));
            for ((y, &u), &w) in y.port(0).iter_mut().zip(us).zip(vs) {
                let (i, s) = locate(&self.rows, u, self.clip);
                let (j, t) = locate(&self.cols, w, self.clip);
                let (a, b) = (i * nc + j, (i + 1) * nc + j);
                *y = (1.0 - s) * ((1.0 - t) * v[a] + t * v[a + 1])
                    + s * ((1.0 - t) * v[b] + t * v[b + 1]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;

    use crate::harness::Harness;
    use crate::params::PathSeg;

    const TABLE_1D: &str = "{ breakpoints: [-1, 0, 2], values: [3, 1, 5] }";
    const TABLE_2D: &str =
        "{ breakpoints: [[0, 1, 3], [10, 20]], values: [[0, 1], [2, 4], [6, 10]] }";

    fn y1(params: &str, u: f64) -> f64 {
        let mut h = Harness::of_kind("lookup_table", params).unwrap();
        h.set_input("u", &[u]);
        h.output("y")[0]
    }

    fn y2(params: &str, u: f64, v: f64) -> f64 {
        let mut h = Harness::of_kind("lookup_table", params).unwrap();
        h.set_input("u", &[u]).set_input("v", &[v]);
        h.output("y")[0]
    }

    #[test]
    fn ports_and_feedthrough() {
        let h = Harness::of_kind("lookup_table", "{ width: 2 }").unwrap();
        assert_eq!(h.spec().inputs().len(), 1);
        assert_eq!(h.spec().inputs()[0].width, 2);
        assert_eq!(h.spec().outputs()[0].width, 2);
        assert!(h.feedthrough("u", "y"));
        assert!(h.spec().is_time_invariant());
        assert_eq!(h.spec().n_continuous() + h.spec().n_discrete(), 0);
        let h = Harness::of_kind("lookup_table", TABLE_2D).unwrap();
        let names: Vec<_> = h.spec().inputs().iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["u", "v"]);
        assert!(h.feedthrough("u", "y") && h.feedthrough("v", "y"));
    }

    #[test]
    fn one_d_is_exact_at_breakpoints_and_linear_between() {
        for (u, y) in [(-1.0, 3.0), (0.0, 1.0), (2.0, 5.0)] {
            assert_eq!(y1(TABLE_1D, u), y, "at breakpoint {u}");
        }
        assert_relative_eq!(y1(TABLE_1D, -0.25), 1.5, epsilon = 1e-15);
        assert_relative_eq!(y1(TABLE_1D, 0.5), 2.0, epsilon = 1e-15);
        assert_relative_eq!(y1(TABLE_1D, 1.5), 4.0, epsilon = 1e-15);
        assert!(y1(TABLE_1D, f64::NAN).is_nan());
        // The table of a function linear on each segment reproduces it.
        let mut h = Harness::of_kind(
            "lookup_table",
            "{ breakpoints: [0, 1, 4], values: [0, 2, 2.75] }",
        )
        .unwrap();
        for i in 0..=40 {
            let u = i as f64 * 0.1;
            let expected = if u <= 1.0 {
                2.0 * u
            } else {
                2.0 + 0.25 * (u - 1.0)
            };
            h.set_input("u", &[u]);
            assert_relative_eq!(h.output("y")[0], expected, epsilon = 1e-14);
        }
    }

    #[test]
    fn one_d_extrapolation_clips_or_continues() {
        assert_eq!(y1(TABLE_1D, -5.0), 3.0);
        assert_eq!(y1(TABLE_1D, 10.0), 5.0);
        let linear = TABLE_1D.replace(" }", ", extrapolate: linear }");
        assert_relative_eq!(y1(&linear, -2.0), 5.0, epsilon = 1e-14);
        assert_relative_eq!(y1(&linear, 4.0), 9.0, epsilon = 1e-14);
    }

    #[test]
    fn two_d_is_bilinear() {
        // The corners of each cell, exactly.
        let corners = [
            ((0.0, 10.0), 0.0),
            ((0.0, 20.0), 1.0),
            ((1.0, 10.0), 2.0),
            ((1.0, 20.0), 4.0),
            ((3.0, 10.0), 6.0),
            ((3.0, 20.0), 10.0),
        ];
        for ((u, v), y) in corners {
            assert_eq!(y2(TABLE_2D, u, v), y, "at ({u}, {v})");
        }
        // Cell [1, 3] × [10, 20] at s = 0.5, t = 0.25:
        // 0.5·(0.75·2 + 0.25·4) + 0.5·(0.75·6 + 0.25·10) = 4.75.
        assert_relative_eq!(y2(TABLE_2D, 2.0, 12.5), 4.75, epsilon = 1e-14);
        // Along an edge it is the 1-D interpolation of that edge.
        assert_relative_eq!(y2(TABLE_2D, 0.5, 10.0), 1.0, epsilon = 1e-15);
        // Clip: the nearest edge; linear: the corner cell continued.
        assert_eq!(y2(TABLE_2D, -1.0, 0.0), 0.0);
        assert_eq!(y2(TABLE_2D, 9.0, 99.0), 10.0);
        let linear = TABLE_2D.replace(" }", ", extrapolate: linear }");
        // Cell [1, 3] × [10, 20], s = 1.5, t = 0: 6 + 0.5·(6 − 2) = 8.
        assert_relative_eq!(y2(&linear, 4.0, 10.0), 8.0, epsilon = 1e-14);
        // s = 0, t = 2 on the row u = 0: 0 + 2·(1 − 0) = 2.
        assert_relative_eq!(y2(&linear, 0.0, 30.0), 2.0, epsilon = 1e-14);
    }

    #[test]
    fn a_function_bilinear_in_each_cell_is_reproduced() {
        // f(u, v) = 1 + 2u − v + 0.5·u·v is bilinear: the table interpolates it exactly.
        let f = |u: f64, v: f64| 1.0 + 2.0 * u - v + 0.5 * u * v;
        let (rb, cb) = ([0.0, 0.5, 2.0], [-1.0, 1.0, 1.5, 4.0]);
        let rows: Vec<String> = rb
            .iter()
            .map(|&u| {
                let r: Vec<String> = cb.iter().map(|&v| f(u, v).to_string()).collect();
                format!("[{}]", r.join(", "))
            })
            .collect();
        let params = format!(
            "{{ breakpoints: [{rb:?}, {cb:?}], values: [{}], width: 2 }}",
            rows.join(", ")
        );
        let mut h = Harness::of_kind("lookup_table", &params).unwrap();
        for (u, v) in [(0.1, -0.5), (1.9, 3.9), (0.5, 1.2), (1.0, 1.0)] {
            h.set_input("u", &[u, v]).set_input("v", &[v, u]);
            let y = h.output("y");
            assert_relative_eq!(y[0], f(u, v), epsilon = 1e-12);
            // Second element: (v, u), inside the table only if it is.
            if (0.0..=2.0).contains(&v) && (-1.0..=4.0).contains(&u) {
                assert_relative_eq!(y[1], f(v, u), epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        let err = |p: &str| Harness::of_kind("lookup_table", p).err().unwrap();
        let key = |k: &str| PathSeg::Key(k.into());
        let idx = PathSeg::Index;
        // 1-D breakpoints: the first element not above the one before.
        let e = err("{ breakpoints: [0, 1, 1, 2], values: [0, 0, 0, 0] }");
        assert_eq!(e.field, vec![key("breakpoints"), idx(2)]);
        assert!(e.message.contains("strictly increasing"), "{}", e.message);
        let e = err("{ breakpoints: [0, .nan], values: [0, 0] }");
        assert_eq!(e.field, vec![key("breakpoints"), idx(1)]);
        let e = err("{ breakpoints: [0], values: [0] }");
        assert_eq!(e.field, vec![key("breakpoints")]);
        // 1-D values: one per breakpoint, finite, a flat list.
        let e = err("{ breakpoints: [0, 1, 2], values: [0, 1] }");
        assert_eq!(e.field, vec![key("values")]);
        assert!(e.message.contains("3 elements"), "{}", e.message);
        let e = err("{ values: [0, .inf] }");
        assert_eq!(e.field, vec![key("values"), idx(1)]);
        let e = err("{ values: [[0], [1]] }");
        assert_eq!(e.field, vec![key("values")]);
        assert!(e.message.contains("1-D"), "{}", e.message);
        // 2-D breakpoints: two lists, each increasing (the path names the list).
        let e = err("{ breakpoints: [[0, 1]], values: [[0, 1]] }");
        assert_eq!(e.field, vec![key("breakpoints")]);
        let e = err("{ breakpoints: [[0, 1], [5, 4]], values: [[0, 1], [2, 3]] }");
        assert_eq!(e.field, vec![key("breakpoints"), idx(1), idx(1)]);
        let e = err("{ breakpoints: [[0, 1], [5]], values: [[0], [2]] }");
        assert_eq!(e.field, vec![key("breakpoints"), idx(1)]);
        // 2-D values: rows x cols.
        let e = err("{ breakpoints: [[0, 1, 2], [0, 1]], values: [[0, 1], [2, 3]] }");
        assert_eq!(e.field, vec![key("values")]);
        assert!(e.message.contains("must be 3x2"), "{}", e.message);
        let e = err("{ breakpoints: [[0, 1], [0, 1]], values: [[0, 1], [2]] }");
        assert_eq!(e.field, vec![key("values"), idx(1)]);
        let e = err("{ breakpoints: [[0, 1], [0, 1]], values: [0, 1] }");
        assert_eq!(e.field, vec![key("values")]);
        let e = err("{ breakpoints: [[0, 1], [0, 1]], values: [[0, 1], [2, .nan]] }");
        assert_eq!(e.field, vec![key("values"), idx(1), idx(1)]);
        // Mixed lists, other fields.
        let e = err("{ breakpoints: [0, [1]] }");
        assert_eq!(e.field, vec![key("breakpoints")]);
        assert!(e.message.contains("element 1"), "{}", e.message);
        let e = err("{ extrapolate: nearest }");
        assert_eq!(e.field, vec![key("extrapolate")]);
        assert_eq!(err("{ width: 0 }").field, vec![key("width")]);
    }
}

//! The `waypoints` block: hover and point-to-point references, minimum-jerk (quintic)
//! segments between timed waypoints.

use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, State};
use crate::library::trajectories::trajectory_spec;
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks waypoints`) share one text.
macro_rules! doc {
    () => {
        r#"A reference through timed waypoints, joined by minimum-jerk quintic segments that stop at each point.

Not in Ahmed & Alrasheedi 2025 (section 4.1.1 uses only the Lissajous and the helix);
for hover and point-to-point tests. Each waypoint is `[t, x, y, z]`, times strictly
increasing. Between waypoints k and k+1 (T = t_k+1 − t_k, Δ = p_k+1 − p_k):

```text
s   = (t − t_k) / T ∈ [0, 1]
pos = p_k + Δ · (10 s³ − 15 s⁴ + 6 s⁵)
vel = Δ / T  · (30 s² − 60 s³ + 30 s⁴)
acc = Δ / T² · (60 s − 180 s² + 120 s³)
before t_0: pos = p_0;  after the last time: pos = p_last;  vel = acc = 0 there
```

Velocity and acceleration are zero at every waypoint, so the reference is C² and
passes through each point at rest. A single waypoint is a hover at that point.

| port | dir | width | meaning                    |
|------|-----|-------|----------------------------|
| pos  | out | 3     | position x, y, z (m)       |
| vel  | out | 3     | velocity (m/s)             |
| acc  | out | 3     | acceleration (m/s²)        |

Feedthrough: none (no inputs). Sample time: continuous (or the diagram's `sample_time`)."#
    };
}

#[doc = doc!()]
pub struct Waypoints {
    spec: BlockSpec,
    times: Vec<f64>,
    points: Vec<[f64; 3]>,
}

/// Registry entry of `waypoints`.
pub const KIND: KindInfo = KindInfo::of::<Waypoints>("waypoints", doc!());

crate::block_params! {
    /// Parameters of [`Waypoints`].
    pub struct WaypointsParams {
        /// Waypoints `[t, x, y, z]` (s, m, m, m), at least one, times strictly
        /// increasing. Default: take off from the origin to a 1 m hover in 5 s (not
        /// from the paper).
        points: Vec<Vec<f64>> = vec![vec![0.0, 0.0, 0.0, 0.0], vec![5.0, 0.0, 0.0, 1.0]]; "",
    }
}

impl FromParams for Waypoints {
    type Params = WaypointsParams;

    fn from_params(p: WaypointsParams, cx: &BuildContext) -> Result<Self, ParamError> {
        if p.points.is_empty() {
            return Err(ParamError::new(
                "points",
                "must have at least one waypoint [t, x, y, z]",
            ));
        }
        let mut times = Vec::with_capacity(p.points.len());
        let mut points = Vec::with_capacity(p.points.len());
        for (i, w) in p.points.iter().enumerate() {
            if w.len() != 4 {
                return Err(ParamError::at_index(
                    "points",
                    i,
                    format!("must be [t, x, y, z] (4 numbers), got {} numbers", w.len()),
                ));
            }
            if let Some(x) = w.iter().find(|x| !x.is_finite()) {
                return Err(ParamError::at_index(
                    "points",
                    i,
                    format!("must be finite, got {x}"),
                ));
            }
            if let Some(&prev) = times.last() {
                if w[0] <= prev {
                    return Err(ParamError::at_index(
                        "points",
                        i,
                        format!(
                            "time {} must be greater than the previous waypoint's {prev}",
                            w[0]
                        ),
                    ));
                }
            }
            times.push(w[0]);
            points.push([w[1], w[2], w[3]]);
        }
        Ok(Waypoints {
            spec: trajectory_spec(cx),
            times,
            points,
        })
    }
}

impl Block for Waypoints {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, cx: &Context, _x: &State, _u: &Inputs, y: &mut Outputs) {
        let t = cx.t;
        let last = self.times.len() - 1;
        // The segment [t_k, t_k+1] holding t, or a hold before the first / after the
        // last waypoint.
        let hold = if t <= self.times[0] {
            Some(0)
        } else if t >= self.times[last] {
            Some(last)
        } else {
            None
        };
        if let Some(k) = hold {
            y.port(0).copy_from_slice(&self.points[k]);
            y.port(1).fill(0.0);
            y.port(2).fill(0.0);
            return;
        }
        // First k with t_k+1 > t; t_0 < t < t_last so 0 ≤ k < last.
        let k = self.times.partition_point(|&tk| tk <= t) - 1;
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let big_t = t1 - t0;
        let s = (t - t0) / big_t;
        let (s2, s3) = (s * s, s * s * s);
        let shape = s3 * (10.0 - 15.0 * s + 6.0 * s2);
        let dshape = s2 * (30.0 - 60.0 * s + 30.0 * s2) / big_t;
        let ddshape = s * (60.0 - 180.0 * s + 120.0 * s2) / (big_t * big_t);
        let (p0, p1) = (self.points[k], self.points[k + 1]);
        let mut pos = [0.0; 3];
        let mut vel = [0.0; 3];
        let mut acc = [0.0; 3];
        for i in 0..3 {
            let delta = p1[i] - p0[i];
            pos[i] = p0[i] + delta * shape;
            vel[i] = delta * dshape;
            acc[i] = delta * ddshape;
        }
        y.port(0).copy_from_slice(&pos);
        y.port(1).copy_from_slice(&vel);
        y.port(2).copy_from_slice(&acc);
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;

    use crate::harness::Harness;
    use crate::library::trajectories::{check_derivatives, eval};
    use crate::params::PathSeg;

    const ROUTE: &str =
        "{ points: [[1, 0, 0, 0], [3, 2, -1, 1.5], [4, 2, 1, 1.5], [10, -3, 0, 4]] }";

    #[test]
    fn ports_and_no_inputs() {
        let h = Harness::of_kind("waypoints", "").unwrap();
        assert!(h.spec().inputs().is_empty());
        let names: Vec<_> = h.spec().outputs().iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["pos", "vel", "acc"]);
    }

    #[test]
    fn passes_through_each_point_at_rest_and_holds_the_ends() {
        let mut h = Harness::of_kind("waypoints", ROUTE).unwrap();
        for (t, p) in [
            (1.0, [0.0, 0.0, 0.0]),
            (3.0, [2.0, -1.0, 1.5]),
            (4.0, [2.0, 1.0, 1.5]),
            (10.0, [-3.0, 0.0, 4.0]),
        ] {
            let [pos, vel, acc] = eval(&mut h, t);
            for i in 0..3 {
                assert_relative_eq!(pos[i], p[i], epsilon = 1e-12);
                assert_relative_eq!(vel[i], 0.0, epsilon = 1e-12);
                assert_relative_eq!(acc[i], 0.0, epsilon = 1e-12);
            }
            // Just inside the neighbouring segments the velocity is still ~0
            // (vel = O(s²)): continuity at the waypoint.
            for dt in [-1e-6, 1e-6] {
                let [pos2, vel2, _] = eval(&mut h, t + dt);
                for i in 0..3 {
                    assert!((pos2[i] - p[i]).abs() < 1e-9);
                    assert!(vel2[i].abs() < 1e-9);
                }
            }
        }
        // Hold before the first and after the last waypoint.
        assert_eq!(eval(&mut h, 0.0)[0], vec![0.0, 0.0, 0.0]);
        let [pos, vel, acc] = eval(&mut h, 50.0);
        assert_eq!(pos, vec![-3.0, 0.0, 4.0]);
        assert_eq!(vel, vec![0.0; 3]);
        assert_eq!(acc, vec![0.0; 3]);
        // Midpoint of the second segment: s = 1/2, shape = 1/2, speed 15/8·Δ/T.
        let [pos, vel, acc] = eval(&mut h, 3.5);
        assert_relative_eq!(pos[1], 0.0, epsilon = 1e-12);
        assert_relative_eq!(vel[1], 2.0 * 15.0 / 8.0, epsilon = 1e-12);
        assert_relative_eq!(acc[1], 0.0, epsilon = 1e-12);
        assert_relative_eq!(vel[0], 0.0, epsilon = 1e-12);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        // |x'''| ≤ 60·|Δ|/T³ = 60·2/1 = 120 on the 1 s segment: with h = 1e-4
        // truncation ≤ 1e-8/6·120 = 2e-7; tolerance 1e-6.
        let mut h = Harness::of_kind("waypoints", ROUTE).unwrap();
        check_derivatives(
            &mut h,
            &[1.3, 2.0, 2.9, 3.2, 3.5, 3.9, 5.0, 7.5, 9.9],
            1e-4,
            1e-6,
        );
    }

    #[test]
    fn one_point_is_a_hover() {
        let mut h = Harness::of_kind("waypoints", "{ points: [[0, 1, 2, 3]] }").unwrap();
        for t in [0.0, 1.0, 100.0] {
            let [pos, vel, acc] = eval(&mut h, t);
            assert_eq!(pos, vec![1.0, 2.0, 3.0]);
            assert_eq!(vel, vec![0.0; 3]);
            assert_eq!(acc, vec![0.0; 3]);
        }
    }

    #[test]
    fn rejects_bad_waypoints_by_index() {
        let e = Harness::of_kind("waypoints", "{ points: [] }")
            .err()
            .unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("points".into())]);
        for (yaml, i) in [
            ("{ points: [[0, 1, 2, 3], [1, 2, 3]] }", 1),
            ("{ points: [[0, 1, .nan, 3]] }", 0),
            ("{ points: [[0, 0, 0, 0], [2, 0, 0, 1], [2, 1, 1, 1]] }", 2),
            ("{ points: [[5, 0, 0, 0], [1, 0, 0, 1]] }", 1),
        ] {
            let e = Harness::of_kind("waypoints", yaml).err().unwrap();
            assert_eq!(
                e.field,
                vec![PathSeg::Key("points".into()), PathSeg::Index(i)],
                "{yaml}"
            );
        }
    }
}

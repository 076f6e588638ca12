//! The `rate_limiter` block: the output follows the input at a bounded slew rate.

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, State};
use crate::library::shared::{broadcast, discrete_only, sample_period};
use crate::library::values::ScalarOrVector;
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks rate_limiter`) share one text.
macro_rules! doc {
    () => {
        r#"Follows its input element-wise with the rate of change limited to [falling, rising] per second.

```text
y[k] = y[k−1] + clamp(u[k] − y[k−1], falling·h, rising·h)      y[−1] = initial
```

| port | dir | width   | meaning               |
|------|-----|---------|-----------------------|
| u    | in  | `width` | input                 |
| y    | out | `width` | rate-limited input    |

h is the sample period. The previous output y[k−1] is the discrete state, updated at
every sample hit with the output of that hit; the simulator holds y between hits (the
solver's stages see the held value). A slope of `.inf` (rising) or `-.inf` (falling)
leaves that direction unlimited. `initial` is a number (repeated `width` times) or a
list; a list of n elements with `width` left at its default 1 sets the width to n.

Feedthrough: u -> y (y[k] moves toward u[k] at once, by at most one step's slew).
Sample time: the diagram's `sample_time`, else the base step dt."#
    };
}

#[doc = doc!()]
pub struct RateLimiter {
    spec: BlockSpec,
    /// Largest rise per sample, `rising·h`.
    up: f64,
    /// Largest fall per sample, `falling·h` (< 0).
    down: f64,
    initial: Vec<f64>,
}

/// Registry entry of `rate_limiter`.
pub const KIND: KindInfo = KindInfo::of::<RateLimiter>("rate_limiter", doc!());

crate::block_params! {
    /// Parameters of [`RateLimiter`].
    pub struct RateLimiterParams {
        /// Largest rate of increase (> 0, or `.inf`), units of u per second.
        rising: f64 = 1.0; "1/s",
        /// Largest rate of decrease (< 0, or `-.inf`), units of u per second.
        falling: f64 = -1.0; "1/s",
        /// The output before the first hit, y[−1]: a number (every element) or a list.
        initial: ScalarOrVector = ScalarOrVector::Scalar(0.0); "",
        /// Width of u and y; at 1 a list `initial` sets it.
        width: usize = 1; "",
    }
}

impl FromParams for RateLimiter {
    type Params = RateLimiterParams;

    fn from_params(p: RateLimiterParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let st = discrete_only(cx, "rate_limiter")?;
        let h = sample_period(st, cx.dt).expect("a discrete sample time has a period");
        if p.rising.is_nan() || p.rising <= 0.0 {
            return Err(ParamError::new(
                "rising",
                format!("must be > 0 (or .inf for no limit), got {}", p.rising),
            ));
        }
        if p.falling.is_nan() || p.falling >= 0.0 {
            return Err(ParamError::new(
                "falling",
                format!("must be < 0 (or -.inf for no limit), got {}", p.falling),
            ));
        }
        let width = check::width("width", p.width)?;
        let initial = broadcast("initial", &p.initial, width)?;
        let n = initial.len();
        let spec = BlockSpec::new()
            .input("u", n)
            .output("y", n)
            .feedthrough("u", "y")
            .discrete_states(n)
            .sample_time(st);
        Ok(RateLimiter {
            spec,
            up: p.rising * h,
            down: p.falling * h,
            initial,
        })
    }
}

impl RateLimiter {
    /// `y = prev + clamp(u − prev, down, up)` element-wise.
    #[inline]
    fn limit(&self, prev: &[f64], u: &[f64], y: &mut [f64]) {
        // Validated: down < 0 < up, neither NaN, so `clamp` cannot panic.
        let (down, up) = (self.down, self.up);
        for ((y, &p), &u) in y.iter_mut().zip(prev).zip(u) {
            *y = p + (u - p).clamp(down, up);
        }
    }
}

impl Block for RateLimiter {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    fn initial_state(&self, _xc: &mut [f64], xd: &mut [f64]) {
        xd.copy_from_slice(&self.initial);
    }

    #[inline]
    fn outputs(&self, _cx: &Context, x: &State, u: &Inputs, y: &mut Outputs) {
        self.limit(x.xd, u.port(0), y.port(0));
    }

    fn update(&self, _cx: &Context, x: &State, u: &Inputs, xd_next: &mut [f64]) {
        self.limit(x.xd, u.port(0), xd_next);
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;

    use crate::contract::SampleTime;
    use crate::harness::Harness;
    use crate::params::{BuildContext, PathSeg};

    #[test]
    fn ports_state_and_feedthrough() {
        let h = Harness::of_kind("rate_limiter", "{ width: 3 }").unwrap();
        assert_eq!(h.spec().inputs()[0].width, 3);
        assert_eq!(h.spec().outputs()[0].width, 3);
        assert_eq!(h.spec().n_discrete(), 3);
        assert_eq!(h.spec().n_continuous(), 0);
        assert!(h.feedthrough("u", "y"));
        assert_eq!(h.spec().sample(), SampleTime::BaseRate);
    }

    #[test]
    fn a_step_becomes_a_ramp_up_and_down() {
        let dt = 0.01;
        let cx = BuildContext {
            dt,
            ..BuildContext::default()
        };
        let mut h =
            Harness::of_kind_with("rate_limiter", "{ rising: 2, falling: -5 }", &cx).unwrap();
        // Up to 1 at 2/s: y = 2·(k+1)·dt until it reaches 1 at step 49.
        h.set_input("u", &[1.0]);
        for k in 0..60 {
            let y = h.output("y")[0];
            assert_relative_eq!(y, (2.0 * (k + 1) as f64 * dt).min(1.0), epsilon = 1e-12);
            h.step(dt);
        }
        assert_eq!(h.discrete_state(), &[1.0]);
        // Down to -1 at 5/s: 0.05 per step, 40 steps.
        h.set_input("u", &[-1.0]);
        for k in 0..50 {
            let y = h.output("y")[0];
            assert_relative_eq!(y, (1.0 - 0.05 * (k + 1) as f64).max(-1.0), epsilon = 1e-12);
            h.step(dt);
        }
        // Small moves pass unchanged.
        h.set_input("u", &[-0.99]);
        assert_relative_eq!(h.output("y")[0], -0.99, epsilon = 1e-12);
    }

    #[test]
    fn initial_and_unlimited_directions() {
        let mut h = Harness::of_kind(
            "rate_limiter",
            "{ rising: .inf, falling: -1, initial: [3, -3] }",
        )
        .unwrap();
        assert_eq!(h.discrete_state(), &[3.0, -3.0]);
        h.set_input("u", &[100.0, 100.0]);
        assert_eq!(h.output("y"), vec![100.0, 100.0]);
        h.set_input("u", &[-100.0, -100.0]);
        assert_eq!(h.output("y"), vec![3.0 - 1e-3, -3.0 - 1e-3]);
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        let err = |p: &str| Harness::of_kind("rate_limiter", p).err().unwrap();
        let key = |k: &str| vec![PathSeg::Key(k.into())];
        for bad in ["0", "-1", ".nan", "-.inf"] {
            assert_eq!(err(&format!("{{ rising: {bad} }}")).field, key("rising"));
        }
        for bad in ["0", "1", ".nan", ".inf"] {
            assert_eq!(err(&format!("{{ falling: {bad} }}")).field, key("falling"));
        }
        assert_eq!(err("{ width: 0 }").field, key("width"));
        assert_eq!(err("{ initial: [1, 2], width: 3 }").field, key("initial"));
        let cx = BuildContext {
            sample_time: Some(SampleTime::Continuous),
            ..BuildContext::default()
        };
        let e = Harness::of_kind_with("rate_limiter", "", &cx)
            .err()
            .unwrap();
        assert_eq!(e.field, key("sample_time"));
    }
}

//! The `uniform_disturbance` block: uniform random numbers held for `period`
//! (section 4.1.2, the pitch disturbance; Simulink's Uniform Random Number block).

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, State};
use crate::library::disturbances::held_for;
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;
use crate::rng;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks uniform_disturbance`) share one text.
macro_rules! doc {
    () => {
        r#"Uniformly distributed random disturbance, a new independent sample every `period` seconds, held in between.

Ahmed & Alrasheedi 2025, section 4.1.2 (pitch: uniform, peak-to-peak 0.5, sample time
1 s). ERRATA S4: ±0.25 rad/s², an angular acceleration in eq. 7.

```text
d_i(hit n) = minimum + (maximum − minimum) · U_i(n),     U_i(n) = rng::uniform(key, n, i) ∈ (0, 1)
mean = (minimum + maximum)/2,   variance = (maximum − minimum)²/12
```

The numbers are a pure function of the block's random key (run seed and block path)
and the hit index n. The paper's "seed 0.5" is replaced by the run seed (ERRATA S4).

| port | dir | width   | meaning                                           |
|------|-----|---------|---------------------------------------------------|
| d    | out | `width` | the disturbance (independent streams per element) |

Feedthrough: none (no inputs). Sample time: discrete, period `period`, offset 0 (a
different diagram `sample_time` is an error)."#
    };
}

#[doc = doc!()]
pub struct UniformDisturbance {
    spec: BlockSpec,
    minimum: f64,
    span: f64,
}

/// Registry entry of `uniform_disturbance`.
pub const KIND: KindInfo = KindInfo::of::<UniformDisturbance>("uniform_disturbance", doc!());

crate::block_params! {
    /// Parameters of [`UniformDisturbance`].
    pub struct UniformDisturbanceParams {
        /// Lower bound (paper: peak-to-peak 0.5 about 0, so −0.25).
        minimum: f64 = -0.25; "",
        /// Upper bound (> minimum; paper: 0.25).
        maximum: f64 = 0.25; "",
        /// Hold period: one new sample per period (> 0; paper: 1 s).
        period: f64 = 1.0; "s",
        /// Width of d (independent samples per element).
        width: usize = 1; "",
    }
}

impl FromParams for UniformDisturbance {
    type Params = UniformDisturbanceParams;

    fn from_params(p: UniformDisturbanceParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let minimum = check::finite("minimum", p.minimum)?;
        let maximum = check::finite("maximum", p.maximum)?;
        if maximum <= minimum {
            return Err(ParamError::new(
                "maximum",
                format!("must be greater than `minimum` ({minimum}), got {maximum}"),
            ));
        }
        let st = held_for(cx, "uniform_disturbance", p.period)?;
        let width = check::width("width", p.width)?;
        let spec = BlockSpec::new().output("d", width).sample_time(st);
        Ok(UniformDisturbance {
            spec,
            minimum,
            span: maximum - minimum,
        })
    }
}

impl Block for UniformDisturbance {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, cx: &Context, _x: &State, _u: &Inputs, y: &mut Outputs) {
        for (i, d) in y.port(0).iter_mut().enumerate() {
            *d = self.minimum + self.span * rng::uniform(cx.key, cx.hit, i as u64);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::contract::SampleTime;
    use crate::harness::Harness;
    use crate::library::disturbances::{moments, sample_hits};
    use crate::params::PathSeg;
    use crate::rng;

    #[test]
    fn ports_and_sample_time() {
        let h = Harness::of_kind("uniform_disturbance", "{ width: 3 }").unwrap();
        assert!(h.spec().inputs().is_empty());
        assert_eq!(h.spec().outputs()[0].name, "d");
        assert_eq!(h.spec().outputs()[0].width, 3);
        assert_eq!(
            h.spec().sample(),
            SampleTime::Discrete {
                period: 1.0,
                offset: 0.0
            }
        );
    }

    #[test]
    fn statistics_match_plus_minus_0_25() {
        // n = 20 000 on U(−0.25, 0.25): σ² = 0.5²/12 = 0.020833; standard error of the
        // mean σ/√n = 0.00102; of the variance √((μ4 − σ⁴)/n) with μ4 = 0.5⁴/80:
        // √((7.8125e-4 − 4.34e-4)/n) = 1.32e-4. Bounds: 5 standard errors.
        let mut h = Harness::of_kind("uniform_disturbance", "").unwrap();
        let xs = sample_hits(&mut h, rng::key(0, "pitch.disturbance"), 1.0, 20_000);
        assert!(xs.iter().all(|x| (-0.25..0.25).contains(x)));
        let (mean, var) = moments(&xs);
        assert!(mean.abs() < 0.0051, "mean {mean}");
        assert!((var - 0.25 / 12.0).abs() < 6.6e-4, "variance {var}");
        // Both ends of the range are reached: P(no sample in the top 1 %) = 0.99^20000.
        let (lo, hi) = xs
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &x| (l.min(x), h.max(x)));
        assert!(lo < -0.245 && hi > 0.245, "range [{lo}, {hi}]");
    }

    #[test]
    fn deterministic_in_key_and_hit() {
        let key = rng::key(0, "pitch.disturbance");
        let mut a = Harness::of_kind("uniform_disturbance", "{ minimum: 1, maximum: 3 }").unwrap();
        let mut b = Harness::of_kind("uniform_disturbance", "{ minimum: 1, maximum: 3 }").unwrap();
        let xa = sample_hits(&mut a, key, 1.0, 100);
        assert_eq!(xa, sample_hits(&mut b, key, 1.0, 100));
        assert!(xa.iter().all(|x| (1.0..3.0).contains(x)));
        let xc = sample_hits(&mut b, rng::key(1, "pitch.disturbance"), 1.0, 100);
        assert!(xa.iter().zip(&xc).all(|(a, c)| a != c));
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        for (yaml, field) in [
            ("{ minimum: .nan }", "minimum"),
            ("{ maximum: .inf }", "maximum"),
            ("{ minimum: 1, maximum: 1 }", "maximum"),
            ("{ period: -1 }", "period"),
            ("{ width: 0 }", "width"),
        ] {
            let e = Harness::of_kind("uniform_disturbance", yaml).err().unwrap();
            assert_eq!(e.field, vec![PathSeg::Key(field.into())], "{yaml}");
        }
    }
}

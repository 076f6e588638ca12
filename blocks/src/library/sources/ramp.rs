//! The `ramp` block: `y = initial + slope·max(0, t − start)`.

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, SampleTime, State};
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks ramp`) share one text.
macro_rules! doc {
    () => {
        r#"Holds an initial value, then rises (or falls) linearly from a start time.

```text
y = initial + slope · max(0, t − start)      (every element, width `width`)
```

| port | dir | width | meaning          |
|------|-----|-------|------------------|
| y    | out | width | the ramp signal  |

Feedthrough: none (no inputs). Sample time: continuous (or the diagram's `sample_time`)."#
    };
}

#[doc = doc!()]
pub struct Ramp {
    spec: BlockSpec,
    slope: f64,
    start: f64,
    initial: f64,
}

/// Registry entry of `ramp`.
pub const KIND: KindInfo = KindInfo::of::<Ramp>("ramp", doc!());

crate::block_params! {
    /// Parameters of [`Ramp`].
    pub struct RampParams {
        /// Rate of change of y after `start` (output units per second).
        slope: f64 = 1.0; "1/s",
        /// Time the ramp starts.
        start: f64 = 0.0; "s",
        /// Output up to `start`.
        initial: f64 = 0.0; "",
        /// Width of y (every element takes the same value).
        width: usize = 1; "",
    }
}

impl FromParams for Ramp {
    type Params = RampParams;

    fn from_params(p: RampParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let slope = check::finite("slope", p.slope)?;
        let start = check::finite("start", p.start)?;
        let initial = check::finite("initial", p.initial)?;
        let width = check::width("width", p.width)?;
        let spec = BlockSpec::new()
            .output("y", width)
            .sample_time(cx.sample_time_or(SampleTime::Continuous));
        Ok(Ramp {
            spec,
            slope,
            start,
            initial,
        })
    }
}

impl Block for Ramp {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, cx: &Context, _x: &State, _u: &Inputs, y: &mut Outputs) {
        let v = self.initial + self.slope * (cx.t - self.start).max(0.0);
        y.port(0).fill(v);
    }
}

#[cfg(test)]
mod tests {
    use crate::harness::Harness;
    use crate::params::PathSeg;
    use approx::assert_relative_eq;

    #[test]
    fn ports_and_no_inputs() {
        let h = Harness::of_kind("ramp", "{ width: 3 }").unwrap();
        assert!(h.spec().inputs().is_empty());
        assert_eq!(h.spec().outputs().len(), 1);
        assert_eq!(h.spec().outputs()[0].name, "y");
        assert_eq!(h.spec().outputs()[0].width, 3);
        assert_eq!(h.spec().n_continuous() + h.spec().n_discrete(), 0);
    }

    #[test]
    fn holds_then_ramps() {
        let mut h =
            Harness::of_kind("ramp", "{ slope: -2, start: 1.5, initial: 4, width: 2 }").unwrap();
        h.set_time(1.0);
        assert_eq!(h.output("y"), vec![4.0, 4.0]);
        h.set_time(1.5);
        assert_eq!(h.output("y"), vec![4.0, 4.0]);
        // 4 − 2·(2.75 − 1.5) = 1.5
        h.set_time(2.75);
        let y = h.output("y");
        assert_relative_eq!(y[0], 1.5);
        assert_relative_eq!(y[1], 1.5);
    }

    #[test]
    fn defaults_are_the_unit_ramp_from_zero() {
        let mut h = Harness::of_kind("ramp", "").unwrap();
        h.set_time(0.3);
        assert_relative_eq!(h.output("y")[0], 0.3);
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        for (yaml, field) in [
            ("{ slope: .inf }", "slope"),
            ("{ start: .nan }", "start"),
            ("{ initial: -.inf }", "initial"),
            ("{ width: 0 }", "width"),
        ] {
            let e = Harness::of_kind("ramp", yaml).err().unwrap();
            assert_eq!(e.field, vec![PathSeg::Key(field.into())], "{yaml}");
        }
    }
}

//! The `dead_zone` block: zero inside `[start, end]`, shifted input outside.

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, SampleTime, State};
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks dead_zone`) share one text.
macro_rules! doc {
    () => {
        r#"Outputs zero inside a band and the input shifted by the band edge outside it.

```text
y = u − start   for u < start
y = 0           for start <= u <= end
y = u − end     for u > end            (element-wise; NaN stays NaN)
```

| port | dir | width | meaning     |
|------|-----|-------|-------------|
| u    | in  | width | input       |
| y    | out | width | output      |

Feedthrough: u -> y. Sample time: continuous (or the diagram's `sample_time`)."#
    };
}

#[doc = doc!()]
pub struct DeadZone {
    spec: BlockSpec,
    start: f64,
    end: f64,
}

/// Registry entry of `dead_zone`.
pub const KIND: KindInfo = KindInfo::of::<DeadZone>("dead_zone", doc!());

crate::block_params! {
    /// Parameters of [`DeadZone`].
    pub struct DeadZoneParams {
        /// Lower edge of the band.
        start: f64 = -0.5; "",
        /// Upper edge of the band; must be >= `start`.
        end: f64 = 0.5; "",
        /// Width of u and y.
        width: usize = 1; "",
    }
}

impl FromParams for DeadZone {
    type Params = DeadZoneParams;

    fn from_params(p: DeadZoneParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let start = check::finite("start", p.start)?;
        let end = check::finite("end", p.end)?;
        let width = check::width("width", p.width)?;
        if start > end {
            return Err(ParamError::new(
                "end",
                format!("must be >= start, got start = {start} and end = {end}"),
            ));
        }
        let spec = BlockSpec::new()
            .input("u", width)
            .output("y", width)
            .feedthrough("u", "y")
            .sample_time(cx.sample_time_or(SampleTime::Continuous));
        Ok(DeadZone { spec, start, end })
    }
}

impl Block for DeadZone {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, _cx: &Context, _x: &State, u: &Inputs, y: &mut Outputs) {
        let (start, end) = (self.start, self.end);
        y.port(0).iter_mut().zip(u.port(0)).for_each(|(y, &u)| {
            *y = if u >= start && u <= end {
                0.0
            } else if u > end {
                u - end
            } else {
                // u < start, or NaN (which propagates).
                u - start
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use crate::harness::Harness;
    use crate::params::PathSeg;
    use approx::assert_relative_eq;

    #[test]
    fn ports_and_feedthrough() {
        let h = Harness::of_kind("dead_zone", "{ width: 2 }").unwrap();
        assert_eq!(h.spec().inputs().len(), 1);
        assert_eq!(h.spec().inputs()[0].width, 2);
        assert_eq!(h.spec().outputs().len(), 1);
        assert_eq!(h.spec().outputs()[0].width, 2);
        assert!(h.feedthrough("u", "y"));
        assert_eq!(h.spec().n_continuous() + h.spec().n_discrete(), 0);
    }

    #[test]
    fn zero_inside_shifted_outside() {
        let mut h = Harness::of_kind("dead_zone", "{ start: -1, end: 0.5, width: 6 }").unwrap();
        h.set_input("u", &[-3.0, -1.0, 0.0, 0.5, 2.25, f64::NAN]);
        let y = h.output("y");
        assert_relative_eq!(y[0], -2.0);
        assert_eq!(&y[1..4], &[0.0, 0.0, 0.0]);
        assert_relative_eq!(y[4], 1.75);
        assert!(y[5].is_nan());
    }

    #[test]
    fn defaults_are_a_symmetric_half_band() {
        let mut h = Harness::of_kind("dead_zone", "").unwrap();
        h.set_input("u", &[0.8]);
        assert_relative_eq!(h.output("y")[0], 0.3, epsilon = 1e-12);
        h.set_input("u", &[-0.8]);
        assert_relative_eq!(h.output("y")[0], -0.3, epsilon = 1e-12);
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        let e = Harness::of_kind("dead_zone", "{ start: 1, end: -1 }")
            .err()
            .unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("end".into())]);
        assert!(e.message.contains("start = 1"), "{}", e.message);
        assert!(e.message.contains("end = -1"), "{}", e.message);
        let e = Harness::of_kind("dead_zone", "{ start: .nan }")
            .err()
            .unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("start".into())]);
        let e = Harness::of_kind("dead_zone", "{ end: .inf }")
            .err()
            .unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("end".into())]);
        let e = Harness::of_kind("dead_zone", "{ width: 0 }").err().unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("width".into())]);
    }
}

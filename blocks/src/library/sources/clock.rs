//! The `clock` block: `t` = simulated time.

use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, SampleTime, State};
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks clock`) share one text.
macro_rules! doc {
    () => {
        r#"Outputs the simulated time.

```text
t = simulated time in seconds (k·dt at major steps, the stage time inside a solver step)
```

| port | dir | width | meaning             |
|------|-----|-------|---------------------|
| t    | out | 1     | simulated time (s)  |

Feedthrough: none (no inputs). Sample time: continuous (or the diagram's `sample_time`)."#
    };
}

#[doc = doc!()]
pub struct Clock {
    spec: BlockSpec,
}

/// Registry entry of `clock`.
pub const KIND: KindInfo = KindInfo::of::<Clock>("clock", doc!());

crate::block_params! {
    /// Parameters of [`Clock`]: none.
    pub struct ClockParams {}
}

impl FromParams for Clock {
    type Params = ClockParams;

    fn from_params(_p: ClockParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let spec = BlockSpec::new()
            .output_with("t", 1, &[], "s")
            .sample_time(cx.sample_time_or(SampleTime::Continuous));
        Ok(Clock { spec })
    }
}

impl Block for Clock {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, cx: &Context, _x: &State, _u: &Inputs, y: &mut Outputs) {
        y.set(0, cx.t);
    }
}

#[cfg(test)]
mod tests {
    use crate::harness::Harness;

    #[test]
    fn ports_and_no_inputs() {
        let h = Harness::of_kind("clock", "").unwrap();
        assert!(h.spec().inputs().is_empty());
        assert_eq!(h.spec().outputs().len(), 1);
        let t = &h.spec().outputs()[0];
        assert_eq!((t.name.as_str(), t.width, t.unit.as_str()), ("t", 1, "s"));
        assert_eq!(t.labels().collect::<Vec<_>>(), vec!["t"]);
        assert_eq!(h.spec().n_continuous() + h.spec().n_discrete(), 0);
    }

    #[test]
    fn outputs_the_time() {
        let mut h = Harness::of_kind("clock", "{}").unwrap();
        assert_eq!(h.output("t"), vec![0.0]);
        h.set_time(2.625);
        assert_eq!(h.output("t"), vec![2.625]);
        h.step(0.125);
        assert_eq!(h.output("t"), vec![2.75]);
    }

    #[test]
    fn rejects_any_parameter() {
        let e = Harness::of_kind("clock", "{ width: 2 }").err().unwrap();
        assert!(e.message.contains("unknown field `width`"), "{}", e.message);
    }
}

//! The `zero_order_hold` block: samples its input at each hit and holds it.

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, State};
use crate::library::discrete::discrete_only;
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks zero_order_hold`) share one text.
macro_rules! doc {
    () => {
        r#"Samples its input at each sample hit and holds the value until the next hit.

```text
y(t) = u(t_k)     for t_k ≤ t < t_k+1      (t_k the sample hits)
```

| port | dir | width   | meaning        |
|------|-----|---------|----------------|
| u    | in  | `width` | input          |
| y    | out | `width` | sampled input  |

The block has no state: it computes `y = u` at its hits, and the simulator holds a
discrete block's outputs between hits.

Feedthrough: u -> y (at a hit, y is the input at that instant). Sample time: the
diagram's `sample_time`, else the base step dt."#
    };
}

#[doc = doc!()]
pub struct ZeroOrderHold {
    spec: BlockSpec,
}

/// Registry entry of `zero_order_hold`.
pub const KIND: KindInfo = KindInfo::of::<ZeroOrderHold>("zero_order_hold", doc!());

crate::block_params! {
    /// Parameters of [`ZeroOrderHold`].
    pub struct ZeroOrderHoldParams {
        /// Width of u and y.
        width: usize = 1; "",
    }
}

impl FromParams for ZeroOrderHold {
    type Params = ZeroOrderHoldParams;

    fn from_params(p: ZeroOrderHoldParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let st = discrete_only(cx, "zero_order_hold")?;
        let width = check::width("width", p.width)?;
        let spec = BlockSpec::new()
            .input("u", width)
            .output("y", width)
            .feedthrough("u", "y")
            .sample_time(st);
        Ok(ZeroOrderHold { spec })
    }
}

impl Block for ZeroOrderHold {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, _cx: &Context, _x: &State, u: &Inputs, y: &mut Outputs) {
        y.port(0).copy_from_slice(u.port(0));
    }
}

#[cfg(test)]
mod tests {
    use crate::contract::SampleTime;
    use crate::harness::Harness;
    use crate::params::{BuildContext, PathSeg};

    #[test]
    fn ports_feedthrough_and_no_state() {
        let h = Harness::of_kind("zero_order_hold", "{ width: 3 }").unwrap();
        assert_eq!(h.spec().inputs()[0].width, 3);
        assert_eq!(h.spec().outputs()[0].width, 3);
        assert!(h.feedthrough("u", "y"));
        assert_eq!(h.spec().n_continuous() + h.spec().n_discrete(), 0);
        assert_eq!(h.spec().sample(), SampleTime::BaseRate);
    }

    #[test]
    fn output_is_the_input_at_a_hit() {
        let mut h = Harness::of_kind("zero_order_hold", "{ width: 2 }").unwrap();
        h.set_input("u", &[1.5, -2.0]);
        assert_eq!(h.output("y"), vec![1.5, -2.0]);
        h.set_input("u", &[0.0, 9.0]);
        assert_eq!(h.output("y"), vec![0.0, 9.0]);
    }

    #[test]
    fn uses_the_diagram_sample_time() {
        let st = SampleTime::Discrete {
            period: 0.05,
            offset: 0.01,
        };
        let cx = BuildContext {
            sample_time: Some(st),
            ..BuildContext::default()
        };
        let h = Harness::of_kind_with("zero_order_hold", "", &cx).unwrap();
        assert_eq!(h.spec().sample(), st);
    }

    #[test]
    fn rejects_bad_parameters() {
        let e = Harness::of_kind("zero_order_hold", "{ width: 0 }")
            .err()
            .unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("width".into())]);
        let e = Harness::of_kind("zero_order_hold", "{ x0: 1 }")
            .err()
            .unwrap();
        assert!(e.message.contains("unknown field `x0`"), "{}", e.message);
        let cx = BuildContext {
            sample_time: Some(SampleTime::Continuous),
            ..BuildContext::default()
        };
        let e = Harness::of_kind_with("zero_order_hold", "", &cx)
            .err()
            .unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("sample_time".into())]);
        assert!(e.message.contains("discrete"), "{}", e.message);
    }
}

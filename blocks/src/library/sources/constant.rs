//! The `constant` block: `y = value`.

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, SampleTime, State};
use crate::library::values::ScalarOrVector;
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks constant`) share one text.
macro_rules! doc {
    () => {
        r#"Outputs a constant number or vector.

```text
y = value        (width 1 for a number, n for a list of n numbers)
```

| port | dir | width | meaning            |
|------|-----|-------|--------------------|
| y    | out | n     | the constant value |

Feedthrough: none (no inputs). Sample time: continuous (or the diagram's `sample_time`)."#
    };
}

#[doc = doc!()]
pub struct Constant {
    spec: BlockSpec,
    value: Vec<f64>,
}

/// Registry entry of `constant`.
pub const KIND: KindInfo = KindInfo::of::<Constant>("constant", doc!());

crate::block_params! {
    /// Parameters of [`Constant`].
    pub struct ConstantParams {
        /// The value: a number, or a list of numbers for a vector output.
        value: ScalarOrVector = ScalarOrVector::Scalar(1.0); "",
    }
}

impl FromParams for Constant {
    type Params = ConstantParams;

    fn from_params(p: ConstantParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let value = match &p.value {
            ScalarOrVector::Scalar(v) => vec![check::finite("value", *v)?],
            ScalarOrVector::Vector(v) => {
                if v.is_empty() {
                    return Err(ParamError::new("value", "must have at least one element"));
                }
                check::all_finite("value", v)?;
                v.clone()
            }
        };
        let spec = BlockSpec::new()
            .output("y", value.len())
            .time_invariant()
            .sample_time(cx.sample_time_or(SampleTime::Continuous));
        Ok(Constant { spec, value })
    }
}

impl Block for Constant {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, _cx: &Context, _x: &State, _u: &Inputs, y: &mut Outputs) {
        y.port(0).copy_from_slice(&self.value);
    }
}

#[cfg(test)]
mod tests {
    use crate::contract::SampleTime;
    use crate::harness::Harness;
    use crate::params::{BuildContext, PathSeg};

    #[test]
    fn ports_and_no_inputs() {
        let h = Harness::of_kind("constant", "{ value: [1, 2, 3] }").unwrap();
        assert!(h.spec().inputs().is_empty());
        assert_eq!(h.spec().outputs().len(), 1);
        assert_eq!(h.spec().outputs()[0].name, "y");
        assert_eq!(h.spec().outputs()[0].width, 3);
        assert_eq!(h.spec().n_continuous() + h.spec().n_discrete(), 0);
        let h = Harness::of_kind("constant", "{ value: 4 }").unwrap();
        assert_eq!(h.spec().outputs()[0].width, 1);
        assert_eq!(h.spec().sample(), SampleTime::Continuous);
    }

    #[test]
    fn outputs_the_value_at_any_time() {
        let mut h = Harness::of_kind("constant", "{ value: [1.5, -2, 0] }").unwrap();
        assert_eq!(h.output("y"), vec![1.5, -2.0, 0.0]);
        h.set_time(123.4);
        assert_eq!(h.output("y"), vec![1.5, -2.0, 0.0]);
        let mut h = Harness::of_kind("constant", "").unwrap();
        assert_eq!(h.output("y"), vec![1.0]);
    }

    #[test]
    fn takes_the_diagram_sample_time() {
        let st = SampleTime::Discrete {
            period: 0.01,
            offset: 0.0,
        };
        let cx = BuildContext {
            sample_time: Some(st),
            ..BuildContext::default()
        };
        let h = Harness::of_kind_with("constant", "{ value: 2 }", &cx).unwrap();
        assert_eq!(h.spec().sample(), st);
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        let e = Harness::of_kind("constant", "{ value: [] }").err().unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("value".into())]);
        let e = Harness::of_kind("constant", "{ value: [1, .inf] }")
            .err()
            .unwrap();
        assert_eq!(
            e.field,
            vec![PathSeg::Key("value".into()), PathSeg::Index(1)]
        );
        let e = Harness::of_kind("constant", "{ value: .nan }")
            .err()
            .unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("value".into())]);
        let e = Harness::of_kind("constant", "{ value: [1, x] }")
            .err()
            .unwrap();
        assert_eq!(
            e.field,
            vec![PathSeg::Key("value".into()), PathSeg::Index(1)]
        );
        let e = Harness::of_kind("constant", "{ width: 2 }").err().unwrap();
        assert!(e.message.contains("unknown field `width`"), "{}", e.message);
    }
}

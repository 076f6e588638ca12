//! The `select` block: picks elements of its input by index.

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, SampleTime, State};
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks select`) share one text.
macro_rules! doc {
    () => {
        r#"Picks elements of its input by 0-based index, in any order, repeats allowed.

```text
y[j] = u[indices[j]]      (j = 0 … len(indices) − 1)
```

| port | dir | width         | meaning               |
|------|-----|---------------|-----------------------|
| u    | in  | width         | input                 |
| y    | out | len(indices)  | the selected elements |

Feedthrough: u -> y. Sample time: continuous (or the diagram's `sample_time`)."#
    };
}

#[doc = doc!()]
pub struct Select {
    spec: BlockSpec,
    indices: Vec<usize>,
}

/// Registry entry of `select`.
pub const KIND: KindInfo = KindInfo::of::<Select>("select", doc!());

crate::block_params! {
    /// Parameters of [`Select`].
    pub struct SelectParams {
        /// 0-based indices into u of the elements to output, in output order.
        indices: Vec<usize> = vec![0]; "",
        /// Width of u.
        width: usize = 1; "",
    }
}

impl FromParams for Select {
    type Params = SelectParams;

    fn from_params(p: SelectParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let width = check::width("width", p.width)?;
        if p.indices.is_empty() {
            return Err(ParamError::new(
                "indices",
                "must list at least one index, e.g. [0]",
            ));
        }
        if let Some(i) = p.indices.iter().position(|&k| k >= width) {
            return Err(ParamError::at_index(
                "indices",
                i,
                format!(
                    "index {} is out of range: u has width {width}, so valid indices are 0..={}",
                    p.indices[i],
                    width - 1
                ),
            ));
        }
        let spec = BlockSpec::new()
            .input("u", width)
            .output("y", p.indices.len())
            .feedthrough("u", "y")
            .time_invariant()
            .sample_time(cx.sample_time_or(SampleTime::Continuous));
        Ok(Select {
            spec,
            indices: p.indices,
        })
    }
}

impl Block for Select {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, _cx: &Context, _x: &State, u: &Inputs, y: &mut Outputs) {
        let u = u.port(0);
        y.port(0)
            .iter_mut()
            .zip(&self.indices)
            .for_each(|(y, &k)| *y = u[k]);
    }
}

#[cfg(test)]
mod tests {
    use crate::harness::Harness;
    use crate::params::PathSeg;

    #[test]
    fn ports_and_feedthrough() {
        let h = Harness::of_kind("select", "{ indices: [2, 0], width: 4 }").unwrap();
        assert_eq!(h.spec().inputs().len(), 1);
        assert_eq!(h.spec().inputs()[0].width, 4);
        assert_eq!(h.spec().outputs().len(), 1);
        assert_eq!(h.spec().outputs()[0].width, 2);
        assert!(h.feedthrough("u", "y"));
        assert_eq!(h.spec().n_continuous() + h.spec().n_discrete(), 0);
    }

    #[test]
    fn picks_by_index_in_order_with_repeats() {
        let mut h = Harness::of_kind("select", "{ indices: [3, 0, 3, 1], width: 4 }").unwrap();
        h.set_input("u", &[10.0, 11.0, 12.0, 13.0]);
        assert_eq!(h.output("y"), vec![13.0, 10.0, 13.0, 11.0]);
        let mut h = Harness::of_kind("select", "").unwrap();
        h.set_input("u", &[-4.0]);
        assert_eq!(h.output("y"), vec![-4.0]);
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        let e = Harness::of_kind("select", "{ indices: [0, 1, 3], width: 3 }")
            .err()
            .unwrap();
        assert_eq!(
            e.field,
            vec![PathSeg::Key("indices".into()), PathSeg::Index(2)]
        );
        assert!(e.message.contains("0..=2"), "{}", e.message);
        let e = Harness::of_kind("select", "{ indices: [] }").err().unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("indices".into())]);
        let e = Harness::of_kind("select", "{ indices: [0], width: 0 }")
            .err()
            .unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("width".into())]);
    }
}

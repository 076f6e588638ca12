//! The `mux` block: concatenates its inputs into one vector.

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, SampleTime, State};
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks mux`) share one text.
macro_rules! doc {
    () => {
        r#"Concatenates its inputs, in order, into one vector.

```text
y = [u1; u2; …; uN]      (ui has widths[i−1] elements; y has their sum)
```

| port        | dir | width       | meaning                |
|-------------|-----|-------------|------------------------|
| u1 … uN     | in  | widths[i−1] | the pieces, in order   |
| y           | out | sum(widths) | the concatenation      |

Feedthrough: every ui -> y. Sample time: continuous (or the diagram's `sample_time`)."#
    };
}

#[doc = doc!()]
pub struct Mux {
    spec: BlockSpec,
}

/// Registry entry of `mux`.
pub const KIND: KindInfo = KindInfo::of::<Mux>("mux", doc!());

crate::block_params! {
    /// Parameters of [`Mux`].
    pub struct MuxParams {
        /// Width of each input, in order; the number of entries is the number of inputs.
        widths: Vec<usize> = vec![1, 1]; "",
    }
}

impl FromParams for Mux {
    type Params = MuxParams;

    fn from_params(p: MuxParams, cx: &BuildContext) -> Result<Self, ParamError> {
        check::concatenated_widths("widths", &p.widths, "input", "y")?;
        let mut spec = BlockSpec::new();
        for (i, &w) in p.widths.iter().enumerate() {
            spec = spec.input(&format!("u{}", i + 1), w);
        }
        let spec = spec
            .output("y", p.widths.iter().sum())
            .feedthrough_all()
            .time_invariant()
            .sample_time(cx.sample_time_or(SampleTime::Continuous));
        Ok(Mux { spec })
    }
}

impl Block for Mux {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, _cx: &Context, _x: &State, u: &Inputs, y: &mut Outputs) {
        // The inputs are stored concatenated in port order: exactly y.
        y.port(0).copy_from_slice(u.all());
    }
}

#[cfg(test)]
mod tests {
    use crate::harness::Harness;
    use crate::params::PathSeg;

    #[test]
    fn ports_and_feedthrough() {
        let h = Harness::of_kind("mux", "{ widths: [2, 1, 3] }").unwrap();
        let ins: Vec<_> = h
            .spec()
            .inputs()
            .iter()
            .map(|p| (p.name.as_str(), p.width))
            .collect();
        assert_eq!(ins, [("u1", 2), ("u2", 1), ("u3", 3)]);
        assert_eq!(h.spec().outputs().len(), 1);
        assert_eq!(h.spec().outputs()[0].width, 6);
        for u in ["u1", "u2", "u3"] {
            assert!(h.feedthrough(u, "y"), "{u} -> y");
        }
        assert_eq!(h.spec().n_continuous() + h.spec().n_discrete(), 0);
        let h = Harness::of_kind("mux", "").unwrap();
        assert_eq!(h.spec().inputs().len(), 2);
        assert_eq!(h.spec().outputs()[0].width, 2);
    }

    #[test]
    fn concatenates_in_order() {
        let mut h = Harness::of_kind("mux", "{ widths: [2, 1, 3] }").unwrap();
        h.set_input("u1", &[1.0, 2.0])
            .set_input("u2", &[3.0])
            .set_input("u3", &[4.0, 5.0, 6.0]);
        assert_eq!(h.output("y"), vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        h.set_input("u2", &[-9.0]);
        assert_eq!(h.output("y"), vec![1.0, 2.0, -9.0, 4.0, 5.0, 6.0]);
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        let e = Harness::of_kind("mux", "{ widths: [1, 0, 2] }")
            .err()
            .unwrap();
        assert_eq!(
            e.field,
            vec![PathSeg::Key("widths".into()), PathSeg::Index(1)]
        );
        let e = Harness::of_kind("mux", "{ widths: [] }").err().unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("widths".into())]);
        let e = Harness::of_kind("mux", "{ widths: [1, -2] }")
            .err()
            .unwrap();
        assert_eq!(
            e.field,
            vec![PathSeg::Key("widths".into()), PathSeg::Index(1)]
        );
    }
}

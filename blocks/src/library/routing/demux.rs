//! The `demux` block: splits one vector into consecutive pieces.

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, SampleTime, State};
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks demux`) share one text.
macro_rules! doc {
    () => {
        r#"Splits its input, in order, into consecutive pieces.

```text
[y1; y2; …; yN] = u      (yi has widths[i−1] elements; u has their sum)
```

| port        | dir | width       | meaning              |
|-------------|-----|-------------|----------------------|
| u           | in  | sum(widths) | the whole vector     |
| y1 … yN     | out | widths[i−1] | the pieces, in order |

Feedthrough: u -> every yi. Sample time: continuous (or the diagram's `sample_time`)."#
    };
}

#[doc = doc!()]
pub struct Demux {
    spec: BlockSpec,
}

/// Registry entry of `demux`.
pub const KIND: KindInfo = KindInfo::of::<Demux>("demux", doc!());

crate::block_params! {
    /// Parameters of [`Demux`].
    pub struct DemuxParams {
        /// Width of each output, in order; the number of entries is the number of outputs.
        widths: Vec<usize> = vec![1, 1]; "",
    }
}

impl FromParams for Demux {
    type Params = DemuxParams;

    fn from_params(p: DemuxParams, cx: &BuildContext) -> Result<Self, ParamError> {
        check::concatenated_widths("widths", &p.widths, "output", "u")?;
        let mut spec = BlockSpec::new().input("u", p.widths.iter().sum());
        for (i, &w) in p.widths.iter().enumerate() {
            spec = spec.output(&format!("y{}", i + 1), w);
        }
        let spec = spec
            .feedthrough_all()
            .time_invariant()
            .sample_time(cx.sample_time_or(SampleTime::Continuous));
        Ok(Demux { spec })
    }
}

impl Block for Demux {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, _cx: &Context, _x: &State, u: &Inputs, y: &mut Outputs) {
        // The outputs are stored concatenated in port order: exactly u.
        y.all().copy_from_slice(u.port(0));
    }
}

#[cfg(test)]
mod tests {
    use crate::harness::Harness;
    use crate::params::PathSeg;

    #[test]
    fn ports_and_feedthrough() {
        let h = Harness::of_kind("demux", "{ widths: [1, 3, 2] }").unwrap();
        assert_eq!(h.spec().inputs().len(), 1);
        assert_eq!(h.spec().inputs()[0].width, 6);
        let outs: Vec<_> = h
            .spec()
            .outputs()
            .iter()
            .map(|p| (p.name.as_str(), p.width))
            .collect();
        assert_eq!(outs, [("y1", 1), ("y2", 3), ("y3", 2)]);
        for y in ["y1", "y2", "y3"] {
            assert!(h.feedthrough("u", y), "u -> {y}");
        }
        assert_eq!(h.spec().n_continuous() + h.spec().n_discrete(), 0);
        let h = Harness::of_kind("demux", "").unwrap();
        assert_eq!(h.spec().inputs()[0].width, 2);
        assert!(h.feedthrough("u", "y1") && h.feedthrough("u", "y2"));
    }

    #[test]
    fn splits_in_order() {
        let mut h = Harness::of_kind("demux", "{ widths: [1, 3, 2] }").unwrap();
        h.set_input("u", &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(h.output("y1"), vec![1.0]);
        assert_eq!(h.output("y2"), vec![2.0, 3.0, 4.0]);
        assert_eq!(h.output("y3"), vec![5.0, 6.0]);
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        let e = Harness::of_kind("demux", "{ widths: [2, 2, 0] }")
            .err()
            .unwrap();
        assert_eq!(
            e.field,
            vec![PathSeg::Key("widths".into()), PathSeg::Index(2)]
        );
        let e = Harness::of_kind("demux", "{ widths: [] }").err().unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("widths".into())]);
    }
}

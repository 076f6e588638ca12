//! The `product` block: `y = u1 ∘ u2 ∘ … ∘ uN` with `∘` multiply or divide.

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, SampleTime, State};
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks product`) share one text.
macro_rules! doc {
    () => {
        r#"Multiplies and divides its inputs element-wise, one operator per input.

```text
y = 1 ∘1 u1 ∘2 u2 … ∘N uN      (∘i = × for '*', ÷ for '/'; N = length of `ops`)
"*/" gives u1 / u2, "/" gives 1 / u1. Division by zero gives ±inf (or NaN for 0/0).
```

| port        | dir | width | meaning                 |
|-------------|-----|-------|-------------------------|
| u1 … uN     | in  | width | factors, in `ops` order |
| y           | out | width | product                 |

Feedthrough: every ui -> y. Sample time: continuous (or the diagram's `sample_time`)."#
    };
}

#[doc = doc!()]
pub struct Product {
    spec: BlockSpec,
    /// `true` where the input divides.
    divide: Vec<bool>,
}

/// Registry entry of `product`.
pub const KIND: KindInfo = KindInfo::of::<Product>("product", doc!());

crate::block_params! {
    /// Parameters of [`Product`].
    pub struct ProductParams {
        /// One character per input, `*` to multiply by it or `/` to divide by it, e.g. `"*/"`.
        ops: String = String::from("**"); "",
        /// Width of every input and of y.
        width: usize = 1; "",
    }
}

impl FromParams for Product {
    type Params = ProductParams;

    fn from_params(p: ProductParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let width = check::width("width", p.width)?;
        if p.ops.is_empty() {
            return Err(ParamError::new(
                "ops",
                "must have at least one operator (`*` or `/`), e.g. \"**\"",
            ));
        }
        let divide = p
            .ops
            .chars()
            .enumerate()
            .map(|(i, c)| match c {
                '*' => Ok(false),
                '/' => Ok(true),
                c => Err(ParamError::new(
                    "ops",
                    format!(
                        "character {i} (0-based) of {:?} is `{c}`; only `*` and `/` are allowed",
                        p.ops
                    ),
                )),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut spec = BlockSpec::new();
        for i in 1..=divide.len() {
            spec = spec.input(&format!("u{i}"), width);
        }
        let spec = spec
            .output("y", width)
            .feedthrough_all()
            .sample_time(cx.sample_time_or(SampleTime::Continuous));
        Ok(Product { spec, divide })
    }
}

impl Block for Product {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, _cx: &Context, _x: &State, u: &Inputs, y: &mut Outputs) {
        let y = y.port(0);
        y.fill(1.0);
        for (i, &divide) in self.divide.iter().enumerate() {
            let ui = u.port(i);
            if divide {
                y.iter_mut().zip(ui).for_each(|(y, u)| *y /= u);
            } else {
                y.iter_mut().zip(ui).for_each(|(y, u)| *y *= u);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::harness::Harness;
    use crate::params::PathSeg;
    use approx::assert_relative_eq;

    #[test]
    fn ports_and_feedthrough() {
        let h = Harness::of_kind("product", "{ ops: '*/*', width: 3 }").unwrap();
        let names: Vec<_> = h.spec().inputs().iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["u1", "u2", "u3"]);
        assert!(h.spec().inputs().iter().all(|p| p.width == 3));
        assert_eq!(h.spec().outputs().len(), 1);
        assert_eq!(h.spec().outputs()[0].width, 3);
        for u in ["u1", "u2", "u3"] {
            assert!(h.feedthrough(u, "y"), "{u} -> y");
        }
        assert_eq!(h.spec().n_continuous() + h.spec().n_discrete(), 0);
        let h = Harness::of_kind("product", "").unwrap();
        assert_eq!(h.spec().inputs().len(), 2);
    }

    #[test]
    fn multiplies_and_divides_element_wise() {
        let mut h = Harness::of_kind("product", "{ ops: '*/*', width: 2 }").unwrap();
        h.set_input("u1", &[3.0, -2.0])
            .set_input("u2", &[4.0, 0.5])
            .set_input("u3", &[2.0, 5.0]);
        let y = h.output("y");
        assert_relative_eq!(y[0], 1.5);
        assert_relative_eq!(y[1], -20.0);
    }

    #[test]
    fn leading_divide_is_a_reciprocal_and_zero_gives_inf() {
        let mut h = Harness::of_kind("product", "{ ops: '/', width: 2 }").unwrap();
        h.set_input("u1", &[4.0, 0.0]);
        let y = h.output("y");
        assert_relative_eq!(y[0], 0.25);
        assert_eq!(y[1], f64::INFINITY);
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        let e = Harness::of_kind("product", "{ ops: '*+' }").err().unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("ops".into())]);
        assert!(e.message.contains("character 1"), "{}", e.message);
        assert!(e.message.contains("`+`"), "{}", e.message);
        let e = Harness::of_kind("product", "{ ops: '' }").err().unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("ops".into())]);
        let e = Harness::of_kind("product", "{ width: 0 }").err().unwrap();
        assert_eq!(e.field, vec![PathSeg::Key("width".into())]);
    }
}

//! The `relay` block: an on/off switch with hysteresis.

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, State};
use crate::library::shared::discrete_only;
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks relay`) share one text.
macro_rules! doc {
    () => {
        r#"Switches element-wise between two values with hysteresis: on at `on_point`, off at `off_point`.

```text
on[k] = true        if u[k] ≥ on_point
        false       else if u[k] ≤ off_point
        on[k−1]     otherwise                 on[−1] = initial_on
y[k]  = on_value if on[k] else off_value
```

| port | dir | width   | meaning       |
|------|-----|---------|---------------|
| u    | in  | `width` | input         |
| y    | out | `width` | relay output  |

`on_point ≥ off_point`; between them the relay keeps its state. The on/off memory is
the discrete state (1 on, 0 off per element), updated at every sample hit with the state
of that hit. The output is computed at the hits from the input at that instant and held
by the simulator in between: the solver's stages see the held value, and an input
crossing a switching point between two hits switches the relay at the next hit. A NaN
input keeps the state.

Feedthrough: u -> y. Sample time: the diagram's `sample_time`, else the base step dt."#
    };
}

#[doc = doc!()]
pub struct Relay {
    spec: BlockSpec,
    on_point: f64,
    off_point: f64,
    on_value: f64,
    off_value: f64,
    initial_on: bool,
}

/// Registry entry of `relay`.
pub const KIND: KindInfo = KindInfo::of::<Relay>("relay", doc!());

crate::block_params! {
    /// Parameters of [`Relay`].
    pub struct RelayParams {
        /// The input at and above which the relay switches on.
        on_point: f64 = 0.5; "",
        /// The input at and below which the relay switches off (<= on_point).
        off_point: f64 = -0.5; "",
        /// Output while on.
        on_value: f64 = 1.0; "",
        /// Output while off.
        off_value: f64 = 0.0; "",
        /// Whether the relay starts on.
        initial_on: bool = false; "",
        /// Width of u and y.
        width: usize = 1; "",
    }
}

impl FromParams for Relay {
    type Params = RelayParams;

    fn from_params(p: RelayParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let st = discrete_only(cx, "relay")?;
        let on_point = check::finite("on_point", p.on_point)?;
        let off_point = check::finite("off_point", p.off_point)?;
        if off_point > on_point {
            return Err(ParamError::new(
                "off_point",
                format!(
                    "must be <= on_point, got off_point = {off_point} and on_point = {on_point}"
                ),
            ));
        }
        let on_value = check::finite("on_value", p.on_value)?;
        let off_value = check::finite("off_value", p.off_value)?;
        let width = check::width("width", p.width)?;
        let spec = BlockSpec::new()
            .input("u", width)
            .output("y", width)
            .feedthrough("u", "y")
            .discrete_states(width)
            .sample_time(st);
        Ok(Relay {
            spec,
            on_point,
            off_point,
            on_value,
            off_value,
            initial_on: p.initial_on,
        })
    }
}

impl Relay {
    /// The state after seeing `u` in state `was_on`.
    #[inline]
    fn on(&self, was_on: f64, u: f64) -> bool {
        if u >= self.on_point {
            true
        } else if u <= self.off_point {
            false
        } else {
            was_on != 0.0
        }
    }
}

impl Block for Relay {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    fn initial_state(&self, _xc: &mut [f64], xd: &mut [f64]) {
        xd.fill(if self.initial_on { 1.0 } else { 0.0 });
    }

    #[inline]
    fn outputs(&self, _cx: &Context, x: &State, u: &Inputs, y: &mut Outputs) {
        for ((y, &m), &u) in y.port(0).iter_mut().zip(x.xd).zip(u.port(0)) {
            *y = if self.on(m, u) {
                self.on_value
            } else {
                self.off_value
            };
        }
    }

    fn update(&self, _cx: &Context, x: &State, u: &Inputs, xd_next: &mut [f64]) {
        for ((next, &m), &u) in xd_next.iter_mut().zip(x.xd).zip(u.port(0)) {
            *next = if self.on(m, u) { 1.0 } else { 0.0 };
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::contract::SampleTime;
    use crate::harness::Harness;
    use crate::params::{BuildContext, PathSeg};

    #[test]
    fn ports_state_and_feedthrough() {
        let h = Harness::of_kind("relay", "{ width: 2, initial_on: true }").unwrap();
        assert_eq!(h.spec().inputs()[0].width, 2);
        assert_eq!(h.spec().outputs()[0].width, 2);
        assert_eq!(h.spec().n_discrete(), 2);
        assert_eq!(h.discrete_state(), &[1.0, 1.0]);
        assert!(h.feedthrough("u", "y"));
        assert_eq!(h.spec().sample(), SampleTime::BaseRate);
    }

    #[test]
    fn hysteresis_over_a_triangle() {
        let mut h = Harness::of_kind(
            "relay",
            "{ on_point: 1, off_point: -1, on_value: 5, off_value: -5 }",
        )
        .unwrap();
        // (input, expected output): off until 1, on until -1, off until 1 again.
        let path = [
            (0.0, -5.0),
            (0.99, -5.0),
            (1.0, 5.0),
            (2.0, 5.0),
            (0.0, 5.0),
            (-0.99, 5.0),
            (f64::NAN, 5.0),
            (-1.0, -5.0),
            (-2.0, -5.0),
            (0.5, -5.0),
            (1.5, 5.0),
        ];
        for (k, (u, y)) in path.into_iter().enumerate() {
            h.set_input("u", &[u]);
            assert_eq!(h.output("y"), vec![y], "step {k}, u = {u}");
            h.step(0.001);
        }
    }

    #[test]
    fn elements_switch_independently_and_equal_points_favour_on() {
        let mut h = Harness::of_kind(
            "relay",
            "{ on_point: 0, off_point: 0, width: 3, initial_on: true }",
        )
        .unwrap();
        h.set_input("u", &[-1.0, 0.0, 1.0]);
        assert_eq!(h.output("y"), vec![0.0, 1.0, 1.0]);
        assert_eq!(h.update(), &[0.0, 1.0, 1.0]);
        h.set_input("u", &[0.0, 0.0, -1e-9]);
        assert_eq!(h.output("y"), vec![1.0, 1.0, 0.0]);
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        let err = |p: &str| Harness::of_kind("relay", p).err().unwrap();
        let key = |k: &str| vec![PathSeg::Key(k.into())];
        let e = err("{ on_point: 0, off_point: 1 }");
        assert_eq!(e.field, key("off_point"));
        assert!(e.message.contains("on_point = 0"), "{}", e.message);
        for field in ["on_point", "off_point", "on_value", "off_value"] {
            assert_eq!(err(&format!("{{ {field}: .nan }}")).field, key(field));
        }
        assert_eq!(err("{ on_point: .inf }").field, key("on_point"));
        assert_eq!(err("{ width: 0 }").field, key("width"));
        assert!(err("{ initial_on: 2 }").message.contains("invalid type"));
        let cx = BuildContext {
            sample_time: Some(SampleTime::Continuous),
            ..BuildContext::default()
        };
        let e = Harness::of_kind_with("relay", "", &cx).err().unwrap();
        assert_eq!(e.field, key("sample_time"));
    }
}

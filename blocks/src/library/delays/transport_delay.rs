//! The `transport_delay` block: `y(t) = u(t − delay)`.

use crate::check;
use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, State};
use crate::library::delays::{snap, History, MAX_SAMPLES};
use crate::library::shared::{broadcast, discrete_only, sample_period};
use crate::library::values::ScalarOrVector;
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

// The doc lives in a local macro so the struct's rustdoc and the registry entry
// (`ferrolink blocks transport_delay`) share one text.
macro_rules! doc {
    () => {
        r#"Delays its input by a fixed time, interpolating linearly between stored samples.

```text
y(t_k) = initial                      for t_k < delay
y(t_k) = u(t_k − delay)               for t_k ≥ delay

with delay = (n + f)·h, n whole, 0 ≤ f < 1, h the sample period:
u(t_k − delay) = (1 − f)·u[k − n] + f·u[k − n − 1]
```

| port | dir | width   | meaning            |
|------|-----|---------|--------------------|
| u    | in  | `width` | input              |
| y    | out | `width` | input `delay` ago  |

The block is discrete, like Simulink's Transport Delay run at a fixed step: the past
inputs are kept in a ring buffer in the discrete state (`delay/h` + 2 samples, sized once
at construction), appended at every sample hit. At each hit t_k the output is the
buffer interpolated at t_k − delay, exact when the delay is a whole number of periods;
between hits (the solver's stages) the simulator holds it, so continuous blocks
downstream see the delayed signal sampled and held, and the input is only sampled at
the hits. `initial` is a number (repeated `width` times) or a list; a list of n elements
with `width` left at its default 1 sets the width to n. A delay longer than 10 million
samples (buffer × width) is refused.

Feedthrough: none when delay ≥ h (the output reads only the buffer, so the block breaks
an algebraic loop); u -> y when delay < h (y interpolates toward the current input).
Sample time: the diagram's `sample_time`, else the base step dt (h is that period)."#
    };
}

#[doc = doc!()]
pub struct TransportDelay {
    spec: BlockSpec,
    history: History,
    /// The delay in sample periods, `n + f`.
    periods: f64,
    n: usize,
    f: f64,
    initial: Vec<f64>,
}

/// Registry entry of `transport_delay`.
pub const KIND: KindInfo = KindInfo::of::<TransportDelay>("transport_delay", doc!());

crate::block_params! {
    /// Parameters of [`TransportDelay`].
    pub struct TransportDelayParams {
        /// The delay (> 0).
        delay: f64 = 1.0; "s",
        /// Output until `delay` has passed: a number (every element) or a list.
        initial: ScalarOrVector = ScalarOrVector::Scalar(0.0); "",
        /// Width of u and y; at 1 a list `initial` sets it.
        width: usize = 1; "",
    }
}

impl FromParams for TransportDelay {
    type Params = TransportDelayParams;

    fn from_params(p: TransportDelayParams, cx: &BuildContext) -> Result<Self, ParamError> {
        let st = discrete_only(cx, "transport_delay")?;
        let h = sample_period(st, cx.dt).expect("a discrete sample time has a period");
        let delay = check::positive("delay", p.delay)?;
        let width = check::at_least_one("width", p.width)?;
        let initial = broadcast("initial", &p.initial, width)?;
        let width = initial.len();
        let periods = snap(delay / h);
        if periods > MAX_SAMPLES as f64 {
            return Err(ParamError::new(
                "delay",
                format!(
                    "{delay} s is {periods:.0} sample periods of {h} s, more than the \
                     {MAX_SAMPLES} samples a delay may keep; shorten the delay or give the \
                     block a longer sample_time"
                ),
            ));
        }
        let n = periods.floor() as usize;
        let f = periods - n as f64;
        let history = History::new("delay", width, n + 2, h)?;
        let mut spec = BlockSpec::new()
            .input("u", width)
            .output("y", width)
            .discrete_states(history.len())
            .sample_time(st);
        if n == 0 {
            spec = spec.feedthrough("u", "y");
        }
        Ok(TransportDelay {
            spec,
            history,
            periods,
            n,
            f,
            initial,
        })
    }
}

impl Block for TransportDelay {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    #[inline]
    fn outputs(&self, _cx: &Context, x: &State, u: &Inputs, y: &mut Outputs) {
        let y = y.port(0);
        // Fewer samples than the delay: t_k − delay is before the first hit.
        if (self.history.stored(x.xd) as f64) < self.periods {
            y.copy_from_slice(&self.initial);
        } else {
            // With n ≥ 1 `interpolate` does not read u (no feedthrough declared).
            self.history.interpolate(x.xd, u.port(0), self.n, self.f, y);
        }
    }

    fn update(&self, _cx: &Context, _x: &State, u: &Inputs, xd_next: &mut [f64]) {
        self.history.push(xd_next, u.port(0));
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;

    use crate::contract::SampleTime;
    use crate::harness::Harness;
    use crate::params::{BuildContext, PathSeg};

    fn dt(dt: f64) -> BuildContext {
        BuildContext {
            dt,
            ..BuildContext::default()
        }
    }

    /// Drives `h` with `u(t)` at steps of `dt`, returning (t, y) at every step.
    fn run(h: &mut Harness, dt: f64, steps: usize, u: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        (0..steps)
            .map(|k| {
                let t = k as f64 * dt;
                h.set_input("u", &[u(t)]);
                let y = h.output("y")[0];
                h.step(dt);
                (t, y)
            })
            .collect()
    }

    #[test]
    fn ports_state_and_feedthrough_follow_the_delay() {
        let h = Harness::of_kind("transport_delay", "{ delay: 0.01, width: 3 }").unwrap();
        assert_eq!(h.spec().inputs()[0].width, 3);
        assert_eq!(h.spec().outputs()[0].width, 3);
        // 10 samples + 2 slots of 3, and the two counters.
        assert_eq!(h.spec().n_discrete(), 2 + 3 * 12);
        assert_eq!(h.spec().n_continuous(), 0);
        assert_eq!(h.spec().sample(), SampleTime::BaseRate);
        assert!(!h.feedthrough("u", "y"));
        // Exactly one step: still only the buffer.
        let h = Harness::of_kind("transport_delay", "{ delay: 0.001 }").unwrap();
        assert!(!h.feedthrough("u", "y"));
        // Less than one step: the current input is interpolated in.
        let h = Harness::of_kind("transport_delay", "{ delay: 0.0004 }").unwrap();
        assert!(h.feedthrough("u", "y"));
    }

    #[test]
    fn a_ramp_is_delayed_exactly_at_the_steps() {
        let mut h = Harness::of_kind_with(
            "transport_delay",
            "{ delay: 0.003, initial: -1 }",
            &dt(0.001),
        )
        .unwrap();
        let ys = run(&mut h, 0.001, 50, |t| 10.0 * t);
        for (k, &(t, y)) in ys.iter().enumerate() {
            if k < 3 {
                assert_eq!(y, -1.0, "initial at step {k}");
            } else {
                // The stored sample of step k − 3, bit for bit.
                assert_eq!(y, 10.0 * ((k - 3) as f64 * 0.001), "at t = {t}");
            }
        }
    }

    #[test]
    fn between_samples_it_interpolates_linearly() {
        // 2.5 steps: the mean of the samples 2 and 3 steps ago; exact on a ramp.
        let mut h =
            Harness::of_kind_with("transport_delay", "{ delay: 0.0025 }", &dt(0.001)).unwrap();
        let ys = run(&mut h, 0.001, 40, |t| 4.0 * t + 1.0);
        assert_eq!(ys[2].1, 0.0, "t = 0.002 < delay: initial");
        for &(t, y) in &ys[3..] {
            assert_relative_eq!(y, 4.0 * (t - 0.0025) + 1.0, epsilon = 1e-12);
        }
        // A sine: within the interpolation error (ω·h)²/8 of the delayed sine.
        let (w, delay, step) = (2.0 * std::f64::consts::PI, 0.1234, 1e-3);
        let mut h = Harness::of_kind_with(
            "transport_delay",
            &format!("{{ delay: {delay} }}"),
            &dt(step),
        )
        .unwrap();
        let ys = run(&mut h, step, 2000, |t| (w * t).sin());
        let bound = (w * step).powi(2) / 8.0 + 1e-12;
        for &(t, y) in &ys {
            if t < delay {
                assert_eq!(y, 0.0);
            } else {
                let err = (y - (w * (t - delay)).sin()).abs();
                assert!(err <= bound, "t = {t}: error {err} > {bound}");
            }
        }
    }

    #[test]
    fn a_delay_under_one_step_reads_the_current_input() {
        let mut h = Harness::of_kind_with(
            "transport_delay",
            "{ delay: 0.0004, initial: [7, 8] }",
            &dt(0.001),
        )
        .unwrap();
        assert_eq!(h.spec().inputs()[0].width, 2);
        h.set_input("u", &[1.0, 2.0]);
        assert_eq!(h.output("y"), vec![7.0, 8.0], "t = 0 < delay");
        h.step(0.001);
        h.set_input("u", &[3.0, 6.0]);
        // 0.6·u(now) + 0.4·u(previous step).
        let y = h.output("y");
        assert_relative_eq!(y[0], 0.6 * 3.0 + 0.4 * 1.0, epsilon = 1e-12);
        assert_relative_eq!(y[1], 0.6 * 6.0 + 0.4 * 2.0, epsilon = 1e-12);
    }

    #[test]
    fn without_feedthrough_the_current_input_is_not_read() {
        let mut h = Harness::of_kind("transport_delay", "{ delay: 0.002 }").unwrap();
        for k in 0..4 {
            h.set_input("u", &[k as f64]);
            h.step(0.001);
        }
        h.set_input("u", &[f64::NAN]);
        assert_eq!(h.output("y"), vec![2.0]);
    }

    #[test]
    fn the_diagram_sample_time_sets_the_buffer_period() {
        let cx = BuildContext {
            sample_time: Some(SampleTime::Discrete {
                period: 0.01,
                offset: 0.0,
            }),
            ..dt(0.001)
        };
        let mut h = Harness::of_kind_with("transport_delay", "{ delay: 0.05 }", &cx).unwrap();
        assert_eq!(h.spec().n_discrete(), 2 + 7);
        // Updates at hits only (every 10 steps): after 10 hits, y is the 5th-last one.
        for k in 0..100 {
            h.set_input("u", &[k as f64]);
            h.step(0.001);
        }
        assert_eq!(h.output("y"), vec![50.0]);
    }

    #[test]
    fn rejects_bad_parameters_by_field() {
        let err = |p: &str| Harness::of_kind("transport_delay", p).err().unwrap();
        let key = |k: &str| vec![PathSeg::Key(k.into())];
        for bad in ["0", "-1", ".nan", ".inf"] {
            assert_eq!(err(&format!("{{ delay: {bad} }}")).field, key("delay"));
        }
        let e = err("{ delay: 100000 }");
        assert_eq!(e.field, key("delay"));
        assert!(e.message.contains("10000000"), "{}", e.message);
        // Long but allowed per element, too much for the width.
        let e = err("{ delay: 5000, width: 3 }");
        assert_eq!(e.field, key("delay"));
        assert_eq!(err("{ width: 0 }").field, key("width"));
        assert_eq!(err("{ initial: [1, 2], width: 3 }").field, key("initial"));
        assert_eq!(
            err("{ initial: [1, .nan] }").field,
            vec![PathSeg::Key("initial".into()), PathSeg::Index(1)]
        );
        assert!(err("{ delay_s: 1 }").message.contains("unknown field"));
        let cx = BuildContext {
            sample_time: Some(SampleTime::Continuous),
            ..BuildContext::default()
        };
        let e = Harness::of_kind_with("transport_delay", "", &cx)
            .err()
            .unwrap();
        assert_eq!(e.field, key("sample_time"));
    }
}

//! Kinds with state: continuous and discrete linear systems, delays, the `pid` and
//! the `ode`, all stable; an output feeds through only where the kind says so.

use super::super::diagram::{list, num, rows, Block, Bound, Sim};
use super::super::draw::Draw;
use super::{coef, initial, positive, sampled, width};

/// A `integrator` with random parameters.
pub fn integrator(d: &mut Draw, sim: &Sim) -> Block {
    let w = width(d);
    let (x0, most) = initial(d, w);
    Block::new("integrator")
        .param("x0", x0)
        .input("u", w)
        .output("y", w, Bound::Lin(most, sim.stop()))
}

/// A `first_order_lag` with random parameters.
pub fn first_order_lag(d: &mut Draw, _sim: &Sim) -> Block {
    let (tau, k, x0) = (d.grid(0.125, 0.125, 8), coef(d), coef(d));
    Block::new("first_order_lag")
        .param("tau", num(tau))
        .param("gain", num(k))
        .param("x0", num(x0))
        .input("u", 1)
        .output("y", 1, Bound::Lin(x0.abs(), k.abs()))
}

/// A `transfer_function` with random parameters.
pub fn transfer_function(d: &mut Draw, _sim: &Sim) -> Block {
    let b = Block::new("transfer_function").input("u", 1);
    match d.pick(3) {
        // k / (τs + 1): the L1 norm of its impulse response is |k|.
        0 => {
            let (k, tau) = (coef(d), d.grid(0.125, 0.125, 8));
            b.param("num", list(&[k]))
                .param("den", list(&[tau, 1.0]))
                .output("y", 1, Bound::Lin(0.0, k.abs()))
        }
        // w² / (s² + 2ζw s + w²), ζ ≥ 0.5: the L1 norm of the impulse response is
        // below 3.
        1 => {
            let (w, z) = (d.grid(1.0, 1.0, 4), d.grid(0.5, 0.25, 5));
            b.param("num", list(&[w * w]))
                .param("den", list(&[1.0, 2.0 * z * w, w * w]))
                .output("y", 1, Bound::Lin(0.0, 3.0))
        }
        // (a s + c) / (s + p) = a + (c - a p)/(s + p): feeds through unless a = 0
        // (a leading zero of `num` is dropped).
        _ => {
            let (a, c, p) = (coef(d), coef(d), positive(d));
            b.param("num", list(&[a, c]))
                .param("den", list(&[1.0, p]))
                .output("y", 1, Bound::Lin(0.0, a.abs() + (c - a * p).abs() / p))
                .through_if(a != 0.0)
        }
    }
}

/// A `state_space` with random parameters.
pub fn state_space(d: &mut Draw, _sim: &Sim) -> Block {
    // Upper triangular A with negative diagonal: stable, any coupling.
    let (a1, a2, c12) = (-positive(d), -positive(d), coef(d));
    let m = 1 + d.pick(2);
    let p = 1 + d.pick(2);
    let bm: Vec<Vec<f64>> = (0..2).map(|_| (0..m).map(|_| coef(d)).collect()).collect();
    let cm: Vec<Vec<f64>> = (0..p).map(|_| vec![coef(d), coef(d)]).collect();
    let feeds = d.one_in(2);
    let dm: Vec<Vec<f64>> = (0..p)
        .map(|_| (0..m).map(|_| if feeds { coef(d) } else { 0.0 }).collect())
        .collect();
    let x0 = [coef(d), coef(d)];
    let r = |v: &[Vec<f64>]| {
        let rs: Vec<&[f64]> = v.iter().map(Vec::as_slice).collect();
        rows(&rs)
    };
    let abs = |v: &[Vec<f64>]| v.iter().flatten().map(|x| x.abs()).sum::<f64>();
    // |x| ≤ |x0|·(1 + |c12|/amin) + |B|·u·(1 + |c12|/amin)/amin, summed coarsely.
    let amin = a1.abs().min(a2.abs());
    let grow = 1.0 + c12.abs() / amin;
    let (cs, ds) = (abs(&cm), abs(&dm));
    let bound = Bound::Lin(
        cs * grow * (x0[0].abs() + x0[1].abs()),
        cs * grow * abs(&bm) / amin + ds,
    );
    let b = Block::new("state_space")
        .param("A", rows(&[&[a1, c12], &[0.0, a2]]))
        .param("B", r(&bm))
        .param("C", r(&cm))
        .param("D", r(&dm))
        .param("x0", list(&x0))
        .input("u", m)
        .output("y", p, bound);
    b.through_if(dm.iter().flatten().any(|&x| x != 0.0))
}

/// A `pid` with random parameters.
pub fn pid(d: &mut Draw, _sim: &Sim) -> Block {
    let (kp, ki, kd, limit) = (
        d.grid(0.0, 0.5, 5),
        d.grid(0.0, 0.5, 5),
        d.grid(0.0, 0.05, 3),
        positive(d),
    );
    let b = Block::new("pid")
        .param("kp", num(kp))
        .param("ki", num(ki))
        .param("kd", num(kd))
        .param("tf", num(0.0625))
        .param("u_min", num(-limit))
        .param("u_max", num(limit))
        .input("e", 1)
        .output("u", 1, Bound::At(limit));
    // Pure integral action reads only the state.
    b.through_if(kp != 0.0 || kd != 0.0)
}

/// A `unit_delay` with random parameters.
pub fn unit_delay(d: &mut Draw, sim: &Sim) -> Block {
    let w = width(d);
    let (x0, most) = initial(d, w);
    let b = Block::new("unit_delay")
        .param("x0", x0)
        .input("u", w)
        .output("y", w, Bound::Lin(most, 1.0));
    sampled(b, d, sim)
}

/// A `discrete_transfer_function` with random parameters.
pub fn discrete_transfer_function(d: &mut Draw, sim: &Sim) -> Block {
    let (pole, b1) = (d.grid(-0.75, 0.25, 7), coef(d));
    let gain = 1.0 / (1.0 - pole.abs());
    let b = Block::new("discrete_transfer_function")
        .param("den", list(&[1.0, 0.0 - pole]))
        .input("u", 1);
    let b = if d.one_in(2) {
        // (b0 z + b1)/(z - p) = b0 + (b1 + p·b0)/(z - p): feeds through unless
        // b0 = 0 (dropped as a leading zero).
        let b0 = coef(d);
        b.param("num", list(&[b0, b1]))
            .output(
                "y",
                1,
                Bound::Lin(0.0, b0.abs() + (b1 + pole * b0).abs() * gain),
            )
            .through_if(b0 != 0.0)
    } else {
        b.param("num", list(&[b1]))
            .output("y", 1, Bound::Lin(0.0, b1.abs() * gain))
    };
    sampled(b, d, sim)
}

/// A `discrete_state_space` with random parameters.
pub fn discrete_state_space(d: &mut Draw, sim: &Sim) -> Block {
    let (a, bb, c, x0) = (d.grid(-0.75, 0.25, 7), coef(d), coef(d), coef(d));
    let dd = if d.one_in(2) { coef(d) } else { 0.0 };
    let gain = 1.0 / (1.0 - a.abs());
    let b = Block::new("discrete_state_space")
        .param("A", rows(&[&[a]]))
        .param("B", rows(&[&[bb]]))
        .param("C", rows(&[&[c]]))
        .param("D", rows(&[&[dd]]))
        .param("x0", list(&[x0]))
        .input("u", 1)
        .output(
            "y",
            1,
            Bound::Lin((c * x0).abs(), (c * bb).abs() * gain + dd.abs()),
        );
    let b = b.through_if(dd != 0.0);
    sampled(b, d, sim)
}

/// A `transport_delay` with random parameters.
pub fn transport_delay(d: &mut Draw, sim: &Sim) -> Block {
    // In half steps: 1 is under a step (feeds through), the others are not.
    let half = [1, 2, 5, 40][d.pick(4)];
    let init = coef(d);
    let delay = num((sim.dt_us * half) as f64 / 2e6);
    Block::new("transport_delay")
        .param("delay", delay)
        .param("initial", num(init))
        .input("u", 1)
        .output("y", 1, Bound::Lin(init.abs(), 1.0))
        .through_if(half < 2)
}

/// A `variable_delay` with random parameters.
pub fn variable_delay(d: &mut Draw, sim: &Sim) -> Block {
    let max = sim.steps_s([1, 5, 20][d.pick(3)]);
    let init = coef(d);
    Block::new("variable_delay")
        .param("max_delay", max)
        .param("initial", num(init))
        .input("u", 1)
        .input("tau", 1)
        .output("y", 1, Bound::Lin(init.abs(), 1.0))
        .through_all()
}

/// A `ode` with random parameters.
pub fn ode(d: &mut Draw, _sim: &Sim) -> Block {
    let (a, k, c, x0) = (positive(d), coef(d), coef(d), coef(d));
    let consts = format!("{{ a: {}, k: {}, c: {} }}", num(a), num(k), num(c));
    let b = Block::new("ode")
        .param("constants", consts)
        .param("inputs", "{ u: 1 }")
        .input("u", 1);
    // x' = -a x + k u: |x| ≤ |x0| + |k|/a · u.
    let lag = Bound::Lin(x0.abs(), k.abs() / a);
    match d.pick(3) {
        0 => b
            .param("states", format!("{{ x: {} }}", num(x0)))
            .param("derivatives", "{ x: \"-a*x + k*u\" }")
            .param("outputs", "{ y: \"x\" }")
            .output("y", 1, lag),
        // A second output reading the input: only it feeds through.
        1 => b
            .param("states", format!("{{ x: {} }}", num(x0)))
            .param("derivatives", "{ x: \"-a*x + k*u\" }")
            .param("outputs", "{ y: \"x\", z: \"x + c*u\" }")
            .output("y", 1, lag)
            .output("z", 1, Bound::Lin(x0.abs(), k.abs() / a + c.abs()))
            .through(0, 1),
        // x'' = a²(u - x) - a x': a damped oscillator (ζ = 0.5, overshoot 16 %),
        // bounded by a few times its input and initial state.
        _ => b
            .param("states", format!("{{ x: {}, v: 0 }}", num(x0)))
            .param("derivatives", "{ x: \"v\", v: \"a^2*(u - x) - a*v\" }")
            .param("outputs", "{ y: \"x\", v: \"v\" }")
            .output("y", 1, Bound::Lin(3.0 * x0.abs(), 3.0))
            .output("v", 1, Bound::Lin(3.0 * a * x0.abs(), 3.0 * a)),
    }
}

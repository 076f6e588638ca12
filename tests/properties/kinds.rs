//! The pool of block kinds the generator draws from: each entry makes one block of its
//! kind with random, valid parameters, and declares its ports, its feedthrough (as
//! `ferrolink blocks KIND` documents it) and a bound on its outputs.
//!
//! Parameters are chosen so that every block is stable on its own (poles in the left
//! half plane, inside the unit circle) and produces no NaN (no division, no `ln` or
//! `sqrt` of a signal); the wiring bounds what flows between blocks.

mod dynamics;
mod functions;
mod sources;

use dynamics::*;
use functions::*;
use sources::*;

use super::diagram::{list, num, Block, Sim};
use super::draw::Draw;

/// Makes one block of a kind.
pub type Make = fn(&mut Draw, &Sim) -> Block;

/// Kinds without inputs.
pub const SOURCES: [Make; 8] = [
    constant,
    sine,
    step,
    ramp,
    clock,
    gaussian_disturbance,
    uniform_disturbance,
    band_limited_noise,
];

/// Kinds with inputs. `gain` comes first: it is what a shrunk gene makes, and it always
/// feeds through.
pub const BODY: [Make; 27] = [
    gain,
    sum,
    product,
    saturation,
    dead_zone,
    sign,
    integrator,
    first_order_lag,
    transfer_function,
    state_space,
    pid,
    unit_delay,
    zero_order_hold,
    discrete_transfer_function,
    discrete_state_space,
    transport_delay,
    variable_delay,
    relay,
    quantizer,
    rate_limiter,
    switch,
    lookup_table,
    mux,
    demux,
    select,
    expression,
    ode,
];

/// A sample time for a block that may run at one: mostly none, else a period of 1 to 5
/// base steps, sometimes with an offset of whole steps.
pub fn sampled(b: Block, d: &mut Draw, sim: &Sim) -> Block {
    let (choice, period, offset) = (d.pick(4), 1 + d.pick(5) as u64, d.pick(5) as u64);
    let sample_time = match choice {
        2 => Some(sim.steps_s(period)),
        3 if period > 1 => Some(format!(
            "{{ period: {}, offset: {} }}",
            sim.steps_s(period),
            sim.steps_s(1 + offset % (period - 1))
        )),
        _ => None,
    };
    Block { sample_time, ..b }
}

/// A value in [-2, 2] in steps of 1/4.
pub fn coef(d: &mut Draw) -> f64 {
    d.grid(-2.0, 0.25, 17)
}

/// A value in [0.25, 2] in steps of 1/4.
pub fn positive(d: &mut Draw) -> f64 {
    d.grid(0.25, 0.25, 8)
}

/// A width of 1 or, once in three, 2.
pub fn width(d: &mut Draw) -> usize {
    if d.one_in(3) {
        2
    } else {
        1
    }
}

/// `x0` for a block of width `w`: a number, or a list for width 2.
pub fn initial(d: &mut Draw, w: usize) -> (String, f64) {
    let xs: Vec<f64> = (0..w).map(|_| coef(d)).collect();
    let most = xs.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if w == 1 {
        (num(xs[0]), most)
    } else {
        (list(&xs), most)
    }
}

/// A block that feeds through from some input to some output: a kind from the body
/// pool, or a gain when the kind drawn does not.
pub fn feedthrough(d: &mut Draw, sim: &Sim) -> Block {
    let b = BODY[d.pick(BODY.len())](d, sim);
    if b.through.is_empty() {
        gain(d, sim)
    } else {
        b
    }
}

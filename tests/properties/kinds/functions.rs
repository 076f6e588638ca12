//! Functions of the inputs at the same instant, all feeding through (the relay, rate
//! limiter and hold keep a discrete memory or a held value besides).

use super::super::diagram::{list, num, rows, Block, Bound, Sim};
use super::super::draw::Draw;
use super::{coef, positive, sampled, width};

/// A `gain` with random parameters.
pub fn gain(d: &mut Draw, sim: &Sim) -> Block {
    let b = match d.pick(4) {
        // A 1×2 or 2×2 matrix gain.
        3 => {
            let (m, r) = ([coef(d), coef(d)], [coef(d), coef(d)]);
            let two = d.one_in(2);
            let k = if two { rows(&[&m, &r]) } else { rows(&[&m]) };
            let most = (m[0].abs() + m[1].abs()).max(r[0].abs() + r[1].abs());
            Block::new("gain").param("k", k).input("u", 2).output(
                "y",
                if two { 2 } else { 1 },
                Bound::Lin(0.0, most),
            )
        }
        _ => {
            let (k, w) = (coef(d), width(d));
            Block::new("gain")
                .param("k", num(k))
                .param("width", w.to_string())
                .input("u", w)
                .output("y", w, Bound::Lin(0.0, k.abs()))
        }
    };
    sampled(b.through_all(), d, sim)
}

/// A `sum` with random parameters.
pub fn sum(d: &mut Draw, sim: &Sim) -> Block {
    let (n, w) = (2 + d.pick(2), width(d));
    let signs: String = (0..n)
        .map(|_| if d.one_in(3) { '-' } else { '+' })
        .collect();
    let mut b = Block::new("sum")
        .param("signs", format!("\"{signs}\""))
        .param("width", w.to_string());
    for i in 1..=n {
        b = b.input(&format!("u{i}"), w);
    }
    let b = b.output("y", w, Bound::Lin(0.0, n as f64)).through_all();
    sampled(b, d, sim)
}

/// A `product` with random parameters.
pub fn product(d: &mut Draw, sim: &Sim) -> Block {
    let n = 2 + d.pick(2);
    let mut b = Block::new("product").param("ops", format!("\"{}\"", "*".repeat(n)));
    for i in 1..=n {
        b = b.input(&format!("u{i}"), 1);
    }
    let b = b.output("y", 1, Bound::Pow(1.0, n as i32)).through_all();
    sampled(b, d, sim)
}

/// A `saturation` with random parameters.
pub fn saturation(d: &mut Draw, sim: &Sim) -> Block {
    let (lo, hi) = (-positive(d), positive(d));
    let b = Block::new("saturation")
        .param("lower", num(lo))
        .param("upper", num(hi))
        .input("u", 1)
        .output("y", 1, Bound::At(hi.max(-lo)))
        .through_all();
    sampled(b, d, sim)
}

/// A `dead_zone` with random parameters.
pub fn dead_zone(d: &mut Draw, sim: &Sim) -> Block {
    // `0.0 - x`, not `-x`: no `-0.0` in the file.
    let (start, end) = (0.0 - d.grid(0.0, 0.25, 4), d.grid(0.0, 0.25, 4));
    let b = Block::new("dead_zone")
        .param("start", num(start))
        .param("end", num(end))
        .input("u", 1)
        .output("y", 1, Bound::Lin(0.0, 1.0))
        .through_all();
    sampled(b, d, sim)
}

/// A `sign` with random parameters.
pub fn sign(d: &mut Draw, sim: &Sim) -> Block {
    let b = Block::new("sign")
        .input("u", 1)
        .output("y", 1, Bound::At(1.0))
        .through_all();
    sampled(b, d, sim)
}

/// A `relay` with random parameters.
pub fn relay(d: &mut Draw, sim: &Sim) -> Block {
    let (on, off, von, voff) = (
        d.grid(0.0, 0.25, 4),
        0.0 - d.grid(0.0, 0.25, 4),
        coef(d),
        coef(d),
    );
    let b = Block::new("relay")
        .param("on_point", num(on))
        .param("off_point", num(off))
        .param("on_value", num(von))
        .param("off_value", num(voff))
        .input("u", 1)
        .output("y", 1, Bound::At(von.abs().max(voff.abs())))
        .through_all();
    sampled(b, d, sim)
}

/// A `quantizer` with random parameters.
pub fn quantizer(d: &mut Draw, sim: &Sim) -> Block {
    let q = d.grid(0.125, 0.125, 4);
    let b = Block::new("quantizer")
        .param("interval", num(q))
        .input("u", 1)
        .output("y", 1, Bound::Lin(q, 1.0))
        .through_all();
    sampled(b, d, sim)
}

/// A `rate_limiter` with random parameters.
pub fn rate_limiter(d: &mut Draw, sim: &Sim) -> Block {
    let (rise, fall, init) = (d.grid(0.5, 0.5, 8), -d.grid(0.5, 0.5, 8), coef(d));
    let b = Block::new("rate_limiter")
        .param("rising", num(rise))
        .param("falling", num(fall))
        .param("initial", num(init))
        .input("u", 1)
        .output("y", 1, Bound::Lin(init.abs(), 1.0))
        .through_all();
    sampled(b, d, sim)
}

/// A `switch` with random parameters.
pub fn switch(d: &mut Draw, sim: &Sim) -> Block {
    let criterion = ["ge", "gt", "ne0"][d.pick(3)];
    let threshold = coef(d);
    let b = Block::new("switch")
        .param("criterion", criterion)
        .param("threshold", num(threshold))
        .input("u1", 1)
        .input("c", 1)
        .input("u2", 1)
        .output("y", 1, Bound::Lin(0.0, 1.0))
        .through_all();
    sampled(b, d, sim)
}

/// A `lookup_table` with random parameters.
pub fn lookup_table(d: &mut Draw, sim: &Sim) -> Block {
    let values = [coef(d), coef(d), coef(d)];
    let linear = d.one_in(2);
    let most = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    // Breakpoints -1, 0, 1: each segment's slope is at most 4.
    let bound = if linear {
        Bound::Lin(most + 4.0, 4.0)
    } else {
        Bound::At(most)
    };
    let b = Block::new("lookup_table")
        .param("breakpoints", list(&[-1.0, 0.0, 1.0]))
        .param("values", list(&values))
        .param("extrapolate", if linear { "linear" } else { "clip" })
        .input("u", 1)
        .output("y", 1, bound)
        .through_all();
    sampled(b, d, sim)
}

/// A `mux` with random parameters.
pub fn mux(d: &mut Draw, sim: &Sim) -> Block {
    let widths = [[1, 1], [1, 2], [2, 1]][d.pick(3)];
    let b = Block::new("mux")
        .param("widths", format!("[{}, {}]", widths[0], widths[1]))
        .input("u1", widths[0])
        .input("u2", widths[1])
        .output("y", widths[0] + widths[1], Bound::Lin(0.0, 1.0))
        .through_all();
    sampled(b, d, sim)
}

/// A `demux` with random parameters.
pub fn demux(d: &mut Draw, sim: &Sim) -> Block {
    let widths = [[1, 1], [1, 2], [2, 1]][d.pick(3)];
    let b = Block::new("demux")
        .param("widths", format!("[{}, {}]", widths[0], widths[1]))
        .input("u", widths[0] + widths[1])
        .output("y1", widths[0], Bound::Lin(0.0, 1.0))
        .output("y2", widths[1], Bound::Lin(0.0, 1.0))
        .through_all();
    sampled(b, d, sim)
}

/// A `select` with random parameters.
pub fn select(d: &mut Draw, sim: &Sim) -> Block {
    let w = 2 + d.pick(2);
    let n = 1 + d.pick(3);
    let idx: Vec<String> = (0..n).map(|_| d.pick(w).to_string()).collect();
    let b = Block::new("select")
        .param("width", w.to_string())
        .param("indices", format!("[{}]", idx.join(", ")))
        .input("u", w)
        .output("y", n, Bound::Lin(0.0, 1.0))
        .through_all();
    sampled(b, d, sim)
}

/// A `expression` with random parameters.
pub fn expression(d: &mut Draw, sim: &Sim) -> Block {
    let (k1, k2, c) = (coef(d), coef(d), positive(d));
    let consts = format!("{{ k1: {}, k2: {}, c: {} }}", num(k1), num(k2), num(c));
    let b = Block::new("expression").param("constants", consts);
    let b = match d.pick(5) {
        0 => b
            .param("inputs", "{ a: 1, b: 1 }")
            .param("outputs", "{ y: \"k1*a + k2*b\" }")
            .input("a", 1)
            .input("b", 1)
            .output("y", 1, Bound::Lin(0.0, k1.abs() + k2.abs()))
            .through_all(),
        1 => b
            .param("inputs", "{ a: 1, b: 1 }")
            .param("outputs", "{ y: \"sat(a*b, c)\" }")
            .input("a", 1)
            .input("b", 1)
            .output("y", 1, Bound::At(c))
            .through_all(),
        // Two outputs, `z` reading `a` only: feedthrough is per (input, output).
        2 => b
            .param("inputs", "{ a: 1, b: 1 }")
            .param("outputs", "{ y: \"if(a > c, b, -b)\", z: \"k1*sin(a)\" }")
            .input("a", 1)
            .input("b", 1)
            .output("y", 1, Bound::Lin(0.0, 1.0))
            .output("z", 1, Bound::At(k1.abs()))
            .through(0, 0)
            .through(1, 0)
            .through(0, 1),
        3 => b
            .param("inputs", "{ a: 1 }")
            .param("outputs", "{ y: \"abs(a) + k1*t\" }")
            .input("a", 1)
            .output("y", 1, Bound::Lin(k1.abs() * sim.stop(), 1.0))
            .through_all(),
        _ => b
            .param("inputs", "{ v: 2 }")
            .param(
                "outputs",
                "{ y: [\"v[0] + k2*v[1]\", \"max(v[0], v[1])\"] }",
            )
            .input("v", 2)
            .output("y", 2, Bound::Lin(0.0, 1.0 + k2.abs()))
            .through_all(),
    };
    sampled(b, d, sim)
}

/// A `zero_order_hold` with random parameters.
pub fn zero_order_hold(d: &mut Draw, sim: &Sim) -> Block {
    let b = Block::new("zero_order_hold")
        .input("u", 1)
        .output("y", 1, Bound::Lin(0.0, 1.0))
        .through_all();
    sampled(b, d, sim)
}

//! The bytecode and its evaluator: an accumulator machine over `f64`.
//!
//! The value being computed lives in a local (`acc`, a register); pending left operands
//! go on a fixed-size stack array on the Rust stack, sized at compile time. Leaves are
//! operands of the instructions (`MulI(3)`: `acc *= u[3]`), so `kp*e` is two
//! instructions and nothing is allocated or borrowed mutably.

use super::check::Fn1;
use super::parser::BinOp;

/// One instruction. `C` = a constant, `I` = an input element (offset into the
/// concatenated inputs), `S` = a state element, `T` = the time.
/// `Load*` overwrites the accumulator; `Push*` first pushes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Op {
    LoadC(f64),
    LoadI(u32),
    LoadS(u32),
    LoadT,
    PushC(f64),
    PushI(u32),
    PushS(u32),
    PushT,
    // The four arithmetic operators with a leaf right operand, spelled out so the
    // commonest instructions are one dispatch.
    AddC(f64),
    SubC(f64),
    MulC(f64),
    DivC(f64),
    AddI(u32),
    SubI(u32),
    MulI(u32),
    DivI(u32),
    AddS(u32),
    SubS(u32),
    MulS(u32),
    DivS(u32),
    /// Any operator with a leaf right operand.
    BinC(BinOp, f64),
    BinI(BinOp, u32),
    BinS(BinOp, u32),
    BinT(BinOp),
    /// `acc = pop() op acc`.
    Bin(BinOp),
    Neg,
    Un(Fn1),
    /// Jump to the target when `acc == 0` (the `if` condition, consumed).
    Jz(u32),
    /// Jump to the target.
    Jmp(u32),
}

/// `a op b`, the one definition used by the evaluator and by constant folding, so a
/// folded constant has the bits the unfolded program would compute.
#[inline(always)]
pub(crate) fn bin(op: BinOp, a: f64, b: f64) -> f64 {
    match op {
        BinOp::Add => a + b,
        BinOp::Sub => a - b,
        BinOp::Mul => a * b,
        BinOp::Div => a / b,
        BinOp::Pow => a.powf(b),
        BinOp::Lt => f64::from(u8::from(a < b)),
        BinOp::Le => f64::from(u8::from(a <= b)),
        BinOp::Gt => f64::from(u8::from(a > b)),
        BinOp::Ge => f64::from(u8::from(a >= b)),
        BinOp::Eq => f64::from(u8::from(a == b)),
        BinOp::Ne => f64::from(u8::from(a != b)),
        BinOp::Atan2 => a.atan2(b),
        BinOp::Hypot => a.hypot(b),
        BinOp::Min => a.min(b),
        BinOp::Max => a.max(b),
        BinOp::Lo => lo(a, b),
        BinOp::Hi => hi(a, b),
        BinOp::Sat => hi(lo(a, -b), b),
    }
}

// The two halves of `f64::clamp` (which panics on lo > hi or a NaN bound): the same
// result when the bounds are valid, NaN input kept.
#[inline(always)]
fn lo(a: f64, lo: f64) -> f64 {
    if a < lo {
        lo
    } else {
        a
    }
}

#[inline(always)]
fn hi(a: f64, hi: f64) -> f64 {
    if a > hi {
        hi
    } else {
        a
    }
}

/// `f(a)`, shared by the evaluator and constant folding.
#[inline(always)]
pub(crate) fn un(f: Fn1, a: f64) -> f64 {
    match f {
        Fn1::Neg => -a,
        Fn1::Square => a * a,
        Fn1::Cube => a * a * a,
        Fn1::Sin => a.sin(),
        Fn1::Cos => a.cos(),
        Fn1::Tan => a.tan(),
        Fn1::Asin => a.asin(),
        Fn1::Acos => a.acos(),
        Fn1::Atan => a.atan(),
        Fn1::Sinh => a.sinh(),
        Fn1::Cosh => a.cosh(),
        Fn1::Tanh => a.tanh(),
        Fn1::Exp => a.exp(),
        Fn1::Ln => a.ln(),
        Fn1::Log10 => a.log10(),
        Fn1::Sqrt => a.sqrt(),
        Fn1::Abs => a.abs(),
        Fn1::Sign => {
            if a > 0.0 {
                1.0
            } else if a < 0.0 {
                -1.0
            } else if a == 0.0 {
                0.0
            } else {
                a
            }
        }
        Fn1::Floor => a.floor(),
        Fn1::Ceil => a.ceil(),
        Fn1::Round => a.round(),
    }
}

/// Runs `ops` with a stack of `N` slots. The compiler guarantees the program never
/// holds more than `N` pending values and that every offset is within `u` and `x` of
/// the block it was compiled for.
#[inline(always)]
pub(crate) fn run<const N: usize>(ops: &[Op], u: &[f64], x: &[f64], t: f64) -> f64 {
    let mut stack = [0.0f64; N];
    let mut sp = 0usize;
    let mut acc = 0.0f64;
    let mut pc = 0usize;
    macro_rules! push {
        ($v:expr) => {{
            stack[sp] = acc;
            sp += 1;
            acc = $v;
        }};
    }
    while let Some(&op) = ops.get(pc) {
        pc += 1;
        match op {
            Op::LoadC(c) => acc = c,
            Op::LoadI(i) => acc = u[i as usize],
            Op::LoadS(i) => acc = x[i as usize],
            Op::LoadT => acc = t,
            Op::PushC(c) => push!(c),
            Op::PushI(i) => push!(u[i as usize]),
            Op::PushS(i) => push!(x[i as usize]),
            Op::PushT => push!(t),
            Op::AddC(c) => acc += c,
            Op::SubC(c) => acc -= c,
            Op::MulC(c) => acc *= c,
            Op::DivC(c) => acc /= c,
            Op::AddI(i) => acc += u[i as usize],
            Op::SubI(i) => acc -= u[i as usize],
            Op::MulI(i) => acc *= u[i as usize],
            Op::DivI(i) => acc /= u[i as usize],
            Op::AddS(i) => acc += x[i as usize],
            Op::SubS(i) => acc -= x[i as usize],
            Op::MulS(i) => acc *= x[i as usize],
            Op::DivS(i) => acc /= x[i as usize],
            Op::BinC(op, c) => acc = bin(op, acc, c),
            Op::BinI(op, i) => acc = bin(op, acc, u[i as usize]),
            Op::BinS(op, i) => acc = bin(op, acc, x[i as usize]),
            Op::BinT(op) => acc = bin(op, acc, t),
            Op::Bin(op) => {
                sp -= 1;
                acc = bin(op, stack[sp], acc);
            }
            Op::Neg => acc = -acc,
            Op::Un(f) => acc = un(f, acc),
            Op::Jz(to) => {
                if acc == 0.0 {
                    pc = to as usize;
                }
            }
            Op::Jmp(to) => pc = to as usize,
        }
    }
    acc
}

//! The tape: a function leaf's expression lowered to straight-line
//! instructions in SSA form (each instruction's result is its index), with
//! sub-functions inlined, constants folded and repeated subexpressions
//! shared. Registers are then allocated so that a run needs a handful of
//! slots, not one per instruction.
//!
//! [`Tape::simplify`] is fidget's tape simplification: over a box, a
//! `min`, `max` or branch whose one side surely wins is replaced by that
//! side, and the instructions only the other side needed are dropped.

use super::noise::{noise, Generator};
use super::num::{Jet, Scalar};
use crate::Interval;
use std::collections::HashMap;

/// Most instructions a tape may hold after inlining.
pub const MAX_INSTRUCTIONS: usize = 100_000;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Un {
    Neg,
    Abs,
    Square,
    Sqrt,
    Exp,
    Ln,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Floor,
    Ceil,
    Trunc,
    Not,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Bin {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Atan2,
    Min,
    Max,
    Mod,
    Lt,
    Le,
    Eq,
    Ne,
    And,
    Or,
}

/// One instruction; operands are indices of earlier results (in SSA form)
/// or register slots (in the allocated form).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Inst {
    Const(f64),
    /// x, y or z.
    Var(u8),
    Un(Un, u32),
    Powi(u32, i32),
    Bin(Bin, u32, u32),
    /// `a` where `c ≠ 0`, else `b`.
    Select(u32, u32, u32),
    /// `a · k` for a constant k (cheaper than a product of two jets).
    Scale(u32, f64),
    /// `a + k` for a constant k.
    Offset(u32, f64),
    /// POV-Ray's noise at (x, y, z) (see [`super::noise`]).
    Noise(u32, u32, u32, Generator),
}

impl Inst {
    fn operands(&self) -> impl Iterator<Item = u32> {
        let (n, a) = match *self {
            Inst::Const(_) | Inst::Var(_) => (0, [0; 3]),
            Inst::Un(_, a) | Inst::Powi(a, _) | Inst::Scale(a, _) | Inst::Offset(a, _) => {
                (1, [a, 0, 0])
            }
            Inst::Bin(_, a, b) => (2, [a, b, 0]),
            Inst::Select(c, a, b) | Inst::Noise(c, a, b, _) => (3, [c, a, b]),
        };
        a.into_iter().take(n)
    }

    fn map(self, f: impl Fn(u32) -> u32) -> Inst {
        match self {
            Inst::Const(_) | Inst::Var(_) => self,
            Inst::Un(o, a) => Inst::Un(o, f(a)),
            Inst::Powi(a, n) => Inst::Powi(f(a), n),
            Inst::Scale(a, k) => Inst::Scale(f(a), k),
            Inst::Offset(a, k) => Inst::Offset(f(a), k),
            Inst::Bin(o, a, b) => Inst::Bin(o, f(a), f(b)),
            Inst::Select(c, a, b) => Inst::Select(f(c), f(a), f(b)),
            Inst::Noise(x, y, z, g) => Inst::Noise(f(x), f(y), f(z), g),
        }
    }

    /// A hashable key for sharing equal instructions.
    fn key(&self) -> (u8, u64, u32, u32, u32) {
        match *self {
            Inst::Const(c) => (0, c.to_bits(), 0, 0, 0),
            Inst::Var(v) => (1, v as u64, 0, 0, 0),
            Inst::Un(o, a) => (2, o as u64, a, 0, 0),
            Inst::Powi(a, n) => (3, n as u64, a, 0, 0),
            Inst::Bin(o, a, b) => (4, o as u64, a, b, 0),
            Inst::Select(c, a, b) => (5, 0, c, a, b),
            Inst::Scale(a, k) => (6, k.to_bits(), a, 0, 0),
            Inst::Offset(a, k) => (7, k.to_bits(), a, 0, 0),
            Inst::Noise(x, y, z, g) => (8, g as u64, x, y, z),
        }
    }
}

/// Runs one instruction on jets; `r` reads an operand.
#[inline]
pub fn apply<T: Scalar, const N: usize>(
    inst: &Inst,
    vars: &[Jet<T, N>; 3],
    r: impl Fn(u32) -> Jet<T, N>,
) -> Jet<T, N> {
    apply_with::<T, N, true>(inst, vars, r)
}

/// [`apply`] for a tape that holds noise (`NOISE`) or not. The tape
/// runners' loops are this match inlined; the noise arm's code in it (a
/// call, and its operands' copies) made LLVM spill the loop's registers,
/// and a blob sum's interval runs took a quarter longer. Tapes without
/// noise run the match without it.
#[inline]
fn apply_with<T: Scalar, const N: usize, const NOISE: bool>(
    inst: &Inst,
    vars: &[Jet<T, N>; 3],
    r: impl Fn(u32) -> Jet<T, N>,
) -> Jet<T, N> {
    match *inst {
        Inst::Const(c) => Jet::constant(c),
        Inst::Var(v) => vars[v as usize],
        Inst::Un(op, a) => {
            let a = r(a);
            match op {
                Un::Neg => a.neg(),
                Un::Abs => a.abs(),
                Un::Square => a.square(),
                Un::Sqrt => a.sqrt(),
                Un::Exp => a.exp(),
                Un::Ln => a.ln(),
                Un::Sin => a.sin(),
                Un::Cos => a.cos(),
                Un::Tan => a.tan(),
                Un::Asin => a.asin(),
                Un::Acos => a.acos(),
                Un::Atan => a.atan(),
                Un::Floor => a.step(f64::floor, T::floor),
                Un::Ceil => a.step(f64::ceil, T::ceil),
                Un::Trunc => a.step(f64::trunc, T::trunc),
                Un::Not => Jet::truth(a.holds().map(|h| !h)),
            }
        }
        Inst::Powi(a, n) => r(a).powi(n),
        Inst::Scale(a, k) => r(a).scale(k),
        Inst::Offset(a, k) => r(a).offset(k),
        Inst::Noise(x, y, z, g) => match NOISE {
            true => noise(&[r(x), r(y), r(z)], g),
            false => unreachable!("noise in a tape marked without it"),
        },
        Inst::Bin(op, a, b) => {
            let (a, b) = (r(a), r(b));
            match op {
                Bin::Add => a.add(b),
                Bin::Sub => a.sub(b),
                Bin::Mul => a.mul(b),
                Bin::Div => a.div(b),
                Bin::Pow => a.pow(b),
                Bin::Atan2 => a.atan2(b),
                Bin::Min => a.min(b),
                Bin::Max => a.max(b),
                Bin::Mod => a.fmod(b),
                Bin::Lt => Jet::truth(a.v.less(b.v)),
                Bin::Le => Jet::truth(b.v.less(a.v).map(|l| !l)),
                Bin::Eq => Jet::truth(a.v.equal(b.v)),
                Bin::Ne => Jet::truth(a.v.equal(b.v).map(|e| !e)),
                Bin::And => Jet::truth(match (a.holds(), b.holds()) {
                    (Some(false), _) | (_, Some(false)) => Some(false),
                    (Some(true), Some(true)) => Some(true),
                    _ => None,
                }),
                Bin::Or => Jet::truth(match (a.holds(), b.holds()) {
                    (Some(true), _) | (_, Some(true)) => Some(true),
                    (Some(false), Some(false)) => Some(false),
                    _ => None,
                }),
            }
        }
        Inst::Select(c, a, b) => Jet::select(r(c).holds(), r(a), r(b)),
    }
}

/// SSA instructions being built, with sharing and folding.
#[derive(Default)]
pub struct Builder {
    pub ssa: Vec<Inst>,
    seen: HashMap<(u8, u64, u32, u32, u32), u32>,
}

impl Builder {
    /// Adds an instruction, or finds an equal one, or folds it to a
    /// constant when its operands are constants. `None` when the tape is
    /// full.
    pub fn push(&mut self, inst: Inst) -> Option<u32> {
        let inst = self.fold(inst);
        let key = inst.key();
        if let Some(&id) = self.seen.get(&key) {
            return Some(id);
        }
        if self.ssa.len() >= MAX_INSTRUCTIONS {
            return None;
        }
        let id = self.ssa.len() as u32;
        self.ssa.push(inst);
        self.seen.insert(key, id);
        Some(id)
    }

    fn constant(&self, id: u32) -> Option<f64> {
        match self.ssa[id as usize] {
            Inst::Const(c) => Some(c),
            _ => None,
        }
    }

    fn fold(&self, inst: Inst) -> Inst {
        if matches!(inst, Inst::Const(_) | Inst::Var(_)) {
            return inst;
        }
        // `a · a` is `a²`: the same value, and an interval square knows
        // both factors are one number (x·x over [−1, 2] is [−2, 4]; x² is
        // [0, 4]).
        if let Inst::Bin(Bin::Mul, a, b) = inst {
            if a == b {
                return self.fold(Inst::Un(Un::Square, a));
            }
        }
        // A constant operand of a product or a sum (not both constant:
        // those fold below) becomes a scale or an offset.
        if let Inst::Bin(op @ (Bin::Mul | Bin::Add | Bin::Sub), a, b) = inst {
            // Finite constants only: ∞ · 0 must stay the product's NaN.
            let finite = |k: Option<f64>| k.filter(|k| k.is_finite());
            let (ka, kb) = (finite(self.constant(a)), finite(self.constant(b)));
            match (op, ka, kb) {
                (Bin::Mul, None, Some(k)) => return Inst::Scale(a, k),
                (Bin::Mul, Some(k), None) => return Inst::Scale(b, k),
                (Bin::Add, None, Some(k)) => return Inst::Offset(a, k),
                (Bin::Add, Some(k), None) => return Inst::Offset(b, k),
                // a − k is a + (−k) exactly (negation does not round).
                (Bin::Sub, None, Some(k)) => return Inst::Offset(a, -k),
                _ => {}
            }
        }
        // A quotient by a power of two is the product by its inverse, bit
        // for bit (both round the same real number); by 1 it is the
        // dividend itself (a blob's `/ (R*R)` with R = 1).
        if let Inst::Bin(Bin::Div, a, b) = inst {
            if let (None, Some(k)) = (self.constant(a), self.constant(b)) {
                let (mantissa, exp) = (k.to_bits() & ((1 << 52) - 1), k.abs().log2());
                if k.is_normal() && mantissa == 0 && exp.abs() < 1000.0 {
                    if k == 1.0 {
                        return self.ssa[a as usize];
                    }
                    return Inst::Scale(a, 1.0 / k);
                }
            }
        }
        if let Inst::Select(c, a, b) = inst {
            // A constant condition picks its side, whatever the sides are.
            if let Some(c) = self.constant(c) {
                return self.ssa[if c != 0.0 { a } else { b } as usize];
            }
        }
        if inst.operands().all(|o| self.constant(o).is_some()) {
            let vars = [Jet::<f64, 0>::constant(0.0); 3];
            let v = apply(&inst, &vars, |o| {
                Jet::constant(self.constant(o).unwrap_or(f64::NAN))
            });
            return Inst::Const(v.v);
        }
        inst
    }
}

/// A runnable tape.
#[derive(Clone, Debug, PartialEq)]
pub struct Tape {
    /// SSA form, the result last.
    ssa: Vec<Inst>,
    /// Register form: the instruction (operands are slots) and its slot.
    regs: Vec<(Inst, u32)>,
    slots: usize,
    /// The register form for point values ([`Tape::value`]), where it fits
    /// the stack's slots: one flat match, no jets.
    steps: Vec<(Step, u8)>,
    /// Whether an instruction is noise (see [`apply_with`]).
    noisy: bool,
}

/// One instruction of [`Tape::value`]: operands and results are slots.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Step {
    Const(f64),
    Var(u8),
    Add(u8, u8),
    Sub(u8, u8),
    Mul(u8, u8),
    Div(u8, u8),
    Powi(u8, i32),
    Abs(u8),
    Sqrt(u8),
    Scale(u8, f64),
    Offset(u8, f64),
    Square(u8),
    Neg(u8),
    Min(u8, u8),
    Max(u8, u8),
    /// `a / k`.
    DivBy(u8, f64),
    /// `k / a`.
    DivInto(u8, f64),
    /// `k − a`.
    SubFrom(u8, f64),
    /// `min(a, k)`, `min(k, a)`, `max(a, k)`, `max(k, a)`: the order
    /// matters where a is NaN, as in [`Step::Min`].
    MinK(u8, f64),
    KMin(u8, f64),
    MaxK(u8, f64),
    KMax(u8, f64),
    /// `sin a` (or `cos a` when `cos`), leaving the other in slot `stash`
    /// for a later [`Step::Stashed`]: one sincos for the pair.
    SinCos {
        a: u8,
        cos: bool,
        stash: u8,
    },
    /// The other half of an earlier [`Step::SinCos`].
    Stashed(u8),
    /// Any other instruction (`regs[i]`), run as a jet of no derivatives.
    Other(u32),
}

/// `min(x, y)` as [`Step::Min`] takes it: `y` unless `x` is less (so a
/// NaN `x` gives `y`, a NaN `y` gives `y`).
#[inline]
fn min2(x: f64, y: f64) -> f64 {
    if x < y {
        x
    } else {
        y
    }
}

/// `max(x, y)` as [`Step::Max`] takes it: `y` unless `x` is greater.
#[inline]
fn max2(x: f64, y: f64) -> f64 {
    if y < x {
        x
    } else {
        y
    }
}

/// Points per chunk of [`Tape::values`].
const LANES: usize = 64;

/// Slot `o` for writing, and a reader of the other slots: the result's
/// lanes and its operands' without copying them (a step's operands are
/// other slots unless its result reuses one).
#[inline]
fn split<'a>(
    s: &'a mut [[f64; LANES]; STACK_SLOTS],
    o: usize,
) -> (&'a mut [f64; LANES], impl Fn(usize) -> &'a [f64; LANES]) {
    let (lo, hi) = s.split_at_mut(o);
    let (z, rest) = hi.split_first_mut().expect("o is a slot");
    let (lo, rest) = (&*lo, &*rest);
    (
        z,
        move |k: usize| if k < o { &lo[k] } else { &rest[k - o - 1] },
    )
}

/// Lane `i` of slot `o` becomes `f` of lane `i` of slot `a`, for the first
/// `n` lanes; loops the compiler can vectorize. `o` may be `a` (the
/// operand's lanes are then copied first).
#[inline]
fn lanes1(
    s: &mut [[f64; LANES]; STACK_SLOTS],
    o: usize,
    a: usize,
    n: usize,
    f: impl Fn(f64) -> f64,
) {
    if o == a {
        let x = s[a];
        s[o][..n]
            .iter_mut()
            .zip(&x[..n])
            .for_each(|(z, x)| *z = f(*x));
        return;
    }
    let (z, read) = split(s, o);
    let x = read(a);
    z[..n].iter_mut().zip(&x[..n]).for_each(|(z, x)| *z = f(*x));
}

/// As [`lanes1`], of two operands.
#[inline]
fn lanes2(
    s: &mut [[f64; LANES]; STACK_SLOTS],
    o: usize,
    a: usize,
    b: usize,
    n: usize,
    f: impl Fn(f64, f64) -> f64,
) {
    if o == a || o == b {
        let (x, y) = (s[a], s[b]);
        s[o][..n]
            .iter_mut()
            .zip(x[..n].iter().zip(&y[..n]))
            .for_each(|(z, (x, y))| *z = f(*x, *y));
        return;
    }
    let (z, read) = split(s, o);
    let (x, y) = (read(a), read(b));
    z[..n]
        .iter_mut()
        .zip(x[..n].iter().zip(&y[..n]))
        .for_each(|(z, (x, y))| *z = f(*x, *y));
}

/// The point-value steps of a register form; empty when it needs more
/// slots than the stack holds.
fn steps(ssa: &[Inst], regs: &[(Inst, u32)], slots: usize) -> Vec<(Step, u8)> {
    if slots > STACK_SLOTS {
        return Vec::new();
    }
    // Pair each sin with a cos of the same operand (a gyroid's sin(3x) and
    // cos(3x)), while slots the allocator never hands out are left to
    // stash the second half in.
    let mut pair: Vec<Option<(bool, u8)>> = vec![None; ssa.len()];
    let mut open: HashMap<u32, usize> = HashMap::new();
    let mut stash = slots;
    for (i, inst) in ssa.iter().enumerate() {
        let Inst::Un(Un::Sin | Un::Cos, x) = *inst else {
            continue;
        };
        match open.get(&x) {
            Some(&k) if ssa[k] != *inst && stash < STACK_SLOTS => {
                pair[k] = Some((true, stash as u8));
                pair[i] = Some((false, stash as u8));
                stash += 1;
                open.remove(&x);
            }
            Some(_) => {}
            None => {
                open.insert(x, i);
            }
        }
    }
    // x, y and z live in the last three slots when they are free: steps
    // read them there, and the Var steps go (a sphere's tape loses three
    // of its ten). A constant operand of a difference, a quotient, a min
    // or a max is held in the step (`1 − a`, `max(a, 0)`: a blob's
    // falloff), and its Const step goes. What a generic step (`Other`)
    // reads stays in its register.
    let fused = stash + 3 <= STACK_SLOTS;
    let constant = |o: u32| match ssa[o as usize] {
        Inst::Const(c) => Some(c),
        _ => None,
    };
    let plan: Vec<Plan> = ssa
        .iter()
        .enumerate()
        .map(|(i, inst)| match (pair[i], *inst) {
            (Some(_), _) => Plan::Regs,
            (None, Inst::Bin(Bin::Sub | Bin::Div | Bin::Min | Bin::Max, a, b)) => {
                match (constant(a), constant(b)) {
                    (None, Some(k)) => Plan::ConstRight(k),
                    (Some(k), None) => Plan::ConstLeft(k),
                    _ => Plan::Regs,
                }
            }
            (None, inst) if step_kind_is_other(&inst) => Plan::Other,
            _ => Plan::Regs,
        })
        .collect();
    // Which results some step reads from their registers.
    let mut read = vec![false; ssa.len()];
    if let Some(last) = read.last_mut() {
        *last = true;
    }
    for (i, inst) in ssa.iter().enumerate() {
        for (k, o) in inst.operands().enumerate() {
            let held = match plan[i] {
                Plan::Other => false,
                Plan::ConstRight(..) => k == 1,
                Plan::ConstLeft(..) => k == 0,
                Plan::Regs => fused && matches!(ssa[o as usize], Inst::Var(_)),
            };
            read[o as usize] |= !held;
        }
    }
    // Operand k of instruction i, whose register is `o`: the variable's
    // own slot when it has one.
    let s = |i: usize, k: usize, o: u32| -> u8 {
        let sa = ssa[i].operands().nth(k).expect("operand");
        match ssa[sa as usize] {
            Inst::Var(v) if fused && !read[sa as usize] => (VAR_SLOTS + v as usize % 3) as u8,
            _ => o as u8,
        }
    };
    regs.iter()
        .enumerate()
        .filter(|&(i, _)| !matches!(ssa[i], Inst::Var(_) | Inst::Const(_)) || read[i])
        .map(|(i, &(inst, out))| {
            let step = match (inst, pair[i], plan[i]) {
                (Inst::Un(op, a), Some((true, stash)), _) => Step::SinCos {
                    a: s(i, 0, a),
                    cos: op == Un::Cos,
                    stash,
                },
                (_, Some((false, stash)), _) => Step::Stashed(stash),
                (Inst::Bin(op, a, _), _, Plan::ConstRight(k)) => {
                    let a = s(i, 0, a);
                    match op {
                        Bin::Sub => Step::Offset(a, -k),
                        Bin::Div => Step::DivBy(a, k),
                        Bin::Min => Step::MinK(a, k),
                        _ => Step::MaxK(a, k),
                    }
                }
                (Inst::Bin(op, _, b), _, Plan::ConstLeft(k)) => {
                    let b = s(i, 1, b);
                    match op {
                        Bin::Sub => Step::SubFrom(b, k),
                        Bin::Div => Step::DivInto(b, k),
                        Bin::Min => Step::KMin(b, k),
                        _ => Step::KMax(b, k),
                    }
                }
                _ => match inst {
                    Inst::Const(c) => Step::Const(c),
                    Inst::Var(v) => Step::Var(v),
                    Inst::Bin(Bin::Add, a, b) => Step::Add(s(i, 0, a), s(i, 1, b)),
                    Inst::Bin(Bin::Sub, a, b) => Step::Sub(s(i, 0, a), s(i, 1, b)),
                    Inst::Bin(Bin::Mul, a, b) => Step::Mul(s(i, 0, a), s(i, 1, b)),
                    Inst::Bin(Bin::Div, a, b) => Step::Div(s(i, 0, a), s(i, 1, b)),
                    Inst::Powi(a, n) => Step::Powi(s(i, 0, a), n),
                    Inst::Un(Un::Abs, a) => Step::Abs(s(i, 0, a)),
                    Inst::Un(Un::Sqrt, a) => Step::Sqrt(s(i, 0, a)),
                    Inst::Bin(Bin::Min, a, b) => Step::Min(s(i, 0, a), s(i, 1, b)),
                    Inst::Bin(Bin::Max, a, b) => Step::Max(s(i, 0, a), s(i, 1, b)),
                    Inst::Scale(a, k) => Step::Scale(s(i, 0, a), k),
                    Inst::Offset(a, k) => Step::Offset(s(i, 0, a), k),
                    Inst::Un(Un::Square, a) => Step::Square(s(i, 0, a)),
                    Inst::Un(Un::Neg, a) => Step::Neg(s(i, 0, a)),
                    _ => Step::Other(i as u32),
                },
            };
            (step, out as u8)
        })
        .collect()
}

/// How [`steps`] runs an instruction: from registers, with a constant
/// operand held in the step (right or left of a non-commutative op), or
/// as a generic step.
#[derive(Clone, Copy)]
enum Plan {
    Regs,
    ConstRight(f64),
    ConstLeft(f64),
    Other,
}

/// Whether `inst` runs as [`Step::Other`] (reading its operands from their
/// registers) when it is not half of a sincos.
fn step_kind_is_other(inst: &Inst) -> bool {
    !matches!(
        inst,
        Inst::Const(_)
            | Inst::Var(_)
            | Inst::Bin(
                Bin::Add | Bin::Sub | Bin::Mul | Bin::Div | Bin::Min | Bin::Max,
                _,
                _
            )
            | Inst::Powi(..)
            | Inst::Un(Un::Abs | Un::Sqrt | Un::Square | Un::Neg, _)
            | Inst::Scale(..)
            | Inst::Offset(..)
    )
}

/// Slots a run keeps on the stack; longer tapes use the heap.
const STACK_SLOTS: usize = 32;
/// The slots of x, y and z in [`Tape::value`] and [`Tape::values`] (the
/// last three), filled before the steps run.
const VAR_SLOTS: usize = STACK_SLOTS - 3;

impl Tape {
    /// The tape that ends in `out`, keeping only what `out` needs.
    pub fn new(ssa: &[Inst], out: u32) -> Tape {
        let ssa = live(ssa, out, &|_| None);
        let (regs, slots) = allocate(&ssa);
        let steps = steps(&ssa, &regs, slots);
        Tape {
            noisy: ssa.iter().any(|i| matches!(i, Inst::Noise(..))),
            ssa,
            regs,
            slots,
            steps,
        }
    }

    /// One step at point `p`, `r` reading a slot.
    #[inline]
    fn step(&self, step: Step, p: [f64; 3], r: impl Fn(u8) -> f64) -> f64 {
        match step {
            Step::Const(c) => c,
            Step::Var(v) => p[v as usize % 3],
            Step::Add(a, b) => r(a) + r(b),
            Step::Sub(a, b) => r(a) - r(b),
            Step::Mul(a, b) => r(a) * r(b),
            Step::Div(a, b) => r(a) / r(b),
            Step::Powi(a, n) => r(a).powi(n),
            Step::Abs(a) => {
                let x = r(a);
                if x < 0.0 {
                    -x
                } else {
                    x.abs()
                }
            }
            // Jet::sqrt: flat 0 below 0, and NaN clamps to 0.
            Step::Sqrt(a) => {
                let x = r(a);
                if x < 0.0 {
                    0.0
                } else {
                    x.max(0.0).sqrt()
                }
            }
            Step::Scale(a, k) => r(a) * k,
            Step::Offset(a, k) => r(a) + k,
            Step::Square(a) => r(a) * r(a),
            Step::Neg(a) => -r(a),
            Step::Min(a, b) => {
                let (x, y) = (r(a), r(b));
                if x < y {
                    x
                } else {
                    y
                }
            }
            Step::Max(a, b) => {
                let (x, y) = (r(a), r(b));
                if y < x {
                    x
                } else {
                    y
                }
            }
            Step::DivBy(a, k) => r(a) / k,
            Step::DivInto(a, k) => k / r(a),
            Step::SubFrom(a, k) => k - r(a),
            Step::MinK(a, k) => min2(r(a), k),
            Step::KMin(a, k) => min2(k, r(a)),
            Step::MaxK(a, k) => max2(r(a), k),
            Step::KMax(a, k) => max2(k, r(a)),
            Step::Stashed(k) => r(k),
            // Run by the loops, which also fill the stash.
            Step::SinCos { a, cos, .. } => {
                if cos {
                    r(a).cos()
                } else {
                    r(a).sin()
                }
            }
            Step::Other(i) => {
                let vars = p.map(|v| Jet::<f64, 0> { v, d: [] });
                apply(&self.regs[i as usize].0, &vars, |o| Jet {
                    v: r(o as u8),
                    d: [],
                })
                .v
            }
        }
    }

    /// [`Tape::value`] at many points: each step runs over a chunk of
    /// points at once, so the dispatch is paid once per chunk and the
    /// arithmetic is plain loops (what a block of a mesh grid asks). The
    /// same numbers, point by point.
    // A sincos writes two slots per lane: lanes are indexed, not iterated.
    #[allow(clippy::needless_range_loop)]
    pub fn values(&self, pts: &[glam::DVec3], out: &mut [f64]) {
        if self.steps.is_empty() {
            out.iter_mut()
                .zip(pts)
                .for_each(|(o, p)| *o = self.value(p.to_array()));
            return;
        }
        let mut s = [[0.0f64; LANES]; STACK_SLOTS];
        let slot = |a: u8| a as usize % STACK_SLOTS;
        for (ps, os) in pts.chunks(LANES).zip(out.chunks_mut(LANES)) {
            let n = ps.len();
            for (k, p) in ps.iter().enumerate() {
                for v in 0..3 {
                    s[VAR_SLOTS + v][k] = p[v];
                }
            }
            let mut last = 0;
            for &(step, out) in &self.steps {
                let o = slot(out);
                match step {
                    Step::Const(c) => s[o][..n].fill(c),
                    Step::Var(v) => s[o]
                        .iter_mut()
                        .zip(ps)
                        .for_each(|(z, p)| *z = p[v as usize % 3]),
                    Step::Add(a, b) => lanes2(&mut s, o, slot(a), slot(b), n, |x, y| x + y),
                    Step::Sub(a, b) => lanes2(&mut s, o, slot(a), slot(b), n, |x, y| x - y),
                    Step::Mul(a, b) => lanes2(&mut s, o, slot(a), slot(b), n, |x, y| x * y),
                    Step::Div(a, b) => lanes2(&mut s, o, slot(a), slot(b), n, |x, y| x / y),
                    Step::Min(a, b) => {
                        lanes2(
                            &mut s,
                            o,
                            slot(a),
                            slot(b),
                            n,
                            |x, y| if x < y { x } else { y },
                        )
                    }
                    Step::Max(a, b) => {
                        lanes2(
                            &mut s,
                            o,
                            slot(a),
                            slot(b),
                            n,
                            |x, y| if y < x { x } else { y },
                        )
                    }
                    Step::Scale(a, k) => lanes1(&mut s, o, slot(a), n, |x| x * k),
                    Step::Offset(a, k) => lanes1(&mut s, o, slot(a), n, |x| x + k),
                    Step::Square(a) => lanes1(&mut s, o, slot(a), n, |x| x * x),
                    Step::DivBy(a, k) => lanes1(&mut s, o, slot(a), n, |x| x / k),
                    Step::DivInto(a, k) => lanes1(&mut s, o, slot(a), n, |x| k / x),
                    Step::SubFrom(a, k) => lanes1(&mut s, o, slot(a), n, |x| k - x),
                    Step::MinK(a, k) => lanes1(&mut s, o, slot(a), n, |x| min2(x, k)),
                    Step::KMin(a, k) => lanes1(&mut s, o, slot(a), n, |x| min2(k, x)),
                    Step::MaxK(a, k) => lanes1(&mut s, o, slot(a), n, |x| max2(x, k)),
                    Step::KMax(a, k) => lanes1(&mut s, o, slot(a), n, |x| max2(k, x)),
                    Step::Powi(a, k) => lanes1(&mut s, o, slot(a), n, |x| x.powi(k)),
                    Step::SinCos { a, cos, stash } => {
                        let (a, st) = (slot(a), slot(stash));
                        for i in 0..n {
                            let (sn, cs) = s[a][i].sin_cos();
                            let (v, other) = if cos { (cs, sn) } else { (sn, cs) };
                            s[st][i] = other;
                            s[o][i] = v;
                        }
                    }
                    // The rest point by point, by the one-point rules.
                    _ => {
                        for (i, p) in ps.iter().enumerate() {
                            let v = self.step(step, p.to_array(), |a| s[slot(a)][i]);
                            s[o][i] = v;
                        }
                    }
                }
                last = o;
            }
            os.copy_from_slice(&s[last][..n]);
        }
    }

    /// The value at a point: the same numbers as [`Tape::run`] on jets of
    /// no derivatives (each step below is that jet operation on plain
    /// numbers: `max` keeps its first operand unless the second is
    /// greater, NaN included), with the common steps in one flat match.
    #[inline]
    pub fn value(&self, p: [f64; 3]) -> f64 {
        if self.steps.is_empty() {
            let vars = p.map(|v| Jet::<f64, 0> { v, d: [] });
            return self.run(&vars).0.v;
        }
        let mut s = [0.0f64; STACK_SLOTS];
        s[VAR_SLOTS..].copy_from_slice(&p);
        let mut last = 0;
        for &(step, out) in &self.steps {
            let v = match step {
                Step::SinCos { a, cos, stash } => {
                    let (sn, cs) = s[a as usize % STACK_SLOTS].sin_cos();
                    let (v, other) = if cos { (cs, sn) } else { (sn, cs) };
                    s[stash as usize % STACK_SLOTS] = other;
                    v
                }
                _ => self.step(step, p, |o| s[o as usize % STACK_SLOTS]),
            };
            s[out as usize % STACK_SLOTS] = v;
            last = out;
        }
        s[last as usize % STACK_SLOTS]
    }

    /// Instructions in the tape.
    pub fn len(&self) -> usize {
        self.ssa.len()
    }

    /// Runs the tape on jets of x, y and z. The flag says whether some
    /// step's value became unknowable over a box ([`Scalar::lost`]): only
    /// then can a point of it give NaN.
    #[inline]
    pub fn run<T: Scalar, const N: usize>(&self, vars: &[Jet<T, N>; 3]) -> (Jet<T, N>, bool) {
        let zero = Jet::constant(0.0);
        if self.slots <= STACK_SLOTS {
            let mut s = [zero; STACK_SLOTS];
            self.run_fixed(vars, &mut s)
        } else {
            let mut s = vec![zero; self.slots];
            self.run_in(vars, &mut s)
        }
    }

    /// [`Tape::run_in`] on a power-of-two array: slots are masked into
    /// it, so no read or write needs a bounds check.
    fn run_fixed<T: Scalar, const N: usize>(
        &self,
        vars: &[Jet<T, N>; 3],
        s: &mut [Jet<T, N>; STACK_SLOTS],
    ) -> (Jet<T, N>, bool) {
        match self.noisy {
            true => self.run_fixed_with::<T, N, true>(vars, s),
            false => self.run_fixed_with::<T, N, false>(vars, s),
        }
    }

    fn run_fixed_with<T: Scalar, const N: usize, const NOISE: bool>(
        &self,
        vars: &[Jet<T, N>; 3],
        s: &mut [Jet<T, N>; STACK_SLOTS],
    ) -> (Jet<T, N>, bool) {
        let mut last = 0;
        let mut lost = false;
        for (inst, slot) in &self.regs {
            let v = apply_with::<T, N, NOISE>(inst, vars, |o| s[o as usize % STACK_SLOTS]);
            lost |= v.v.lost();
            s[*slot as usize % STACK_SLOTS] = v;
            last = *slot;
        }
        (s[last as usize % STACK_SLOTS], lost)
    }

    fn run_in<T: Scalar, const N: usize>(
        &self,
        vars: &[Jet<T, N>; 3],
        s: &mut [Jet<T, N>],
    ) -> (Jet<T, N>, bool) {
        match self.noisy {
            true => self.run_in_with::<T, N, true>(vars, s),
            false => self.run_in_with::<T, N, false>(vars, s),
        }
    }

    fn run_in_with<T: Scalar, const N: usize, const NOISE: bool>(
        &self,
        vars: &[Jet<T, N>; 3],
        s: &mut [Jet<T, N>],
    ) -> (Jet<T, N>, bool) {
        let mut last = 0;
        let mut lost = false;
        for (inst, slot) in &self.regs {
            let v = apply_with::<T, N, NOISE>(inst, vars, |o| s[o as usize]);
            lost |= v.v.lost();
            s[*slot as usize] = v;
            last = *slot;
        }
        (s[last as usize], lost)
    }

    /// The tape over a box whose interval jets are `vars`, with every
    /// choice that the box decides made; `None` when nothing is decided.
    pub fn simplify(&self, vars: &[Jet<Interval, 0>; 3]) -> Option<Tape> {
        let mut vals: Vec<Jet<Interval, 0>> = Vec::with_capacity(self.ssa.len());
        let mut choice: Vec<Option<u32>> = vec![None; self.ssa.len()];
        let mut any = false;
        for (i, inst) in self.ssa.iter().enumerate() {
            let v = apply(inst, vars, |o| vals[o as usize]);
            let pick = match *inst {
                Inst::Bin(Bin::Min, a, b) => match vals[a as usize].v.less(vals[b as usize].v) {
                    Some(true) => Some(a),
                    Some(false) => Some(b),
                    None => None,
                },
                Inst::Bin(Bin::Max, a, b) => match vals[b as usize].v.less(vals[a as usize].v) {
                    Some(true) => Some(a),
                    Some(false) => Some(b),
                    None => None,
                },
                Inst::Select(c, a, b) => vals[c as usize].holds().map(|h| if h { a } else { b }),
                _ => None,
            };
            any |= pick.is_some();
            choice[i] = pick;
            vals.push(v);
        }
        if !any {
            return None;
        }
        let out = self.ssa.len() as u32 - 1;
        let ssa = live(&self.ssa, out, &|i| choice[i as usize]);
        let (regs, slots) = allocate(&ssa);
        let steps = steps(&ssa, &regs, slots);
        Some(Tape {
            noisy: ssa.iter().any(|i| matches!(i, Inst::Noise(..))),
            ssa,
            regs,
            slots,
            steps,
        })
    }
}

/// The instructions `out` depends on, in order and renumbered, each
/// choice `pick(i) = Some(j)` replacing instruction i by its operand j.
fn live(ssa: &[Inst], out: u32, pick: &dyn Fn(u32) -> Option<u32>) -> Vec<Inst> {
    let resolve = |mut i: u32| {
        while let Some(j) = pick(i) {
            i = j;
        }
        i
    };
    let mut used = vec![false; ssa.len()];
    used[resolve(out) as usize] = true;
    for i in (0..ssa.len()).rev() {
        if used[i] {
            for o in ssa[i].operands() {
                used[resolve(o) as usize] = true;
            }
        }
    }
    let mut new_id = vec![u32::MAX; ssa.len()];
    let mut res = Vec::new();
    for i in 0..ssa.len() {
        if used[i] && pick(i as u32).is_none() {
            new_id[i] = res.len() as u32;
            res.push(ssa[i].map(|o| new_id[resolve(o) as usize]));
        }
    }
    // The result must come last (it may be an earlier, shared value).
    let r = new_id[resolve(out) as usize];
    if r as usize != res.len() - 1 {
        let inst = res[r as usize];
        res.push(match inst {
            // Re-emit a leaf; anything else is copied through `max(v, v)`.
            Inst::Const(_) | Inst::Var(_) => inst,
            _ => Inst::Bin(Bin::Max, r, r),
        });
    }
    res
}

/// Linear-scan allocation of SSA results to reusable slots.
fn allocate(ssa: &[Inst]) -> (Vec<(Inst, u32)>, usize) {
    let mut last_use = vec![0usize; ssa.len()];
    for (i, inst) in ssa.iter().enumerate() {
        for o in inst.operands() {
            last_use[o as usize] = i;
        }
    }
    let mut slot_of = vec![0u32; ssa.len()];
    let mut free: Vec<u32> = Vec::new();
    let mut slots = 0u32;
    let mut out = Vec::with_capacity(ssa.len());
    for (i, inst) in ssa.iter().enumerate() {
        let mapped = inst.map(|o| slot_of[o as usize]);
        // Operands read here for the last time free their slots first, so
        // the result may take one (operands are read before it is written).
        let mut ops: Vec<u32> = inst.operands().collect();
        ops.sort_unstable();
        ops.dedup();
        for o in ops {
            if last_use[o as usize] == i {
                free.push(slot_of[o as usize]);
            }
        }
        let s = free.pop().unwrap_or_else(|| {
            slots += 1;
            slots - 1
        });
        slot_of[i] = s;
        out.push((mapped, s));
    }
    (out, slots.max(1) as usize)
}

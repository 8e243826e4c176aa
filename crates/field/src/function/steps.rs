//! The point-value form of a tape: its register instructions flattened
//! into one match of plain `f64` steps (x, y, z and constant operands held
//! in the steps, a sin and a cos of one operand sharing a sincos), run at
//! one point ([`Tape::value`]) or over chunks of points ([`Tape::values`],
//! what a mesh block asks). The same numbers as [`Tape::run`] on jets of
//! no derivatives.

use super::num::Jet;
use super::tape::{apply, Bin, Inst, Tape, Un};
use std::collections::HashMap;

/// One instruction of [`Tape::value`]: operands and results are slots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Step {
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
pub(super) fn steps(ssa: &[Inst], regs: &[(Inst, u32)], slots: usize) -> Vec<(Step, u8)> {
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
pub(super) const STACK_SLOTS: usize = 32;
/// The slots of x, y and z in [`Tape::value`] and [`Tape::values`] (the
/// last three), filled before the steps run.
const VAR_SLOTS: usize = STACK_SLOTS - 3;

impl Tape {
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
}

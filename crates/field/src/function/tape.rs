//! The tape: a function leaf's expression lowered to straight-line
//! instructions in SSA form (each instruction's result is its index), with
//! sub-functions inlined, constants folded and repeated subexpressions
//! shared. Registers are then allocated so that a run needs a handful of
//! slots, not one per instruction.
//!
//! [`Tape::simplify`] is fidget's tape simplification: over a box, a
//! `min`, `max` or branch whose one side surely wins is replaced by that
//! side, and the instructions only the other side needed are dropped.

use super::num::{Jet, Scalar};
use super::steps::{steps, Step, STACK_SLOTS};
use crate::noise::{noise, Generator};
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
    /// POV-Ray's noise at (x, y, z) (see [`crate::noise`]).
    Noise(u32, u32, u32, Generator),
}

impl Inst {
    pub(super) fn operands(&self) -> impl Iterator<Item = u32> {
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
    pub(super) ssa: Vec<Inst>,
    /// Register form: the instruction (operands are slots) and its slot.
    pub(super) regs: Vec<(Inst, u32)>,
    pub(super) slots: usize,
    /// The register form for point values ([`Tape::value`]), where it fits
    /// the stack's slots: one flat match, no jets.
    pub(super) steps: Vec<(Step, u8)>,
    /// Whether an instruction is noise (see [`apply_with`]).
    pub(super) noisy: bool,
}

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

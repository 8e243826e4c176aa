//! The numbers a tape runs on. One generic [`Jet`] carries a value and N
//! forward-mode derivatives over a [`Scalar`]: plain `f64` at a point, or
//! [`Interval`] over a box. So one set of derivative rules serves the
//! four passes: value (`Jet<f64, 0>`), gradient (`Jet<f64, 3>`), bound
//! (`Jet<Interval, 0>`) and slope along a direction (`Jet<Interval, 1>`).
//!
//! Where an operation jumps (floor, comparisons, a branch not yet decided)
//! the derivative over a box is unknown: [`Scalar::any`]. At a point the
//! derivative is that of the side taken.

use crate::Interval;

/// What the tape needs of a number: arithmetic, the functions, and how
/// sure a comparison is.
pub trait Scalar: Copy {
    fn k(c: f64) -> Self;
    fn add(self, o: Self) -> Self;
    /// `self · k`.
    fn scale(self, k: f64) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    fn div(self, o: Self) -> Self;
    fn neg(self) -> Self;
    fn abs(self) -> Self;
    fn square(self) -> Self;
    fn powi(self, n: i32) -> Self;
    fn sqrt(self) -> Self;
    fn exp(self) -> Self;
    fn ln(self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    fn tan(self) -> Self;
    fn asin(self) -> Self;
    fn acos(self) -> Self;
    fn atan(self) -> Self;
    fn atan2(self, x: Self) -> Self;
    fn floor(self) -> Self;
    fn ceil(self) -> Self;
    fn trunc(self) -> Self;
    fn fmod(self, b: Self) -> Self;
    fn min(self, o: Self) -> Self;
    fn max(self, o: Self) -> Self;
    /// Every value of both.
    fn hull(self, o: Self) -> Self;
    /// A derivative that is not known (a jump may lie inside).
    fn any() -> Self;
    /// Whether `self < o` surely holds (`Some(true)`), surely fails, or
    /// may go either way.
    fn less(self, o: Self) -> Option<bool>;
    /// Whether the value is surely equal to `o`, surely not, or unknown.
    fn equal(self, o: Self) -> Option<bool>;
    /// 1 for true, 0 for false, both for unknown.
    fn truth(b: Option<bool>) -> Self;
    /// Whether the step functions (floor, ceil, trunc) are constant over
    /// the value: always at a point.
    fn steady(self, f: fn(f64) -> f64) -> bool;
    /// Whether `atan2(self, x)` may jump across its cut.
    fn cut(self, x: Self) -> bool;
    /// The value became unknowable (NaN at some point of the box).
    fn lost(self) -> bool;
    /// One number the value holds (a box's lowest), for what is constant
    /// over it (a lattice cell, once `steady` says so).
    fn sample(self) -> f64;
}

impl Scalar for f64 {
    #[inline]
    fn k(c: f64) -> Self {
        c
    }
    #[inline]
    fn scale(self, k: f64) -> Self {
        self * k
    }
    #[inline]
    fn add(self, o: Self) -> Self {
        self + o
    }
    #[inline]
    fn sub(self, o: Self) -> Self {
        self - o
    }
    #[inline]
    fn mul(self, o: Self) -> Self {
        self * o
    }
    #[inline]
    fn div(self, o: Self) -> Self {
        self / o
    }
    #[inline]
    fn neg(self) -> Self {
        -self
    }
    #[inline]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline]
    fn square(self) -> Self {
        self * self
    }
    #[inline]
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }
    #[inline]
    fn sqrt(self) -> Self {
        self.max(0.0).sqrt()
    }
    #[inline]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline]
    fn ln(self) -> Self {
        self.max(0.0).ln()
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        f64::tan(self)
    }
    #[inline]
    fn asin(self) -> Self {
        self.clamp(-1.0, 1.0).asin()
    }
    #[inline]
    fn acos(self) -> Self {
        self.clamp(-1.0, 1.0).acos()
    }
    #[inline]
    fn atan(self) -> Self {
        f64::atan(self)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    #[inline]
    fn floor(self) -> Self {
        f64::floor(self)
    }
    #[inline]
    fn ceil(self) -> Self {
        f64::ceil(self)
    }
    #[inline]
    fn trunc(self) -> Self {
        f64::trunc(self)
    }
    #[inline]
    fn fmod(self, b: Self) -> Self {
        self % b
    }
    #[inline]
    fn min(self, o: Self) -> Self {
        f64::min(self, o)
    }
    #[inline]
    fn max(self, o: Self) -> Self {
        f64::max(self, o)
    }
    #[inline]
    fn hull(self, _: Self) -> Self {
        self
    }
    #[inline]
    fn any() -> Self {
        0.0
    }
    #[inline]
    fn less(self, o: Self) -> Option<bool> {
        Some(self < o)
    }
    #[inline]
    fn equal(self, o: Self) -> Option<bool> {
        Some(self == o)
    }
    #[inline]
    fn truth(b: Option<bool>) -> Self {
        if b == Some(true) {
            1.0
        } else {
            0.0
        }
    }
    #[inline]
    fn steady(self, _: fn(f64) -> f64) -> bool {
        true
    }
    #[inline]
    fn cut(self, _: Self) -> bool {
        false
    }
    #[inline]
    fn lost(self) -> bool {
        false
    }
    #[inline]
    fn sample(self) -> f64 {
        self
    }
}

impl Scalar for Interval {
    #[inline]
    fn k(c: f64) -> Self {
        Interval::point(c)
    }
    #[inline]
    fn scale(self, k: f64) -> Self {
        Interval::scale(self, k)
    }
    #[inline]
    fn add(self, o: Self) -> Self {
        self.sum(o)
    }
    #[inline]
    fn sub(self, o: Self) -> Self {
        self - o
    }
    #[inline]
    fn mul(self, o: Self) -> Self {
        self * o
    }
    #[inline]
    fn div(self, o: Self) -> Self {
        self / o
    }
    #[inline]
    fn neg(self) -> Self {
        -self
    }
    #[inline]
    fn abs(self) -> Self {
        Interval::abs(self)
    }
    #[inline]
    fn square(self) -> Self {
        Interval::square(self)
    }
    #[inline]
    fn powi(self, n: i32) -> Self {
        Interval::powi(self, n)
    }
    #[inline]
    fn sqrt(self) -> Self {
        Interval::sqrt(self)
    }
    #[inline]
    fn exp(self) -> Self {
        Interval::exp(self)
    }
    #[inline]
    fn ln(self) -> Self {
        Interval::ln(self)
    }
    #[inline]
    fn sin(self) -> Self {
        Interval::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        Interval::cos(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        Interval::sin_cos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        Interval::tan(self)
    }
    #[inline]
    fn asin(self) -> Self {
        Interval::asin(self)
    }
    #[inline]
    fn acos(self) -> Self {
        Interval::acos(self)
    }
    #[inline]
    fn atan(self) -> Self {
        Interval::atan(self)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        Interval::atan2(self, x)
    }
    #[inline]
    fn floor(self) -> Self {
        Interval::floor(self)
    }
    #[inline]
    fn ceil(self) -> Self {
        Interval::ceil(self)
    }
    #[inline]
    fn trunc(self) -> Self {
        Interval::new(self.lo.trunc(), self.hi.trunc())
    }
    #[inline]
    fn fmod(self, b: Self) -> Self {
        Interval::fmod(self, b)
    }
    #[inline]
    fn min(self, o: Self) -> Self {
        Interval::min(self, o)
    }
    #[inline]
    fn max(self, o: Self) -> Self {
        Interval::max(self, o)
    }
    #[inline]
    fn hull(self, o: Self) -> Self {
        Interval::hull(self, o)
    }
    #[inline]
    fn any() -> Self {
        Interval::ANY
    }
    #[inline]
    fn less(self, o: Self) -> Option<bool> {
        if self.hi < o.lo {
            Some(true)
        } else if self.lo >= o.hi {
            Some(false)
        } else {
            None
        }
    }
    #[inline]
    fn equal(self, o: Self) -> Option<bool> {
        if self.lo == self.hi && o.lo == o.hi && self.lo == o.lo {
            Some(true)
        } else if self.hi < o.lo || o.hi < self.lo {
            Some(false)
        } else {
            None
        }
    }
    #[inline]
    fn truth(b: Option<bool>) -> Self {
        match b {
            Some(true) => Interval::point(1.0),
            Some(false) => Interval::point(0.0),
            None => Interval::new(0.0, 1.0),
        }
    }
    #[inline]
    fn steady(self, f: fn(f64) -> f64) -> bool {
        self.lo.is_finite() && f(self.lo) == f(self.hi)
    }
    #[inline]
    fn cut(self, x: Self) -> bool {
        x.lo < 0.0 && self.has_zero()
    }
    #[inline]
    fn lost(self) -> bool {
        self.lo == f64::NEG_INFINITY && self.hi == f64::INFINITY
    }
    #[inline]
    fn sample(self) -> f64 {
        self.lo
    }
}

/// A value and its derivatives along N directions.
#[derive(Clone, Copy, Debug)]
pub struct Jet<T, const N: usize> {
    pub v: T,
    pub d: [T; N],
}

impl<T: Scalar, const N: usize> Jet<T, N> {
    #[inline]
    pub fn constant(c: f64) -> Self {
        Jet {
            v: T::k(c),
            d: [T::k(0.0); N],
        }
    }

    /// `f(v)` with derivative `f'(v)` (given the result) times each `d`.
    #[inline]
    fn chain(self, v: T, slope: impl Fn(T) -> T) -> Self {
        let s = slope(v);
        Jet {
            v,
            d: self.d.map(|d| s.mul(d)),
        }
    }

    #[inline]
    fn flat(v: T) -> Self {
        Jet {
            v,
            d: [T::k(0.0); N],
        }
    }

    /// A value whose derivative is unknown where it may jump.
    #[inline]
    fn jump(v: T, steady: bool) -> Self {
        Jet {
            v,
            d: [if steady { T::k(0.0) } else { T::any() }; N],
        }
    }

    #[inline]
    pub fn add(self, o: Self) -> Self {
        Jet {
            v: self.v.add(o.v),
            d: std::array::from_fn(|i| self.d[i].add(o.d[i])),
        }
    }
    #[inline]
    pub fn sub(self, o: Self) -> Self {
        Jet {
            v: self.v.sub(o.v),
            d: std::array::from_fn(|i| self.d[i].sub(o.d[i])),
        }
    }
    #[inline]
    pub fn mul(self, o: Self) -> Self {
        Jet {
            v: self.v.mul(o.v),
            d: std::array::from_fn(|i| self.d[i].mul(o.v).add(o.d[i].mul(self.v))),
        }
    }
    #[inline]
    pub fn div(self, o: Self) -> Self {
        let v = self.v.div(o.v);
        Jet {
            v,
            d: std::array::from_fn(|i| self.d[i].sub(v.mul(o.d[i])).div(o.v)),
        }
    }
    #[inline]
    pub fn scale(self, k: f64) -> Self {
        Jet {
            v: self.v.scale(k),
            d: self.d.map(|d| d.scale(k)),
        }
    }
    #[inline]
    pub fn offset(self, k: f64) -> Self {
        Jet {
            v: self.v.add(T::k(k)),
            d: self.d,
        }
    }
    #[inline]
    pub fn neg(self) -> Self {
        Jet {
            v: self.v.neg(),
            d: self.d.map(T::neg),
        }
    }
    #[inline]
    pub fn abs(self) -> Self {
        match self.v.less(T::k(0.0)) {
            Some(true) => self.neg(),
            Some(false) => Jet {
                v: self.v.abs(),
                d: self.d,
            },
            None => Jet {
                v: self.v.abs(),
                d: self.d.map(|d| d.hull(d.neg())),
            },
        }
    }
    #[inline]
    pub fn square(self) -> Self {
        let two_x = self.v.mul(T::k(2.0));
        Jet {
            v: self.v.square(),
            d: self.d.map(|d| two_x.mul(d)),
        }
    }
    #[inline]
    pub fn powi(self, n: i32) -> Self {
        let s = self.v.powi(n - 1).mul(T::k(f64::from(n)));
        Jet {
            v: self.v.powi(n),
            d: self.d.map(|d| s.mul(d)),
        }
    }
    #[inline]
    pub fn sqrt(self) -> Self {
        if self.v.less(T::k(0.0)) == Some(true) {
            return Self::flat(T::k(0.0));
        }
        let v = self.v.sqrt();
        self.chain(v, |r| T::k(0.5).div(r))
    }
    #[inline]
    pub fn exp(self) -> Self {
        let v = self.v.exp();
        self.chain(v, |r| r)
    }
    #[inline]
    pub fn ln(self) -> Self {
        if T::k(0.0).less(self.v) == Some(false) {
            return Self::flat(self.v.ln());
        }
        let x = self.v;
        self.chain(x.ln(), |_| T::k(1.0).div(x))
    }
    #[inline]
    pub fn sin(self) -> Self {
        if N == 0 {
            return Self::flat(self.v.sin());
        }
        let (s, c) = self.v.sin_cos();
        self.chain(s, |_| c)
    }
    #[inline]
    pub fn cos(self) -> Self {
        if N == 0 {
            return Self::flat(self.v.cos());
        }
        let (s, c) = self.v.sin_cos();
        self.chain(c, |_| s.neg())
    }
    #[inline]
    pub fn tan(self) -> Self {
        let v = self.v.tan();
        self.chain(v, |r| T::k(1.0).add(r.square()))
    }
    /// Whether |x| ≥ 1 surely, where asin and acos clamp and stay flat.
    #[inline]
    fn beyond_one(&self) -> bool {
        self.v.abs().less(T::k(1.0)) == Some(false)
    }
    #[inline]
    pub fn asin(self) -> Self {
        if self.beyond_one() {
            return Self::flat(self.v.asin());
        }
        let x = self.v;
        self.chain(x.asin(), |_| {
            T::k(1.0).div(T::k(1.0).sub(x.square()).sqrt())
        })
    }
    #[inline]
    pub fn acos(self) -> Self {
        if self.beyond_one() {
            return Self::flat(self.v.acos());
        }
        let x = self.v;
        self.chain(x.acos(), |_| {
            T::k(-1.0).div(T::k(1.0).sub(x.square()).sqrt())
        })
    }
    #[inline]
    pub fn atan(self) -> Self {
        let x = self.v;
        self.chain(x.atan(), |_| T::k(1.0).div(T::k(1.0).add(x.square())))
    }
    #[inline]
    pub fn atan2(self, x: Self) -> Self {
        let y = self;
        let v = y.v.atan2(x.v);
        if y.v.cut(x.v) {
            return Self::jump(v, false);
        }
        let r2 = x.v.square().add(y.v.square());
        Jet {
            v,
            d: std::array::from_fn(|i| x.v.mul(y.d[i]).sub(y.v.mul(x.d[i])).div(r2)),
        }
    }
    #[inline]
    pub fn step(self, f: fn(f64) -> f64, g: fn(T) -> T) -> Self {
        Self::jump(g(self.v), self.v.steady(f))
    }
    #[inline]
    pub fn pow(self, b: Self) -> Self {
        // aᵇ = exp(b ln a), with a's sign clamped as `ln` clamps it.
        b.mul(self.ln()).exp()
    }
    #[inline]
    pub fn fmod(self, b: Self) -> Self {
        let q = self.v.div(b.v);
        let v = self.v.fmod(b.v);
        if !q.steady(f64::trunc) {
            return Self::jump(v, false);
        }
        let k = q.trunc();
        Jet {
            v,
            d: std::array::from_fn(|i| self.d[i].sub(k.mul(b.d[i]))),
        }
    }
    #[inline]
    pub fn min(self, o: Self) -> Self {
        match self.v.less(o.v) {
            Some(true) => self,
            Some(false) => o,
            None => Jet {
                v: self.v.min(o.v),
                d: std::array::from_fn(|i| self.d[i].hull(o.d[i])),
            },
        }
    }
    #[inline]
    pub fn max(self, o: Self) -> Self {
        match o.v.less(self.v) {
            Some(true) => self,
            Some(false) => o,
            None => Jet {
                v: self.v.max(o.v),
                d: std::array::from_fn(|i| self.d[i].hull(o.d[i])),
            },
        }
    }
    /// A truth value (1 or 0) of a comparison.
    #[inline]
    pub fn truth(b: Option<bool>) -> Self {
        Self::jump(T::truth(b), b.is_some())
    }
    /// Whether the value is surely non-zero (true), surely zero, or unknown.
    #[inline]
    pub fn holds(self) -> Option<bool> {
        self.v.equal(T::k(0.0)).map(|z| !z)
    }
    /// `a` where `c` holds, else `b`; both, and no slope, where unknown.
    #[inline]
    pub fn select(c: Option<bool>, a: Self, b: Self) -> Self {
        match c {
            Some(true) => a,
            Some(false) => b,
            None => Self::jump(a.v.hull(b.v), false),
        }
    }
}

//! Closed intervals of f64, the arithmetic behind conservative field bounds.

/// A closed interval `[lo, hi]`. Bounds may be infinite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl Interval {
    /// `[lo, hi]`.
    pub const fn new(lo: f64, hi: f64) -> Self {
        Interval { lo, hi }
    }

    /// The single point `x`.
    pub const fn point(x: f64) -> Self {
        Interval { lo: x, hi: x }
    }

    /// True when `x` lies in the interval.
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// Width `hi - lo`.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// Scaled by a constant (sign-aware).
    pub fn scale(self, s: f64) -> Interval {
        let a = self.lo * s;
        let b = self.hi * s;
        Interval {
            lo: widen_down(a.min(b)),
            hi: widen_up(a.max(b)),
        }
    }

    /// `c - self`.
    pub fn sub_from(self, c: f64) -> Interval {
        Interval {
            lo: widen_down(c - self.hi),
            hi: widen_up(c - self.lo),
        }
    }

    /// Pointwise max of two intervals.
    pub fn max(self, o: Interval) -> Interval {
        Interval {
            lo: self.lo.max(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    /// Pointwise min of two intervals.
    pub fn min(self, o: Interval) -> Interval {
        Interval {
            lo: self.lo.min(o.lo),
            hi: self.hi.min(o.hi),
        }
    }

    /// The smallest interval holding both.
    pub fn hull(self, o: Interval) -> Interval {
        Interval {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }
}

impl std::ops::Add for Interval {
    type Output = Interval;
    /// Sum of intervals, widened by an ulp-scale margin each side so that
    /// rounding in the evaluator never escapes the bound.
    fn add(self, o: Interval) -> Interval {
        // The field's hottest bound: no NaN check (its terms are finite
        // or one-signed); the function leaves' sums add it ([`Interval::sum`]).
        Interval {
            lo: widen_down(self.lo + o.lo),
            hi: widen_up(self.hi + o.hi),
        }
    }
}

/// Every real number: the bound where nothing better is known (a NaN
/// anywhere in an operation's corners also gives this).
pub const ANY: Interval = Interval::new(f64::NEG_INFINITY, f64::INFINITY);

impl Interval {
    /// Every real number.
    pub const ANY: Interval = ANY;

    /// True when the interval holds 0.
    pub fn has_zero(&self) -> bool {
        self.lo <= 0.0 && self.hi >= 0.0
    }

    /// A NaN bound (from `0 · ∞`, `∞ − ∞`) becomes [`Interval::ANY`]: a bound must
    /// hold every value, and NaN says nothing.
    #[inline]
    fn sane(self) -> Interval {
        if self.lo.is_nan() || self.hi.is_nan() {
            ANY
        } else {
            self
        }
    }

    #[inline]
    fn widened(lo: f64, hi: f64) -> Interval {
        Interval::new(widen_down(lo), widen_up(hi)).sane()
    }

    /// `a + b`, with `∞ − ∞` giving [`Interval::ANY`].
    #[inline]
    pub fn sum(self, o: Interval) -> Interval {
        (self + o).sane()
    }

    /// `|x|`.
    pub fn abs(self) -> Interval {
        if self.lo >= 0.0 {
            self
        } else if self.hi <= 0.0 {
            -self
        } else {
            Interval::new(0.0, (-self.lo).max(self.hi))
        }
    }

    /// `x²`, tighter than `x · x` (which forgets both are the same x).
    pub fn square(self) -> Interval {
        let a = self.abs();
        Interval::widened(a.lo * a.lo, a.hi * a.hi)
    }

    /// `xⁿ` for an integer n (negative powers through the reciprocal).
    pub fn powi(self, n: i32) -> Interval {
        if n == 0 {
            return Interval::point(1.0);
        }
        if n < 0 {
            return Interval::point(1.0) / self.powi(-n);
        }
        let (l, h) = (self.lo.powi(n), self.hi.powi(n));
        let (lo, hi) = if n % 2 == 1 {
            (l, h)
        } else if self.has_zero() {
            (0.0, l.max(h))
        } else {
            (l.min(h), l.max(h))
        };
        // powi rounds once per multiplication: widen by n ulps' worth.
        let slack = f64::from(n) * 2.0 * f64::EPSILON;
        Interval::widened(lo - lo.abs() * slack, hi + hi.abs() * slack)
    }

    /// `√max(x, 0)`: the function leaves' total square root.
    pub fn sqrt(self) -> Interval {
        Interval::widened(self.lo.max(0.0).sqrt(), self.hi.max(0.0).sqrt()).at_least(0.0)
    }

    /// `eˣ`.
    pub fn exp(self) -> Interval {
        Interval::widened(self.lo.exp(), self.hi.exp()).at_least(0.0)
    }

    /// `ln max(x, 0)` (−∞ at and below 0).
    pub fn ln(self) -> Interval {
        Interval::widened(self.lo.max(0.0).ln(), self.hi.max(0.0).ln())
    }

    /// `sin x`: the ends, and ±1 where a peak lies inside.
    pub fn sin(self) -> Interval {
        self.sin_cos().0
    }

    /// `cos x`.
    pub fn cos(self) -> Interval {
        self.sin_cos().1
    }

    /// `sin x` and `cos x` at once: the ends' values, and ±1 wherever a
    /// multiple of π/2 (a peak or trough of one of them) lies inside. On
    /// an interval narrower than 1.5 (well under π) each holds at
    /// most one peak, where the other changes sign between the ends: no
    /// division, no search.
    pub fn sin_cos(self) -> (Interval, Interval) {
        use std::f64::consts::{FRAC_PI_2, TAU};
        if !self.lo.is_finite() || !self.hi.is_finite() {
            // sin(±∞) is NaN.
            return (ANY, ANY);
        }
        let unit = Interval::new(-1.0, 1.0);
        if self.hi - self.lo <= NARROW_TRIG && self.lo.abs().max(self.hi.abs()) <= 1e15 {
            let ((sa, ca), (sb, cb)) = (self.lo.sin_cos(), self.hi.sin_cos());
            let (mut s, mut c) = ([sa.min(sb), sa.max(sb)], [ca.min(cb), ca.max(cb)]);
            // A sign change of cos is a peak of sin (+1 when cos falls
            // through 0, −1 when it rises), and one of sin a peak of cos.
            // A zero at an end counts: its peak's value is that end's.
            match (ca > 0.0, cb > 0.0) {
                (true, false) => s[1] = 1.0,
                (false, true) => s[0] = -1.0,
                _ => {}
            }
            match (sa > 0.0, sb > 0.0) {
                (true, false) => c[0] = -1.0,
                (false, true) => c[1] = 1.0,
                _ => {}
            }
            return (
                Interval::widened(s[0], s[1]).clamp_to(-1.0, 1.0),
                Interval::widened(c[0], c[1]).clamp_to(-1.0, 1.0),
            );
        }
        if self.hi - self.lo >= TAU {
            return (unit, unit);
        }
        let ((sa, ca), (sb, cb)) = (self.lo.sin_cos(), self.hi.sin_cos());
        let (mut s, mut c) = ([sa.min(sb), sa.max(sb)], [ca.min(cb), ca.max(cb)]);
        // The multiples n·π/2 inside, with a little slack so that one at an
        // end counts (counting one too many only widens the bound): n mod 4
        // is 0 at cos = 1, 1 at sin = 1, 2 at cos = −1, 3 at sin = −1.
        let slack = 1e-12 * (1.0 + self.lo.abs().max(self.hi.abs()));
        let first = ((self.lo - slack) / FRAC_PI_2).ceil();
        let last = ((self.hi + slack) / FRAC_PI_2).floor();
        if first.abs() > 1e15 || last - first > 5.0 {
            // Beyond where n + 1 is exact, or an interval the slack made
            // wide: every value.
            return (unit, unit);
        }
        let mut n = first;
        while n <= last {
            match n.rem_euclid(4.0) as u8 {
                0 => c[1] = 1.0,
                1 => s[1] = 1.0,
                2 => c[0] = -1.0,
                _ => s[0] = -1.0,
            }
            n += 1.0;
        }
        (
            Interval::widened(s[0], s[1]).clamp_to(-1.0, 1.0),
            Interval::widened(c[0], c[1]).clamp_to(-1.0, 1.0),
        )
    }

    /// `tan x`: [`Interval::ANY`] across a pole.
    pub fn tan(self) -> Interval {
        use std::f64::consts::PI;
        if !self.lo.is_finite() || !self.hi.is_finite() || self.hi - self.lo >= PI {
            return ANY;
        }
        // Poles at π/2 + kπ; none may lie in [lo, hi].
        let k = ((self.lo - PI / 2.0) / PI).ceil();
        if PI / 2.0 + k * PI <= self.hi + 1e-12 * (1.0 + self.hi.abs()) {
            return ANY;
        }
        Interval::widened(self.lo.tan(), self.hi.tan())
    }

    /// `asin` of x clamped to [−1, 1].
    pub fn asin(self) -> Interval {
        let c = self.clamp_to(-1.0, 1.0);
        Interval::widened(c.lo.asin(), c.hi.asin())
    }

    /// `acos` of x clamped to [−1, 1] (decreasing).
    pub fn acos(self) -> Interval {
        let c = self.clamp_to(-1.0, 1.0);
        Interval::widened(c.hi.acos(), c.lo.acos()).at_least(0.0)
    }

    /// `atan x`.
    pub fn atan(self) -> Interval {
        Interval::widened(self.lo.atan(), self.hi.atan())
    }

    /// `atan2(y, x)` over the rectangle `y × x`: the angles of a convex set
    /// that neither holds the origin nor crosses the cut along −x are
    /// those of its corners; otherwise all of [−π, π].
    pub fn atan2(y: Interval, x: Interval) -> Interval {
        use std::f64::consts::PI;
        let full = Interval::widened(-PI, PI);
        let crosses_cut = x.lo < 0.0 && y.lo < 0.0 && y.hi >= 0.0;
        if (x.has_zero() && y.has_zero()) || crosses_cut {
            return full;
        }
        if ![y.lo, y.hi, x.lo, x.hi].iter().all(|v| v.is_finite()) {
            return full;
        }
        let c = [
            y.lo.atan2(x.lo),
            y.lo.atan2(x.hi),
            y.hi.atan2(x.lo),
            y.hi.atan2(x.hi),
        ];
        let lo = c.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = c.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Interval::widened(lo, hi)
    }

    /// `⌊x⌋`.
    pub fn floor(self) -> Interval {
        Interval::new(self.lo.floor(), self.hi.floor()).sane()
    }

    /// `⌈x⌉`.
    pub fn ceil(self) -> Interval {
        Interval::new(self.lo.ceil(), self.hi.ceil()).sane()
    }

    /// `aᵇ` through `exp(b · ln a)` with a clamped to ≥ 0 (use
    /// [`Interval::powi`] for integer exponents of signed bases).
    pub fn pow(self, b: Interval) -> Interval {
        (b * self.ln()).exp()
    }

    /// `fmod(a, b)`: the remainder with a's sign, `|r| < |b|` and
    /// `|r| ≤ |a|`; exact where a stays within one period of a constant b.
    pub fn fmod(self, b: Interval) -> Interval {
        if !self.lo.is_finite() || !self.hi.is_finite() || b.has_zero() {
            // fmod(±∞, b) and fmod(a, 0) are NaN.
            return ANY;
        }
        let m = b.abs().hi;
        if b.lo == b.hi && b.lo != 0.0 && self.lo.is_finite() && self.hi.is_finite() {
            let c = b.lo.abs();
            let (ka, kb) = ((self.lo / c).trunc(), (self.hi / c).trunc());
            // Same quotient and no sign change: r = a − k·c, increasing.
            if ka == kb && (self.lo >= 0.0 || self.hi <= 0.0) {
                // k·c rounds at a's scale, not the remainder's.
                let e = 4.0 * f64::EPSILON * self.abs().hi;
                return Interval::widened(self.lo - ka * c - e, self.hi - ka * c + e);
            }
        }
        let r = if self.lo >= 0.0 {
            Interval::new(0.0, m)
        } else if self.hi <= 0.0 {
            Interval::new(-m, 0.0)
        } else {
            Interval::new(-m, m)
        };
        let a = self.abs().hi;
        Interval::new(r.lo.max(-a), r.hi.min(a)).sane()
    }

    /// Clamped below at `v` (a bound known from the function's range).
    fn at_least(self, v: f64) -> Interval {
        Interval::new(self.lo.max(v), self.hi.max(v))
    }

    /// Clamped into `[lo, hi]`.
    pub fn clamp_to(self, lo: f64, hi: f64) -> Interval {
        Interval::new(self.lo.clamp(lo, hi), self.hi.clamp(lo, hi))
    }
}

impl std::ops::Neg for Interval {
    type Output = Interval;
    #[inline]
    fn neg(self) -> Interval {
        Interval::new(-self.hi, -self.lo)
    }
}

impl std::ops::Sub for Interval {
    type Output = Interval;
    #[inline]
    fn sub(self, o: Interval) -> Interval {
        Interval::widened(self.lo - o.hi, self.hi - o.lo)
    }
}

impl std::ops::Mul for Interval {
    type Output = Interval;
    /// The corners' extremes; `0 · ∞` makes [`Interval::ANY`].
    #[inline]
    fn mul(self, o: Interval) -> Interval {
        let p = [
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ];
        if p[0].is_nan() | p[1].is_nan() | p[2].is_nan() | p[3].is_nan() {
            return ANY;
        }
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Interval::new(widen_down(lo), widen_up(hi))
    }
}

impl std::ops::Div for Interval {
    type Output = Interval;
    /// [`Interval::ANY`] where the divisor may be 0.
    #[inline]
    fn div(self, o: Interval) -> Interval {
        if o.has_zero() {
            return ANY;
        }
        let p = [
            self.lo / o.lo,
            self.lo / o.hi,
            self.hi / o.lo,
            self.hi / o.hi,
        ];
        if p[0].is_nan() | p[1].is_nan() | p[2].is_nan() | p[3].is_nan() {
            return ANY;
        }
        let lo = p[0].min(p[1]).min(p[2].min(p[3]));
        let hi = p[0].max(p[1]).max(p[2].max(p[3]));
        Interval::widened(lo, hi)
    }
}

/// One relative ulp-ish step toward -inf; keeps bounds conservative under
/// the evaluator's own rounding.
/// The widths up to which [`Interval::sin_cos`] finds peaks by the signs
/// at the ends: well under π, so that rounding cannot hide a second one.
const NARROW_TRIG: f64 = 1.5;

pub(crate) fn widen_down(x: f64) -> f64 {
    if x.is_finite() {
        x - (x.abs() * 4.0 * f64::EPSILON + f64::MIN_POSITIVE)
    } else {
        x
    }
}

/// One relative ulp-ish step toward +inf.
pub(crate) fn widen_up(x: f64) -> f64 {
    if x.is_finite() {
        x + (x.abs() * 4.0 * f64::EPSILON + f64::MIN_POSITIVE)
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_is_conservative() {
        let a = Interval::new(-1.0, 2.0);
        let b = Interval::new(0.5, 0.75);
        let s = a + b;
        assert!(s.lo <= -0.5 && s.hi >= 2.75);
        let n = a.scale(-2.0);
        assert!(n.lo <= -4.0 && n.hi >= 2.0);
        let d = b.sub_from(1.0);
        assert!(d.lo <= 0.25 && d.hi >= 0.5);
        assert_eq!(a.max(b), Interval::new(0.5, 2.0));
        assert_eq!(a.min(b), Interval::new(-1.0, 0.75));
    }

    /// Narrow intervals find their peaks by the signs at the ends: they
    /// hold dense samples, far from 0 and across peaks and troughs, and
    /// are the range the samples span (to rounding).
    #[test]
    fn narrow_sin_cos_holds_its_samples_and_is_tight() {
        use std::f64::consts::{FRAC_PI_2, PI};
        let centres = [0.0, 0.3, FRAC_PI_2, PI, -FRAC_PI_2, 2.0, -7.1, 1e3, 1e6];
        for &centre in &centres {
            for &r in &[0.0, 1e-9, 1e-4, 0.01, 0.1, 0.5, 0.5 * NARROW_TRIG] {
                for shift in [-r, 0.0, 0.7 * r] {
                    let a = Interval::new(centre + shift - r, centre + shift + r);
                    let (s, c) = a.sin_cos();
                    let (mut sr, mut cr) = ([f64::MAX, f64::MIN], [f64::MAX, f64::MIN]);
                    for k in 0..=4000 {
                        let x = (a.lo + (a.hi - a.lo) * k as f64 / 4000.0).min(a.hi);
                        let (sx, cx) = x.sin_cos();
                        assert!(
                            s.contains(sx) && c.contains(cx),
                            "{a:?} at {x}: {s:?} {c:?}"
                        );
                        sr = [sr[0].min(sx), sr[1].max(sx)];
                        cr = [cr[0].min(cx), cr[1].max(cx)];
                    }
                    // Samples 4000 apart miss at most (w/4000)²/2 of a peak.
                    let slack = 1e-12 + (2.0 * r / 4000.0).powi(2);
                    assert!(
                        s.hi - s.lo <= sr[1] - sr[0] + slack,
                        "sin {a:?}: {s:?} {sr:?}"
                    );
                    assert!(
                        c.hi - c.lo <= cr[1] - cr[0] + slack,
                        "cos {a:?}: {c:?} {cr:?}"
                    );
                }
            }
        }
    }

    /// Every operator holds the values at sampled points of its inputs,
    /// ends and interiors, over intervals of every sign and width.
    #[test]
    fn every_operator_holds_its_samples() {
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        type Un = (&'static str, fn(Interval) -> Interval, fn(f64) -> f64);
        let unary: [Un; 16] = [
            ("abs", Interval::abs, f64::abs),
            ("square", Interval::square, |x| x * x),
            ("sqrt", Interval::sqrt, |x| x.max(0.0).sqrt()),
            ("exp", Interval::exp, f64::exp),
            ("ln", Interval::ln, |x| x.max(0.0).ln()),
            ("sin", Interval::sin, f64::sin),
            ("cos", Interval::cos, f64::cos),
            ("sin of sin_cos", |a| a.sin_cos().0, f64::sin),
            ("cos of sin_cos", |a| a.sin_cos().1, f64::cos),
            ("tan", Interval::tan, f64::tan),
            ("asin", Interval::asin, |x| x.clamp(-1.0, 1.0).asin()),
            ("acos", Interval::acos, |x| x.clamp(-1.0, 1.0).acos()),
            ("atan", Interval::atan, f64::atan),
            ("floor", Interval::floor, f64::floor),
            ("cube", |a| a.powi(3), |x| x.powi(3)),
            ("inverse square", |a| a.powi(-2), |x| x.powi(-2)),
        ];
        type Bin = (
            &'static str,
            fn(Interval, Interval) -> Interval,
            fn(f64, f64) -> f64,
        );
        let binary: [Bin; 8] = [
            ("sum", Interval::sum, |x, y| x + y),
            ("sub", |a, b| a - b, |x, y| x - y),
            ("mul", |a, b| a * b, |x, y| x * y),
            ("div", |a, b| a / b, |x, y| x / y),
            ("atan2", Interval::atan2, f64::atan2),
            ("pow", Interval::pow, |x, y| (y * x.max(0.0).ln()).exp()),
            ("fmod", Interval::fmod, |x, y| x % y),
            (
                "fmod by constant",
                |a, _| a.fmod(Interval::point(0.7)),
                |x, _| x % 0.7,
            ),
        ];
        let mut iv = |scale: f64| {
            let (a, b) = ((rnd() - 0.5) * scale, (rnd() - 0.5) * scale);
            Interval::new(a.min(b), a.max(b))
        };
        for round in 0..4000 {
            let scale = [0.1, 2.0, 20.0, 2000.0][round % 4];
            let (a, b) = (iv(scale), iv(scale));
            for k in 0..=8 {
                let t = k as f64 / 8.0;
                let x = (a.lo + (a.hi - a.lo) * t).clamp(a.lo, a.hi);
                let y = (b.hi - (b.hi - b.lo) * t).clamp(b.lo, b.hi);
                for (name, op, f) in unary {
                    let (r, v) = (op(a), f(x));
                    assert!(
                        v.is_nan() || r.contains(v),
                        "{name}({a:?}) = {r:?} misses {name}({x}) = {v}"
                    );
                }
                for (name, op, f) in binary {
                    let (r, v) = (op(a, b), f(x, y));
                    assert!(
                        v.is_nan() || r.contains(v) || (v.is_infinite() && r == ANY),
                        "{name}({a:?}, {b:?}) = {r:?} misses {name}({x}, {y}) = {v}"
                    );
                }
            }
        }
    }

    #[test]
    fn trig_bounds_are_tight_where_monotone() {
        let s = Interval::new(0.1, 0.2).sin();
        assert!(s.lo >= 0.1f64.sin() - 1e-12 && s.hi <= 0.2f64.sin() + 1e-12);
        assert_eq!(Interval::new(1.0, 2.0).sin().hi, 1.0);
        assert_eq!(Interval::new(3.0, 3.5).cos().lo, -1.0);
        assert_eq!(Interval::new(1.5, 1.7).tan(), ANY);
        assert_eq!(Interval::new(-1.0, 8.0).cos(), Interval::new(-1.0, 1.0));
        // sin(∞) is NaN: no bound but ANY holds it.
        assert_eq!(Interval::new(0.0, f64::INFINITY).sin(), ANY);
        // Far out, where n·π/2 steps are not exact, the bound is [−1, 1].
        assert_eq!(Interval::point(1e20).cos(), Interval::new(-1.0, 1.0));
    }
}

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
        Interval {
            lo: widen_down(self.lo + o.lo),
            hi: widen_up(self.hi + o.hi),
        }
    }
}

/// One relative ulp-ish step toward -inf; keeps bounds conservative under
/// the evaluator's own rounding.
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
}

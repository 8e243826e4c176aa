//! The combining operators, shared by every evaluator so that they agree
//! exactly: values, gradients and interval bounds.

use crate::interval::{widen_down, widen_up};
use crate::Interval;
use glam::DVec3;

/// Max of a non-empty sequence.
#[inline]
pub fn fold_max(mut it: impl Iterator<Item = f64>) -> f64 {
    let first = it.next().unwrap_or(0.0);
    it.fold(first, f64::max)
}

/// Min of a non-empty sequence.
#[inline]
pub fn fold_min(mut it: impl Iterator<Item = f64>) -> f64 {
    let first = it.next().unwrap_or(0.0);
    it.fold(first, f64::min)
}

/// `min(F₀, 2·iso − F₁, 2·iso − F₂, …)`: inside the first, outside the rest.
#[inline]
pub fn fold_difference(mut it: impl Iterator<Item = f64>, iso: f64) -> f64 {
    let first = it.next().unwrap_or(0.0);
    it.fold(first, |a, v| a.min(2.0 * iso - v))
}

/// `vⁿ` for `v ≥ 0`: by multiplication for small whole `n` (the usual
/// exponents; `powf` was half of a smooth union's meshing time), else
/// `powf`. Every evaluator goes through here, so they agree bit for bit.
#[inline]
pub fn pow_n(v: f64, n: f64) -> f64 {
    match n {
        1.0 => v,
        2.0 => v * v,
        3.0 => v * v * v,
        4.0 => {
            let v2 = v * v;
            v2 * v2
        }
        _ => v.powf(n),
    }
}

/// `s^(1/n)` for `s ≥ 0`: `sqrt` and `cbrt` where they apply, else `powf`.
#[inline]
pub fn root_n(s: f64, n: f64) -> f64 {
    match n {
        1.0 => s,
        2.0 => s.sqrt(),
        3.0 => cbrt(s),
        _ => s.powf(1.0 / n),
    }
}

/// Cube root by a bit-level estimate, two Halley steps (cubic
/// convergence: 5e-2 → 1e-4 → 1e-12) and a Newton step, a few times faster
/// than the soft `f64::cbrt` Rust links, and plain arithmetic, so the same
/// bits everywhere. Zero, subnormals and non-finite values take `f64::cbrt`.
#[inline]
pub fn cbrt(x: f64) -> f64 {
    if !(x.abs() >= f64::MIN_POSITIVE && x.is_finite()) {
        return x.cbrt();
    }
    let a = x.abs();
    // The exponent divided by 3, the mantissa roughly too.
    let mut y = f64::from_bits(a.to_bits() / 3 + 0x2a9f_7893_782d_a1ce);
    for _ in 0..2 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * a) / (2.0 * y3 + a);
    }
    // A last Newton step on the residual rounds to within an ulp.
    let y2 = y * y;
    y -= (y2 * y - a) / (3.0 * y2);
    y.copysign(x)
}

/// Ricci's super-elliptic union `(Σ max(Fᵢ, 0)ⁿ)^(1/n)`.
#[inline]
pub fn smooth_union(it: impl Iterator<Item = f64>, n: f64) -> f64 {
    let s = it.fold(0.0, |s, v| s + pow_n(v.max(0.0), n));
    root_n(s, n)
}

/// Gradient of the smooth union from the children's values and gradients.
pub fn smooth_union_gradient(vals: &[(f64, DVec3)], n: f64) -> DVec3 {
    let total = smooth_union(vals.iter().map(|v| v.0), n);
    if total <= 0.0 {
        return DVec3::ZERO;
    }
    vals.iter()
        .filter(|(v, _)| *v > 0.0)
        .fold(DVec3::ZERO, |g, (v, gv)| {
            g + *gv * pow_n(v / total, n - 1.0)
        })
}

/// Bound of a max.
pub fn bound_max(mut it: impl Iterator<Item = Interval>) -> Interval {
    let first = it.next().unwrap_or(Interval::point(0.0));
    it.fold(first, Interval::max)
}

/// Bound of a min.
pub fn bound_min(mut it: impl Iterator<Item = Interval>) -> Interval {
    let first = it.next().unwrap_or(Interval::point(0.0));
    it.fold(first, Interval::min)
}

/// Bound of a difference.
pub fn bound_difference(mut it: impl Iterator<Item = Interval>, iso: f64) -> Interval {
    let first = it.next().unwrap_or(Interval::point(0.0));
    it.fold(first, |a, v| a.min(v.sub_from(2.0 * iso)))
}

/// Bound of a smooth union (monotone in each child).
pub fn bound_smooth_union(it: impl Iterator<Item = Interval>, n: f64) -> Interval {
    let (lo, hi) = it.fold((0.0, 0.0), |(lo, hi), v| {
        (lo + pow_n(v.lo.max(0.0), n), hi + pow_n(v.hi.max(0.0), n))
    });
    let lo = root_n(lo, n);
    let hi = root_n(hi, n);
    Interval::new(
        widen_down(lo * (1.0 - 1e-12)).max(0.0),
        widen_up(hi * (1.0 + 1e-12)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cbrt_is_within_an_ulp() {
        let mut x = 1e-300;
        while x < 1e300 {
            for v in [x, -x, x * 1.37, x * 2.9] {
                let (a, b) = (cbrt(v), v.cbrt());
                let ulps = (a.to_bits() as i64 - b.to_bits() as i64).abs();
                assert!(ulps <= 1, "{v}: {a} vs {b}");
            }
            x *= 1.9;
        }
        assert_eq!(cbrt(27.0), 3.0);
        assert_eq!(cbrt(0.0), 0.0);
        assert!(cbrt(f64::NAN).is_nan());
    }

    #[test]
    fn whole_powers_match_powf() {
        for v in [0.0, 0.3, 1.0, 2.5, 1e-5, 7e3] {
            for n in [1.0, 2.0, 3.0, 4.0, 2.5] {
                let (a, b) = (pow_n(v, n), f64::powf(v, n));
                assert!((a - b).abs() <= b * 1e-15, "{v}^{n}: {a} vs {b}");
                let r = root_n(a, n);
                assert!((r - v).abs() <= v * 1e-15, "root {n} of {a}: {r}");
            }
        }
    }
}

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

/// Ricci's super-elliptic union `(Σ max(Fᵢ, 0)ⁿ)^(1/n)`.
#[inline]
pub fn smooth_union(it: impl Iterator<Item = f64>, n: f64) -> f64 {
    let s = it.fold(0.0, |s, v| s + v.max(0.0).powf(n));
    s.powf(1.0 / n)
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
            g + *gv * (v / total).powf(n - 1.0)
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
        (lo + v.lo.max(0.0).powf(n), hi + v.hi.max(0.0).powf(n))
    });
    let lo = lo.powf(1.0 / n);
    let hi = hi.powf(1.0 / n);
    Interval::new(
        widen_down(lo * (1.0 - 1e-12)).max(0.0),
        widen_up(hi * (1.0 + 1e-12)),
    )
}

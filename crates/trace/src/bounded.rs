//! One span of a swept blend whose terms are not all polynomials along the
//! ray (Nishimura, inverse square, Gaussian, rational potentials): each
//! term is `strength · p(q(s))` with `q(s)` an exact quadratic on the span,
//! so its range and its slope over a part of the span are tight (p is
//! monotone in q, q′ is linear in s). Parts whose value bound clears iso are
//! settled, parts whose slope bound excludes zero hold at most one
//! crossing and take one regula falsi solve, and the rest are halved.

use crate::roots::regula_falsi;
use blobtree_field::{Aabb, Interval, Potential, Primitive};
use glam::DVec3;

/// Parts are halved down to this fraction of the span.
const MIN_PART: f64 = 1e-9;
/// Roots are refined to this fraction of the span.
const ROOT_TOL: f64 = 1e-14;

/// A term of the span.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Term {
    /// `strength · potential(a s² + b s + c)`.
    Quadratic(Quadratic),
    /// A primitive whose q is not piecewise quadratic along a line (discs,
    /// circles), at `o + s d`: bounded through the field crate's box
    /// bounds of its value and slope. The index is the caller's.
    Field { prim: u32, o: DVec3, d: DVec3 },
}

/// The primitives behind [`Term::Field`]s, by index.
pub(crate) type Prims<'p> = dyn Fn(u32) -> &'p Primitive + 'p;

/// `strength · potential(a s² + b s + c)`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Quadratic {
    pub q: (f64, f64, f64),
    pub strength: f64,
    pub potential: Potential,
}

impl Term {
    #[inline]
    fn value(&self, s: f64, prim: &Prims<'_>) -> f64 {
        match self {
            Term::Quadratic(t) => t.value(s),
            Term::Field { prim: k, o, d } => prim(*k).value(*o + *d * s),
        }
    }

    fn bounds(&self, s0: f64, s1: f64, prim: &Prims<'_>) -> (Interval, Interval) {
        match self {
            Term::Quadratic(t) => t.bounds(s0, s1),
            Term::Field { prim: k, o, d } => {
                prim(*k).bound_slope(&Aabb::new(*o + *d * s0, *o + *d * s1), *d)
            }
        }
    }
}

impl Quadratic {
    #[inline]
    fn q_at(&self, s: f64) -> f64 {
        let (a, b, c) = self.q;
        ((a * s + b) * s + c).max(0.0)
    }

    #[inline]
    fn value(&self, s: f64) -> f64 {
        self.strength * self.potential.value_q(self.q_at(s))
    }

    /// Bounds of the value and of d/ds over `[s0, s1]`.
    fn bounds(&self, s0: f64, s1: f64) -> (Interval, Interval) {
        let (a, b, _) = self.q;
        let (q0, q1) = (self.q_at(s0), self.q_at(s1));
        let mut lo = q0.min(q1);
        let hi = q0.max(q1);
        if a > 0.0 {
            let v = -b / (2.0 * a);
            if v > s0 && v < s1 {
                lo = lo.min(self.q_at(v));
            }
        }
        // Rounding of the quadratic, relative to its size.
        let e = 1e-13 * (1.0 + hi);
        let q = Interval::new((lo - e).max(0.0), hi + e);
        let p = self.potential.bound_q(q);
        let dq = Interval::new(2.0 * a * s0 + b - e, 2.0 * a * s1 + b + e);
        let dp = self.potential.derivative_bound_q(q);
        let slope = mul(mul(dp, dq), Interval::point(self.strength));
        (p.scale(self.strength), slope)
    }
}

fn mul(a: Interval, b: Interval) -> Interval {
    let p = [a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi];
    if p.iter().any(|x| x.is_nan()) {
        return Interval::new(f64::NEG_INFINITY, f64::INFINITY);
    }
    let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let w = 4.0 * f64::EPSILON * lo.abs().max(hi.abs());
    Interval::new(lo - w, hi + w)
}

/// Calls `set(inside, s)` at every change of inside state (`Σ terms > iso`)
/// over `[0, 1]`, in order, starting with the state at 0. `set` returns
/// true to stop early (a first hit found); so does this.
/// `prim(k)` is the primitive of a [`Term::Field`].
pub(crate) fn solve(
    terms: &[Term],
    iso: f64,
    prim: &Prims<'_>,
    set: &mut dyn FnMut(bool, f64) -> bool,
) -> bool {
    part(terms, iso, prim, 0.0, 1.0, set)
}

fn part(
    terms: &[Term],
    iso: f64,
    prim: &Prims<'_>,
    s0: f64,
    s1: f64,
    set: &mut dyn FnMut(bool, f64) -> bool,
) -> bool {
    let (v, d) = terms
        .iter()
        .fold((Interval::point(0.0), Interval::point(0.0)), |(v, d), t| {
            let (a, b) = t.bounds(s0, s1, prim);
            (v + a, d + b)
        });
    if v.lo > iso {
        return set(true, s0);
    }
    if v.hi <= iso {
        return set(false, s0);
    }
    if d.lo > 0.0 || d.hi < 0.0 || s1 - s0 <= MIN_PART {
        // Monotone (or as small as it gets): the ends decide.
        let g = |s: f64| terms.iter().map(|t| t.value(s, prim)).sum::<f64>() - iso;
        let (g0, g1) = (g(s0), g(s1));
        if set(g0 > 0.0, s0) {
            return true;
        }
        if (g0 > 0.0) != (g1 > 0.0) {
            let r = regula_falsi(g, s0, s1, ROOT_TOL);
            return set(g1 > 0.0, r);
        }
        return false;
    }
    let m = 0.5 * (s0 + s1);
    part(terms, iso, prim, s0, m, set) || part(terms, iso, prim, m, s1, set)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two Nishimura terms whose sum crosses iso twice: both crossings are
    /// found, and they are where the sum equals iso.
    #[test]
    fn finds_both_crossings() {
        let nishimura = blobtree_field::ALL_POTENTIALS
            .into_iter()
            .find(|p| p.kind() == "nishimura")
            .expect("listed");
        let t = |c: f64| {
            Term::Quadratic(Quadratic {
                q: (16.0, -32.0 * c, 16.0 * c * c),
                strength: 1.0,
                // Nishimura's metaball, the field crate's own test value.
                potential: nishimura,
            })
        };
        let terms = [t(0.4), t(0.6)];
        let iso = 0.5;
        let mut seen = Vec::new();
        let none = |_: u32| -> &Primitive { unreachable!("no field terms") };
        solve(&terms, iso, &none, &mut |inside, s| {
            if seen.last().map(|x: &(bool, f64)| x.0) != Some(inside) {
                seen.push((inside, s));
            }
            false
        });
        let states: Vec<bool> = seen.iter().map(|x| x.0).collect();
        assert_eq!(states, [false, true, false], "{seen:?}");
        for &(_, s) in &seen[1..] {
            let f: f64 = terms.iter().map(|x| x.value(s, &none)).sum();
            assert!((f - iso).abs() < 1e-9, "{s}: {f}");
        }
    }
}

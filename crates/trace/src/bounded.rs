//! One span of a swept blend whose terms are not all polynomials along the
//! ray (Nishimura, inverse square, Gaussian, rational potentials): each
//! term is `strength · p(q(s))` with `q(s)` an exact quadratic on the span,
//! so its range and its slope over a part of the span are tight (p is
//! monotone in q, q′ is linear in s). Parts whose value bound clears iso are
//! settled, parts whose slope bound excludes zero hold at most one
//! crossing and take one regula falsi solve, and the rest are halved.
//!
//! The terms may also fall into groups combined by a smooth union,
//! `(Σ max(g, 0)ⁿ)^(1/n)`: it is nondecreasing in every group, so its range
//! over a part is the union of the groups' ends, and it is monotone wherever
//! every group that can be positive is.

use crate::roots::bernstein::{bernstein, split};
use crate::roots::{eval, regula_falsi_from};
use blobtree_field::{ops, Aabb, Interval, Potential, Primitive};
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

/// How the terms make the field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Combine {
    /// Their sum.
    Sum,
    /// A smooth union of the groups' sums, with exponent `n ≥ 1`; term `i`
    /// is in group `groups[i] < MAX_GROUPS`.
    Smooth(f64),
}

/// The most groups a smooth union of sweeps takes.
pub(crate) const MAX_GROUPS: usize = 16;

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
        let slope = (dp * dq).scale(self.strength);
        (p.scale(self.strength), slope)
    }
}

/// The terms of one span and how they combine.
pub(crate) struct Span<'a, 'p> {
    pub terms: &'a [Term],
    /// Each term's group, for [`Combine::Smooth`] (empty for a sum).
    pub groups: &'a [u32],
    pub combine: Combine,
    pub iso: f64,
    /// The primitive of a [`Term::Field`].
    pub prim: &'a Prims<'p>,
}

/// Calls `set(inside, s)` at every change of inside state (field > iso)
/// over `[0, 1]`, in order, starting with the state at 0. `set` returns
/// true to stop early (a first hit found); so does this.
pub(crate) fn solve(span: &Span<'_, '_>, set: &mut dyn FnMut(bool, f64) -> bool) -> bool {
    part(span, 0.0, 1.0, set)
}

impl Span<'_, '_> {
    /// The field less iso at `s`.
    fn value(&self, s: f64) -> f64 {
        let v = |t: &Term| t.value(s, self.prim);
        match self.combine {
            Combine::Sum => self.terms.iter().map(v).sum::<f64>() - self.iso,
            Combine::Smooth(n) => {
                let mut g = [0.0; MAX_GROUPS];
                for (t, &k) in self.terms.iter().zip(self.groups) {
                    g[k as usize] += v(t);
                }
                ops::smooth_union(g.into_iter(), n) - self.iso
            }
        }
    }

    /// Bounds of the field over `[s0, s1]`, and whether it is monotone there.
    fn bounds(&self, s0: f64, s1: f64) -> (Interval, bool) {
        let b = |t: &Term| t.bounds(s0, s1, self.prim);
        let zero = (Interval::point(0.0), Interval::point(0.0));
        let add = |(v, d): (Interval, Interval), (a, b): (Interval, Interval)| (v + a, d + b);
        match self.combine {
            Combine::Sum => {
                let (v, d) = self.terms.iter().map(b).fold(zero, add);
                (v, d.lo > 0.0 || d.hi < 0.0)
            }
            Combine::Smooth(n) => {
                let mut g = [zero; MAX_GROUPS];
                for (t, &k) in self.terms.iter().zip(self.groups) {
                    g[k as usize] = add(g[k as usize], b(t));
                }
                let lo = ops::smooth_union(g.iter().map(|x| x.0.lo), n);
                let hi = ops::smooth_union(g.iter().map(|x| x.0.hi), n);
                // dF/ds = Σ wₖ gₖ′ with wₖ ≥ 0, and wₖ = 0 where gₖ ≤ 0.
                let live = g.iter().filter(|x| x.0.hi > 0.0);
                let up = live.clone().all(|x| x.1.lo > 0.0);
                let down = live.clone().all(|x| x.1.hi < 0.0);
                // Rounding of the powers, relative to the value.
                let e = 1e-13 * hi.abs();
                (Interval::new(lo - e, hi + e), up || down)
            }
        }
    }
}

/// A part that is monotone (or as small as it gets), `g` the field less
/// iso: the ends decide, and a sign change is one crossing.
fn settle(
    g: impl Fn(f64) -> f64,
    s0: f64,
    s1: f64,
    set: &mut dyn FnMut(bool, f64) -> bool,
) -> bool {
    let (g0, g1) = (g(s0), g(s1));
    if set(g0 > 0.0, s0) {
        return true;
    }
    if (g0 > 0.0) != (g1 > 0.0) {
        let r = regula_falsi_from(g, (s0, g0), (s1, g1), ROOT_TOL);
        return set(g1 > 0.0, r);
    }
    false
}

fn part(span: &Span<'_, '_>, s0: f64, s1: f64, set: &mut dyn FnMut(bool, f64) -> bool) -> bool {
    let iso = span.iso;
    let (v, monotone) = span.bounds(s0, s1);
    if v.lo > iso {
        return set(true, s0);
    }
    if v.hi <= iso {
        return set(false, s0);
    }
    // NaN bounds (no model reaches them: validation caps magnitudes) would
    // never settle: the ends decide instead of halving without end.
    if monotone || s1 - s0 <= MIN_PART || v.lo.is_nan() || v.hi.is_nan() {
        return settle(|s| span.value(s), s0, s1, set);
    }
    let m = 0.5 * (s0 + s1);
    part(span, s0, m, set) || part(span, m, s1, set)
}

/// Calls `set(inside, s)` as [`solve`] does, for the smooth union with
/// exponent `n` of polynomials on [0, 1] (power form, degree `deg` ≤ 6):
/// the groups of a span of polynomial terms. Parts are bounded by each
/// group's Bernstein coefficients, halved by de Casteljau.
pub(crate) fn solve_groups(
    polys: &[[f64; 7]],
    deg: usize,
    n: f64,
    iso: f64,
    set: &mut dyn FnMut(bool, f64) -> bool,
) -> bool {
    let mut bs = [[0.0; 7]; MAX_GROUPS];
    for (b, p) in bs.iter_mut().zip(polys) {
        *b = bernstein(&p[..=deg]).0;
    }
    let g = Groups { polys, deg, n, iso };
    g.part(&bs[..polys.len()], 0.0, 1.0, set)
}

struct Groups<'a> {
    polys: &'a [[f64; 7]],
    deg: usize,
    n: f64,
    iso: f64,
}

impl Groups<'_> {
    fn value(&self, s: f64) -> f64 {
        let v = self.polys.iter().map(|p| eval(&p[..=self.deg], s));
        ops::smooth_union(v, self.n) - self.iso
    }

    fn part(
        &self,
        bs: &[[f64; 7]],
        s0: f64,
        s1: f64,
        set: &mut dyn FnMut(bool, f64) -> bool,
    ) -> bool {
        let len = self.deg + 1;
        // Each group's range is in its coefficients' hull, and it rises
        // (falls) where their differences are all positive (negative).
        let mut lo = [0.0; MAX_GROUPS];
        let mut hi = [0.0; MAX_GROUPS];
        let (mut up, mut down) = (true, true);
        for (k, b) in bs.iter().enumerate() {
            let b = &b[..len];
            let (l, h) = b
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            // Rounding of the conversion and the halvings.
            let e = 1e-12 * l.abs().max(h.abs());
            (lo[k], hi[k]) = (l - e, h + e);
            if hi[k] > 0.0 {
                up &= b.windows(2).all(|w| w[1] > w[0]);
                down &= b.windows(2).all(|w| w[1] < w[0]);
            }
        }
        let groups = bs.len();
        if ops::smooth_union(lo[..groups].iter().copied(), self.n) > self.iso {
            return set(true, s0);
        }
        if ops::smooth_union(hi[..groups].iter().copied(), self.n) <= self.iso {
            return set(false, s0);
        }
        if up || down || s1 - s0 <= MIN_PART {
            return settle(|s| self.value(s), s0, s1, set);
        }
        let mut l = [[0.0; 7]; MAX_GROUPS];
        let mut r = [[0.0; 7]; MAX_GROUPS];
        for k in 0..groups {
            (l[k], r[k]) = split(&bs[k][..len]);
        }
        let m = 0.5 * (s0 + s1);
        self.part(&l[..groups], s0, m, set) || self.part(&r[..groups], m, s1, set)
    }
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
        let span = Span {
            terms: &terms,
            groups: &[],
            combine: Combine::Sum,
            iso,
            prim: &none,
        };
        solve(&span, &mut |inside, s| {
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

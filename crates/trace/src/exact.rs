//! Exact spans of a blend of point (and anisotropic point) primitives
//! whose potentials are polynomials in r²: along a ray each one is a
//! polynomial in t inside its support. Entry and exit events come from an
//! obvhs BVH over the supports; between events the sum is one polynomial,
//! rebuilt in s = (t − ta)/(tb − ta) ∈ [0, 1] for conditioning, skipped when
//! its Bernstein coefficients share a sign, and solved otherwise.

use crate::camera::Ray;
use crate::intervals::{End, Span, Spans};
use crate::roots;
use blobtree_field::{Aabb, Primitive, Skeleton};
use glam::DVec3;
use obvhs::cwbvh::{builder::build_cwbvh, CwBvh};

/// Highest degree in s of a span polynomial (degree 3 in r², times 2).
const MAX_DEGREE: usize = 6;

/// A primitive of an exact blend.
#[derive(Clone, Debug)]
pub(crate) struct PolyPrim {
    center: DVec3,
    /// Per-axis metric (1 for a point, 1/axes for an ellipsoid), times 1/R.
    metric: DVec3,
    strength: f64,
    coeffs: &'static [f64],
    /// The source primitive, for gradients and materials.
    pub prim: Primitive,
}

impl PolyPrim {
    /// `Some` for point and ellipsoid skeletons with polynomial potentials.
    pub fn new(p: &Primitive) -> Option<PolyPrim> {
        let coeffs = p.potential.coefficients()?;
        // The written-out quadratic-in-q path below assumes (1 − q)².
        debug_assert!(coeffs.len() != 3 || coeffs == [1.0, -2.0, 1.0]);
        let (center, axes) = match p.skeleton {
            Skeleton::Point { center } => (center, DVec3::ONE),
            Skeleton::Ellipsoid { center, axes } => (center, axes),
            _ => return None,
        };
        Some(PolyPrim {
            center,
            metric: 1.0 / (axes * p.radius),
            strength: p.strength,
            coeffs,
            prim: p.clone(),
        })
    }

    /// q(t) = A t² + B t + C along the ray, as (A, B, C).
    #[inline]
    fn q_along(&self, origin: DVec3, dir: DVec3) -> (f64, f64, f64) {
        if self.metric.x == self.metric.y && self.metric.y == self.metric.z {
            // A point: one scale for every axis.
            let m2 = self.metric.x * self.metric.x;
            let e = origin - self.center;
            return (
                dir.length_squared() * m2,
                2.0 * e.dot(dir) * m2,
                e.length_squared() * m2,
            );
        }
        let e = (origin - self.center) * self.metric;
        let d = dir * self.metric;
        (d.length_squared(), 2.0 * e.dot(d), e.length_squared())
    }
}

/// An exact blend: the primitives and a BVH over their supports.
pub(crate) struct ExactBlend {
    pub prims: Vec<PolyPrim>,
    bvh: Option<CwBvh>,
    pub support: Aabb,
    /// First window of a first-hit sweep: a few support diameters.
    window: f64,
}

/// Below this many primitives a linear scan beats the BVH.
const BVH_MIN: usize = 8;

impl ExactBlend {
    pub fn new(prims: Vec<PolyPrim>) -> ExactBlend {
        let boxes: Vec<Aabb> = prims.iter().map(|p| p.prim.support()).collect();
        let support = boxes.iter().fold(Aabb::EMPTY, |a, b| a.union(b));
        let pad = 1e-5 * (1.0 + support.size().max_element());
        let bvh = (prims.len() >= BVH_MIN).then(|| {
            let f32_boxes: Vec<_> = boxes
                .iter()
                .map(|b| b.expand(pad).to_f32_outward())
                .collect();
            let mut t = std::time::Duration::ZERO;
            // A compressed wide BVH (8 children per node) traverses faster
            // than a binary one; small leaves let the f32 box test cull most
            // supports before any f64 work.
            let params = obvhs::BvhBuildParams {
                max_prims_per_leaf: 2,
                ..obvhs::BvhBuildParams::medium_build()
            };
            build_cwbvh(&f32_boxes, params, &mut t)
        });
        let diameter = boxes
            .iter()
            .map(|b| b.size().max_element())
            .fold(0.0, f64::max);
        ExactBlend {
            prims,
            bvh,
            support,
            window: 2.0 * diameter,
        }
    }

    /// Inside intervals of `Σ fields > iso` along the ray in `[t0, t1]`.
    /// With `first`, stops at the first entry (its exit is then `t1`).
    pub fn spans(
        &self,
        ray: &Ray,
        t0: f64,
        t1: f64,
        iso: f64,
        first: bool,
        scratch: &mut Scratch,
    ) -> Spans {
        if !first || self.bvh.is_none() {
            return self.sweep(ray, t0, t1, iso, first, scratch);
        }
        // For the first hit, sweep growing windows from the front: most rays
        // stop in the first, and the BVH culls everything beyond it.
        let mut a = t0;
        let mut w = self.window / ray.dir.length().max(1e-300);
        loop {
            let b = (a + w).min(t1);
            let v = self.sweep(ray, a, b, iso, true, scratch);
            if !v.is_empty() || b >= t1 {
                return v;
            }
            a = b;
            w *= 2.0;
        }
    }

    fn sweep(
        &self,
        ray: &Ray,
        t0: f64,
        t1: f64,
        iso: f64,
        first: bool,
        scratch: &mut Scratch,
    ) -> Spans {
        let Scratch { entries, active } = scratch;
        entries.clear();
        active.clear();
        let mut push = |i: usize| {
            let p = &self.prims[i];
            let (a, b, c) = p.q_along(ray.origin, ray.dir);
            if let Some((t_in, t_out)) = support_span(a, b, c) {
                if t_out > t0 && t_in < t1 {
                    // The most this primitive adds anywhere on the ray: at
                    // its closest approach, where q is least.
                    let q_min = (c - b * b / (4.0 * a)).max(0.0);
                    let peak = (p.strength * p.prim.potential.value_q(q_min)).max(0.0);
                    entries.push((t_in.max(t0), i as u32, t_out, peak));
                }
            }
        };
        match &self.bvh {
            Some(bvh) => {
                let o = ray.origin.as_vec3a();
                let d = ray.dir.as_vec3a();
                let r =
                    obvhs::ray::Ray::new(o, d, t0.max(0.0) as f32 - 1e-3, t1 as f32 * 1.001 + 1e-3);
                bvh.ray_traverse_anyhit(r, |_, id| push(bvh.primitive_indices[id] as usize));
            }
            None => (0..self.prims.len()).for_each(&mut push),
        }
        // Entries are >= t0 >= 0 here, so their bit patterns sort like the
        // values; the index breaks ties for determinism.
        entries.sort_unstable_by_key(|e| (e.0.to_bits(), e.1));
        let mut out = Spans::new();
        let mut open: Option<End> = None;
        // Empty space is inside when iso < 0.
        let empty_inside = 0.0 > iso;
        let mut ta = t0;
        let mut k = 0;
        loop {
            let next_entry = entries.get(k).map_or(f64::INFINITY, |e| e.0);
            let (exit_at, next_exit) =
                active
                    .iter()
                    .enumerate()
                    .fold((usize::MAX, f64::INFINITY), |m, (j, a)| {
                        if a.1 < m.1 {
                            (j, a.1)
                        } else {
                            m
                        }
                    });
            let tb = next_entry.min(next_exit).min(t1);
            if tb > ta {
                if active.is_empty() {
                    if self.set_state(empty_inside, ta, ray, active, &mut open, &mut out, first) {
                        return out;
                    }
                } else if self.solve_span(ray, ta, tb, iso, active, &mut open, &mut out, first) {
                    return out;
                }
                ta = tb;
            }
            if tb >= t1 {
                break;
            }
            if next_exit <= next_entry {
                active.swap_remove(exit_at);
            } else {
                active.push((entries[k].1, entries[k].2, entries[k].3));
                k += 1;
            }
        }
        if let Some(enter) = open {
            out.push(Span {
                enter,
                exit: End {
                    t: t1,
                    normal: DVec3::ZERO,
                },
            });
        }
        out
    }

    /// Records the inside state from `t` on, with the surface normal there
    /// (zero where no primitive is active). Returns true when `first` is
    /// satisfied.
    #[allow(clippy::too_many_arguments)]
    fn set_state(
        &self,
        inside: bool,
        t: f64,
        ray: &Ray,
        active: &[(u32, f64, f64)],
        open: &mut Option<End>,
        out: &mut Spans,
        first: bool,
    ) -> bool {
        match (inside, open.is_some()) {
            (true, false) => {
                let enter = End {
                    t,
                    normal: self.normal(ray, t, active),
                };
                if first {
                    out.push(Span {
                        enter,
                        exit: End {
                            t: f64::INFINITY,
                            normal: DVec3::ZERO,
                        },
                    });
                    return true;
                }
                *open = Some(enter);
            }
            (false, true) => {
                let enter = open.take().expect("open");
                out.push(Span {
                    enter,
                    exit: End {
                        t,
                        normal: self.normal(ray, t, active),
                    },
                });
            }
            _ => {}
        }
        false
    }

    /// Outward normal (−∇F) at `t`.
    fn normal(&self, ray: &Ray, t: f64, active: &[(u32, f64, f64)]) -> DVec3 {
        let x = ray.at(t);
        -active.iter().fold(DVec3::ZERO, |g, &(i, _, _)| {
            g + self.prims[i as usize].prim.gradient(x)
        })
    }

    /// One span between events. Returns true when `first` is satisfied.
    #[allow(clippy::too_many_arguments)]
    fn solve_span(
        &self,
        ray: &Ray,
        ta: f64,
        tb: f64,
        iso: f64,
        active: &[(u32, f64, f64)],
        open: &mut Option<End>,
        out: &mut Spans,
        first: bool,
    ) -> bool {
        // The positive peaks bound the sum from above: when they cannot
        // reach iso the span is outside, with no polynomial to build.
        if open.is_none() && active.iter().map(|a| a.2).sum::<f64>() <= iso {
            return false;
        }
        let len = tb - ta;
        let o = ray.at(ta);
        let d = ray.dir * len;
        let mut poly = [0.0f64; MAX_DEGREE + 1];
        poly[0] = -iso;
        let mut deg = 0;
        for &(i, _, _) in active {
            let p = &self.prims[i as usize];
            let (a, b, c) = p.q_along(o, d);
            if p.coeffs.len() == 3 {
                // (1 − q)², the common blob potential, written out:
                // 1 − q = u + v s + w s².
                let (u, v, w) = (1.0 - c, -b, -a);
                let st = p.strength;
                poly[0] += st * u * u;
                poly[1] += st * 2.0 * u * v;
                poly[2] += st * (v * v + 2.0 * u * w);
                poly[3] += st * 2.0 * v * w;
                poly[4] += st * w * w;
                deg = deg.max(4);
                continue;
            }
            // Σ c_k q^k, q = a s² + b s + c, times the strength.
            let q = [c, b, a];
            let mut pow = [0.0f64; MAX_DEGREE + 1];
            pow[0] = 1.0;
            let mut pd = 0;
            for (k, &ck) in p.coeffs.iter().enumerate() {
                if k > 0 {
                    pow = mul_q(&pow, pd, &q);
                    pd += 2;
                }
                let w = ck * p.strength;
                for j in 0..=pd {
                    poly[j] += w * pow[j];
                }
            }
            deg = deg.max(pd);
        }
        let poly = &poly[..=deg];
        let inside_at = |s: f64| roots::eval(poly, s) > 0.0;
        // Bernstein coefficients of one sign: no root in the span.
        if let Some(positive) = bernstein_sign(poly) {
            return self.set_state(positive, ta, ray, active, open, out, first);
        }
        let rs = span_roots(poly);
        let mut cuts = Vec::with_capacity(rs.len() + 2);
        cuts.push(0.0);
        cuts.extend(rs.iter().copied().filter(|&s| s > 0.0 && s < 1.0));
        cuts.push(1.0);
        for w in cuts.windows(2) {
            let mid = 0.5 * (w[0] + w[1]);
            let inside = inside_at(mid);
            let t = ta + w[0] * len;
            if self.set_state(inside, t, ray, active, open, out, first) {
                return true;
            }
        }
        false
    }
}

/// Per-ray working memory, reused between rays.
#[derive(Default)]
pub(crate) struct Scratch {
    /// (t_in clamped to t0, primitive, t_out, peak contribution) of the
    /// supports the ray meets.
    entries: Vec<(f64, u32, f64, f64)>,
    /// Primitives whose support holds the current span, with their exits
    /// and peak contributions.
    active: Vec<(u32, f64, f64)>,
}

/// Where `q(t) = a t² + b t + c` is below 1 (the support), without
/// cancellation.
#[inline]
fn support_span(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    let c = c - 1.0;
    let disc = b * b - 4.0 * a * c;
    if disc <= 0.0 || a <= 0.0 {
        return None;
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    let (r1, r2) = (q / a, c / q);
    Some((r1.min(r2), r1.max(r2)))
}

/// `p(s) · q(s)` with q of degree 2 and p of degree `pd`.
fn mul_q(p: &[f64; MAX_DEGREE + 1], pd: usize, q: &[f64; 3]) -> [f64; MAX_DEGREE + 1] {
    let mut r = [0.0; MAX_DEGREE + 1];
    for i in 0..=pd {
        for (j, qj) in q.iter().enumerate() {
            if i + j <= MAX_DEGREE {
                r[i + j] += p[i] * qj;
            }
        }
    }
    r
}

/// Roots in [0, 1]. The Bernstein coefficients' sign changes V bound the
/// root count (count ≤ V, same parity): when the closed form or Laguerre
/// finds V roots the count is certain; otherwise the Sturm-certified path
/// decides.
fn span_roots(poly: &[f64]) -> Vec<f64> {
    let rs = roots::polished_roots(poly, 0.0, 1.0);
    if rs.len() == bernstein_variations(poly) {
        return rs;
    }
    roots::real_roots(poly, 0.0, 1.0)
}

/// Bernstein coefficients on [0, 1] of a polynomial of degree ≤ 6:
/// `b_i = Σ_{j ≤ i} C(i, j) / C(n, j) a_j`. The polynomial's values lie in
/// their convex hull.
fn bernstein(a: &[f64]) -> ([f64; MAX_DEGREE + 1], usize) {
    let n = a.len() - 1;
    let mut b = [0.0; MAX_DEGREE + 1];
    for (i, bi) in b.iter_mut().enumerate().take(n + 1) {
        *bi = a
            .iter()
            .enumerate()
            .take(i + 1)
            .map(|(j, aj)| binom(i, j) / binom(n, j) * aj)
            .sum();
    }
    (b, n + 1)
}

/// Sign changes of the Bernstein coefficients on [0, 1].
fn bernstein_variations(a: &[f64]) -> usize {
    let (b, len) = bernstein(a);
    let mut last = 0.0f64;
    let mut v = 0;
    for &x in &b[..len] {
        if x != 0.0 {
            if last != 0.0 && (x < 0.0) != (last < 0.0) {
                v += 1;
            }
            last = x;
        }
    }
    v
}

/// `Some(true)` when all Bernstein coefficients on [0, 1] are > 0,
/// `Some(false)` when all are < 0, else `None` (a root is possible).
fn bernstein_sign(a: &[f64]) -> Option<bool> {
    let (b, len) = bernstein(a);
    let b = &b[..len];
    if b.iter().all(|&x| x > 0.0) {
        Some(true)
    } else if b.iter().all(|&x| x < 0.0) {
        Some(false)
    } else {
        None
    }
}

fn binom(n: usize, k: usize) -> f64 {
    const T: [[f64; 7]; 7] = [
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 2.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 3.0, 3.0, 1.0, 0.0, 0.0, 0.0],
        [1.0, 4.0, 6.0, 4.0, 1.0, 0.0, 0.0],
        [1.0, 5.0, 10.0, 10.0, 5.0, 1.0, 0.0],
        [1.0, 6.0, 15.0, 20.0, 15.0, 6.0, 1.0],
    ];
    T[n][k]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bernstein_hull_bounds_values() {
        let p = [0.5, -3.0, 3.0]; // min 0.5 - 0.75 < 0 at s = 0.5
        assert_eq!(bernstein_sign(&p), None);
        let p = [1.0, 0.5, 0.25];
        assert_eq!(bernstein_sign(&p), Some(true));
        let p = [-1.0, 0.5, -0.25];
        assert_eq!(bernstein_sign(&p), Some(false));
    }
}

//! Spans of a blend of primitives whose squared distance along a line is
//! piecewise quadratic (points, ellipsoids, segments, triangles, polygons,
//! boxes, planes). With a potential that is a polynomial in r², each one
//! is a polynomial in t on each piece of its support, solved exactly; with
//! any other potential a span goes to [`crate::bounded`], which bisects on
//! the terms' tight bounds along the ray. Entry
//! and exit events (supports and the field crate's piece boundaries) come
//! from a wide BVH over the supports; between events the sum is one
//! polynomial, rebuilt in s = (t − ta)/(tb − ta) ∈ [0, 1] for conditioning,
//! skipped when its Bernstein coefficients share a sign, and solved
//! otherwise.

use crate::bounded::{self, Combine, Quadratic, Term, MAX_GROUPS};
use crate::intervals::{End, Span, Spans};
use crate::roots;
use crate::roots::bernstein::{bernstein_sign, bernstein_variations};
use blobtree_field::{split_outliers, Aabb, Bvh, Primitive, QuadraticPiece, Ray, Split};
use glam::DVec3;

/// Highest degree in s of a span polynomial (degree 3 in r², times 2).
const MAX_DEGREE: usize = 6;

/// A primitive of an exact blend.
#[derive(Clone, Debug)]
pub(crate) struct PolyPrim {
    /// `Some((center, metric))` when q is one quadratic everywhere with a
    /// diagonal metric (points, ellipsoids): the fast, piece-free case.
    diagonal: Option<(DVec3, DVec3)>,
    strength: f64,
    /// The potential's coefficients in q, when it is a polynomial.
    coeffs: Option<&'static [f64]>,
    /// q at the edge of the support.
    q_cut: f64,
    /// q is not piecewise quadratic along a line (discs, circles): spans
    /// holding it are solved by the field's box bounds.
    opaque: bool,
    /// The child of a smooth union that holds it (0 in a plain blend).
    group: u32,
    /// The source primitive, for pieces, gradients and materials.
    pub prim: Primitive,
}

impl PolyPrim {
    /// `Some` for compact potentials on skeletons with quadratic pieces.
    pub fn new(p: &Primitive) -> Option<PolyPrim> {
        let coeffs = p.potential.coefficients();
        // The written-out quadratic-in-q path below assumes (1 − q)².
        debug_assert!(coeffs.is_none_or(|c| c.len() != 3 || c == [1.0, -2.0, 1.0]));
        let r = p.potential.support()?;
        if !(r * r).is_finite() {
            return None;
        }
        Some(PolyPrim {
            diagonal: p.diagonal_metric(),
            strength: p.strength,
            coeffs,
            q_cut: r * r,
            opaque: !p.has_quadratic_pieces(),
            group: 0,
            prim: p.clone(),
        })
    }

    /// The same primitive in group `g` of a smooth union.
    pub fn in_group(self, g: u32) -> PolyPrim {
        PolyPrim { group: g, ..self }
    }
}

/// q(t) = A t² + B t + C along `o + t d` for a diagonal metric, as (A, B, C).
#[inline]
fn q_diagonal(center: DVec3, metric: DVec3, origin: DVec3, dir: DVec3) -> (f64, f64, f64) {
    if metric.x == metric.y && metric.y == metric.z {
        // A point: one scale for every axis.
        let m2 = metric.x * metric.x;
        let e = origin - center;
        return (
            dir.length_squared() * m2,
            2.0 * e.dot(dir) * m2,
            e.length_squared() * m2,
        );
    }
    let e = (origin - center) * metric;
    let d = dir * metric;
    (d.length_squared(), 2.0 * e.dot(d), e.length_squared())
}

/// An exact blend: the primitives and a BVH over their supports.
pub(crate) struct ExactBlend {
    pub prims: Vec<PolyPrim>,
    bvh: Option<Bvh>,
    /// With a BVH: the primitives it does not hold (unbounded supports).
    always: Vec<u32>,
    pub support: Aabb,
    /// The union of the bounded supports.
    bounded: Aabb,
    /// First window of a first-hit sweep: a few support diameters.
    window: f64,
    /// How the primitives' fields make the blend's.
    combine: Combine,
}

/// Below this many primitives a linear scan beats the BVH.
const BVH_MIN: usize = 8;

impl ExactBlend {
    pub fn new(prims: Vec<PolyPrim>) -> ExactBlend {
        let boxes: Vec<Aabb> = prims.iter().map(|p| p.prim.support()).collect();
        let support = boxes.iter().fold(Aabb::EMPTY, |a, b| a.union(b));
        // Unbounded supports (planes) stay out of the BVH: every ray tests them.
        // So do huge outliers, which would degrade the build.
        let Split {
            held: finite,
            always,
        } = split_outliers(&boxes);
        let bounded = finite
            .iter()
            .fold(Aabb::EMPTY, |a, &i| a.union(&boxes[i as usize]));
        let pad = 1e-5 * (1.0 + bounded.size().max_element());
        // A compressed wide BVH (8 children per node) traverses faster than a
        // binary one; small leaves let the f32 box test cull most supports
        // before any f64 work. A failed build leaves the blend without one.
        let bvh = (finite.len() >= BVH_MIN).then_some(()).and_then(|()| {
            let padded: Vec<Aabb> = finite
                .iter()
                .map(|&i| boxes[i as usize].expand(pad))
                .collect();
            Bvh::for_rays(&padded, &finite, 2)
        });
        let diameter = finite
            .iter()
            .map(|&i| boxes[i as usize].size().max_element())
            .fold(0.0, f64::max);
        let always = if bvh.is_some() { always } else { Vec::new() };
        ExactBlend {
            prims,
            bvh,
            always,
            support,
            bounded,
            window: 2.0 * diameter,
            combine: Combine::Sum,
        }
    }

    /// A smooth union with exponent `n ≥ 1` of the sums of the primitives'
    /// groups (fewer than [`MAX_GROUPS`]): every span is solved by bounds,
    /// the union being no polynomial.
    pub fn smooth(prims: Vec<PolyPrim>, n: f64) -> ExactBlend {
        debug_assert!(n >= 1.0 && prims.iter().all(|p| (p.group as usize) < MAX_GROUPS));
        ExactBlend {
            combine: Combine::Smooth(n),
            ..ExactBlend::new(prims)
        }
    }

    /// Whether the blend is large enough to have a BVH: its sweeps cost
    /// in proportion to the length of ray they cover.
    pub fn is_large(&self) -> bool {
        self.bvh.is_some()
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
        // Past the bounded supports only unbounded ones are left: one sweep.
        // Where they end is looked up only once the first window came back
        // empty (most rays stop in it).
        let mut last: Option<f64> = None;
        loop {
            let b = match last {
                None => (a + w).min(t1),
                Some(l) if a + w >= l => t1,
                Some(_) => a + w,
            };
            let v = self.sweep(ray, a, b, iso, true, scratch);
            if !v.is_empty() || b >= t1 {
                return v;
            }
            scratch.spare = v;
            a = b;
            w *= 2.0;
            last.get_or_insert_with(|| self.bounded.clip_ray(ray, t0, t1).map_or(t0, |r| r.1));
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
        let Scratch {
            entries,
            active,
            pieces,
            cut,
            terms,
            spare,
            ..
        } = scratch;
        entries.clear();
        active.clear();
        pieces.clear();
        let n = self.prims.len() as u32;
        let mut push = |i: usize| {
            let p = &self.prims[i];
            let value_q = |q: f64| (p.strength * p.prim.potential.value_q(q)).max(0.0);
            if let Some((center, metric)) = p.diagonal {
                let (a, b, c) = q_diagonal(center, metric, ray.origin, ray.dir);
                if let Some((t_in, t_out)) = support_span(a, b, c - p.q_cut) {
                    if t_out > t0 && t_in < t1 {
                        // The most this primitive adds anywhere on the ray: at
                        // its closest approach, where q is least.
                        let q_min = (c - b * b / (4.0 * a)).max(0.0);
                        entries.push((t_in.max(t0), i as u32, t_out, value_q(q_min)));
                    }
                }
                return;
            }
            if p.opaque {
                let s = p.prim.support();
                if let Some((t_in, t_out)) = s.clip_ray(ray, t0, t1) {
                    let seg = Aabb::new(ray.at(t_in), ray.at(t_out));
                    let peak = p.prim.bound(&seg).hi.max(0.0);
                    entries.push((t_in, i as u32, t_out, peak));
                }
                return;
            }
            cut.clear();
            p.prim.quadratic_pieces(ray.origin, ray.dir, t0, t1, cut);
            for pc in cut.iter() {
                let (a, b, c) = pc.along(ray.origin, ray.dir);
                let Some((t_in, t_out)) = piece_support(a, b, c - p.q_cut, pc.t0, pc.t1) else {
                    continue;
                };
                let tm = if a > 0.0 {
                    (-b / (2.0 * a)).clamp(t_in, t_out)
                } else {
                    t_in
                };
                let q_min = ((a * tm + b) * tm + c).max(0.0);
                let id = n + pieces.len() as u32;
                pieces.push((*pc, i as u32));
                entries.push((t_in.max(t0), id, t_out, value_q(q_min)));
            }
        };
        match &self.bvh {
            Some(bvh) => {
                bvh.along(ray, t0, t1, |i| push(i as usize));
                self.always.iter().for_each(|&i| push(i as usize));
            }
            None => (0..self.prims.len()).for_each(&mut push),
        }
        // Entries are >= t0 >= 0 here, so their bit patterns sort like the
        // values; the index breaks ties for determinism.
        entries.sort_unstable_by_key(|e| (e.0.to_bits(), e.1));
        let pieces = &*pieces;
        let mut out = std::mem::take(spare);
        out.clear();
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
                    if self.set_state(
                        empty_inside,
                        ta,
                        ray,
                        active,
                        pieces,
                        &mut open,
                        &mut out,
                        first,
                    ) {
                        return out;
                    }
                } else if self.solve_span(
                    ray, ta, tb, iso, active, pieces, terms, &mut open, &mut out, first,
                ) {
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
        pieces: &[(QuadraticPiece, u32)],
        open: &mut Option<End>,
        out: &mut Spans,
        first: bool,
    ) -> bool {
        match (inside, open.is_some()) {
            (true, false) => {
                let enter = End {
                    t,
                    normal: self.normal(ray, t, active, pieces),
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
                        normal: self.normal(ray, t, active, pieces),
                    },
                });
            }
            _ => {}
        }
        false
    }

    /// Outward normal (−∇F) at `t`.
    fn normal(
        &self,
        ray: &Ray,
        t: f64,
        active: &[(u32, f64, f64)],
        pieces: &[(QuadraticPiece, u32)],
    ) -> DVec3 {
        let x = ray.at(t);
        let prims = active
            .iter()
            .map(|&(id, _, _)| &self.prims[self.prim_of(id, pieces)]);
        match self.combine {
            Combine::Sum => -prims.fold(DVec3::ZERO, |g, p| g + p.prim.gradient(x)),
            Combine::Smooth(n) => {
                let mut g = [(0.0, DVec3::ZERO); MAX_GROUPS];
                for p in prims {
                    let (v, d) = p.prim.value_and_gradient(x);
                    let k = &mut g[p.group as usize];
                    *k = (k.0 + v, k.1 + d);
                }
                -blobtree_field::ops::smooth_union_gradient(&g, n)
            }
        }
    }

    /// q of an active term along `o + s d`, as (a, b, c).
    #[inline(always)]
    fn term_q(
        &self,
        id: u32,
        pieces: &[(QuadraticPiece, u32)],
        o: DVec3,
        d: DVec3,
    ) -> (f64, f64, f64) {
        match (id as usize).checked_sub(self.prims.len()) {
            None => {
                let (center, metric) = self.prims[id as usize].diagonal.expect("a diagonal term");
                q_diagonal(center, metric, o, d)
            }
            Some(k) => pieces[k].0.along(o, d),
        }
    }

    /// The primitive behind an active term (a primitive or one of its pieces).
    #[inline]
    fn prim_of(&self, id: u32, pieces: &[(QuadraticPiece, u32)]) -> usize {
        let n = self.prims.len();
        match (id as usize).checked_sub(n) {
            None => id as usize,
            Some(k) => pieces[k].1 as usize,
        }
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
        pieces: &[(QuadraticPiece, u32)],
        terms: &mut (Vec<Term>, Vec<u32>),
        open: &mut Option<End>,
        out: &mut Spans,
        first: bool,
    ) -> bool {
        // The positive peaks bound the sum from above: when they cannot
        // reach iso the span is outside, with no polynomial to build.
        // (A smooth union with n ≥ 1 is at most the sum of its groups.)
        if open.is_none() && active.iter().map(|a| a.2).sum::<f64>() <= iso {
            return false;
        }
        let len = tb - ta;
        let o = ray.at(ta);
        let d = ray.dir * len;
        match self.combine {
            Combine::Sum => {
                // The sum built in the same pass that checks that every
                // term is a polynomial.
                let mut poly = [0.0f64; MAX_DEGREE + 1];
                poly[0] = -iso;
                let mut deg = 0;
                for &(id, _, _) in active {
                    let p = &self.prims[self.prim_of(id, pieces)];
                    if p.coeffs.is_none() || p.opaque {
                        return self.solve_bounded(
                            ray, ta, tb, iso, active, pieces, terms, open, out, first,
                        );
                    }
                    add_term(&mut poly, &mut deg, p, self.term_q(id, pieces, o, d));
                }
                self.solve_poly(
                    &poly[..=deg],
                    ta,
                    len,
                    ray,
                    active,
                    pieces,
                    open,
                    out,
                    first,
                )
            }
            Combine::Smooth(n) => {
                let polynomial = |&(id, _, _): &(u32, f64, f64)| {
                    let p = &self.prims[self.prim_of(id, pieces)];
                    p.coeffs.is_some() && !p.opaque
                };
                if !active.iter().all(polynomial) {
                    return self
                        .solve_bounded(ray, ta, tb, iso, active, pieces, terms, open, out, first);
                }
                let mut polys = [[0.0f64; MAX_DEGREE + 1]; MAX_GROUPS];
                let mut deg = 0;
                let mut groups = 0;
                for &(id, _, _) in active {
                    let p = &self.prims[self.prim_of(id, pieces)];
                    let g = p.group as usize;
                    add_term(&mut polys[g], &mut deg, p, self.term_q(id, pieces, o, d));
                    groups = groups.max(g + 1);
                }
                bounded::solve_groups(&polys[..groups], deg, n, iso, &mut |inside, s| {
                    self.set_state(inside, ta + s * len, ray, active, pieces, open, out, first)
                })
            }
        }
    }

    /// The inside states over the span `[ta, ta + len]` whose field minus
    /// iso is `poly` in s ∈ [0, 1]. Returns true when `first` is satisfied.
    #[allow(clippy::too_many_arguments)]
    fn solve_poly(
        &self,
        poly: &[f64],
        ta: f64,
        len: f64,
        ray: &Ray,
        active: &[(u32, f64, f64)],
        pieces: &[(QuadraticPiece, u32)],
        open: &mut Option<End>,
        out: &mut Spans,
        first: bool,
    ) -> bool {
        let inside_at = |s: f64| roots::eval(poly, s) > 0.0;
        // Bernstein coefficients of one sign: no root in the span.
        if let Some(positive) = bernstein_sign(poly) {
            return self.set_state(positive, ta, ray, active, pieces, open, out, first);
        }
        let rs = span_roots(poly);
        // The states between 0, the roots inside (0, 1), and 1.
        let mut from = 0.0;
        let inner = rs.iter().copied().filter(|&s| s > 0.0 && s < 1.0);
        for to in inner.chain(std::iter::once(1.0)) {
            let inside = inside_at(0.5 * (from + to));
            if self.set_state(
                inside,
                ta + from * len,
                ray,
                active,
                pieces,
                open,
                out,
                first,
            ) {
                return true;
            }
            from = to;
        }
        false
    }
}

impl ExactBlend {
    /// A span with a non-polynomial term: solved by [`bounded::solve`] on
    /// the active terms' quadratics in s.
    #[allow(clippy::too_many_arguments)]
    fn solve_bounded(
        &self,
        ray: &Ray,
        ta: f64,
        tb: f64,
        iso: f64,
        active: &[(u32, f64, f64)],
        pieces: &[(QuadraticPiece, u32)],
        (terms, groups): &mut (Vec<Term>, Vec<u32>),
        open: &mut Option<End>,
        out: &mut Spans,
        first: bool,
    ) -> bool {
        let len = tb - ta;
        let o = ray.at(ta);
        let d = ray.dir * len;
        terms.clear();
        groups.clear();
        if self.combine != Combine::Sum {
            groups.extend(
                active
                    .iter()
                    .map(|&(id, _, _)| self.prims[self.prim_of(id, pieces)].group),
            );
        }
        terms.extend(active.iter().map(|&(id, _, _)| {
            let k = self.prim_of(id, pieces);
            let p = &self.prims[k];
            if p.opaque {
                return Term::Field {
                    prim: k as u32,
                    o,
                    d,
                };
            }
            let q = self.term_q(id, pieces, o, d);
            Term::Quadratic(Quadratic {
                q,
                strength: p.strength,
                potential: p.prim.potential,
            })
        }));
        let prim = |k: u32| &self.prims[k as usize].prim;
        let span = bounded::Span {
            terms,
            groups,
            combine: self.combine,
            iso,
            prim: &prim,
        };
        bounded::solve(&span, &mut |inside, s| {
            self.set_state(inside, ta + s * len, ray, active, pieces, open, out, first)
        })
    }
}

/// Per-ray working memory, reused between rays.
#[derive(Default)]
pub(crate) struct Scratch {
    /// The query needs no surface normals (a shadow ray asks only whether
    /// something is in the way): walks that find them by extra
    /// evaluations (robust fields, fractals) leave them zero.
    pub(crate) skip_normals: bool,
    /// (t_in clamped to t0, primitive, t_out, peak contribution) of the
    /// supports the ray meets.
    entries: Vec<(f64, u32, f64, f64)>,
    /// Terms whose support holds the current span, with their exits and
    /// peak contributions. A term below the primitive count is that
    /// primitive; above, it is `pieces[term - count]`.
    active: Vec<(u32, f64, f64)>,
    /// The pieces of piecewise skeletons that this ray meets, with their
    /// primitives.
    pieces: Vec<(QuadraticPiece, u32)>,
    /// One primitive's pieces, before the support test.
    cut: Vec<QuadraticPiece>,
    /// The terms of a span solved by bounds, and their groups.
    terms: (Vec<Term>, Vec<u32>),
    /// A spans vector to fill next: a caller that has read the spans it
    /// got hands the vector back here, so a ray allocates none.
    pub(crate) spare: Spans,
}

/// Where `a t² + b t + c` is below 0 (with `c` already less the support's
/// q), without cancellation.
#[inline]
fn support_span(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    let disc = b * b - 4.0 * a * c;
    if disc <= 0.0 || a <= 0.0 {
        return None;
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    let (r1, r2) = (q / a, c / q);
    Some((r1.min(r2), r1.max(r2)))
}

/// Where a piece's `a t² + b t + c` (q less the support's q) is below 0
/// within `[lo, hi]`;
/// a piece along which q is constant or linear (a ray parallel to a plane
/// or a line skeleton) is handled too.
#[inline]
fn piece_support(a: f64, b: f64, c: f64, lo: f64, hi: f64) -> Option<(f64, f64)> {
    let (t_in, t_out) = if a > 0.0 {
        support_span(a, b, c)?
    } else if c < 0.0 {
        // q ≥ 0 everywhere, so a = 0 forces b = 0 up to rounding.
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        return None;
    };
    let (t_in, t_out) = (t_in.max(lo), t_out.min(hi));
    (t_in < t_out).then_some((t_in, t_out))
}

/// Adds `strength · p(q(s))` to `poly` (degree `deg`, raised as needed),
/// with `q = a s² + b s + c`, for a polynomial potential.
#[inline(always)]
fn add_term(
    poly: &mut [f64; MAX_DEGREE + 1],
    deg: &mut usize,
    p: &PolyPrim,
    (a, b, c): (f64, f64, f64),
) {
    let coeffs = p.coeffs.expect("a polynomial potential");
    if coeffs.len() == 3 {
        // (1 − q)², the common blob potential, written out:
        // 1 − q = u + v s + w s².
        let (u, v, w) = (1.0 - c, -b, -a);
        let st = p.strength;
        poly[0] += st * u * u;
        poly[1] += st * 2.0 * u * v;
        poly[2] += st * (v * v + 2.0 * u * w);
        poly[3] += st * 2.0 * v * w;
        poly[4] += st * w * w;
        *deg = (*deg).max(4);
        return;
    }
    // Σ c_k q^k, q = a s² + b s + c, times the strength.
    let q = [c, b, a];
    let mut pow = [0.0f64; MAX_DEGREE + 1];
    pow[0] = 1.0;
    let mut pd = 0;
    for (k, &ck) in coeffs.iter().enumerate() {
        if k > 0 {
            pow = mul_q(&pow, pd, &q);
            pd += 2;
        }
        let w = ck * p.strength;
        for j in 0..=pd {
            poly[j] += w * pow[j];
        }
    }
    *deg = (*deg).max(pd);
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
/// root count (count ≤ V, same parity). Below degree 5, when the closed
/// form finds V roots the count is certain; from degree 5 on, Descartes
/// isolation on the Bernstein form (one sign change: one root, refined by
/// safeguarded Newton) replaces Laguerre's complex iterations. Whatever
/// neither settles goes to the Sturm-certified path.
fn span_roots(poly: &[f64]) -> SpanRoots {
    if poly.len() > 5 {
        if let Some(rs) = roots::bernstein::isolate_unit(poly) {
            return SpanRoots::Many(rs);
        }
    } else {
        let rs = roots::polished_closed(poly, 0.0, 1.0);
        if rs.len() == bernstein_variations(poly) {
            return SpanRoots::Few(rs);
        }
    }
    SpanRoots::Many(roots::real_roots(poly, 0.0, 1.0))
}

/// A span's roots: in place below degree 5 (the plain blend's every span),
/// on the heap from Descartes or Sturm isolation.
enum SpanRoots {
    Few(roots::Roots),
    Many(Vec<f64>),
}

impl std::ops::Deref for SpanRoots {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        match self {
            SpanRoots::Few(r) => r,
            SpanRoots::Many(v) => v,
        }
    }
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

//! Bounds of the field's slope along a direction over a box: an interval
//! holding `∇F(x) · d` (one-sided derivatives where F has a kink) for every
//! x in the box. A ray piece whose slope bound excludes zero is monotone,
//! so it holds at most one crossing and a root finder can take it at once
//! instead of splitting it down to the resolution.
//!
//! Every node and primitive gives a finite bound except analytic shapes,
//! fractals and bends, which answer "any slope": the caller then splits.

use crate::compile::{Item, Nary, Op, Tape};
use crate::interval::{widen_down, widen_up};
use crate::{Aabb, Field, Interval, Potential, Primitive, Skeleton, Warp, INVERSE_SQUARE_Q_MIN};
use glam::{DMat3, DVec3};

const ANY: Interval = Interval::new(f64::NEG_INFINITY, f64::INFINITY);

/// A direction whose components are known only to lie in intervals (the
/// image of a ray's direction under a warp's Jacobian over a box).
type Dir = [Interval; 3];

fn point_dir(d: DVec3) -> Dir {
    [
        Interval::point(d.x),
        Interval::point(d.y),
        Interval::point(d.z),
    ]
}

/// `v · d` for `v` in a box of vectors.
fn dot(v: &Aabb, d: &Dir) -> Interval {
    (0..3)
        .map(|i| Interval::new(v.min[i], v.max[i]) * d[i])
        .fold(Interval::point(0.0), |s, x| s + x)
}

/// `M d` for a fixed matrix.
fn mat_dir(m: &DMat3, d: &Dir) -> Dir {
    let row = |r: usize| {
        (0..3)
            .map(|c| Interval::point(m.col(c)[r]) * d[c])
            .fold(Interval::point(0.0), |s, x| s + x)
    };
    [row(0), row(1), row(2)]
}

impl Field {
    /// Bounds of the value and of the slope `∇F · dir` over a box.
    pub fn bound_slope(&self, b: &Aabb, dir: DVec3) -> (Interval, Interval) {
        self.tape.slope(self.root, b, &point_dir(dir))
    }

    /// A box of vectors holding the gradient (one-sided where F has a
    /// kink) at every point of `b`, from the slopes along the three axes;
    /// `None` where one of them is unknown. The slope along any `d` is then
    /// within `Σ G_i d_i`: a tracer that sorts space into cells once asks
    /// each cell once instead of every ray through it.
    pub fn bound_gradient(&self, b: &Aabb) -> Option<[Interval; 3]> {
        let mut g = [ANY; 3];
        for (i, e) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
            g[i] = self.bound_slope(b, e).1;
            if !(g[i].lo.is_finite() && g[i].hi.is_finite()) {
                return None;
            }
        }
        Some(g)
    }
}

impl Potential {
    /// A bound of dp/dq over q in `q` (q ≥ 0), one-sided derivatives
    /// included at kinks (the support's edge, the caps).
    pub fn derivative_bound_q(&self, q: Interval) -> Interval {
        let lo = q.lo.max(0.0);
        let edge = self.support().map_or(f64::INFINITY, |r| r * r);
        let support_edge = q.hi >= edge;
        let hi = q.hi.min(edge);
        if lo > hi {
            return Interval::point(0.0);
        }
        let below = |x: f64| widen_down(x);
        let above = |x: f64| widen_up(x);
        let iv = match *self {
            // p' is non-decreasing in q (p is convex) for these: the ends
            // bound it. Evaluated just inside the support at its edge.
            Potential::Quartic
            | Potential::Sextic
            | Potential::Wyvill
            | Potential::Nishimura
            | Potential::Gaussian { .. } => {
                let top = if support_edge { hi * (1.0 - 1e-15) } else { hi };
                Interval::new(below(self.derivative_q(lo)), above(self.derivative_q(top)))
            }
            Potential::InverseSquare => {
                // −1/q², flat (0) below the cap and beyond the support.
                let a = lo.max(INVERSE_SQUARE_Q_MIN);
                let z = hi.max(INVERSE_SQUARE_Q_MIN);
                let mut iv = Interval::new(below(-1.0 / (a * a)), above(-1.0 / (z * z)));
                if lo < INVERSE_SQUARE_Q_MIN {
                    iv = iv.hull(Interval::point(0.0));
                }
                iv
            }
            Potential::Rational { d } => {
                // −(1 − q)(2 + d + d q) / (1 + d q)², by interval arithmetic.
                let qi = Interval::new(lo, hi);
                let s = Interval::new(widen_down(1.0 - hi), widen_up(1.0 - lo));
                let lin = Interval::point(2.0 + d) + (Interval::point(d) * qi);
                let den = Interval::point(1.0) + (Interval::point(d) * qi);
                if den.lo <= 0.0 {
                    return ANY;
                }
                let inv2 = Interval::new(
                    widen_down(1.0 / (den.hi * den.hi)),
                    widen_up(1.0 / (den.lo * den.lo)),
                );
                -((s * lin) * inv2)
            }
        };
        if support_edge {
            iv.hull(Interval::point(0.0))
        } else {
            iv
        }
    }
}

impl Primitive {
    /// Bounds of the primitive's value and of its slope `∇f · dir` over a
    /// box (for tracers that sweep a ray through a blend).
    pub fn bound_slope(&self, b: &Aabb, dir: DVec3) -> (Interval, Interval) {
        self.bound_slope_dir(b, &point_dir(dir))
    }

    fn bound_slope_dir(&self, b: &Aabb, dir: &Dir) -> (Interval, Interval) {
        let value = self.bound(b);
        let k = self.inv_radius_squared();
        let d2 = self.skeleton.distance_squared_bound(b);
        let q = Interval::new(widen_down(d2.lo * k).max(0.0), widen_up(d2.hi * k));
        let dp = self.potential.derivative_bound_q(q);
        if dp == Interval::point(0.0) {
            return (value, dp);
        }
        // ∇(d²) · dir, from the offset x − (closest point) over the box.
        let grad = match &self.skeleton {
            Skeleton::Point { center } => dot(&offset(b, *center, *center), dir),
            Skeleton::Ellipsoid { center, axes } => {
                let inv = 1.0 / (*axes * *axes);
                let o = offset(b, *center, *center);
                dot(&Aabb::new(o.min * inv, o.max * inv), dir)
            }
            Skeleton::Plane { point, normal } => {
                let n = *normal / normal.length_squared();
                let h = n.dot(b.center() - *point) * normal.length_squared();
                let w = normal.abs().dot(0.5 * b.size());
                Interval::new(widen_down(h - w), widen_up(h + w))
                    * (0..3)
                        .map(|i| Interval::point(n[i]) * dir[i])
                        .fold(Interval::point(0.0), |s, x| s + x)
            }
            Skeleton::Box { min, max } => {
                // x − clamp(x) is non-decreasing per axis.
                let f = |x: DVec3| x - x.clamp(*min, *max);
                dot(&Aabb::new(f(b.min), f(b.max)), dir)
            }
            Skeleton::Segment { a, b: e } => dot(&offset_hull(b, &Aabb::new(*a, *e)), dir),
            Skeleton::Triangle { a, b: v, c } => {
                dot(&offset_hull(b, &Aabb::from_points([*a, *v, *c])), dir)
            }
            Skeleton::Polygon { vertices } => dot(
                &offset_hull(b, &Aabb::from_points(vertices.iter().copied())),
                dir,
            ),
            Skeleton::Disc { .. } | Skeleton::Circle { .. } => {
                // The closest point lies within the skeleton's support box
                // shrunk back by the radius: its own bounding box.
                let hull = self.skeleton.support_box(0.0);
                dot(&offset_hull(b, &hull), dir)
            }
        };
        let slope = (dp * grad) * Interval::point(2.0 * k * self.strength);
        (value, slope)
    }
}

/// The box of `x − c` for x in `b` and c in `[c0, c1]`.
fn offset(b: &Aabb, c0: DVec3, c1: DVec3) -> Aabb {
    Aabb {
        min: b.min - c1,
        max: b.max - c0,
    }
}

fn offset_hull(b: &Aabb, hull: &Aabb) -> Aabb {
    offset(b, hull.min, hull.max)
}

impl Tape {
    fn item_slope(&self, it: Item, b: &Aabb, dir: &Dir) -> (Interval, Interval) {
        match it {
            Item::Prim(i) => {
                if self.prim_support[i as usize].intersects(b) {
                    self.prims[i as usize].bound_slope_dir(b, dir)
                } else {
                    (Interval::point(0.0), Interval::point(0.0))
                }
            }
            Item::Node(i) => self.slope(i, b, dir),
        }
    }

    pub(crate) fn slope(&self, id: u32, b: &Aabb, dir: &Dir) -> (Interval, Interval) {
        let node = &self.nodes[id as usize];
        if !node.support.intersects(b) {
            return (Interval::point(node.outside), Interval::point(0.0));
        }
        let sum = |acc: (Interval, Interval), v: (Interval, Interval)| (acc.0 + v.0, acc.1 + v.1);
        let zero = (Interval::point(0.0), Interval::point(0.0));
        match &node.op {
            Op::Const(c) => (Interval::point(*c), Interval::point(0.0)),
            Op::Shape(s) => {
                let s = &self.shapes[*s as usize];
                s.bound_slope(b, dir, self.iso)
                    .unwrap_or_else(|| (s.bound(b, self.iso), ANY))
            }
            Op::Nary {
                kind: Nary::Blend,
                start,
                end,
                bvh: Some(h),
            } => {
                let items = &self.items[*start as usize..*end as usize];
                self.candidates(*h, b)
                    .iter()
                    .map(|&o| self.item_slope(items[o as usize], b, dir))
                    .fold(zero, sum)
            }
            Op::Nary {
                kind, start, end, ..
            } => {
                let items = &self.items[*start as usize..*end as usize];
                // Most nodes have a few children: no allocation for them.
                let mut few = [(Interval::point(0.0), Interval::point(0.0)); 8];
                let mut many = Vec::new();
                let parts: &mut [(Interval, Interval)] = if items.len() <= few.len() {
                    &mut few[..items.len()]
                } else {
                    many.resize(items.len(), few[0]);
                    &mut many
                };
                for (p, &i) in parts.iter_mut().zip(items) {
                    *p = self.item_slope(i, b, dir);
                }
                combine_slopes(*kind, parts, self.iso)
            }
            Op::Transform { inv, child, .. } => {
                self.slope(*child, &b.transform(inv), &mat_dir(&inv.matrix3, dir))
            }
            Op::Warp { warp, child } => {
                let inner = warp.inverse_box(b);
                match warp_dir(warp, b, &inner, dir) {
                    Some(d) => self.slope(*child, &inner, &d),
                    None => (self.bound(*child, &inner), ANY),
                }
            }
        }
    }
}

/// Combines children's (value, slope) bounds by a node's rule. A max or min
/// follows one of the children that can attain it, so the hull of their
/// slopes bounds its one-sided slopes.
fn combine_slopes(kind: Nary, parts: &[(Interval, Interval)], iso: f64) -> (Interval, Interval) {
    let values = parts.iter().map(|p| p.0);
    match kind {
        Nary::Blend => parts
            .iter()
            .fold((Interval::point(0.0), Interval::point(0.0)), |a, p| {
                (a.0 + p.0, a.1 + p.1)
            }),
        Nary::Union | Nary::Intersection | Nary::Clip | Nary::Difference => {
            // Each part as a term of a max or a min (a difference is the
            // min of the first child and 2 iso − the others).
            let term = |(k, p): (usize, &(Interval, Interval))| {
                if kind == Nary::Difference && k > 0 {
                    (p.0.sub_from(2.0 * iso), -(p.1))
                } else {
                    *p
                }
            };
            let terms = || parts.iter().enumerate().map(term);
            let is_max = kind == Nary::Union;
            let value = if is_max {
                crate::ops::bound_max(terms().map(|t| t.0))
            } else {
                crate::ops::bound_min(terms().map(|t| t.0))
            };
            let slope = terms()
                .filter(|t| {
                    if is_max {
                        t.0.hi >= value.lo
                    } else {
                        t.0.lo <= value.hi
                    }
                })
                .map(|t| t.1)
                .reduce(Interval::hull)
                .unwrap_or(Interval::point(0.0));
            (value, slope)
        }
        Nary::SmoothUnion(n) => {
            // F = (Σ gᵢⁿ)^(1/n), gᵢ = max(fᵢ, 0): ∂F/∂fᵢ = (gᵢ / F)^(n−1),
            // bounded by the value bounds.
            let value = crate::ops::bound_smooth_union(values, n);
            let slope = parts
                .iter()
                .filter(|p| p.0.hi > 0.0)
                .map(|p| {
                    let w_lo = if value.hi > 0.0 {
                        (p.0.lo.max(0.0) / value.hi).powf(n - 1.0)
                    } else {
                        0.0
                    };
                    let w_hi = if value.lo > 0.0 {
                        (p.0.hi / value.lo).powf(n - 1.0).min(1.0)
                    } else {
                        1.0
                    };
                    let w = Interval::new(widen_down(w_lo.min(w_hi)).max(0.0), widen_up(w_hi));
                    w * p.1
                })
                .fold(Interval::point(0.0), |s, x| s + x);
            (value, slope)
        }
    }
}

/// `J⁻¹ d` over a world box (the child's direction), or `None` where no
/// cheap bound is known (bends).
fn warp_dir(warp: &Warp, b: &Aabb, inner: &Aabb, d: &Dir) -> Option<Dir> {
    match *warp {
        Warp::Twist { rate } => {
            let (s, c) = sin_cos_bound(Interval::point(rate) * Interval::new(b.min.y, b.max.y));
            let lx = Interval::new(inner.min.x, inner.max.x);
            let lz = Interval::new(inner.min.z, inner.max.z);
            let r = Interval::point(rate);
            // Columns (c, 0, s), (−rate l.z, 1, rate l.x), (−s, 0, c).
            Some([
                (c * d[0]) + (-(r * lz) * d[1]) + (-(s) * d[2]),
                d[1],
                (s * d[0]) + ((r * lx) * d[1]) + (c * d[2]),
            ])
        }
        Warp::Taper { y0, y1, s0, s1 } => {
            let (lo, hi) = (s0.min(s1), s0.max(s1));
            // Scale range over the box's heights, and its slope (zero
            // outside [y0, y1]).
            let (sa, _) = taper_at(b.min.y, y0, y1, s0, s1);
            let (sb, _) = taper_at(b.max.y, y0, y1, s0, s1);
            let s = Interval::new(sa.min(sb).max(lo), sa.max(sb).min(hi));
            let ds = (s1 - s0) / (y1 - y0);
            let ymin = y0.min(y1);
            let ymax = y0.max(y1);
            let ds = if b.max.y < ymin || b.min.y > ymax {
                Interval::point(0.0)
            } else {
                Interval::point(ds).hull(Interval::point(0.0))
            };
            if s.lo <= 0.0 {
                return None;
            }
            let inv = Interval::new(widen_down(1.0 / s.hi), widen_up(1.0 / s.lo));
            let inv2 = inv * inv;
            let x = Interval::new(b.min.x, b.max.x);
            let z = Interval::new(b.min.z, b.max.z);
            // Columns (1/s, 0, 0), (−x s'/s², 1, −z s'/s²), (0, 0, 1/s).
            Some([
                (inv * d[0]) + (-((x * ds) * inv2) * d[1]),
                d[1],
                (-((z * ds) * inv2) * d[1]) + (inv * d[2]),
            ])
        }
        Warp::Bend { rate: 0.0 } => Some(*d),
        Warp::Bend { .. } => None,
    }
}

fn taper_at(y: f64, y0: f64, y1: f64, s0: f64, s1: f64) -> (f64, f64) {
    let t = ((y - y0) / (y1 - y0)).clamp(0.0, 1.0);
    (s0 + (s1 - s0) * t, 0.0)
}

/// Bounds of sin and cos over an interval of angles.
fn sin_cos_bound(a: Interval) -> (Interval, Interval) {
    use std::f64::consts::{FRAC_PI_2, PI, TAU};
    if a.width().is_nan() || a.width() >= TAU {
        let u = Interval::new(-1.0, 1.0);
        return (u, u);
    }
    // Extremes at the ends and at the multiples of π/2 inside.
    let range = |f: fn(f64) -> f64, peaks: f64| {
        let mut lo = f(a.lo).min(f(a.hi));
        let mut hi = f(a.lo).max(f(a.hi));
        // Critical points of f at peaks + k π.
        let k0 = ((a.lo - peaks) / PI).ceil() as i64;
        let k1 = ((a.hi - peaks) / PI).floor() as i64;
        for k in k0..=k1 {
            let v = f(peaks + k as f64 * PI);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        Interval::new(widen_down(lo).max(-1.0), widen_up(hi).min(1.0))
    };
    (range(f64::sin, FRAC_PI_2), range(f64::cos, 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BlobTree, Node};

    /// Sampled directional derivatives (by central differences) lie in the
    /// bound, for every potential, several skeletons and node kinds.
    #[test]
    fn slope_bounds_hold() {
        let mut seed = 11u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let prim = |skeleton: Skeleton, potential: Potential| {
            Node::Primitive(Primitive {
                skeleton,
                potential,
                radius: 1.3,
                strength: 0.9,
                material: None,
            })
        };
        let skeletons = [
            Skeleton::Point {
                center: DVec3::new(0.1, 0.2, -0.1),
            },
            Skeleton::Segment {
                a: DVec3::new(-0.5, 0.0, 0.0),
                b: DVec3::new(0.4, 0.3, 0.1),
            },
            Skeleton::Box {
                min: DVec3::splat(-0.3),
                max: DVec3::splat(0.2),
            },
            Skeleton::Ellipsoid {
                center: DVec3::ZERO,
                axes: DVec3::new(1.0, 0.6, 1.4),
            },
            Skeleton::Disc {
                center: DVec3::ZERO,
                normal: DVec3::new(0.2, 1.0, 0.0),
                radius: 0.5,
            },
        ];
        let mut trees = Vec::new();
        for p in crate::ALL_POTENTIALS {
            for s in &skeletons {
                trees.push(prim(s.clone(), p));
            }
        }
        let a = prim(skeletons[0].clone(), Potential::Quartic);
        let b = prim(skeletons[1].clone(), Potential::Wyvill);
        for kids in [
            Node::Union {
                children: vec![a.clone(), b.clone()],
            },
            Node::Difference {
                children: vec![a.clone(), b.clone()],
            },
            Node::Intersection {
                children: vec![a.clone(), b.clone()],
            },
            Node::SmoothUnion {
                n: 3.0,
                children: vec![a.clone(), b.clone()],
            },
        ] {
            trees.push(kids);
        }
        for w in [
            Warp::Twist { rate: 0.8 },
            Warp::Taper {
                y0: -1.0,
                y1: 1.0,
                s0: 1.4,
                s1: 0.6,
            },
        ] {
            trees.push(Node::Warp {
                warp: w,
                child: std::sync::Arc::new(a.clone()),
            });
        }
        trees.push(Node::Transform {
            transform: crate::Transform {
                rotate: DVec3::new(20.0, 30.0, 10.0),
                scale: DVec3::new(1.2, 0.8, 1.0),
                ..Default::default()
            },
            child: std::sync::Arc::new(b.clone()),
        });
        for root in trees {
            let f = Field::compile(&BlobTree {
                root: root.clone(),
                iso: 0.3,
            })
            .unwrap();
            for _ in 0..60 {
                let c = DVec3::new(rnd(), rnd(), rnd()) * 1.5;
                let h = 0.05 + 0.3 * rnd().abs();
                let bx = Aabb::cube(c, h);
                let dir = DVec3::new(rnd(), rnd(), rnd());
                let (v, s) = f.bound_slope(&bx, dir);
                for _ in 0..20 {
                    let x = c + DVec3::new(rnd(), rnd(), rnd()) * h * 0.99;
                    let e = 1e-6;
                    let fd = (f.value(x + dir * e) - f.value(x - dir * e)) / (2.0 * e);
                    let val = f.value(x);
                    assert!(v.contains(val), "{root:?}: value {val} not in {v:?}");
                    let slack = 1e-4 * (1.0 + fd.abs());
                    assert!(
                        fd >= s.lo - slack && fd <= s.hi + slack,
                        "{root:?}: slope {fd} not in {s:?} at {x} dir {dir}"
                    );
                }
            }
        }
    }
}

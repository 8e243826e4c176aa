//! Robust spans for any field (Gaussian, 1/r², Nishimura, discs and
//! circles, smooth unions, warps, superquadrics): the ray is cut into
//! pieces a few features long, and each piece's box is bounded by the field
//! crate's interval bounds of the value and of the slope along the ray.
//! Pieces that are surely inside or outside are settled at once; a piece
//! whose slope bound excludes zero is monotone, so one regula falsi solve
//! settles it; the rest are split. A piece that reaches the resolution
//! with a sign change is refined the same way. No user-tuned gradient
//! bound is needed, and a feature thinner than a piece is still caught
//! because its bounds straddle iso and zero.

use crate::intervals::{End, Span, Spans};
use crate::roots::regula_falsi;
use blobtree_field::Ray;
use blobtree_field::{Aabb, Field, Interval};
use glam::DVec3;

/// Pieces of a ray are split down to this fraction of the field's support.
const RESOLUTION: f64 = 1e-5;
/// "Any slope": what the field answers where it knows no slope bound.
const ANY: Interval = Interval::new(f64::NEG_INFINITY, f64::INFINITY);
/// Fields with fewer primitives than this are walked unpruned.
const PRUNE_MIN: usize = 16;
/// The most pieces a ray is first cut into.
const MAX_PIECES: f64 = 4096.0;
/// Roots are refined to this fraction of the support.
const ROOT_TOL: f64 = 1e-12;

/// Inside intervals of `field > iso` along the ray in `[t0, t1]`.
pub(crate) fn spans(field: &Field, ray: &Ray, t0: f64, t1: f64, first: bool) -> Spans {
    let mut out = Spans::new();
    let support = field.support();
    let (t0, t1) = match clip_to_box(ray, &support, t0, t1) {
        Some(r) => r,
        None => {
            // Outside the support the field is a constant.
            if field.outside() > field.iso() {
                out.push(Span {
                    enter: End {
                        t: t0,
                        normal: DVec3::ZERO,
                    },
                    exit: End {
                        t: t1,
                        normal: DVec3::ZERO,
                    },
                });
            }
            return out;
        }
    };
    let dlen = ray.dir.length().max(1e-300);
    // Unbounded fields (a Gaussian, a plane): the scale is the ray's own,
    // and the ray stops a long way out.
    let size = if support.is_finite() {
        support.size().max_element().max(1e-300)
    } else {
        1.0 + ray.origin.length()
    };
    let t1 = t1.min(t0 + 1e6 * size / dlen);
    let min_piece = RESOLUTION * size / dlen;
    let tol = ROOT_TOL * size / dlen;
    let mut w = Walk {
        slopes: true,
        ray,
        iso: field.iso(),
        min_piece,
        tol,
        open: None,
        out: &mut out,
        first,
        done: false,
    };
    // Pieces a couple of features long keep the boxes (and the bounds'
    // candidate lists) small from the start. Along an unbounded support
    // (a plane) they double, so that a ray a million sizes long takes a
    // few dozen.
    // At most MAX_PIECES first pieces: a support far larger than its
    // features (one primitive 1e51 away) would otherwise take ~1e51 of
    // them; bigger pieces are split where their bounds need it.
    let mut step = (2.0 * field.feature_size() / dlen).max((t1 - t0) / MAX_PIECES);
    let grow = if support.is_finite() { 1.0 } else { 2.0 };
    let mut a = t0;
    while a < t1 && !w.done {
        let b = if step.is_finite() && step > 0.0 && a + step < t1 {
            a + step
        } else {
            t1
        };
        step *= grow;
        // The field restricted to this piece: equal to it there, with
        // only the primitives that reach it (worth its cost once there are
        // enough primitives for the bounds to need a BVH).
        if field.primitive_count() >= PRUNE_MIN {
            let local = field.prune(&Aabb::new(ray.at(a), ray.at(b)));
            w.piece(&local, a, b);
        } else {
            w.piece(field, a, b);
        }
        a = b;
    }
    if let Some(enter) = w.open.take() {
        out.push(Span {
            enter,
            exit: End {
                t: t1,
                normal: DVec3::ZERO,
            },
        });
    }
    crate::intervals::clean(&mut out);
    out
}

struct Walk<'a> {
    /// Whether slope bounds have been informative on this ray.
    slopes: bool,
    ray: &'a Ray,
    iso: f64,
    min_piece: f64,
    tol: f64,
    open: Option<End>,
    out: &'a mut Spans,
    first: bool,
    done: bool,
}

impl Walk<'_> {
    fn set(&mut self, local: &Field, inside: bool, t: f64) {
        // The local view equals the field on its piece, gradients included.
        let normal = |t: f64| -local.gradient(self.ray.at(t));
        match (inside, self.open.is_some()) {
            (true, false) => {
                let enter = End {
                    t,
                    normal: normal(t),
                };
                if self.first {
                    self.out.push(Span {
                        enter,
                        exit: End {
                            t: f64::INFINITY,
                            normal: DVec3::ZERO,
                        },
                    });
                    self.done = true;
                } else {
                    self.open = Some(enter);
                }
            }
            (false, true) => {
                let enter = self.open.take().expect("open");
                self.out.push(Span {
                    enter,
                    exit: End {
                        t,
                        normal: normal(t),
                    },
                });
            }
            _ => {}
        }
    }

    fn piece(&mut self, local: &Field, a: f64, b: f64) {
        if self.done {
            return;
        }
        let bx = Aabb::new(self.ray.at(a), self.ray.at(b));
        // Trees whose slopes are unknown (analytic shapes) take the plain
        // bound once the first piece has shown it.
        let (iv, slope) = if self.slopes {
            local.bound_slope(&bx, self.ray.dir)
        } else {
            (local.bound(&bx), ANY)
        };
        if slope == ANY {
            self.slopes = false;
        }
        if iv.lo > self.iso {
            self.set(local, true, a);
            return;
        }
        if iv.hi <= self.iso {
            self.set(local, false, a);
            return;
        }
        // Monotone along the piece: at most one crossing, between the ends.
        if slope.lo > 0.0 || slope.hi < 0.0 || b - a <= self.min_piece {
            let (ray, iso) = (self.ray, self.iso);
            let field = local;
            let g = move |t: f64| field.value(ray.at(t)) - iso;
            let (ga, gb) = (g(a), g(b));
            self.set(local, ga > 0.0, a);
            if (ga > 0.0) != (gb > 0.0) {
                let r = regula_falsi(g, a, b, self.tol);
                self.set(local, gb > 0.0, r);
            }
            return;
        }
        let m = 0.5 * (a + b);
        self.piece(local, a, m);
        self.piece(local, m, b);
    }
}

/// The part of `[t0, t1]` where the ray is inside the box (slab test).
pub(crate) fn clip_to_box(ray: &Ray, b: &Aabb, t0: f64, t1: f64) -> Option<(f64, f64)> {
    b.clip_ray(ray, t0, t1)
}

//! Sphere tracing of distance-estimated fractals. The ray steps by the
//! estimate (never less than a floor), so it does not pass the set; the
//! first sample whose orbit stays bounded brackets the crossing, which
//! bisection on the inside test then pins down. Exits are found the same
//! way with fixed steps through the inside, where no distance is known.

use crate::intervals::{End, Span, Spans};
use crate::robust::clip_to_box;
use blobtree_field::Ray;
use blobtree_field::ShapeLeaf;
use glam::DVec3;

/// Smallest step, as a fraction of the set's size: detail finer than this
/// along the ray may be stepped over.
const MIN_STEP: f64 = 1e-6;
/// Step through the inside when looking for an exit.
const INSIDE_STEP: f64 = 1.0 / 512.0;
/// Crossings are bisected to this fraction of the size.
const TOL: f64 = 1e-10;
/// Sphere-tracing steps per ray before giving up (grazing rays).
const MAX_STEPS: usize = 4096;

/// Inside intervals along the ray in `[t0, t1]`; their ends carry
/// normals when `normals` (six estimates each), else zero.
pub(crate) fn spans(
    leaf: &ShapeLeaf,
    ray: &Ray,
    t0: f64,
    t1: f64,
    first: bool,
    normals: bool,
) -> Spans {
    let s = &leaf.shape;
    let b = s.bounds();
    let mut out = Spans::new();
    let Some((a, z)) = clip_to_box(ray, &b, t0, t1) else {
        return out;
    };
    let dlen = ray.dir.length().max(1e-300);
    let size = b.size().max_element();
    let (floor, tol, inside_step) = (
        MIN_STEP * size / dlen,
        TOL * size / dlen,
        INSIDE_STEP * size / dlen,
    );
    let inside = |t: f64| s.distance(ray.at(t)) < 0.0;
    // The crossing between an outside `lo` and an inside `hi` (or back).
    let bisect = |mut lo: f64, mut hi: f64| {
        let want = inside(hi);
        while (hi - lo).abs() > tol {
            let m = 0.5 * (lo + hi);
            if inside(m) == want {
                hi = m
            } else {
                lo = m
            }
        }
        0.5 * (lo + hi)
    };
    // Outward normal at a crossing: the estimate's gradient just outside
    // it, before an entry (side -1) or past an exit (side +1).
    let normal = |t: f64, side: f64| {
        if !normals {
            return DVec3::ZERO;
        }
        let p = ray.at(t) + ray.dir / dlen * (side * 1e-5 * size);
        let h = 1e-5 * size;
        let d = |e: DVec3| s.distance(p + e * h) - s.distance(p - e * h);
        DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z)).normalize_or_zero()
    };
    let mut t = a;
    let mut enter = if inside(t) {
        Some(End {
            t,
            normal: DVec3::ZERO,
        })
    } else {
        None
    };
    let mut steps = 0;
    while t < z && steps < MAX_STEPS {
        steps += 1;
        match enter {
            None => {
                let d = s.distance(ray.at(t));
                let next = (t + (d / dlen).max(floor)).min(z);
                if inside(next) {
                    let c = bisect(t, next);
                    enter = Some(End {
                        t: c,
                        normal: normal(c, -1.0),
                    });
                    if first {
                        break;
                    }
                }
                t = next;
                if t >= z {
                    break;
                }
            }
            Some(e) => {
                let next = (t + inside_step).min(z);
                if !inside(next) {
                    let c = bisect(next, t);
                    out.push(Span {
                        enter: e,
                        exit: End {
                            t: c,
                            normal: normal(c, 1.0),
                        },
                    });
                    enter = None;
                }
                t = next;
            }
        }
    }
    if let Some(e) = enter {
        out.push(Span {
            enter: e,
            exit: End {
                t: z,
                normal: DVec3::ZERO,
            },
        });
    }
    out
}

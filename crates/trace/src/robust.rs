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

use crate::cells::{Cells, Class};
use crate::intervals::{End, Span, Spans};
use crate::roots::secant_root;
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
/// The most first pieces are as long as this fraction of the walk region.
const REGION_PIECES: f64 = 8.0;
/// Octree levels of the search for a robust field's surface box.
const REGION_DEPTH: u32 = 6;
/// Pieces in a row with no slope bound before a ray stops asking for one.
const UNKNOWN_SLOPES: u32 = 4;
/// Roots are refined to this fraction of the support.
const ROOT_TOL: f64 = 1e-12;

/// A box outside of which a field is surely outside: its surface's box
/// (when the field is outside beyond its support), else the support. Rays
/// are walked only through it, not through the empty margin a clamped
/// shape's support adds around it.
pub(crate) fn walk_region(field: &Field) -> Aabb {
    let support = field.support();
    if !support.is_finite() || field.outside() > field.iso() {
        return support;
    }
    match field.surface_bounds(&support, REGION_DEPTH) {
        // A cell grown by its own rounding, so that no edge is lost.
        Some(b) => b
            .expand(1e-9 * (1.0 + b.min.abs().max(b.max.abs()).max_element()))
            .intersection(&support),
        None => Aabb::EMPTY,
    }
}

/// Inside intervals of `field > iso` along the ray in `[t0, t1]`, walked
/// through `region` (from [`walk_region`]); their ends carry normals
/// when `normals` (else zero).
#[allow(clippy::too_many_arguments)]
pub(crate) fn spans(
    field: &Field,
    region: &Aabb,
    cells: Option<&Cells>,
    ray: &Ray,
    t0: f64,
    t1: f64,
    first: bool,
    normals: bool,
) -> Spans {
    let mut out = Spans::new();
    let support = *region;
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
        unknown: 0,
        ray,
        iso: field.iso(),
        min_piece,
        tol,
        open: None,
        out: &mut out,
        first,
        normals,
        done: false,
        last: None,
    };
    // Pieces a couple of features long keep the boxes (and the bounds'
    // candidate lists) small from the start. Along an unbounded support
    // (a plane) they double, so that a ray a million sizes long takes a
    // few dozen.
    // At most MAX_PIECES first pieces: a support far larger than its
    // features (one primitive 1e51 away) would otherwise take ~1e51 of
    // them; bigger pieces are split where their bounds need it.
    // A lone leaf's feature is its whole support: start it at an eighth
    // of the region, so the first bounds are not spent on the whole ray.
    let region_piece = if support.is_finite() {
        support.size().max_element() / (REGION_PIECES * dlen)
    } else {
        f64::INFINITY
    };
    let mut step = (2.0 * field.feature_size() / dlen)
        .min(region_piece)
        .max((t1 - t0) / MAX_PIECES);
    let grow = if support.is_finite() { 1.0 } else { 2.0 };
    let mut a = t0;
    if let Some(cells) = cells {
        // Settled cells set the state at once; only surface cells walk.
        // A surface cell's gradient bound, asked once per cell, gives each
        // ray its slope there: most cells are then monotone along the ray
        // without a bound of their own. The value at a cell's far wall is
        // the next cell's near one.
        // The sign of h where the walk stands, once it knows it: a settled
        // run's class, and after a surface cell the state the walk left
        // it in (a cell's crossings are all found, so that is h's sign
        // at its far wall). Not at the ray's start: the walk begins
        // outside whatever h is there.
        let mut before: Option<bool> = None;
        cells.walk(ray, t0, t1, |k, a, b, i| {
            match k {
                Class::Inside | Class::Outside => {
                    let inside = k == Class::Inside;
                    w.set(field, inside, a);
                    before = Some(inside);
                }
                Class::Surface => {
                    // The cell's view: the same values, maybe a shorter tape.
                    let local = cells.view(field, i);
                    let along = cells.gradient(field, i).map(|g| {
                        (0..3).fold(Interval::point(0.0), |s, k| s + g[k].scale(ray.dir[k]))
                    });
                    let ends = [w.known(a), None];
                    match along {
                        Some(s) if s.lo > 0.0 || s.hi < 0.0 => {
                            w.monotone_after(local, a, b, ends, before, s)
                        }
                        Some(s) => w.reach(local, a, b, ends, s),
                        None => w.piece(local, a, b, ends),
                    }
                    before = Some(w.open.is_some());
                }
            }
            !w.done
        });
        a = t1;
    }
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
            w.piece(&local, a, b, [None, None]);
        } else {
            w.piece(field, a, b, [None, None]);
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
    /// Pieces in a row whose slope bound was unknown.
    unknown: u32,
    ray: &'a Ray,
    iso: f64,
    min_piece: f64,
    tol: f64,
    open: Option<End>,
    out: &'a mut Spans,
    first: bool,
    /// Whether the spans' ends need normals (a shadow ray's do not).
    normals: bool,
    done: bool,
    /// The last piece's far end and `h = F − iso` there.
    last: Option<(f64, f64)>,
}

impl Walk<'_> {
    fn set(&mut self, local: &Field, inside: bool, t: f64) {
        // The local view equals the field on its piece, gradients included.
        let normal = |t: f64| match self.normals {
            true => -local.gradient(self.ray.at(t)),
            false => DVec3::ZERO,
        };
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

    /// `h = F − iso` at both ends, from `ends` where a parent or the last
    /// piece computed it; the far end's is kept for the next piece.
    fn ends(&mut self, local: &Field, a: f64, b: f64, ends: [Option<f64>; 2]) -> (f64, f64) {
        let g = |t: f64| local.value(self.ray.at(t)) - self.iso;
        let (ga, gb) = (
            ends[0].unwrap_or_else(|| g(a)),
            ends[1].unwrap_or_else(|| g(b)),
        );
        self.last = Some((b, gb));
        (ga, gb)
    }

    /// `h` at `t` when the last piece ended there.
    fn known(&self, t: f64) -> Option<f64> {
        self.last.and_then(|(lt, h)| (lt == t).then_some(h))
    }

    /// A piece known to be monotone along the ray (or at the resolution):
    /// at most one crossing, between the ends.
    fn monotone(&mut self, local: &Field, a: f64, b: f64, ends: [Option<f64>; 2]) {
        if self.done {
            return;
        }
        let (ga, gb) = self.ends(local, a, b, ends);
        self.set(local, ga > 0.0, a);
        if (ga > 0.0) != (gb > 0.0) {
            let (ray, iso) = (self.ray, self.iso);
            let g = move |t: f64| local.value(ray.at(t)) - iso;
            let r = secant_root(g, (a, ga), (b, gb), self.tol);
            self.set(local, gb > 0.0, r);
        }
    }

    /// [`Walk::monotone`] for a cell whose slope along the ray is `slope`
    /// (of one sign) and whose near end's sign may be known (`inside`):
    /// where h moves away from zero from there the cell has no crossing
    /// and needs no value at all (a shadow ray leaving a surface); else
    /// the far end is asked first, and when it keeps that sign the near
    /// value is not needed either.
    fn monotone_after(
        &mut self,
        local: &Field,
        a: f64,
        b: f64,
        ends: [Option<f64>; 2],
        inside: Option<bool>,
        slope: Interval,
    ) {
        if self.done {
            return;
        }
        let Some(inside) = ends[0].map(|ga| ga > 0.0).or(inside) else {
            return self.monotone(local, a, b, ends);
        };
        let away = if inside {
            slope.lo > 0.0
        } else {
            slope.hi < 0.0
        };
        if away {
            return self.set(local, inside, a);
        }
        if ends[0].is_some() {
            return self.monotone(local, a, b, ends);
        }
        let gb = local.value(self.ray.at(b)) - self.iso;
        if (gb > 0.0) == inside {
            self.last = Some((b, gb));
            return self.set(local, inside, a);
        }
        self.monotone(local, a, b, [None, Some(gb)])
    }

    /// A piece whose slope bound `slope` (a cell's) holds zero: the values
    /// at the ends and the slope may still show that h keeps its sign (a
    /// cell the surface passes near, not through), for one value instead
    /// of a bound. Otherwise the piece is walked with both ends known.
    fn reach(&mut self, local: &Field, a: f64, b: f64, ends: [Option<f64>; 2], slope: Interval) {
        if self.done {
            return;
        }
        let (ga, gb) = self.ends(local, a, b, ends);
        let (a2, b2) = reaches(a, b, ga, gb, slope);
        if a2 >= b2 && (ga > 0.0) == (gb > 0.0) {
            self.set(local, ga > 0.0, a);
            return;
        }
        self.piece(local, a, b, [Some(ga), Some(gb)]);
    }

    /// Walks the piece `[a, b]`; `ends` holds `h = F − iso` at its ends
    /// where a parent already computed it.
    fn piece(&mut self, local: &Field, a: f64, b: f64, ends: [Option<f64>; 2]) {
        if self.done {
            return;
        }
        let bx = Aabb::new(self.ray.at(a), self.ray.at(b));
        // Trees whose slopes are unknown (analytic shapes) take the plain
        // bound once a few pieces have shown it.
        let (iv, slope) = if self.slopes {
            local.bound_slope(&bx, self.ray.dir)
        } else {
            (local.bound(&bx), ANY)
        };
        // A tree that never knows a slope (analytic shapes) shows it on
        // every piece; a function leaf's slope is unknown only here and
        // there (where a square root's argument reaches 0).
        if slope == ANY {
            self.unknown += 1;
            self.slopes = self.unknown < UNKNOWN_SLOPES;
        } else {
            self.unknown = 0;
        }
        if iv.lo > self.iso {
            self.set(local, true, a);
            return;
        }
        if iv.hi <= self.iso {
            self.set(local, false, a);
            return;
        }
        if slope.lo > 0.0 || slope.hi < 0.0 || b - a <= self.min_piece {
            return self.monotone(local, a, b, ends);
        }
        if !(slope.lo.is_finite() && slope.hi.is_finite()) {
            return self.split(local, a, b, b - a, [None, None]);
        }
        // The slope bound also says how far from each end the value must
        // keep its sign ([`reaches`]).
        let (ga, gb) = self.ends(local, a, b, ends);
        let (a2, b2) = reaches(a, b, ga, gb, slope);
        if a2 >= b2 && (ga > 0.0) == (gb > 0.0) {
            self.set(local, ga > 0.0, a);
            return;
        }
        if a2 < b2 && (a2 > a || b2 < b) {
            self.set(local, ga > 0.0, a);
            let ends = [(a2 == a).then_some(ga), (b2 == b).then_some(gb)];
            self.split(local, a2, b2, b - a, ends);
            if !self.done {
                self.set(local, gb > 0.0, b2);
            }
            return;
        }
        self.split(local, a, b, b - a, [Some(ga), Some(gb)]);
    }

    /// Walks `[a, b]`, cut in two unless it is already under half of
    /// `was` (so that every step at least halves a piece). Known end values
    /// pass down, and the midpoint's is shared by both halves.
    fn split(&mut self, local: &Field, a: f64, b: f64, was: f64, ends: [Option<f64>; 2]) {
        if b - a < 0.5 * was {
            return self.piece(local, a, b, ends);
        }
        let m = 0.5 * (a + b);
        let gm = ends
            .iter()
            .any(Option::is_some)
            .then(|| local.value(self.ray.at(m)) - self.iso);
        self.piece(local, a, m, [ends[0], gm]);
        self.piece(local, m, b, [gm, ends[1]]);
    }
}

/// How far into `[a, b]` from each end `h` must keep the sign it has
/// there, by the slope bound: h(t) ≥ h(a) + s.lo (t − a) and
/// h(t) ≤ h(a) + s.hi (t − a), and likewise back from b. Between the two
/// reaches is where a crossing can be; none when they meet.
fn reaches(a: f64, b: f64, ga: f64, gb: f64, slope: Interval) -> (f64, f64) {
    // Time for h to reach 0 from `h` at slope bound `toward`, shortened a
    // little for the values' rounding.
    let reach = |h: f64, toward: f64| {
        if h == 0.0 || toward * h >= 0.0 {
            0.0
        } else {
            0.999 * (h / toward).abs()
        }
    };
    (
        a + reach(ga, if ga > 0.0 { slope.lo } else { slope.hi }),
        b - reach(gb, if gb > 0.0 { -slope.hi } else { -slope.lo }),
    )
}

/// The part of `[t0, t1]` where the ray is inside the box (slab test).
pub(crate) fn clip_to_box(ray: &Ray, b: &Aabb, t0: f64, t1: f64) -> Option<(f64, f64)> {
    b.clip_ray(ray, t0, t1)
}

//! A primitive's normalised squared distance q along a line `o + t d`,
//! cut where the closest feature of the skeleton changes. On each piece q
//! is one quadratic in t, `|M (x − c)|²`, so a potential that is a
//! polynomial in q is a polynomial in t there: what exact ray spans need.
//!
//! Point, ellipsoid and plane skeletons give one piece; a segment up to
//! three (end, body, end); a box up to seven (each axis enters and leaves
//! its slab); a triangle or convex polygon one per Voronoi region of its
//! faces, edges and vertices that the line crosses. Discs and circles are
//! not here: the distance to a rim is the square root of a quadratic.

use crate::skeleton::polygon_normal;
use crate::{Primitive, Skeleton};
use glam::{DMat3, DVec3};

/// A stretch `[t0, t1]` of a line on which `q(x) = |metric · (x − center)|²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadraticPiece {
    /// Start of the stretch (may be −∞).
    pub t0: f64,
    /// End of the stretch (may be +∞).
    pub t1: f64,
    /// A point of the closest feature.
    pub center: DVec3,
    /// Maps offsets from `center` to normalised distance vectors (already
    /// divided by the radius).
    pub metric: DMat3,
}

impl QuadraticPiece {
    /// `q(s) = a s² + b s + c` along `o + s d`, as `(a, b, c)`.
    #[inline]
    pub fn along(&self, o: DVec3, d: DVec3) -> (f64, f64, f64) {
        let e = self.metric * (o - self.center);
        let d = self.metric * d;
        (d.length_squared(), 2.0 * e.dot(d), e.length_squared())
    }
}

impl Primitive {
    /// `Some((center, metric))` when q is one quadratic with a diagonal
    /// metric everywhere: `q = |(x − center) · metric|²` (points and
    /// ellipsoids), the case a tracer can write out without pieces.
    pub fn diagonal_metric(&self) -> Option<(DVec3, DVec3)> {
        let r = self.radius;
        match &self.skeleton {
            Skeleton::Point { center } => Some((*center, DVec3::splat(1.0 / r))),
            Skeleton::Ellipsoid { center, axes } => Some((*center, 1.0 / (*axes * r))),
            _ => None,
        }
    }

    /// Whether [`Primitive::quadratic_pieces`] handles this skeleton.
    pub fn has_quadratic_pieces(&self) -> bool {
        match &self.skeleton {
            Skeleton::Disc { .. } | Skeleton::Circle { .. } => false,
            Skeleton::Triangle { a, b, c } => polygon_normal(&[*a, *b, *c]).length_squared() > 0.0,
            Skeleton::Polygon { vertices } => polygon_normal(vertices).length_squared() > 0.0,
            _ => true,
        }
    }

    /// Appends the pieces of q along `o + t d` for `t` in `[t0, t1]`, in
    /// order, and returns true; returns false (appending nothing) for
    /// skeletons whose q is not piecewise quadratic along a line (disc,
    /// circle) or that are degenerate.
    pub fn quadratic_pieces(
        &self,
        o: DVec3,
        d: DVec3,
        t0: f64,
        t1: f64,
        out: &mut Vec<QuadraticPiece>,
    ) -> bool {
        let k = 1.0 / self.radius;
        let scaled = |m: DMat3| m * k;
        let mut one = |center: DVec3, metric: DMat3| {
            out.push(QuadraticPiece {
                t0,
                t1,
                center,
                metric,
            });
            true
        };
        match &self.skeleton {
            Skeleton::Point { center } => one(*center, DMat3::from_diagonal(DVec3::splat(k))),
            Skeleton::Ellipsoid { center, axes } => {
                one(*center, DMat3::from_diagonal(1.0 / (*axes * self.radius)))
            }
            Skeleton::Plane { point, normal } => {
                let n = normal.normalize();
                one(*point, scaled(plane_metric(n)))
            }
            Skeleton::Segment { a, b } => segment_pieces(*a, *b, k, o, d, t0, t1, out),
            Skeleton::Box { min, max } => box_pieces(*min, *max, k, o, d, t0, t1, out),
            Skeleton::Triangle { a, b, c } => polygon_pieces(&[*a, *b, *c], k, o, d, t0, t1, out),
            Skeleton::Polygon { vertices } => polygon_pieces(vertices, k, o, d, t0, t1, out),
            Skeleton::Disc { .. } | Skeleton::Circle { .. } => false,
        }
    }
}

/// `|n · v|²` as `|M v|²`: the first row is the unit normal.
fn plane_metric(n: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(n.x, 0.0, 0.0),
        DVec3::new(n.y, 0.0, 0.0),
        DVec3::new(n.z, 0.0, 0.0),
    )
}

/// Distance to the line through a point with unit direction `u`: the
/// projection that removes `u`.
fn line_metric(u: DVec3) -> DMat3 {
    DMat3::IDENTITY - DMat3::from_cols(u * u.x, u * u.y, u * u.z)
}

/// Calls `f` with the sorted roots of the linear functions `f0 + t f1`
/// that fall strictly inside `(t0, t1)`, framed by `t0` and `t1` (on the
/// stack for up to 30 walls: every skeleton but a large polygon).
fn with_cuts(lines: impl Iterator<Item = (f64, f64)>, t0: f64, t1: f64, f: impl FnOnce(&[f64])) {
    let mut buf = [0.0f64; 32];
    let mut heap = Vec::new();
    let mut len = 1;
    buf[0] = t0;
    for (f0, f1) in lines {
        if f1 != 0.0 {
            let t = -f0 / f1;
            if t > t0 && t < t1 {
                if len < buf.len() - 1 {
                    buf[len] = t;
                    len += 1;
                } else {
                    heap.push(t);
                }
            }
        }
    }
    let c: &mut [f64] = if heap.is_empty() {
        buf[len] = t1;
        &mut buf[..=len]
    } else {
        heap.extend_from_slice(&buf[..len]);
        heap.push(t1);
        &mut heap
    };
    c.sort_unstable_by(f64::total_cmp);
    f(c)
}

/// A point of `[a, b]` to classify the piece by (finite even when an end
/// is infinite).
fn inner(a: f64, b: f64) -> f64 {
    match (a.is_finite(), b.is_finite()) {
        (true, true) => 0.5 * (a + b),
        (true, false) => a + 1.0 + a.abs(),
        (false, true) => b - 1.0 - b.abs(),
        (false, false) => 0.0,
    }
}

/// Cuts `[t0, t1]` at `lines`, classifies each part at an inner point and
/// appends one piece per run of equal classes.
#[allow(clippy::too_many_arguments)]
fn classify<C: PartialEq + Copy>(
    lines: impl Iterator<Item = (f64, f64)>,
    o: DVec3,
    d: DVec3,
    t0: f64,
    t1: f64,
    class: impl Fn(DVec3) -> C,
    piece: impl Fn(C) -> (DVec3, DMat3),
    out: &mut Vec<QuadraticPiece>,
) {
    with_cuts(lines, t0, t1, |c| {
        let mut last: Option<C> = None;
        for w in c.windows(2) {
            if w[0] == w[1] {
                continue;
            }
            let k = class(o + d * inner(w[0], w[1]));
            if last == Some(k) {
                out.last_mut().expect("a piece").t1 = w[1];
                continue;
            }
            let (center, metric) = piece(k);
            out.push(QuadraticPiece {
                t0: w[0],
                t1: w[1],
                center,
                metric,
            });
            last = Some(k);
        }
    });
}

#[allow(clippy::too_many_arguments)]
fn segment_pieces(
    a: DVec3,
    b: DVec3,
    k: f64,
    o: DVec3,
    d: DVec3,
    t0: f64,
    t1: f64,
    out: &mut Vec<QuadraticPiece>,
) -> bool {
    let ab = b - a;
    let l2 = ab.length_squared();
    if l2.is_nan() || l2 <= 0.0 {
        out.push(QuadraticPiece {
            t0,
            t1,
            center: a,
            metric: DMat3::from_diagonal(DVec3::splat(k)),
        });
        return true;
    }
    let u = ab / l2.sqrt();
    // (x(t) − a)·ab = f0 + t f1 runs from 0 (the end a) to |ab|² (the end b).
    let f0 = (o - a).dot(ab);
    let f1 = d.dot(ab);
    let point = DMat3::from_diagonal(DVec3::splat(k));
    let line = (a, line_metric(u) * k);
    let mut emit = |lo: f64, hi: f64, (center, metric): (DVec3, DMat3)| {
        let (lo, hi) = (lo.max(t0), hi.min(t1));
        if lo < hi {
            out.push(QuadraticPiece {
                t0: lo,
                t1: hi,
                center,
                metric,
            });
        }
    };
    if f1 == 0.0 {
        let c = if f0 <= 0.0 {
            (a, point)
        } else if f0 >= l2 {
            (b, point)
        } else {
            line
        };
        emit(t0, t1, c);
        return true;
    }
    let (ta, tb) = (-f0 / f1, (l2 - f0) / f1);
    let (first, last) = if f1 > 0.0 { (a, b) } else { (b, a) };
    let (lo, hi) = (ta.min(tb), ta.max(tb));
    emit(t0, lo, (first, point));
    emit(lo, hi, line);
    emit(hi, t1, (last, point));
    true
}

#[allow(clippy::too_many_arguments)]
fn box_pieces(
    min: DVec3,
    max: DVec3,
    k: f64,
    o: DVec3,
    d: DVec3,
    t0: f64,
    t1: f64,
    out: &mut Vec<QuadraticPiece>,
) -> bool {
    let lines = (0..3).flat_map(|i| [(o[i] - min[i], d[i]), (o[i] - max[i], d[i])]);
    // Per axis: below (0), inside (1) or above (2) the slab.
    let class = |x: DVec3| {
        let side = |i: usize| {
            if x[i] < min[i] {
                0u8
            } else if x[i] > max[i] {
                2
            } else {
                1
            }
        };
        [side(0), side(1), side(2)]
    };
    let piece = |c: [u8; 3]| {
        let mut center = DVec3::ZERO;
        let mut diag = DVec3::ZERO;
        for i in 0..3 {
            match c[i] {
                0 => (center[i], diag[i]) = (min[i], k),
                2 => (center[i], diag[i]) = (max[i], k),
                _ => {}
            }
        }
        (center, DMat3::from_diagonal(diag))
    };
    classify(lines, o, d, t0, t1, class, piece, out);
    true
}

/// Which part of a convex polygon is closest: its face, an edge or a vertex.
#[derive(Clone, Copy, PartialEq)]
enum Feature {
    Face,
    Edge(usize),
    Vertex(usize),
}

#[allow(clippy::too_many_arguments)]
fn polygon_pieces(
    v: &[DVec3],
    k: f64,
    o: DVec3,
    d: DVec3,
    t0: f64,
    t1: f64,
    out: &mut Vec<QuadraticPiece>,
) -> bool {
    let n = polygon_normal(v);
    if n.length_squared() <= 0.0 || !n.is_finite() {
        return false;
    }
    let n = n.normalize();
    let m = v.len();
    let edge = |i: usize| (v[i], v[(i + 1) % m]);
    // The Voronoi regions' walls: each edge's line (the plane through it
    // along n) and the perpendiculars at its two ends.
    let lines = (0..m).flat_map(|i| {
        let (a, b) = edge(i);
        let e = b - a;
        let side = n.cross(e);
        [
            ((o - a).dot(side), d.dot(side)),
            ((o - a).dot(e), d.dot(e)),
            ((o - b).dot(e), d.dot(e)),
        ]
    });
    let class = |x: DVec3| {
        // Inside every edge (the polygon is convex and wound about n).
        let inside = (0..m).all(|i| {
            let (a, b) = edge(i);
            n.cross(b - a).dot(x - a) >= 0.0
        });
        if inside {
            return Feature::Face;
        }
        let mut best = (f64::INFINITY, Feature::Face);
        for i in 0..m {
            let (a, b) = edge(i);
            let e = b - a;
            let l2 = e.length_squared();
            let s = if l2 > 0.0 { (x - a).dot(e) / l2 } else { 0.0 };
            let (p, f) = if s <= 0.0 {
                (a, Feature::Vertex(i))
            } else if s >= 1.0 {
                (b, Feature::Vertex((i + 1) % m))
            } else {
                (a + e * s, Feature::Edge(i))
            };
            let dist = (x - p).length_squared();
            if dist < best.0 {
                best = (dist, f);
            }
        }
        best.1
    };
    let piece = |f: Feature| match f {
        Feature::Face => (v[0], plane_metric(n) * k),
        Feature::Vertex(i) => (v[i], DMat3::from_diagonal(DVec3::splat(k))),
        Feature::Edge(i) => {
            let (a, b) = edge(i);
            (a, line_metric((b - a).normalize()) * k)
        }
    };
    classify(lines, o, d, t0, t1, class, piece, out);
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Potential;

    fn prim(skeleton: Skeleton) -> Primitive {
        Primitive {
            skeleton,
            potential: Potential::Quartic,
            radius: 1.7,
            strength: 1.0,
            material: None,
        }
    }

    /// Every piece's quadratic equals the skeleton's own q on its stretch.
    #[test]
    fn pieces_match_distances() {
        let skeletons = [
            Skeleton::Point {
                center: DVec3::new(0.2, -0.1, 0.3),
            },
            Skeleton::Ellipsoid {
                center: DVec3::ZERO,
                axes: DVec3::new(1.0, 0.5, 2.0),
            },
            Skeleton::Plane {
                point: DVec3::Y,
                normal: DVec3::new(0.3, 1.0, -0.2),
            },
            Skeleton::Segment {
                a: DVec3::new(-1.0, 0.0, 0.0),
                b: DVec3::new(1.0, 0.5, 0.2),
            },
            Skeleton::Box {
                min: DVec3::new(-0.5, -0.3, -0.7),
                max: DVec3::new(0.4, 0.6, 0.2),
            },
            Skeleton::Triangle {
                a: DVec3::ZERO,
                b: DVec3::new(1.0, 0.2, 0.0),
                c: DVec3::new(0.1, 1.0, 0.4),
            },
            Skeleton::Polygon {
                vertices: vec![
                    DVec3::new(0.0, 0.0, 0.0),
                    DVec3::new(1.0, 0.0, 0.0),
                    DVec3::new(1.3, 0.8, 0.0),
                    DVec3::new(0.5, 1.4, 0.0),
                    DVec3::new(-0.3, 0.7, 0.0),
                ],
            },
        ];
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for s in &skeletons {
            let p = prim(s.clone());
            for _ in 0..200 {
                let o = DVec3::new(rnd(), rnd(), rnd()) * 3.0;
                let d = DVec3::new(rnd(), rnd(), rnd());
                let mut out = Vec::new();
                assert!(p.quadratic_pieces(o, d, -4.0, 4.0, &mut out));
                assert_eq!(out.first().unwrap().t0, -4.0);
                assert_eq!(out.last().unwrap().t1, 4.0);
                for w in out.windows(2) {
                    assert_eq!(w[0].t1, w[1].t0, "{s:?}: pieces must tile the line");
                }
                for pc in &out {
                    for j in 0..=8 {
                        let t = pc.t0 + (pc.t1 - pc.t0) * j as f64 / 8.0;
                        let (a, b, c) = pc.along(o, d);
                        let q = a * t * t + b * t + c;
                        let want = s.distance_squared(o + d * t) / (1.7 * 1.7);
                        assert!(
                            (q - want).abs() <= 1e-9 * (1.0 + want),
                            "{s:?} at {t}: {q} vs {want}"
                        );
                    }
                }
            }
        }
        assert!(!prim(Skeleton::Disc {
            center: DVec3::ZERO,
            normal: DVec3::Z,
            radius: 1.0
        })
        .quadratic_pieces(DVec3::ZERO, DVec3::X, 0.0, 1.0, &mut Vec::new()));
    }
}

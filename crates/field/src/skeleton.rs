//! Skeletons: the geometric cores of primitives. A primitive's field is a
//! function of the (squared) distance to its skeleton.

use crate::{Aabb, Interval};
use glam::DVec3;

/// A skeleton element. Distances are Euclidean except for [`Skeleton::Ellipsoid`],
/// whose metric is scaled per axis (an anisotropic point).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub enum Skeleton {
    /// A single point.
    Point {
        /// The point.
        center: DVec3,
    },
    /// The line segment from `a` to `b`.
    Segment {
        /// First end.
        a: DVec3,
        /// Second end.
        b: DVec3,
    },
    /// A filled triangle.
    Triangle {
        /// First corner.
        a: DVec3,
        /// Second corner.
        b: DVec3,
        /// Third corner.
        c: DVec3,
    },
    /// A filled, planar, convex polygon (at least three vertices, in order).
    Polygon {
        /// Vertices in order around the boundary.
        vertices: Vec<DVec3>,
    },
    /// A filled disc.
    Disc {
        /// Centre.
        center: DVec3,
        /// Normal of the disc's plane (need not be unit length).
        normal: DVec3,
        /// Disc radius.
        radius: f64,
    },
    /// A circle (a ring, not filled).
    Circle {
        /// Centre.
        center: DVec3,
        /// Normal of the circle's plane (need not be unit length).
        normal: DVec3,
        /// Circle radius.
        radius: f64,
    },
    /// An anisotropic point: distance is `|(x - center) / axes|`, so the
    /// primitive's iso-surfaces are axis-aligned ellipsoids.
    Ellipsoid {
        /// Centre.
        center: DVec3,
        /// Relative semi-axes (all > 0).
        axes: DVec3,
    },
    /// An infinite plane (the field is a slab around it).
    Plane {
        /// A point of the plane.
        point: DVec3,
        /// Plane normal (need not be unit length).
        normal: DVec3,
    },
    /// A filled axis-aligned box.
    Box {
        /// Lower corner.
        min: DVec3,
        /// Upper corner.
        max: DVec3,
    },
}

impl Skeleton {
    /// A short name of the skeleton kind, for reports.
    pub fn kind(&self) -> &'static str {
        match self {
            Skeleton::Point { .. } => "point",
            Skeleton::Segment { .. } => "segment",
            Skeleton::Triangle { .. } => "triangle",
            Skeleton::Polygon { .. } => "polygon",
            Skeleton::Disc { .. } => "disc",
            Skeleton::Circle { .. } => "circle",
            Skeleton::Ellipsoid { .. } => "ellipsoid",
            Skeleton::Plane { .. } => "plane",
            Skeleton::Box { .. } => "box",
        }
    }

    /// The closest point of the skeleton to `p` (in the skeleton's metric;
    /// for an ellipsoid that is its centre).
    pub fn closest_point(&self, p: DVec3) -> DVec3 {
        match self {
            Skeleton::Point { center } | Skeleton::Ellipsoid { center, .. } => *center,
            Skeleton::Segment { a, b } => closest_on_segment(p, *a, *b),
            Skeleton::Triangle { a, b, c } => closest_on_triangle(p, *a, *b, *c),
            Skeleton::Polygon { vertices } => closest_on_polygon(p, vertices),
            Skeleton::Disc {
                center,
                normal,
                radius,
            } => {
                let n = normal.normalize();
                let q = p - n * n.dot(p - *center);
                let v = q - *center;
                let l = v.length();
                if l <= *radius {
                    q
                } else {
                    *center + v * (*radius / l)
                }
            }
            Skeleton::Circle {
                center,
                normal,
                radius,
            } => {
                let n = normal.normalize();
                let v = (p - *center) - n * n.dot(p - *center);
                let l = v.length();
                let dir = if l > 0.0 {
                    v / l
                } else {
                    n.any_orthonormal_vector()
                };
                *center + dir * *radius
            }
            Skeleton::Plane { point, normal } => {
                let n = normal.normalize();
                p - n * n.dot(p - *point)
            }
            Skeleton::Box { min, max } => p.clamp(*min, *max),
        }
    }

    /// Squared distance from `p` to the skeleton.
    pub fn distance_squared(&self, p: DVec3) -> f64 {
        match self {
            Skeleton::Ellipsoid { center, axes } => ((p - *center) / *axes).length_squared(),
            Skeleton::Plane { point, normal } => {
                let d = normal.dot(p - *point);
                d * d / normal.length_squared()
            }
            _ => (p - self.closest_point(p)).length_squared(),
        }
    }

    /// Distance from `p` to the skeleton.
    pub fn distance(&self, p: DVec3) -> f64 {
        self.distance_squared(p).sqrt()
    }

    /// Gradient of the squared distance at `p`.
    pub fn distance_squared_gradient(&self, p: DVec3) -> DVec3 {
        match self {
            Skeleton::Ellipsoid { center, axes } => 2.0 * (p - *center) / (*axes * *axes),
            Skeleton::Plane { point, normal } => {
                2.0 * *normal * (normal.dot(p - *point) / normal.length_squared())
            }
            _ => 2.0 * (p - self.closest_point(p)),
        }
    }

    /// The box of points within distance `r` of the skeleton (unbounded for
    /// a plane unless it is axis-aligned).
    pub fn support_box(&self, r: f64) -> Aabb {
        match self {
            Skeleton::Point { center } => Aabb::cube(*center, r),
            Skeleton::Segment { a, b } => Aabb::new(*a, *b).expand(r),
            Skeleton::Triangle { a, b, c } => Aabb::from_points([*a, *b, *c]).expand(r),
            Skeleton::Polygon { vertices } => Aabb::from_points(vertices.iter().copied()).expand(r),
            Skeleton::Disc {
                center,
                normal,
                radius,
            }
            | Skeleton::Circle {
                center,
                normal,
                radius,
            } => {
                // A disc of radius a with unit normal n spans a*sqrt(1 - n_i^2) on axis i.
                let n = normal.normalize();
                let ext = (DVec3::ONE - n * n).max(DVec3::ZERO);
                let ext = DVec3::new(ext.x.sqrt(), ext.y.sqrt(), ext.z.sqrt()) * *radius;
                Aabb::new(*center - ext, *center + ext).expand(r)
            }
            Skeleton::Ellipsoid { center, axes } => {
                Aabb::new(*center - *axes * r, *center + *axes * r)
            }
            Skeleton::Plane { point, normal } => {
                let n = normal.normalize();
                let mut b = Aabb::INFINITE;
                for i in 0..3 {
                    let others = (0..3).filter(|&j| j != i).all(|j| n[j] == 0.0);
                    if others {
                        b.min[i] = point[i] - r;
                        b.max[i] = point[i] + r;
                    }
                }
                b
            }
            Skeleton::Box { min, max } => Aabb::new(*min, *max).expand(r),
        }
    }

    /// A conservative interval of the squared distance over a box.
    pub fn distance_squared_bound(&self, b: &Aabb) -> Interval {
        match self {
            Skeleton::Point { center } => {
                let lo = b.distance_squared(*center);
                let far = (*center - b.min).abs().max((b.max - *center).abs());
                Interval::new(lo, far.length_squared())
            }
            Skeleton::Ellipsoid { center, axes } => {
                let lo = ((b.min - *center) / *axes)
                    .max((*center - b.max) / *axes)
                    .max(DVec3::ZERO);
                let hi = ((b.min - *center) / *axes)
                    .abs()
                    .max(((b.max - *center) / *axes).abs());
                Interval::new(lo.length_squared(), hi.length_squared())
            }
            Skeleton::Box { min, max } => {
                // Separable: per axis, distance from [lo, hi] to the slab [min, max].
                let mut lo = 0.0;
                let mut hi = 0.0;
                for i in 0..3 {
                    let d = |x: f64| (min[i] - x).max(x - max[i]).max(0.0);
                    let dmin = if b.max[i] < min[i] {
                        min[i] - b.max[i]
                    } else if b.min[i] > max[i] {
                        b.min[i] - max[i]
                    } else {
                        0.0
                    };
                    let dmax = d(b.min[i]).max(d(b.max[i]));
                    lo += dmin * dmin;
                    hi += dmax * dmax;
                }
                Interval::new(lo, hi)
            }
            Skeleton::Plane { point, normal } => {
                let n = normal.normalize();
                let c = n.dot(b.center() - *point);
                let h = n.abs().dot(0.5 * b.size());
                let (a, z) = (c - h, c + h);
                let lo = if a <= 0.0 && z >= 0.0 {
                    0.0
                } else {
                    a.abs().min(z.abs())
                };
                let hi = a.abs().max(z.abs());
                Interval::new(lo * lo, hi * hi)
            }
            _ => {
                // Distance to a set is 1-Lipschitz.
                let d = self.distance(b.center());
                let h = b.half_diagonal();
                let lo = (d - h).max(0.0);
                Interval::new(lo * lo, (d + h) * (d + h))
            }
        }
    }
}

fn closest_on_segment(p: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    let ab = b - a;
    let l2 = ab.length_squared();
    if l2 == 0.0 {
        return a;
    }
    let t = ((p - a).dot(ab) / l2).clamp(0.0, 1.0);
    a + ab * t
}

/// Closest point on a triangle by Voronoi regions (Ericson, Real-Time
/// Collision Detection, 5.1.5). Shared with the mesher.
pub fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Newell's normal of a polygon (robust for any planar polygon).
pub(crate) fn polygon_normal(vertices: &[DVec3]) -> DVec3 {
    let mut n = DVec3::ZERO;
    for (i, v) in vertices.iter().enumerate() {
        let w = vertices[(i + 1) % vertices.len()];
        n += DVec3::new(
            (v.y - w.y) * (v.z + w.z),
            (v.z - w.z) * (v.x + w.x),
            (v.x - w.x) * (v.y + w.y),
        );
    }
    n
}

fn closest_on_polygon(p: DVec3, vertices: &[DVec3]) -> DVec3 {
    let n = polygon_normal(vertices).normalize();
    let q = p - n * n.dot(p - vertices[0]);
    let inside = vertices.iter().enumerate().all(|(i, v)| {
        let w = vertices[(i + 1) % vertices.len()];
        (w - *v).cross(q - *v).dot(n) >= 0.0
    });
    if inside {
        return q;
    }
    let mut best = vertices[0];
    let mut best_d = f64::INFINITY;
    for (i, v) in vertices.iter().enumerate() {
        let w = vertices[(i + 1) % vertices.len()];
        let c = closest_on_segment(p, *v, w);
        let d = (p - c).length_squared();
        if d < best_d {
            best_d = d;
            best = c;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn known_distances() {
        let seg = Skeleton::Segment {
            a: DVec3::ZERO,
            b: DVec3::X * 2.0,
        };
        assert_relative_eq!(seg.distance(DVec3::new(1.0, 3.0, 4.0)), 5.0);
        assert_relative_eq!(seg.distance(DVec3::new(-3.0, 4.0, 0.0)), 5.0);
        let tri = Skeleton::Triangle {
            a: DVec3::ZERO,
            b: DVec3::X,
            c: DVec3::Y,
        };
        assert_relative_eq!(tri.distance(DVec3::new(0.25, 0.25, 2.0)), 2.0);
        assert_relative_eq!(tri.distance(DVec3::new(1.0, 1.0, 0.0)), 0.5f64.sqrt());
        let square = Skeleton::Polygon {
            vertices: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
        };
        assert_relative_eq!(square.distance(DVec3::new(0.9, 0.9, -3.0)), 3.0);
        assert_relative_eq!(square.distance(DVec3::new(2.0, 0.5, 0.0)), 1.0);
        let disc = Skeleton::Disc {
            center: DVec3::ZERO,
            normal: DVec3::Z * 3.0,
            radius: 1.0,
        };
        assert_relative_eq!(disc.distance(DVec3::new(0.5, 0.0, 2.0)), 2.0);
        assert_relative_eq!(disc.distance(DVec3::new(4.0, 0.0, 4.0)), 5.0);
        let ring = Skeleton::Circle {
            center: DVec3::ZERO,
            normal: DVec3::Z,
            radius: 1.0,
        };
        assert_relative_eq!(ring.distance(DVec3::new(0.0, 0.0, 1.0)), 2f64.sqrt());
        assert_relative_eq!(ring.distance(DVec3::new(4.0, 0.0, 4.0)), 5.0);
        let ell = Skeleton::Ellipsoid {
            center: DVec3::ZERO,
            axes: DVec3::new(2.0, 1.0, 1.0),
        };
        assert_relative_eq!(ell.distance(DVec3::new(2.0, 0.0, 0.0)), 1.0);
        let plane = Skeleton::Plane {
            point: DVec3::Y,
            normal: DVec3::Y * 2.0,
        };
        assert_relative_eq!(plane.distance(DVec3::new(7.0, -2.0, 3.0)), 3.0);
        let bx = Skeleton::Box {
            min: DVec3::ZERO,
            max: DVec3::ONE,
        };
        assert_eq!(bx.distance(DVec3::splat(0.5)), 0.0);
        assert_relative_eq!(bx.distance(DVec3::new(4.0, 5.0, 0.5)), 5.0);
    }
}

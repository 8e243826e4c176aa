//! Axis-aligned boxes in f64, shared by every crate (field, trace, mesh).

use glam::{DAffine3, DVec3};

/// An axis-aligned box. Coordinates may be infinite: an unbounded support is
/// the box with all coordinates at ±infinity. A box with `min > max` on any
/// axis is empty.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Aabb {
    /// Lower corner.
    pub min: DVec3,
    /// Upper corner.
    pub max: DVec3,
}

impl Aabb {
    /// The empty box (the identity of [`Aabb::union`]).
    pub const EMPTY: Aabb = Aabb {
        min: DVec3::INFINITY,
        max: DVec3::NEG_INFINITY,
    };
    /// The whole space.
    pub const INFINITE: Aabb = Aabb {
        min: DVec3::NEG_INFINITY,
        max: DVec3::INFINITY,
    };

    /// A box from two corners (in any order).
    pub fn new(a: DVec3, b: DVec3) -> Self {
        Aabb {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// The box of a set of points.
    pub fn from_points(points: impl IntoIterator<Item = DVec3>) -> Self {
        points.into_iter().fold(Aabb::EMPTY, |b, p| b.grow(p))
    }

    /// A cube centred on `c` with half-size `h`.
    pub fn cube(c: DVec3, h: f64) -> Self {
        Aabb {
            min: c - DVec3::splat(h),
            max: c + DVec3::splat(h),
        }
    }

    /// True when no point lies in the box.
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// True when every coordinate is finite.
    pub fn is_finite(&self) -> bool {
        self.min.is_finite() && self.max.is_finite()
    }

    /// The smallest box holding both.
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// The common part (possibly empty).
    pub fn intersection(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: self.min.max(o.min),
            max: self.max.min(o.max),
        }
    }

    /// The box grown to hold `p`.
    pub fn grow(&self, p: DVec3) -> Aabb {
        Aabb {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// The box padded by `d` on every side.
    pub fn expand(&self, d: f64) -> Aabb {
        Aabb {
            min: self.min - DVec3::splat(d),
            max: self.max + DVec3::splat(d),
        }
    }

    /// True when the closed boxes share a point.
    pub fn intersects(&self, o: &Aabb) -> bool {
        self.min.cmple(o.max).all() && o.min.cmple(self.max).all()
    }

    /// True when `p` lies in the closed box.
    pub fn contains(&self, p: DVec3) -> bool {
        self.min.cmple(p).all() && p.cmple(self.max).all()
    }

    /// Centre point.
    pub fn center(&self) -> DVec3 {
        0.5 * (self.min + self.max)
    }

    /// Edge lengths.
    pub fn size(&self) -> DVec3 {
        self.max - self.min
    }

    /// Half the length of the diagonal: every point of the box lies within
    /// this distance of the centre.
    pub fn half_diagonal(&self) -> f64 {
        0.5 * self.size().length()
    }

    /// Corner `i` (bit 0 = x, bit 1 = y, bit 2 = z choose max).
    pub fn corner(&self, i: usize) -> DVec3 {
        DVec3::new(
            if i & 1 == 0 { self.min.x } else { self.max.x },
            if i & 2 == 0 { self.min.y } else { self.max.y },
            if i & 4 == 0 { self.min.z } else { self.max.z },
        )
    }

    /// The eight sub-boxes of an octree split, in corner order.
    pub fn octants(&self) -> [Aabb; 8] {
        let c = self.center();
        std::array::from_fn(|i| Aabb::new(c, self.corner(i)))
    }

    /// The box holding the image of this box under an affine map. Infinite
    /// boxes stay infinite where the map mixes their axes.
    pub fn transform(&self, m: &DAffine3) -> Aabb {
        if self.is_empty() {
            return Aabb::EMPTY;
        }
        // Arvo's method: per output axis, add the min/max of each term.
        let mut min = m.translation;
        let mut max = m.translation;
        let cols = [m.matrix3.x_axis, m.matrix3.y_axis, m.matrix3.z_axis];
        for (j, col) in cols.iter().enumerate() {
            for i in 0..3 {
                let a = col[i];
                if a == 0.0 {
                    continue;
                }
                let e = a * self.min[j];
                let f = a * self.max[j];
                min[i] += e.min(f);
                max[i] += e.max(f);
            }
        }
        Aabb { min, max }
    }

    /// Whether the box is finite and small enough (coordinates within
    /// ±1e30) for the f32 boxes of the BVHs: larger ones would round to
    /// infinity there, which the BVH builders cannot take. Callers test
    /// such boxes on every query instead.
    pub fn fits_f32(&self) -> bool {
        self.is_finite() && self.min.abs().max(self.max.abs()).max_element() <= 1e30
    }

    /// The part of `[t0, t1]` where the ray is inside the box (slab test),
    /// if any.
    pub fn clip_ray(&self, ray: &crate::Ray, t0: f64, t1: f64) -> Option<(f64, f64)> {
        let (origin, dir) = (ray.origin, ray.dir);
        if self.is_empty() {
            return None;
        }
        let (mut lo, mut hi) = (t0, t1);
        for i in 0..3 {
            let (o, d) = (origin[i], dir[i]);
            if d == 0.0 {
                if o < self.min[i] || o > self.max[i] {
                    return None;
                }
                continue;
            }
            let (u, v) = ((self.min[i] - o) / d, (self.max[i] - o) / d);
            lo = lo.max(u.min(v));
            hi = hi.min(u.max(v));
            if lo > hi {
                return None;
            }
        }
        Some((lo, hi))
    }

    /// Squared distance from `p` to the box (0 inside).
    pub fn distance_squared(&self, p: DVec3) -> f64 {
        let d = (self.min - p).max(p - self.max).max(DVec3::ZERO);
        d.length_squared()
    }

    /// The f32 box that holds this one, for obvhs. Coordinates are rounded
    /// outward so that the f32 box never misses a point of the f64 one.
    pub fn to_f32_outward(&self) -> obvhs::aabb::Aabb {
        let down = |x: f64| {
            let f = x as f32;
            if (f as f64) > x {
                f.next_down()
            } else {
                f
            }
        };
        let up = |x: f64| {
            let f = x as f32;
            if (f as f64) < x {
                f.next_up()
            } else {
                f
            }
        };
        obvhs::aabb::Aabb::new(
            glam::Vec3A::new(down(self.min.x), down(self.min.y), down(self.min.z)),
            glam::Vec3A::new(up(self.max.x), up(self.max.y), up(self.max.z)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transform_holds_transformed_corners() {
        let b = Aabb::new(DVec3::new(-1.0, 0.0, 2.0), DVec3::new(3.0, 1.0, 5.0));
        let m = DAffine3::from_scale_rotation_translation(
            DVec3::new(2.0, 0.5, 1.0),
            glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 2.0),
            DVec3::new(1.0, -2.0, 0.5),
        );
        let t = b.transform(&m);
        for i in 0..8 {
            assert!(t.expand(1e-12).contains(m.transform_point3(b.corner(i))));
        }
    }

    #[test]
    fn f32_box_is_outward() {
        let b = Aabb::new(DVec3::splat(0.1), DVec3::splat(0.3));
        let f = b.to_f32_outward();
        assert!((f.min.x as f64) <= 0.1 && (f.max.x as f64) >= 0.3);
    }

    #[test]
    fn empty_and_union() {
        assert!(Aabb::EMPTY.is_empty());
        let a = Aabb::cube(DVec3::ZERO, 1.0);
        assert_eq!(Aabb::EMPTY.union(&a), a);
        assert!(!a.intersects(&Aabb::EMPTY));
        assert_eq!(a.distance_squared(DVec3::new(3.0, 0.0, 0.0)), 4.0);
    }
}

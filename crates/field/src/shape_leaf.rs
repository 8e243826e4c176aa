//! A shape as a leaf of the tree: the field `iso − clamp(sd, −w, w)` of its
//! signed distance, with the clamp's bounds, slopes and support, so that it
//! combines with blobs by max and min and prunes as they do.

use crate::distance::{box_distance, lipschitz_bound};
use crate::interval::{widen_down, widen_up};
use crate::shape::tape;
use crate::{Aabb, Interval, Shape};
use glam::DVec3;

/// A shape leaf of the tree: a shape and its material.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ShapeLeaf {
    /// The solid.
    pub shape: Shape,
    /// Name of its material, if any.
    #[cfg_attr(feature = "serde", serde(default))]
    pub material: Option<String>,
}

impl ShapeLeaf {
    /// The clamp width of its field.
    pub fn clamp_width(&self) -> f64 {
        self.shape.clamp_width()
    }

    /// The field value `iso − clamp(sd, −w, w)`.
    #[inline]
    pub fn value(&self, x: DVec3, iso: f64) -> f64 {
        self.value_with(x, iso, self.clamp_width())
    }

    /// [`ShapeLeaf::value`] with the clamp width `w` already known (the
    /// compiled field keeps each shape's).
    #[inline]
    pub(crate) fn value_with(&self, x: DVec3, iso: f64, w: f64) -> f64 {
        iso - self.shape.distance(x).clamp(-w, w)
    }

    /// [`ShapeLeaf::value`] at many points: a function leaf runs its tape
    /// over chunks of them at once (the same numbers).
    pub fn values(&self, pts: &[DVec3], iso: f64, out: &mut [f64]) {
        let w = self.clamp_width();
        match &self.shape {
            Shape::Function(f) => {
                tape(f).values(pts, out);
                let clip = f.clip();
                for (o, x) in out.iter_mut().zip(pts) {
                    *o = iso - crate::distance::clipped(*o, clip, *x).clamp(-w, w);
                }
            }
            s => out
                .iter_mut()
                .zip(pts)
                .for_each(|(o, x)| *o = iso - s.distance(*x).clamp(-w, w)),
        }
    }

    /// Value and gradient of the field.
    pub fn value_and_gradient(&self, x: DVec3, iso: f64) -> (f64, DVec3) {
        let w = self.clamp_width();
        let (d, g) = match &self.shape {
            // One forward-mode pass gives both (its value is the point
            // value, bit for bit).
            Shape::Function(f) => {
                let (v, g) = tape(f).value_and_gradient(x);
                let clip = f.clip();
                let d = crate::distance::clipped(v, clip, x);
                (d, crate::distance::clipped_gradient(v, g, clip, x))
            }
            s => {
                let d = s.distance(x);
                (
                    d,
                    if d.abs() < w {
                        s.distance_gradient(x)
                    } else {
                        DVec3::ZERO
                    },
                )
            }
        };
        let g = if d.abs() < w { -g } else { DVec3::ZERO };
        (iso - d.clamp(-w, w), g)
    }

    /// A conservative bound of the field over a box.
    pub fn bound(&self, b: &Aabb, iso: f64) -> Interval {
        let w = self.clamp_width();
        let d = self.shape.distance_bound(b);
        Interval::new(
            widen_down(iso - d.hi.clamp(-w, w)),
            widen_up(iso - d.lo.clamp(-w, w)),
        )
    }

    /// Bounds of the field over a box and of its slope along `dir`, for the
    /// shapes that know a slope (function leaves, and users' leaves that
    /// give one); `None` for the others.
    pub fn bound_slope(
        &self,
        b: &Aabb,
        dir: &[Interval; 3],
        iso: f64,
    ) -> Option<(Interval, Interval)> {
        let (mut v, mut slope, clip) = match &self.shape {
            Shape::Function(f) => {
                let (v, s) = tape(f).bound_slope(b, dir);
                (v, s, f.clip())
            }
            s if s.leaf().is_some() => {
                let l = s.leaf().expect("a leaf");
                let (v, mut slope) = l.bound_slope(b, dir)?;
                let (v, may_win) = crate::shape::cut_bound(v, l.bounds(), b);
                if may_win {
                    // The box's distance is 1-Lipschitz.
                    let k = DVec3::from_array(dir.map(|d| d.abs().hi)).length();
                    slope = slope.hull(Interval::new(-k, k));
                }
                (v, slope, None)
            }
            // A distance: 1-Lipschitz.
            Shape::Mesh(_) => {
                let l = DVec3::from_array(dir.map(|d| d.abs().hi)).length();
                (self.shape.distance_bound(b), Interval::new(-l, l), None)
            }
            _ => return None,
        };
        if let Some(c) = clip {
            // max(f, box distance): the box's distance is 1-Lipschitz, and
            // where it may win the slope is either side's.
            let d = lipschitz_bound(|p| box_distance(c.min, c.max, p), b);
            if d.hi >= v.lo {
                let l = DVec3::from_array(dir.map(|d| d.abs().hi)).length();
                slope = slope.hull(Interval::new(-l, l));
            }
            v = v.max(d);
        }
        let w = self.clamp_width();
        let field = Interval::new(
            widen_down(iso - v.hi.clamp(-w, w)),
            widen_up(iso - v.lo.clamp(-w, w)),
        );
        // iso − clamp(f): the slope is −f's where the clamp is off, 0 where on.
        let s = -slope;
        let s = if v.lo > -w && v.hi < w {
            s
        } else {
            s.hull(Interval::point(0.0))
        };
        Some((field, s))
    }

    /// The leaf restricted to a box: equal there, and cheaper where the
    /// box decides a function's branches.
    pub fn restricted(&self, b: &Aabb) -> ShapeLeaf {
        match &self.shape {
            Shape::Function(f) => ShapeLeaf {
                shape: Shape::Function(f.restricted(b)),
                material: self.material.clone(),
            },
            _ => self.clone(),
        }
    }

    /// Outside this box the field is exactly [`ShapeLeaf::outside`].
    pub fn support(&self) -> Aabb {
        let b = self.shape.bounds();
        if !b.is_finite() {
            return Aabb::INFINITE;
        }
        // Outside the box grown by w every point is at least w away.
        let b = b.expand(self.clamp_width());
        b.expand(1e-9 * (1.0 + b.min.abs().max(b.max.abs()).max_element()))
    }

    /// The value outside the support: `iso − w`.
    pub fn outside(&self, iso: f64) -> f64 {
        let w = self.clamp_width();
        if w.is_finite() {
            iso - w
        } else {
            // Never used: an unbounded shape has no outside.
            iso - 1.0
        }
    }
}

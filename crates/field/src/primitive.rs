//! The field of one primitive: `strength · p(d²/R²)`. Both the reference
//! and the compiled evaluator call these, so they agree to the last bit.

use crate::interval::{widen_down, widen_up};
use crate::{Aabb, Interval, Primitive};
use glam::DVec3;

impl Primitive {
    /// 1/R², the factor that turns d² into q = r².
    #[inline]
    pub fn inv_radius_squared(&self) -> f64 {
        1.0 / (self.radius * self.radius)
    }

    /// Field value at `x`.
    #[inline]
    pub fn value(&self, x: DVec3) -> f64 {
        let q = self.skeleton.distance_squared(x) * self.inv_radius_squared();
        self.strength * self.potential.value_q(q)
    }

    /// Analytic gradient at `x`.
    pub fn gradient(&self, x: DVec3) -> DVec3 {
        let k = self.inv_radius_squared();
        let q = self.skeleton.distance_squared(x) * k;
        self.skeleton.distance_squared_gradient(x)
            * (self.strength * self.potential.derivative_q(q) * k)
    }

    /// Value and gradient at `x`; the value is bit for bit [`Self::value`].
    #[inline]
    pub fn value_and_gradient(&self, x: DVec3) -> (f64, DVec3) {
        let k = self.inv_radius_squared();
        let q = self.skeleton.distance_squared(x) * k;
        let g = self.skeleton.distance_squared_gradient(x)
            * (self.strength * self.potential.derivative_q(q) * k);
        (self.strength * self.potential.value_q(q), g)
    }

    /// Conservative bound of the field over a box.
    pub fn bound(&self, b: &Aabb) -> Interval {
        let d = self.skeleton.distance_squared_bound(b);
        let k = self.inv_radius_squared();
        let q = Interval::new(widen_down(d.lo * k).max(0.0), widen_up(d.hi * k));
        let p = self.potential.bound_q(q);
        let p = Interval::new(widen_down(p.lo), widen_up(p.hi));
        p.scale(self.strength)
    }

    /// A box outside of which the field is exactly zero, padded a little so
    /// that rounding at its faces never matters. Infinite for unbounded
    /// potentials.
    pub fn support(&self) -> Aabb {
        match self.potential.support() {
            None => Aabb::INFINITE,
            Some(r) => {
                let b = self.skeleton.support_box(r * self.radius);
                let pad = 1e-9 * (1.0 + b.min.abs().max(b.max.abs()).max_element());
                b.expand(pad)
            }
        }
    }
}

//! The field of one primitive: `strength · p(d²/R²)`. Both the reference
//! and the compiled evaluator call these, so they agree to the last bit.

use crate::interval::{widen_down, widen_up};
use crate::{Aabb, Interval, Potential, Primitive, Skeleton};
use glam::DVec3;

impl Primitive {
    /// A primitive on `skeleton` with radius of influence `radius`: the
    /// quartic potential (1 − r²)², strength 1, no material. The `with_`
    /// methods change the rest.
    pub fn new(skeleton: Skeleton, radius: f64) -> Primitive {
        Primitive {
            skeleton,
            potential: Potential::Quartic,
            radius,
            strength: 1.0,
            material: None,
        }
    }

    /// A point primitive (a metaball) at `center`.
    pub fn point(center: DVec3, radius: f64) -> Primitive {
        Primitive::new(Skeleton::Point { center }, radius)
    }

    /// A segment primitive (a capsule) from `a` to `b`.
    pub fn segment(a: DVec3, b: DVec3, radius: f64) -> Primitive {
        Primitive::new(Skeleton::Segment { a, b }, radius)
    }

    /// The same primitive with another potential.
    pub fn with_potential(self, potential: Potential) -> Primitive {
        Primitive { potential, ..self }
    }

    /// The same primitive with another strength (negative carves).
    pub fn with_strength(self, strength: f64) -> Primitive {
        Primitive { strength, ..self }
    }

    /// The same primitive with a material, by the name a scene gives it.
    pub fn with_material(self, name: impl Into<String>) -> Primitive {
        Primitive {
            material: Some(name.into()),
            ..self
        }
    }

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constructors_and_builders() {
        let p = Primitive::point(DVec3::new(1.0, 2.0, 3.0), 2.0);
        assert_eq!(
            p.skeleton,
            Skeleton::Point {
                center: DVec3::new(1.0, 2.0, 3.0)
            }
        );
        assert_eq!(
            (p.potential, p.radius, p.strength),
            (Potential::Quartic, 2.0, 1.0)
        );
        assert_eq!(p.value(DVec3::new(1.0, 2.0, 3.0)), 1.0);
        // Half way out, r² = 1/4: (1 − 1/4)².
        assert_eq!(p.value(DVec3::new(2.0, 2.0, 3.0)), 0.5625);
        let s = Primitive::segment(DVec3::ZERO, DVec3::X, 1.0)
            .with_potential(Potential::Wyvill)
            .with_strength(-0.5)
            .with_material("red");
        assert_eq!(s.potential, Potential::Wyvill);
        assert_eq!(s.strength, -0.5);
        assert_eq!(s.material.as_deref(), Some("red"));
        assert_eq!(s.value(DVec3::new(0.5, 0.0, 0.0)), -0.5);
    }
}

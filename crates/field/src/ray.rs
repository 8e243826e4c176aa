//! Rays, hits and the ray queries that the tracer answers and the mesh
//! check asks: low in the crate DAG so that both sides share one type.

use glam::DVec3;

/// A ray `P(t) = origin + t · dir`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Start point.
    pub origin: DVec3,
    /// Direction (not necessarily unit length in transformed spaces).
    pub dir: DVec3,
}

impl Ray {
    /// The ray from `origin` along `dir`.
    pub fn new(origin: DVec3, dir: DVec3) -> Ray {
        Ray { origin, dir }
    }

    /// The point at parameter `t`.
    #[inline]
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + self.dir * t
    }
}

/// A surface crossing along a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter.
    pub t: f64,
    /// Unit outward normal (zero where the solid starts at the query's
    /// start: no surface was crossed).
    pub normal: DVec3,
}

/// A solid that answers ray queries: the tracer, for the mesh check.
pub trait RaySurface {
    /// Where the ray first is inside the solid within `[t0, t1]`: the
    /// entry crossing, or `t0` with a zero normal when it starts inside.
    fn first_inside(&self, ray: &Ray, t0: f64, t1: f64) -> Option<Hit>;
}

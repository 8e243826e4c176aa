//! Signed distances (and their gradients and bounds) of the analytic
//! shapes' parts: boxes, clip boxes, discs' boxes, capped cones. Shared by
//! the shape kinds in shape.rs.

use crate::{Aabb, Interval};
use glam::{DVec2, DVec3};

/// The interval of a 1-Lipschitz function over a box, from its centre.
pub(crate) fn lipschitz_bound(f: impl Fn(DVec3) -> f64, b: &Aabb) -> Interval {
    let c = b.center();
    let d = f(c);
    let h = b.half_diagonal();
    let slack = 1e-12 * (1.0 + c.abs().max_element() + h + d.abs());
    Interval::new(d - h - slack, d + h + slack)
}

pub(crate) fn box_distance(min: DVec3, max: DVec3, x: DVec3) -> f64 {
    let c = (min + max) * 0.5;
    let q = (x - c).abs() - (max - min) * 0.5;
    q.max(DVec3::ZERO).length() + q.max_element().min(0.0)
}

pub(crate) fn box_gradient(min: DVec3, max: DVec3, x: DVec3) -> DVec3 {
    let c = (min + max) * 0.5;
    let d = x - c;
    let q = d.abs() - (max - min) * 0.5;
    let s = DVec3::select(d.cmplt(DVec3::ZERO), -DVec3::ONE, DVec3::ONE);
    if q.max_element() > 0.0 {
        (q.max(DVec3::ZERO) * s).normalize_or_zero()
    } else if q.x >= q.y && q.x >= q.z {
        DVec3::new(s.x, 0.0, 0.0)
    } else if q.y >= q.z {
        DVec3::new(0.0, s.y, 0.0)
    } else {
        DVec3::new(0.0, 0.0, s.z)
    }
}

/// An algebraic value cut by a clip box: `max(P, sd_box)`.
pub(crate) fn clipped(v: f64, clip: Option<Aabb>, x: DVec3) -> f64 {
    match clip {
        None => v,
        Some(c) => v.max(box_distance(c.min, c.max, x)),
    }
}

pub(crate) fn clipped_gradient(v: f64, g: DVec3, clip: Option<Aabb>, x: DVec3) -> DVec3 {
    match clip {
        Some(c) if box_distance(c.min, c.max, x) > v => box_gradient(c.min, c.max, x),
        _ => g,
    }
}

/// Box around two discs of radii `ra`, `rb` centred at `a`, `b`, facing
/// along `b − a`.
pub(crate) fn disc_box(a: DVec3, b: DVec3, ra: f64, rb: f64) -> Aabb {
    let u = (b - a).normalize_or_zero();
    // A disc's extent along axis i is r · sqrt(1 − u_i²).
    let e = (DVec3::ONE - u * u).max(DVec3::ZERO);
    let e = DVec3::new(e.x.sqrt(), e.y.sqrt(), e.z.sqrt());
    Aabb::new(a - e * ra, a + e * ra).union(&Aabb::new(b - e * rb, b + e * rb))
}

/// Distance from the axis, position along it from `a`, and its length.
pub(crate) fn axial(x: DVec3, a: DVec3, b: DVec3) -> (f64, f64, f64) {
    let ab = b - a;
    let len = ab.length();
    let u = ab / len;
    let p = x - a;
    let h = p.dot(u);
    ((p - u * h).length(), h, len)
}

/// Signed distance to the 2D quadrant box given the per-axis excesses.
pub(crate) fn box2(q: DVec2) -> f64 {
    q.max(DVec2::ZERO).length() + q.max_element().min(0.0)
}

/// Exact distance to a capped cone (after Quilez's `sdCappedCone`).
pub(crate) fn cone_distance(x: DVec3, a: DVec3, ra: f64, b: DVec3, rb: f64) -> f64 {
    let (rho, h, len) = axial(x, a, b);
    // Work in (rho, s) with s = h / len ∈ [0, 1] along the axis.
    let s = h / len;
    let rba = rb - ra;
    let ll = len * len;
    let cax = (rho - if s < 0.5 { ra } else { rb }).max(0.0);
    let cay = (s - 0.5).abs() - 0.5;
    let k = rba * rba + ll;
    let f = ((rba * (rho - ra) + s * ll) / k).clamp(0.0, 1.0);
    let cbx = rho - ra - f * rba;
    let cby = s - f;
    let sign = if cbx < 0.0 && cay < 0.0 { -1.0 } else { 1.0 };
    sign * (cax * cax + cay * cay * ll)
        .min(cbx * cbx + cby * cby * ll)
        .sqrt()
}

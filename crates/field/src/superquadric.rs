//! Superquadrics after Barr (the super-ellipsoid, super-toroid and
//! super-hyperboloids, built from `|x|^p`) and Blanc & Schlick's
//! ratio-ellipsoid (built from `g_p(t) = t / (p + (1 − p) t)`). Each value
//! is monotone in |x|, |y|, |z| (or in a distance from a circle), so its
//! range over a box is that of a few corner evaluations: the robust tracer
//! and the polygonizer's block pruning need nothing more.

use crate::interval::{widen_down, widen_up};
use crate::Interval;
use glam::DVec3;

/// `(a^p + b^p)^(1/p)` for a, b ≥ 0, scaled so the powers neither
/// overflow nor underflow. At least `max(a, b)` for every p > 0.
pub(crate) fn pnorm(a: f64, b: f64, p: f64) -> f64 {
    let m = a.max(b);
    if m == 0.0 {
        return 0.0;
    }
    m * ((a / m).powf(p) + (b / m).powf(p)).powf(1.0 / p)
}

/// POV-Ray's super-ellipsoid gauge at a point of the positive octant:
/// `((x^(2/e) + y^(2/e))^(e/n) + z^(2/n))^(n/2)`, homogeneous of degree 1.
pub(crate) fn super_gauge(a: DVec3, e: f64, n: f64) -> f64 {
    pnorm(pnorm(a.x, a.y, 2.0 / e), a.z, 2.0 / n)
}

/// Distance-like value of the super-toroid about +y: the tube's
/// cross-section gauge `(d^(2/n) + |y|^(2/n))^(n/2)` of the distance d
/// from the circle of radius `major` (measured with exponent 2/e in the
/// xz plane), minus `minor`. Exact for e = n = 1 (the torus).
pub(crate) fn super_toroid(x: DVec3, major: f64, minor: f64, e: f64, n: f64) -> f64 {
    let rho = pnorm(x.x.abs(), x.z.abs(), 2.0 / e);
    pnorm((rho - major).abs(), x.y.abs(), 2.0 / n) - minor
}

/// [`super_toroid`] over a box: ρ grows with |x| and |z|, the gauge with
/// |ρ − R| and |y|.
pub(crate) fn super_toroid_bound(
    lo: DVec3,
    hi: DVec3,
    major: f64,
    minor: f64,
    e: f64,
    n: f64,
) -> Interval {
    let r_lo = pnorm(lo.x, lo.z, 2.0 / e);
    let r_hi = pnorm(hi.x, hi.z, 2.0 / e);
    let d_lo = if r_lo <= major && major <= r_hi {
        0.0
    } else {
        (r_lo - major).abs().min((r_hi - major).abs())
    };
    let d_hi = (r_lo - major).abs().max((r_hi - major).abs());
    widened(
        pnorm(d_lo, lo.y, 2.0 / n) - minor,
        pnorm(d_hi, hi.y, 2.0 / n) - minor,
    )
}

/// Super-hyperboloid about +y, inside where negative:
/// one sheet `ρ^(2/n) − |y|^(2/n) − 1` with `ρ = (|x|^(2/e) + |z|^(2/e))^(e/2)`,
/// two sheets `1 + ρ^(2/n) − |y|^(2/n)`. For e = n = 1 the quadrics.
pub(crate) fn super_hyperboloid(x: DVec3, e: f64, n: f64, two_sheets: bool) -> f64 {
    let rho = pnorm(x.x.abs(), x.z.abs(), 2.0 / e);
    hyper(rho, x.y.abs(), n, two_sheets)
}

fn hyper(rho: f64, y: f64, n: f64, two_sheets: bool) -> f64 {
    let v = rho.powf(2.0 / n) - y.powf(2.0 / n);
    if two_sheets {
        1.0 + v
    } else {
        v - 1.0
    }
}

/// [`super_hyperboloid`] over a box: up with ρ, down with |y|.
pub(crate) fn super_hyperboloid_bound(lo: DVec3, hi: DVec3, e: f64, n: f64, two: bool) -> Interval {
    let r_lo = pnorm(lo.x, lo.z, 2.0 / e);
    let r_hi = pnorm(hi.x, hi.z, 2.0 / e);
    widened(hyper(r_lo, hi.y, n, two), hyper(r_hi, lo.y, n, two))
}

/// Blanc & Schlick's rational stand-in for a power: `t / (p + (1 − p) t)`
/// on [0, 1], from 0 to 1: it rises early for small p (pinched shapes) and
/// late for large p (boxy shapes).
fn ratio(p: f64, t: f64) -> f64 {
    t / (p + (1.0 - p) * t)
}

/// The ratio-ellipsoid in the unit cube (axes as the super-ellipsoid's):
/// `g_n(g_e(x²) + g_e(y²)) + g_n(z²) − 1`, with the inner sum capped at 1
/// (past it the point is outside anyway), plus the distance to the cube
/// outside it. For e = n = 1 the unit sphere's `|x|² − 1`.
pub(crate) fn ratio_ellipsoid(a: DVec3, e: f64, n: f64) -> f64 {
    let c = a.min(DVec3::ONE);
    let s = (ratio(e, c.x * c.x) + ratio(e, c.y * c.y)).min(1.0);
    let inside = ratio(n, s) + ratio(n, c.z * c.z) - 1.0;
    let out = (a - DVec3::ONE).max(DVec3::ZERO).length();
    inside + out
}

/// The interval spanned by two monotone end values, widened for rounding.
pub(crate) fn widened(lo: f64, hi: f64) -> Interval {
    let slack = 1e-12 * (1.0 + lo.abs().max(hi.abs()));
    Interval::new(widen_down(lo - slack), widen_up(hi + slack))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_exponents_give_the_classical_shapes() {
        let p = DVec3::new(0.3, -0.4, 0.7);
        let torus = (DVec3::new(p.x, 0.0, p.z).length() - 1.0).hypot(p.y) - 0.25;
        assert!((super_toroid(p, 1.0, 0.25, 1.0, 1.0) - torus).abs() < 1e-15);
        let h1 = p.x * p.x + p.z * p.z - p.y * p.y - 1.0;
        assert!((super_hyperboloid(p, 1.0, 1.0, false) - h1).abs() < 1e-15);
        assert!((super_hyperboloid(p, 1.0, 1.0, true) - (h1 + 2.0)).abs() < 1e-15);
        let a = p.abs();
        assert!((ratio_ellipsoid(a, 1.0, 1.0) - (a.length_squared() - 1.0)).abs() < 1e-15);
    }

    #[test]
    fn corner_bounds_hold() {
        let (lo, hi) = (DVec3::new(0.1, 0.0, 0.2), DVec3::new(1.3, 0.6, 0.9));
        let (t, h) = (
            super_toroid_bound(lo, hi, 0.8, 0.2, 0.4, 2.5),
            super_hyperboloid_bound(lo, hi, 2.0, 0.5, true),
        );
        for i in 0..=8 {
            for j in 0..=8 {
                for k in 0..=8 {
                    let f = DVec3::new(i as f64, j as f64, k as f64) / 8.0;
                    let p = lo + (hi - lo) * f;
                    assert!(t.contains(super_toroid(p, 0.8, 0.2, 0.4, 2.5)));
                    assert!(h.contains(super_hyperboloid(p, 2.0, 0.5, true)));
                }
            }
        }
    }
}

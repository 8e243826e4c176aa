//! Escape-time fractals with distance estimates: the Mandelbulb
//! (White & Nylander's power-n bulb) and quaternion Julia sets, sliced at
//! w = 0. A point is inside when its orbit has not escaped after the
//! shape's iteration depth; outside, the estimate `½·r·ln r / |dr|` is
//! close to (and, in practice, below) the distance to the set, which is
//! what sphere tracing and the field's bounds rely on.

use glam::{DVec3, DVec4};

/// Highest iteration depth a fractal may ask for.
pub const MAX_FRACTAL_ITERATIONS: u32 = 64;

/// Orbits beyond this radius have escaped.
const BAILOUT: f64 = 4.0;

/// The value inside the set: no distance is known, only the sign.
pub(crate) const INSIDE: f64 = -1e-12;

/// Radius of a ball holding the Mandelbulb of any power ≥ 2.
pub(crate) const BULB_RADIUS: f64 = 1.5;

/// Distance estimate to the power-`p` Mandelbulb, or [`INSIDE`].
pub(crate) fn mandelbulb(x: DVec3, p: f64, iterations: u32) -> f64 {
    let mut z = x;
    let mut dr = 1.0;
    let mut r = z.length();
    for _ in 0..iterations {
        if r > BAILOUT {
            break;
        }
        if r == 0.0 {
            z = x;
            r = z.length();
            continue;
        }
        // Spherical coordinates about +y, so the bulb stands upright.
        let theta = (z.y / r).clamp(-1.0, 1.0).acos() * p;
        let phi = z.z.atan2(z.x) * p;
        dr = p * r.powf(p - 1.0) * dr + 1.0;
        let zr = r.powf(p);
        z = DVec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            theta.sin() * phi.sin(),
        ) * zr
            + x;
        r = z.length();
    }
    if r <= BAILOUT {
        return INSIDE;
    }
    0.5 * r.ln() * r / dr
}

/// Quaternion product.
fn qmul(a: DVec4, b: DVec4) -> DVec4 {
    DVec4::new(
        a.x * b.x - a.y * b.y - a.z * b.z - a.w * b.w,
        a.x * b.y + a.y * b.x + a.z * b.w - a.w * b.z,
        a.x * b.z - a.y * b.w + a.z * b.x + a.w * b.y,
        a.x * b.w + a.y * b.z - a.z * b.y + a.w * b.x,
    )
}

/// Radius of a ball holding the filled Julia set of `q² + c`.
pub(crate) fn julia_radius(c: [f64; 4]) -> f64 {
    0.5 + (0.25 + DVec4::from_array(c).length()).sqrt()
}

/// Distance estimate to the quaternion Julia set of `q² + c` at w = 0,
/// or [`INSIDE`].
pub(crate) fn julia(x: DVec3, c: [f64; 4], iterations: u32) -> f64 {
    let c = DVec4::from_array(c);
    let mut q = DVec4::new(x.x, x.y, x.z, 0.0);
    let mut dq = DVec4::new(1.0, 0.0, 0.0, 0.0);
    for _ in 0..iterations {
        if q.length_squared() > BAILOUT * BAILOUT {
            break;
        }
        dq = 2.0 * qmul(q, dq);
        q = qmul(q, q) + c;
    }
    let r = q.length();
    if r <= BAILOUT {
        return INSIDE;
    }
    0.5 * r * r.ln() / dq.length()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_points_stay_and_far_points_escape() {
        assert_eq!(mandelbulb(DVec3::ZERO, 8.0, 16), INSIDE);
        assert!(mandelbulb(DVec3::new(1.4, 0.0, 0.0), 8.0, 16) > 0.0);
        assert_eq!(julia(DVec3::ZERO, [-0.2, 0.6, 0.2, 0.0], 16), INSIDE);
        assert!(julia(DVec3::splat(1.5), [-0.2, 0.6, 0.2, 0.0], 16) > 0.0);
    }

    #[test]
    fn the_estimate_does_not_overshoot_the_set() {
        // Along rays from outside, stepping by the estimate never passes
        // the first inside sample found by fine stepping.
        for k in 0..40 {
            let a = k as f64 * 0.157;
            let dir = -DVec3::new(a.cos(), 0.3 * (2.0 * a).sin(), a.sin()).normalize();
            let o = -dir * 1.5;
            let fine = (0..30_000)
                .map(|i| i as f64 * 1e-4)
                .find(|&t| mandelbulb(o + dir * t, 8.0, 12) == INSIDE);
            let mut t = 0.0;
            let mut reached = None;
            for _ in 0..2000 {
                let d = mandelbulb(o + dir * t, 8.0, 12);
                if d == INSIDE || d < 1e-6 {
                    reached = Some(t);
                    break;
                }
                t += d;
                if t > 3.0 {
                    break;
                }
            }
            if let (Some(f), Some(r)) = (fine, reached) {
                assert!(r <= f + 1e-4, "ray {k}: stepped to {r}, set at {f}");
            }
        }
    }
}

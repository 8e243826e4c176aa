//! Global deformations after Barr 1984, about the y axis (+y is up).
//!
//! A warp node evaluates its child at `inverse(x)`; gradients use the
//! Jacobian of `inverse`. Box images are conservative, for bounds and pruning.

use crate::Aabb;
use glam::{DMat3, DVec2, DVec3};
use std::f64::consts::{FRAC_PI_2, PI};

/// A space deformation.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub enum Warp {
    /// Rotate each horizontal slice about the y axis by `rate · y` radians.
    Twist {
        /// Radians per unit of height.
        rate: f64,
    },
    /// Scale x and z by s(y), linear from `s0` at `y0` to `s1` at `y1`,
    /// constant beyond. Both scales must be > 0.
    Taper {
        /// Height where the scale is `s0`.
        y0: f64,
        /// Height where the scale is `s1`.
        y1: f64,
        /// Scale at `y0`.
        s0: f64,
        /// Scale at `y1`.
        s1: f64,
    },
    /// Bend the y axis into a circular arc of curvature `rate` in the xy
    /// plane (centre of curvature at x = 1/rate). Heights beyond ±π/|rate|
    /// wrap around.
    Bend {
        /// Curvature (1/radius); 0 is the identity.
        rate: f64,
    },
}

impl Warp {
    /// A short name of the warp kind, for reports.
    pub fn kind(&self) -> &'static str {
        match self {
            Warp::Twist { .. } => "twist",
            Warp::Taper { .. } => "taper",
            Warp::Bend { .. } => "bend",
        }
    }

    /// `None` when the parameters are usable, else what is wrong.
    pub fn parameter_error(&self) -> Option<String> {
        let ok = |v: f64| v.is_finite() && v.abs() <= crate::validate::MAX_MAGNITUDE;
        let finite = match *self {
            Warp::Twist { rate } | Warp::Bend { rate } => ok(rate),
            Warp::Taper { y0, y1, s0, s1 } => [y0, y1, s0, s1].into_iter().all(ok),
        };
        if !finite {
            return Some(format!(
                "warp parameters must be finite and within ±{:e}",
                crate::validate::MAX_MAGNITUDE
            ));
        }
        if let Warp::Taper { y0, y1, s0, s1 } = *self {
            if s0 <= 0.0 || s1 <= 0.0 {
                return Some(format!(
                    "taper scales must be > 0, got s0 = {s0}, s1 = {s1}"
                ));
            }
            if y0 == y1 {
                return Some(format!("taper needs y0 != y1, got {y0} for both"));
            }
        }
        None
    }

    fn taper_scale(y: f64, y0: f64, y1: f64, s0: f64, s1: f64) -> (f64, f64) {
        let t = (y - y0) / (y1 - y0);
        if t <= 0.0 {
            (s0, 0.0)
        } else if t >= 1.0 {
            (s1, 0.0)
        } else {
            (s0 + (s1 - s0) * t, (s1 - s0) / (y1 - y0))
        }
    }

    /// Bend frame: (sign of rate, 1/rate).
    fn bend_frame(rate: f64) -> (f64, f64) {
        (rate.signum(), 1.0 / rate)
    }

    /// World point to the child's (undeformed) space.
    pub fn inverse(&self, p: DVec3) -> DVec3 {
        match *self {
            Warp::Twist { rate } => {
                let (s, c) = (rate * p.y).sin_cos();
                DVec3::new(p.x * c - p.z * s, p.y, p.x * s + p.z * c)
            }
            Warp::Taper { y0, y1, s0, s1 } => {
                let (s, _) = Self::taper_scale(p.y, y0, y1, s0, s1);
                DVec3::new(p.x / s, p.y, p.z / s)
            }
            Warp::Bend { rate } => {
                if rate == 0.0 {
                    return p;
                }
                let (sg, rk) = Self::bend_frame(rate);
                let u = rk - p.x;
                let v = p.y;
                let h = u.hypot(v);
                let theta = (sg * v).atan2(sg * u);
                DVec3::new(rk - sg * h, theta / rate, p.z)
            }
        }
    }

    /// Child-space point to world space (the inverse of [`Warp::inverse`]).
    pub fn forward(&self, p: DVec3) -> DVec3 {
        match *self {
            Warp::Twist { rate } => {
                let (s, c) = (rate * p.y).sin_cos();
                DVec3::new(p.x * c + p.z * s, p.y, -p.x * s + p.z * c)
            }
            Warp::Taper { y0, y1, s0, s1 } => {
                let (s, _) = Self::taper_scale(p.y, y0, y1, s0, s1);
                DVec3::new(p.x * s, p.y, p.z * s)
            }
            Warp::Bend { rate } => {
                if rate == 0.0 {
                    return p;
                }
                let rk = 1.0 / rate;
                let rho = rk - p.x;
                let (s, c) = (rate * p.y).sin_cos();
                DVec3::new(rk - rho * c, rho * s, p.z)
            }
        }
    }

    /// Jacobian of [`Warp::inverse`] at world point `p` (columns are the
    /// derivatives by world x, y, z).
    pub fn inverse_jacobian(&self, p: DVec3) -> DMat3 {
        match *self {
            Warp::Twist { rate } => {
                let (s, c) = (rate * p.y).sin_cos();
                let l = self.inverse(p);
                DMat3::from_cols(
                    DVec3::new(c, 0.0, s),
                    DVec3::new(-rate * l.z, 1.0, rate * l.x),
                    DVec3::new(-s, 0.0, c),
                )
            }
            Warp::Taper { y0, y1, s0, s1 } => {
                let (s, ds) = Self::taper_scale(p.y, y0, y1, s0, s1);
                DMat3::from_cols(
                    DVec3::new(1.0 / s, 0.0, 0.0),
                    DVec3::new(-p.x * ds / (s * s), 1.0, -p.z * ds / (s * s)),
                    DVec3::new(0.0, 0.0, 1.0 / s),
                )
            }
            Warp::Bend { rate } => {
                if rate == 0.0 {
                    return DMat3::IDENTITY;
                }
                let (sg, rk) = Self::bend_frame(rate);
                let u = rk - p.x;
                let v = p.y;
                let h2 = u * u + v * v;
                let h = h2.sqrt();
                DMat3::from_cols(
                    DVec3::new(sg * u / h, v / (rate * h2), 0.0),
                    DVec3::new(-sg * v / h, u / (rate * h2), 0.0),
                    DVec3::Z,
                )
            }
        }
    }

    /// A box holding the image under [`Warp::inverse`] of a world box.
    pub fn inverse_box(&self, b: &Aabb) -> Aabb {
        if b.is_empty() {
            return Aabb::EMPTY;
        }
        match *self {
            Warp::Twist { rate } => twist_box(b, rate),
            Warp::Taper { y0, y1, s0, s1 } => {
                let (lo, hi) = taper_range(b, y0, y1, s0, s1);
                scale_xz_box(b, 1.0 / hi, 1.0 / lo)
            }
            Warp::Bend { rate } => {
                if rate == 0.0 {
                    return *b;
                }
                let (sg, rk) = Self::bend_frame(rate);
                if !b.is_finite() {
                    return Aabb::INFINITE;
                }
                // Polar coordinates of the box about the centre of curvature.
                let cen = DVec2::new(rk, 0.0);
                let lo2 = DVec2::new(b.min.x, b.min.y);
                let hi2 = DVec2::new(b.max.x, b.max.y);
                let near = cen.clamp(lo2, hi2);
                let hmin = (near - cen).length();
                let corners = [lo2, DVec2::new(hi2.x, lo2.y), DVec2::new(lo2.x, hi2.y), hi2];
                let hmax = corners
                    .iter()
                    .map(|c| (*c - cen).length())
                    .fold(0.0, f64::max);
                let contains_centre = near == cen;
                let angles: Vec<f64> = corners
                    .iter()
                    .map(|c| (sg * c.y).atan2(sg * (rk - c.x)))
                    .collect();
                let amin = angles.iter().copied().fold(f64::INFINITY, f64::min);
                let amax = angles.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let (amin, amax) = if contains_centre || amax - amin > PI {
                    (-PI, PI)
                } else {
                    (amin, amax)
                };
                let ya = amin / rate;
                let yb = amax / rate;
                let xa = rk - sg * hmin;
                let xb = rk - sg * hmax;
                Aabb::new(DVec3::new(xa, ya, b.min.z), DVec3::new(xb, yb, b.max.z))
            }
        }
    }

    /// A box holding the image under [`Warp::forward`] of a child-space box.
    pub fn forward_box(&self, b: &Aabb) -> Aabb {
        if b.is_empty() {
            return Aabb::EMPTY;
        }
        match *self {
            Warp::Twist { rate } => twist_box(b, -rate),
            Warp::Taper { y0, y1, s0, s1 } => {
                let (lo, hi) = taper_range(b, y0, y1, s0, s1);
                scale_xz_box(b, lo, hi)
            }
            Warp::Bend { rate } => {
                if rate == 0.0 {
                    return *b;
                }
                if !b.is_finite() {
                    return Aabb::INFINITE;
                }
                let rk = 1.0 / rate;
                // rho = rk - x, theta = rate * y: an annular sector.
                let r0 = rk - b.max.x;
                let r1 = rk - b.min.x;
                let mut t0 = (rate * b.min.y).min(rate * b.max.y);
                let mut t1 = (rate * b.min.y).max(rate * b.max.y);
                if t1 - t0 >= 2.0 * PI {
                    (t0, t1) = (-PI, PI);
                }
                let mut thetas = vec![t0, t1];
                let mut k = (t0 / FRAC_PI_2).ceil();
                while k * FRAC_PI_2 <= t1 {
                    thetas.push(k * FRAC_PI_2);
                    k += 1.0;
                }
                let mut out = Aabb::EMPTY;
                for &t in &thetas {
                    let (s, c) = t.sin_cos();
                    for rho in [r0, r1] {
                        out = out.grow(DVec3::new(rk - rho * c, rho * s, 0.0));
                    }
                }
                // Where rho changes sign inside the box the arc passes the centre.
                if r0 < 0.0 && r1 > 0.0 {
                    out = out.grow(DVec3::new(rk, 0.0, 0.0));
                }
                out.min.z = b.min.z;
                out.max.z = b.max.z;
                // The sector's extreme points are covered; pad for rounding.
                out.expand(1e-9 * (1.0 + out.size().abs().max_element()))
            }
        }
    }
}

/// Both twist directions: the xz disc through the box's farthest corner.
/// A box holding the images of `b`'s points rotated about the y axis by
/// `rate · y` (the inverse twist; `-rate` gives the forward one). Over the
/// box's heights the angle stays within δ of its middle θ, and a rotation
/// by at most δ moves a point at distance ρ from the axis by at most ρ δ:
/// the rotated corners' box grown by ρ_max δ holds the image. It is cut
/// to the disc box, which holds it for any twist.
fn twist_box(b: &Aabb, rate: f64) -> Aabb {
    let rx = b.min.x.abs().max(b.max.x.abs());
    let rz = b.min.z.abs().max(b.max.z.abs());
    let r = rx.hypot(rz);
    let disc = Aabb::new(DVec3::new(-r, b.min.y, -r), DVec3::new(r, b.max.y, r));
    let (a0, a1) = (rate * b.min.y, rate * b.max.y);
    let mid = 0.5 * (a0 + a1);
    let delta = 0.5 * (a1 - a0).abs();
    if !(mid.is_finite() && delta.is_finite() && r.is_finite()) || delta > 0.5 {
        return disc;
    }
    let (s, c) = mid.sin_cos();
    let corners = [
        (b.min.x, b.min.z),
        (b.max.x, b.min.z),
        (b.min.x, b.max.z),
        (b.max.x, b.max.z),
    ];
    let mut lo = DVec3::new(f64::INFINITY, b.min.y, f64::INFINITY);
    let mut hi = DVec3::new(f64::NEG_INFINITY, b.max.y, f64::NEG_INFINITY);
    for (x, z) in corners {
        let (u, w) = (x * c - z * s, x * s + z * c);
        lo.x = lo.x.min(u);
        hi.x = hi.x.max(u);
        lo.z = lo.z.min(w);
        hi.z = hi.z.max(w);
    }
    // Grown for the angle's spread, and for rounding.
    let grow = r * delta + 1e-12 * (1.0 + r);
    let g = DVec3::new(grow, 0.0, grow);
    Aabb::new(lo - g, hi + g).intersection(&disc)
}

/// Range of the taper scale over the box's heights.
fn taper_range(b: &Aabb, y0: f64, y1: f64, s0: f64, s1: f64) -> (f64, f64) {
    let (a, _) = Warp::taper_scale(b.min.y, y0, y1, s0, s1);
    let (c, _) = Warp::taper_scale(b.max.y, y0, y1, s0, s1);
    (a.min(c), a.max(c))
}

fn scale_xz_box(b: &Aabb, lo: f64, hi: f64) -> Aabb {
    let span = |a: f64, z: f64| {
        let v = [a * lo, a * hi, z * lo, z * hi];
        (
            v.iter().copied().fold(f64::INFINITY, f64::min),
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let (x0, x1) = span(b.min.x, b.max.x);
    let (z0, z1) = span(b.min.z, b.max.z);
    Aabb {
        min: DVec3::new(x0, b.min.y, z0),
        max: DVec3::new(x1, b.max.y, z1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WARPS: [Warp; 5] = [
        Warp::Twist { rate: 0.8 },
        // Slow enough that small boxes take the tight rotated-corner bound.
        Warp::Twist { rate: 0.05 },
        Warp::Taper {
            y0: -1.0,
            y1: 1.5,
            s0: 1.4,
            s1: 0.5,
        },
        Warp::Bend { rate: 0.4 },
        Warp::Bend { rate: -0.7 },
    ];

    fn lcg(s: &mut u64) -> f64 {
        *s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    #[test]
    fn forward_inverts_inverse() {
        let mut s = 7;
        for w in WARPS {
            for _ in 0..1000 {
                let p = DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 2.0;
                let q = w.forward(w.inverse(p));
                assert!((p - q).length() < 1e-9, "{w:?} {p} {q}");
            }
        }
    }

    #[test]
    fn jacobian_matches_differences() {
        let mut s = 11;
        for w in WARPS {
            for _ in 0..300 {
                let p = DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 2.0;
                let j = w.inverse_jacobian(p);
                let h = 1e-6;
                for (k, e) in [DVec3::X, DVec3::Y, DVec3::Z].iter().enumerate() {
                    let fd = (w.inverse(p + *e * h) - w.inverse(p - *e * h)) / (2.0 * h);
                    if matches!(w, Warp::Taper { .. })
                        && ((p.y + 1.0).abs() < 1e-5 || (p.y - 1.5).abs() < 1e-5)
                    {
                        continue;
                    }
                    assert!((j.col(k) - fd).length() < 1e-5, "{w:?} {p} col {k}");
                }
            }
        }
    }

    #[test]
    fn slow_twist_boxes_are_tight() {
        let w = Warp::Twist { rate: 0.02 };
        let b = Aabb::new(DVec3::new(5.0, 1.0, 5.0), DVec3::new(5.5, 1.5, 5.5));
        let ib = w.inverse_box(&b);
        // The disc box would be 15.6 wide; the rotation by 0.02-0.03 rad
        // moves this box by about a fifth of a unit.
        assert!(ib.size().x < 1.0 && ib.size().z < 1.0, "{ib:?}");
    }

    #[test]
    fn box_images_hold_sampled_points() {
        let mut s = 3;
        for w in WARPS {
            for _ in 0..200 {
                let c = DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 2.0;
                let b = Aabb::new(
                    c,
                    c + DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)).abs(),
                );
                let fb = w.forward_box(&b).expand(1e-9);
                let ib = w.inverse_box(&b).expand(1e-9);
                for _ in 0..50 {
                    let t = DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 0.5 + 0.5;
                    let p = b.min + t * b.size();
                    assert!(fb.contains(w.forward(p)), "{w:?} forward {b:?} {p}");
                    assert!(ib.contains(w.inverse(p)), "{w:?} inverse {b:?} {p}");
                }
            }
        }
    }
}

//! Closed-form real roots of quadratics, cubics and quartics, in the
//! numerically careful forms (no subtractive cancellation in the
//! quadratic; trigonometric cubic; Ferrari's quartic through the largest
//! root of its resolvent). Callers polish with Newton on the original.

use std::f64::consts::PI;

/// Real roots of `c[0] + c[1] x + c[2] x²`, ascending (coefficients lowest
/// first, as for [`cubic`] and [`quartic`]).
pub fn quadratic(c: &[f64]) -> Vec<f64> {
    abc(c[2], c[1], c[0])
}

/// Real roots of `a x² + b x + c`.
fn abc(a: f64, b: f64, c: f64) -> Vec<f64> {
    if a == 0.0 {
        return if b == 0.0 { vec![] } else { vec![-c / b] };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        // A double root that rounding pushed just below zero.
        if disc > -1e-14 * b * b {
            return vec![-b / (2.0 * a)];
        }
        return vec![];
    }
    if disc == 0.0 {
        return vec![-b / (2.0 * a)];
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    let (r1, r2) = (q / a, if q != 0.0 { c / q } else { 0.0 });
    if r1 <= r2 {
        vec![r1, r2]
    } else {
        vec![r2, r1]
    }
}

/// Real roots of `c[0] + c[1] x + c[2] x² + c[3] x³`.
pub fn cubic(c: &[f64]) -> Vec<f64> {
    if c[3] == 0.0 {
        return abc(c[2], c[1], c[0]);
    }
    let (a, b, cc) = (c[2] / c[3], c[1] / c[3], c[0] / c[3]);
    let q = (a * a - 3.0 * b) / 9.0;
    let r = (2.0 * a * a * a - 9.0 * a * b + 27.0 * cc) / 54.0;
    let q3 = q * q * q;
    let shift = a / 3.0;
    if r * r < q3 {
        let theta = (r / q3.sqrt()).clamp(-1.0, 1.0).acos();
        let s = -2.0 * q.sqrt();
        let mut v = vec![
            s * (theta / 3.0).cos() - shift,
            s * ((theta + 2.0 * PI) / 3.0).cos() - shift,
            s * ((theta - 2.0 * PI) / 3.0).cos() - shift,
        ];
        v.sort_by(f64::total_cmp);
        v
    } else {
        let big = -(r.abs() + (r * r - q3).sqrt()).cbrt().copysign(r);
        let small = if big != 0.0 { q / big } else { 0.0 };
        let mut v = vec![big + small - shift];
        // The complex pair's imaginary part is √3/2 (big − small); when it
        // vanishes the pair is a real double root.
        if (big - small).abs() <= 1e-7 * (big.abs() + small.abs()) {
            v.push(-0.5 * (big + small) - shift);
        }
        v.sort_by(f64::total_cmp);
        v
    }
}

/// Real roots of `c[0] + c[1] x + … + c[4] x⁴`.
pub fn quartic(c: &[f64]) -> Vec<f64> {
    if c[4] == 0.0 {
        return cubic(&c[..4]);
    }
    let (a, b, cc, d) = (c[3] / c[4], c[2] / c[4], c[1] / c[4], c[0] / c[4]);
    // Depressed quartic y⁴ + p y² + q y + r with x = y − a/4.
    let a2 = a * a;
    let p = b - 3.0 * a2 / 8.0;
    let q = cc - a * b / 2.0 + a2 * a / 8.0;
    let r = d - a * cc / 4.0 + a2 * b / 16.0 - 3.0 * a2 * a2 / 256.0;
    let shift = a / 4.0;
    let scale = p.abs().max(r.abs().sqrt()).max(1e-300);
    let mut ys = Vec::with_capacity(4);
    if q.abs() <= 1e-14 * scale * scale.sqrt() {
        // Biquadratic: z = y².
        for z in abc(1.0, p, r) {
            if z >= 0.0 {
                let s = z.sqrt();
                ys.push(s);
                ys.push(-s);
            } else if z > -1e-14 * scale {
                ys.push(0.0);
            }
        }
    } else {
        // Resolvent cubic m³ + p m² + (p²/4 − r) m − q²/8 = 0 has a root m > 0.
        let res = cubic(&[-q * q / 8.0, p * p / 4.0 - r, p, 1.0]);
        let m = res.into_iter().fold(f64::NEG_INFINITY, f64::max);
        if m > 0.0 {
            let s = (2.0 * m).sqrt();
            let t = q / (2.0 * s);
            ys.extend(abc(1.0, s, p / 2.0 + m - t));
            ys.extend(abc(1.0, -s, p / 2.0 + m + t));
        }
    }
    let mut v: Vec<f64> = ys.into_iter().map(|y| y - shift).collect();
    v.sort_by(f64::total_cmp);
    v
}

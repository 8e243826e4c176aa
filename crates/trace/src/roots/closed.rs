//! Closed-form real roots of quadratics, cubics and quartics, in the
//! numerically careful forms (no subtractive cancellation in the
//! quadratic; trigonometric cubic; Ferrari's quartic through the largest
//! root of its resolvent). Callers polish with Newton on the original.

use std::f64::consts::PI;

/// Up to four real roots, held in place: the closed forms run once per
/// ray span, where a heap vector per call cost more than the formulas.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Roots {
    v: [f64; 4],
    n: usize,
}

impl Roots {
    fn push(&mut self, x: f64) {
        self.v[self.n] = x;
        self.n += 1;
    }

    pub(crate) fn of(xs: &[f64]) -> Roots {
        let mut r = Roots::default();
        xs.iter().for_each(|&x| r.push(x));
        r
    }

    fn sorted(mut self) -> Roots {
        self.v[..self.n].sort_by(f64::total_cmp);
        self
    }

    /// Newton-polished, kept in `[a, b]`, ascending, with roots closer
    /// than `tol` counted once: [`super::polished_roots`] without the heap.
    pub(crate) fn polished(self, c: &[f64], a: f64, b: f64, tol: f64) -> Roots {
        let mut out = Roots::default();
        for r in self {
            let r = super::newton_polish(c, r);
            if r.is_finite() && r >= a && r <= b {
                out.push(r);
            }
        }
        let mut out = out.sorted();
        let mut kept = 0;
        for i in 0..out.n {
            if kept == 0 || (out.v[i] - out.v[kept - 1]).abs() > tol {
                out.v[kept] = out.v[i];
                kept += 1;
            }
        }
        out.n = kept;
        out
    }
}

impl std::ops::Deref for Roots {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.v[..self.n]
    }
}

impl IntoIterator for Roots {
    type Item = f64;
    type IntoIter = std::iter::Take<std::array::IntoIter<f64, 4>>;
    fn into_iter(self) -> Self::IntoIter {
        self.v.into_iter().take(self.n)
    }
}

/// Real roots of `c[0] + c[1] x + c[2] x²`, ascending (coefficients lowest
/// first, as for [`cubic`] and [`quartic`]).
pub fn quadratic(c: &[f64]) -> Roots {
    abc(c[2], c[1], c[0])
}

/// Real roots of `a x² + b x + c`.
fn abc(a: f64, b: f64, c: f64) -> Roots {
    if a == 0.0 {
        return if b == 0.0 {
            Roots::default()
        } else {
            Roots::of(&[-c / b])
        };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        // A double root that rounding pushed just below zero.
        if disc > -1e-14 * b * b {
            return Roots::of(&[-b / (2.0 * a)]);
        }
        return Roots::default();
    }
    if disc == 0.0 {
        return Roots::of(&[-b / (2.0 * a)]);
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    let (r1, r2) = (q / a, if q != 0.0 { c / q } else { 0.0 });
    if r1 <= r2 {
        Roots::of(&[r1, r2])
    } else {
        Roots::of(&[r2, r1])
    }
}

/// Real roots of `c[0] + c[1] x + c[2] x² + c[3] x³`.
pub fn cubic(c: &[f64]) -> Roots {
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
        Roots::of(&[
            s * (theta / 3.0).cos() - shift,
            s * ((theta + 2.0 * PI) / 3.0).cos() - shift,
            s * ((theta - 2.0 * PI) / 3.0).cos() - shift,
        ])
        .sorted()
    } else {
        let big = -(r.abs() + (r * r - q3).sqrt()).cbrt().copysign(r);
        let small = if big != 0.0 { q / big } else { 0.0 };
        let mut v = Roots::of(&[big + small - shift]);
        // The complex pair's imaginary part is √3/2 (big − small); when it
        // vanishes the pair is a real double root.
        if (big - small).abs() <= 1e-7 * (big.abs() + small.abs()) {
            v.push(-0.5 * (big + small) - shift);
        }
        v.sorted()
    }
}

/// Real roots of `c[0] + c[1] x + … + c[4] x⁴`.
pub fn quartic(c: &[f64]) -> Roots {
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
    let mut ys = Roots::default();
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
            abc(1.0, s, p / 2.0 + m - t)
                .into_iter()
                .chain(abc(1.0, -s, p / 2.0 + m + t))
                .for_each(|y| ys.push(y));
        }
    }
    ys.v[..ys.n].iter_mut().for_each(|y| *y -= shift);
    ys.sorted()
}

//! Algebraic surfaces `P(x) = 0`, inside where `P < 0`: quadrics (named
//! kinds or a general 4×4 matrix) and polynomials in x, y, z up to degree
//! [`MAX_POLY_DEGREE`]. Along a ray `P(o + t d)` is a polynomial in t, which
//! the tracer solves exactly; over a box P is bounded by interval
//! arithmetic on its terms.

use crate::{Aabb, Interval};
use glam::{DMat3, DVec3};

/// Highest total degree of a polynomial surface.
pub const MAX_POLY_DEGREE: u32 = 8;

/// A quadric surface about the y axis, or any quadric by its matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub enum Quadric {
    /// Infinite cylinder `x² + z² ≤ r²`.
    Cylinder {
        /// Radius (> 0).
        radius: f64,
    },
    /// Infinite double cone `x² + z² ≤ (k·y)²`.
    Cone {
        /// Radius per unit height k (> 0).
        slope: f64,
    },
    /// Paraboloid `x² + z² ≤ k·y`, opening up.
    Paraboloid {
        /// k (> 0).
        k: f64,
    },
    /// Hyperboloid of one sheet `(x² + z²)/a² − y²/c² ≤ 1`.
    HyperboloidOne {
        /// Waist radius (> 0).
        a: f64,
        /// Vertical scale (> 0).
        c: f64,
    },
    /// Hyperboloid of two sheets `y²/c² − (x² + z²)/a² ≥ 1` (inside both).
    HyperboloidTwo {
        /// Horizontal scale (> 0).
        a: f64,
        /// Distance from the origin to each vertex (> 0).
        c: f64,
    },
    /// `[x 1] Q [x 1]ᵀ ≤ 0` for a symmetric 4×4 `Q`, row-major.
    Matrix {
        /// The 16 entries; only the symmetric part counts.
        q: [f64; 16],
    },
}

impl Quadric {
    /// `(A, b, c)` with `P(x) = xᵀAx + 2bᵀx + c`.
    pub fn coefficients(&self) -> (DMat3, DVec3, f64) {
        let diag = |a: f64, b: f64, c: f64| DMat3::from_diagonal(DVec3::new(a, b, c));
        match *self {
            Quadric::Cylinder { radius } => (diag(1.0, 0.0, 1.0), DVec3::ZERO, -radius * radius),
            Quadric::Cone { slope } => (diag(1.0, -slope * slope, 1.0), DVec3::ZERO, 0.0),
            Quadric::Paraboloid { k } => (diag(1.0, 0.0, 1.0), DVec3::new(0.0, -0.5 * k, 0.0), 0.0),
            Quadric::HyperboloidOne { a, c } => {
                let (a2, c2) = (1.0 / (a * a), 1.0 / (c * c));
                (diag(a2, -c2, a2), DVec3::ZERO, -1.0)
            }
            Quadric::HyperboloidTwo { a, c } => {
                let (a2, c2) = (1.0 / (a * a), 1.0 / (c * c));
                (diag(a2, -c2, a2), DVec3::ZERO, 1.0)
            }
            Quadric::Matrix { q } => {
                let s = |i: usize, j: usize| 0.5 * (q[4 * i + j] + q[4 * j + i]);
                (
                    DMat3::from_cols(
                        DVec3::new(s(0, 0), s(1, 0), s(2, 0)),
                        DVec3::new(s(0, 1), s(1, 1), s(2, 1)),
                        DVec3::new(s(0, 2), s(1, 2), s(2, 2)),
                    ),
                    DVec3::new(s(0, 3), s(1, 3), s(2, 3)),
                    s(3, 3),
                )
            }
        }
    }

    /// P(x).
    pub fn value(&self, x: DVec3) -> f64 {
        let (a, b, c) = self.coefficients();
        x.dot(a * x) + 2.0 * b.dot(x) + c
    }

    /// ∇P(x).
    pub fn gradient(&self, x: DVec3) -> DVec3 {
        let (a, b, _) = self.coefficients();
        2.0 * (a * x + b)
    }

    /// Ascending coefficients of `P(o + t d)`.
    pub fn along(&self, o: DVec3, d: DVec3) -> [f64; 3] {
        let (a, b, c) = self.coefficients();
        [
            o.dot(a * o) + 2.0 * b.dot(o) + c,
            2.0 * (o.dot(a * d) + b.dot(d)),
            d.dot(a * d),
        ]
    }

    /// A conservative interval of P over a box, term by term.
    pub fn bound(&self, bx: &Aabb) -> Interval {
        let (a, b, c) = self.coefficients();
        let iv = |i: usize| Interval::new(bx.min[i], bx.max[i]);
        let mut s = Interval::point(c);
        for i in 0..3 {
            s = s + iv(i).square().scale(a.col(i)[i]);
            s = s + iv(i).scale(2.0 * b[i]);
            for j in i + 1..3 {
                s = s + (iv(i) * iv(j)).scale(2.0 * a.col(j)[i]);
            }
        }
        s
    }

    /// Why the parameters make no quadric, if they do not.
    pub fn parameter_error(&self) -> Option<String> {
        let positive = |name: &str, v: f64| {
            (!(v.is_finite() && v > 0.0)).then(|| format!("{name}: expected a value > 0, got {v}"))
        };
        match *self {
            Quadric::Cylinder { radius } => positive("radius", radius),
            Quadric::Cone { slope } => positive("slope", slope),
            Quadric::Paraboloid { k } => positive("k", k),
            Quadric::HyperboloidOne { a, c } | Quadric::HyperboloidTwo { a, c } => {
                positive("a", a).or_else(|| positive("c", c))
            }
            Quadric::Matrix { q } => {
                if q.iter().any(|v| !v.is_finite()) {
                    return Some("q: expected finite matrix entries".into());
                }
                let (a, b, _) = self.coefficients();
                let scale = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let tiny = 1e-12 * scale.max(f64::MIN_POSITIVE);
                if a.to_cols_array().iter().all(|v| v.abs() <= tiny) {
                    return Some(if b.abs().max_element() > tiny {
                        "q: degenerate quadric: the quadratic part is zero (a plane; use Plane)"
                            .into()
                    } else {
                        "q: degenerate quadric: no x, y or z terms".into()
                    });
                }
                None
            }
        }
    }
}

/// A term `c · x^x · y^y · z^z` of a polynomial surface.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Term {
    /// Coefficient.
    pub c: f64,
    /// Power of x.
    #[cfg_attr(feature = "serde", serde(default))]
    pub x: u32,
    /// Power of y.
    #[cfg_attr(feature = "serde", serde(default))]
    pub y: u32,
    /// Power of z.
    #[cfg_attr(feature = "serde", serde(default))]
    pub z: u32,
}

impl Term {
    /// The term `c · xˣ yʸ zᶻ`.
    pub const fn new(c: f64, x: u32, y: u32, z: u32) -> Term {
        Term { c, x, y, z }
    }

    /// Total degree.
    pub fn degree(&self) -> u32 {
        self.x + self.y + self.z
    }
}

/// P(x) of a polynomial given by its terms.
pub fn poly_value(terms: &[Term], p: DVec3) -> f64 {
    terms
        .iter()
        .map(|t| t.c * p.x.powi(t.x as i32) * p.y.powi(t.y as i32) * p.z.powi(t.z as i32))
        .sum()
}

/// ∇P(x), term by term.
pub fn poly_gradient(terms: &[Term], p: DVec3) -> DVec3 {
    let pw = |v: f64, n: u32| if n == 0 { 1.0 } else { v.powi(n as i32) };
    let dpw = |v: f64, n: u32| {
        if n == 0 {
            0.0
        } else {
            f64::from(n) * pw(v, n - 1)
        }
    };
    terms.iter().fold(DVec3::ZERO, |g, t| {
        let (x, y, z) = (pw(p.x, t.x), pw(p.y, t.y), pw(p.z, t.z));
        g + t.c
            * DVec3::new(
                dpw(p.x, t.x) * y * z,
                x * dpw(p.y, t.y) * z,
                x * y * dpw(p.z, t.z),
            )
    })
}

/// A conservative interval of P over a box.
pub fn poly_bound(terms: &[Term], b: &Aabb) -> Interval {
    terms.iter().fold(Interval::point(0.0), |s, t| {
        let p = |lo: f64, hi: f64, n: u32| Interval::new(lo, hi).powi(n as i32);
        let m = p(b.min.x, b.max.x, t.x) * p(b.min.y, b.max.y, t.y) * p(b.min.z, b.max.z, t.z);
        s + m.scale(t.c)
    })
}

/// Ascending coefficients (degree + 1 of them) of `P(o + t d)`.
pub fn poly_along(terms: &[Term], o: DVec3, d: DVec3) -> Vec<f64> {
    let deg = terms.iter().map(Term::degree).max().unwrap_or(0) as usize;
    // powers[axis][n] = coefficients of (o + t d)^n.
    let powers: Vec<Vec<Vec<f64>>> = (0..3)
        .map(|a| {
            let mut v = vec![vec![1.0]];
            for n in 1..=deg {
                let prev = &v[n - 1];
                let mut next = vec![0.0; n + 1];
                for (k, c) in prev.iter().enumerate() {
                    next[k] += c * o[a];
                    next[k + 1] += c * d[a];
                }
                v.push(next);
            }
            v
        })
        .collect();
    let mut out = vec![0.0; deg + 1];
    for t in terms {
        let xy = convolve(&powers[0][t.x as usize], &powers[1][t.y as usize]);
        let xyz = convolve(&xy, &powers[2][t.z as usize]);
        for (k, c) in xyz.iter().enumerate() {
            out[k] += t.c * c;
        }
    }
    out
}

/// Why the terms make no polynomial surface, if they do not.
pub fn poly_parameter_error(terms: &[Term]) -> Option<String> {
    if terms.is_empty() {
        return Some("expected at least one term".into());
    }
    if let Some(t) = terms.iter().find(|t| !t.c.is_finite()) {
        return Some(format!("expected finite coefficients, got {}", t.c));
    }
    if let Some(t) = terms.iter().find(|t| t.degree() > MAX_POLY_DEGREE) {
        return Some(format!(
            "degree {} is above the limit of {MAX_POLY_DEGREE}",
            t.degree()
        ));
    }
    if terms.iter().all(|t| t.degree() == 0 || t.c == 0.0) {
        return Some("expected a term in x, y or z with a non-zero coefficient".into());
    }
    None
}

fn convolve(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn along_the_ray_equals_evaluation() {
        let terms = [
            Term::new(1.0, 4, 0, 0),
            Term::new(-2.0, 1, 2, 3),
            Term::new(0.5, 0, 0, 0),
            Term::new(3.0, 2, 3, 3),
        ];
        let (o, d) = (DVec3::new(0.3, -0.2, 0.5), DVec3::new(0.1, 0.7, -0.4));
        let c = poly_along(&terms, o, d);
        assert_eq!(c.len(), 9);
        for t in [-1.0, 0.0, 0.4, 2.0] {
            let direct = poly_value(&terms, o + d * t);
            let via: f64 = c.iter().rev().fold(0.0, |s, k| s * t + k);
            assert!((direct - via).abs() < 1e-12 * (1.0 + direct.abs()), "{t}");
        }
        let q = Quadric::HyperboloidOne { a: 0.7, c: 1.3 };
        let c = q.along(o, d);
        for t in [-1.0, 0.5, 3.0] {
            let via = c[0] + t * (c[1] + t * c[2]);
            assert!((q.value(o + d * t) - via).abs() < 1e-12);
        }
    }

    #[test]
    fn bounds_hold_and_gradients_match() {
        let terms = [
            Term::new(1.0, 3, 1, 0),
            Term::new(-2.0, 0, 2, 2),
            Term::new(0.25, 1, 0, 5),
        ];
        let q = Quadric::Matrix {
            q: [
                1.0, 0.2, 0.0, 0.1, 0.2, -1.0, 0.3, 0.0, 0.0, 0.3, 2.0, -0.4, 0.1, 0.0, -0.4, -1.0,
            ],
        };
        let b = Aabb::new(DVec3::new(-0.7, -0.2, 0.1), DVec3::new(0.4, 0.9, 1.2));
        let (pb, qb) = (poly_bound(&terms, &b), q.bound(&b));
        for i in 0..=10 {
            for j in 0..=10 {
                for k in 0..=10 {
                    let f = DVec3::new(i as f64, j as f64, k as f64) / 10.0;
                    let p = b.min + (b.max - b.min) * f;
                    assert!(pb.contains(poly_value(&terms, p)));
                    assert!(qb.contains(q.value(p)));
                }
            }
        }
        let p = DVec3::new(0.3, -0.6, 0.8);
        let h = 1e-6;
        let cd = |f: &dyn Fn(DVec3) -> f64| {
            DVec3::new(
                f(p + DVec3::X * h) - f(p - DVec3::X * h),
                f(p + DVec3::Y * h) - f(p - DVec3::Y * h),
                f(p + DVec3::Z * h) - f(p - DVec3::Z * h),
            ) / (2.0 * h)
        };
        assert!((poly_gradient(&terms, p) - cd(&|x| poly_value(&terms, x))).length() < 1e-7);
        assert!((q.gradient(p) - cd(&|x| q.value(x))).length() < 1e-7);
    }

    #[test]
    fn bad_parameters_are_named() {
        assert!(poly_parameter_error(&[]).unwrap().contains("at least one"));
        let t9 = [Term::new(1.0, 9, 0, 0)];
        assert!(poly_parameter_error(&t9).unwrap().contains("degree 9"));
        let plane = Quadric::Matrix {
            q: [
                0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
            ],
        };
        assert!(plane.parameter_error().unwrap().contains("degenerate"));
        assert!(Quadric::Cone { slope: -1.0 }.parameter_error().is_some());
    }
}

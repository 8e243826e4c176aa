//! Potential (falloff) functions p(r) of the normalised distance r = d / R.
//!
//! Every potential here is written as a function of q = r², which is what
//! the skeletons compute cheaply and what makes the polynomial ones exact
//! polynomials along a ray. All are non-increasing in q, which makes their
//! interval bounds exact: p([q0, q1]) = [p(q1), p(q0)].

use crate::Interval;

/// Smallest q the inverse-square potential is evaluated at: caps its value
/// near the skeleton at 1/Q_MIN - 1, so the field stays finite.
pub const INVERSE_SQUARE_Q_MIN: f64 = 1e-4;

/// The Gaussian is cut to zero where `b r² ≥ GAUSSIAN_CUT`: there
/// e^(−b r²) < 4.3e-18, below the rounding of any field value above 0.05,
/// and the cut gives it a finite support (r < √(40 / b)) that pruning,
/// bins and BVHs can use like every other potential's.
pub const GAUSSIAN_CUT: f64 = 40.0;

/// A falloff function of the normalised distance.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub enum Potential {
    /// Blinn's Gaussian e^(-b r²), cut to zero at b r² = [`GAUSSIAN_CUT`].
    Gaussian {
        /// Sharpness b > 0.
        b: f64,
    },
    /// 1/r² − 1, cut off to zero at r = 1 (so it is continuous there) and
    /// capped at r² = [`INVERSE_SQUARE_Q_MIN`].
    InverseSquare,
    /// Nishimura's metaball: 1 − 3r² for r ≤ 1/3, 1.5 (1 − r)² for r ≤ 1.
    Nishimura,
    /// Wyvill's soft object: 1 − 4/9 r⁶ + 17/9 r⁴ − 22/9 r² for r ≤ 1.
    Wyvill,
    /// (1 − r²)², POV-Ray's blob.
    Quartic,
    /// (1 − r²)³.
    Sextic,
    /// The rational family (r⁴ − 2r² + 1) / (1 + d r²), d > −1.
    Rational {
        /// Shape parameter d > −1.
        d: f64,
    },
}

impl Potential {
    /// A short name of the potential kind, for reports.
    pub fn kind(&self) -> &'static str {
        match self {
            Potential::Gaussian { .. } => "gaussian",
            Potential::InverseSquare => "inverse-square",
            Potential::Nishimura => "nishimura",
            Potential::Wyvill => "wyvill",
            Potential::Quartic => "quartic",
            Potential::Sextic => "sextic",
            Potential::Rational { .. } => "rational",
        }
    }

    /// p as a function of q = r².
    #[inline]
    pub fn value_q(&self, q: f64) -> f64 {
        match *self {
            Potential::Gaussian { b } => {
                if b * q < GAUSSIAN_CUT {
                    (-b * q).exp()
                } else {
                    0.0
                }
            }
            _ if q >= 1.0 => 0.0,
            Potential::InverseSquare => 1.0 / q.max(INVERSE_SQUARE_Q_MIN) - 1.0,
            Potential::Nishimura => {
                if q <= 1.0 / 9.0 {
                    1.0 - 3.0 * q
                } else {
                    let s = 1.0 - q.sqrt();
                    1.5 * s * s
                }
            }
            Potential::Wyvill => 1.0 + q * (-22.0 / 9.0 + q * (17.0 / 9.0 + q * (-4.0 / 9.0))),
            Potential::Quartic => {
                let s = 1.0 - q;
                s * s
            }
            Potential::Sextic => {
                let s = 1.0 - q;
                s * s * s
            }
            Potential::Rational { d } => {
                let s = 1.0 - q;
                s * s / (1.0 + d * q)
            }
        }
    }

    /// dp/dq.
    #[inline]
    pub fn derivative_q(&self, q: f64) -> f64 {
        match *self {
            Potential::Gaussian { b } => {
                if b * q < GAUSSIAN_CUT {
                    -b * (-b * q).exp()
                } else {
                    0.0
                }
            }
            _ if q >= 1.0 => 0.0,
            Potential::InverseSquare => {
                if q < INVERSE_SQUARE_Q_MIN {
                    0.0
                } else {
                    -1.0 / (q * q)
                }
            }
            Potential::Nishimura => {
                if q <= 1.0 / 9.0 {
                    -3.0
                } else {
                    let r = q.sqrt();
                    -1.5 * (1.0 - r) / r
                }
            }
            Potential::Wyvill => -22.0 / 9.0 + q * (34.0 / 9.0 + q * (-12.0 / 9.0)),
            Potential::Quartic => -2.0 * (1.0 - q),
            Potential::Sextic => {
                let s = 1.0 - q;
                -3.0 * s * s
            }
            Potential::Rational { d } => {
                let s = 1.0 - q;
                let den = 1.0 + d * q;
                -s * (2.0 + d + d * q) / (den * den)
            }
        }
    }

    /// p(r).
    pub fn value(&self, r: f64) -> f64 {
        self.value_q(r * r)
    }

    /// dp/dr.
    pub fn derivative(&self, r: f64) -> f64 {
        2.0 * r * self.derivative_q(r * r)
    }

    /// The r beyond which p is zero, or `None` for unbounded support
    /// (none is unbounded now: the Gaussian is cut at [`GAUSSIAN_CUT`]).
    pub fn support(&self) -> Option<f64> {
        match *self {
            Potential::Gaussian { b } => Some((GAUSSIAN_CUT / b).sqrt()),
            _ => Some(1.0),
        }
    }

    /// Degree in r² when p is a polynomial in r² inside its support
    /// (the degree in the ray parameter t is twice this).
    pub fn degree(&self) -> Option<usize> {
        self.coefficients().map(|c| c.len() - 1)
    }

    /// Coefficients c₀, c₁, … of p = Σ cₖ qᵏ inside the support, for the
    /// potentials that are polynomials in q = r².
    pub fn coefficients(&self) -> Option<&'static [f64]> {
        match self {
            Potential::Wyvill => Some(&[1.0, -22.0 / 9.0, 17.0 / 9.0, -4.0 / 9.0]),
            Potential::Quartic => Some(&[1.0, -2.0, 1.0]),
            Potential::Sextic => Some(&[1.0, -3.0, 3.0, -1.0]),
            _ => None,
        }
    }

    /// Exact range of p over q in `[q.lo, q.hi]` (p is non-increasing).
    pub fn bound_q(&self, q: Interval) -> Interval {
        Interval::new(self.value_q(q.hi), self.value_q(q.lo))
    }

    /// A Lipschitz-free sanity check of the parameters; `None` when valid.
    pub fn parameter_error(&self) -> Option<String> {
        let max = crate::validate::MAX_MAGNITUDE;
        match *self {
            Potential::Gaussian { b } if !(b.is_finite() && b > 0.0 && b <= max) => Some(format!(
                "gaussian sharpness b must be > 0 and at most {max:e}, got {b}"
            )),
            Potential::Rational { d } if !(d.is_finite() && d > -1.0 && d <= max) => Some(format!(
                "rational parameter d must be > -1 and at most {max:e}, got {d}"
            )),
            _ => None,
        }
    }
}

/// Every potential kind, with typical parameters (for tests and docs).
pub const ALL_POTENTIALS: [Potential; 7] = [
    Potential::Gaussian { b: 3.0 },
    Potential::InverseSquare,
    Potential::Nishimura,
    Potential::Wyvill,
    Potential::Quartic,
    Potential::Sextic,
    Potential::Rational { d: 2.0 },
];

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn known_values() {
        assert_eq!(Potential::Quartic.value(0.5), 0.75 * 0.75);
        assert_eq!(Potential::Sextic.value(0.0), 1.0);
        assert_relative_eq!(
            Potential::Wyvill.value(0.5),
            1.0 - 4.0 / 9.0 / 64.0 + 17.0 / 9.0 / 16.0 - 22.0 / 36.0
        );
        assert_relative_eq!(Potential::Wyvill.value(1.0), 0.0, epsilon = 1e-15);
        assert_relative_eq!(Potential::Nishimura.value(1.0 / 3.0), 2.0 / 3.0);
        assert_relative_eq!(Potential::Nishimura.value(0.5), 0.375);
        assert_relative_eq!(Potential::InverseSquare.value(0.5), 3.0);
        assert_relative_eq!(Potential::Gaussian { b: 2.0 }.value(1.0), (-2.0f64).exp());
        assert_relative_eq!(Potential::Rational { d: 1.0 }.value(0.5), 0.5625 / 1.25);
        for p in ALL_POTENTIALS {
            if let Some(r) = p.support() {
                assert_eq!(p.value(r), 0.0, "{p:?}");
                assert_eq!(p.value(1.5 * r), 0.0, "{p:?}");
                assert!(p.value(0.999 * r) > 0.0, "{p:?}");
            }
        }
    }

    #[test]
    fn derivatives_match_differences_and_are_non_positive() {
        for p in ALL_POTENTIALS {
            for i in 1..200 {
                let r = i as f64 / 201.0 * 1.2;
                let h = 1e-6;
                let fd = (p.value(r + h) - p.value(r - h)) / (2.0 * h);
                let an = p.derivative(r);
                assert!(an <= 0.0, "{p:?} increasing at {r}");
                if (r - 1.0 / 3.0).abs() > 1e-3 && r > 0.011 {
                    assert_relative_eq!(an, fd, epsilon = 1e-5, max_relative = 1e-5);
                }
            }
        }
    }

    #[test]
    fn polynomial_coefficients_reproduce_values() {
        for p in ALL_POTENTIALS {
            if let Some(c) = p.coefficients() {
                for i in 0..50 {
                    let q = i as f64 / 50.0;
                    let v: f64 = c.iter().rev().fold(0.0, |acc, &a| acc * q + a);
                    assert_relative_eq!(v, p.value_q(q), epsilon = 1e-14);
                }
            }
        }
        assert_eq!(Potential::Wyvill.degree(), Some(3));
        assert_eq!(Potential::Quartic.degree(), Some(2));
        assert_eq!(Potential::Sextic.degree(), Some(3));
        assert_eq!(Potential::Gaussian { b: 1.0 }.degree(), None);
    }
}

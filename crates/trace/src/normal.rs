//! Bumps: POV-Ray's `normal { }`, which tilts the shading normal by a
//! pattern and leaves the surface where it is.
//!
//! As POV-Ray computes it: the normal goes into the pattern's space, six
//! patterns tilt it by their own rules (`bumps` and `dents` by DNoise,
//! `wrinkles` by ten octaves of it, `ripples` and `waves` towards their
//! sources, `quilted` by its cushions), every other pattern by the
//! differences of its value at the four corners of a small tetrahedron
//! (optionally through a slope map), and the normal comes back to world
//! space.

use crate::pattern::{cycloidal, nonzero, pov_floor, quilt_cubic, waves, Pattern, Placed};
use blobtree_field::noise;
use glam::DVec3;

/// How a normal's pattern tilts it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum BumpRule {
    /// By the pattern's own rule: POV-Ray's `bumps` (the noise pattern),
    /// `dents`, `wrinkles`, `ripples`, `waves` and `quilted`.
    Own,
    /// By the slope of the pattern's value (every pattern, and POV-Ray's
    /// `bozo`, `spotted` and the rest in a normal).
    Slope,
}

/// A normal pattern.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Normal {
    /// The pattern and where it lies.
    pub place: Placed,
    /// How the pattern tilts the normal.
    pub rule: BumpRule,
    /// How far (`bump_size`, POV-Ray's default 0.5).
    pub amount: f64,
    /// The tetrahedron's size for slopes (`accuracy`, default 0.02).
    pub accuracy: f64,
    /// `slope_map`: `(value, height, slope)` entries in increasing value,
    /// joined by Hermite cubics.
    #[cfg_attr(feature = "serde", serde(default))]
    pub slope_map: Vec<(f64, f64, f64)>,
}

/// The corners of the tetrahedron POV-Ray samples a slope on.
const PYRAMID: [DVec3; 4] = [
    DVec3::new(0.942809041, -0.333333333, 0.0),
    DVec3::new(-0.471404521, -0.333333333, 0.816496581),
    DVec3::new(-0.471404521, -0.333333333, -0.816496581),
    DVec3::new(0.0, 1.0, 0.0),
];

impl Normal {
    /// `place` tilting by `rule`, with POV-Ray's default amount and
    /// accuracy.
    pub fn new(place: Placed, rule: BumpRule) -> Normal {
        Normal {
            place,
            rule,
            amount: 0.5,
            accuracy: 0.02,
            slope_map: Vec::new(),
        }
    }

    /// Whether POV-Ray tilts by the pattern's own rule when a normal
    /// names it (`bumps`, `dents`, `wrinkles`, `ripples`, `waves`,
    /// `quilted`).
    pub fn has_own_rule(keyword: &str) -> bool {
        matches!(
            keyword,
            "bumps" | "dents" | "wrinkles" | "ripples" | "waves" | "quilted"
        )
    }

    /// The unit normal at world point `p` for the surface's unit normal
    /// `n`.
    pub fn perturb(&self, p: DVec3, n: DVec3) -> DVec3 {
        let pl = &self.place;
        let mut m = pl.normal_to_pattern(n);
        let q = pl.warp(p);
        let a = self.amount;
        match (self.rule, &pl.pattern) {
            (BumpRule::Own, Pattern::Noise) => m += a * noise::vector(q),
            (BumpRule::Own, Pattern::Dents) => {
                let v = noise::value(q, pl.generator);
                m += (v * v * v * a) * noise::vector(q);
            }
            (BumpRule::Own, Pattern::Wrinkles) => {
                let mut sum = DVec3::ZERO;
                let mut scale = 1.0;
                for _ in 0..10 {
                    sum += (noise::vector(q * scale) / scale).abs();
                    scale *= 2.0;
                }
                m += a * sum;
            }
            (BumpRule::Own, Pattern::Ripples | Pattern::Waves) => {
                let w = waves();
                let k = w.sources.len() as f64;
                for (s, f) in w.sources.iter().zip(&w.frequencies) {
                    let d = q - *s;
                    let l = nonzero(d.length());
                    let tilt = if pl.pattern == Pattern::Ripples {
                        cycloidal(l * pl.frequency + pl.phase) * a
                    } else {
                        cycloidal(l * pl.frequency * f + pl.phase) * a / f
                    };
                    m += (tilt / (l * k)) * d;
                }
            }
            (BumpRule::Own, Pattern::Quilted { control0, control1 }) => {
                let v = DVec3::new(
                    q.x - pov_floor(q.x) - 0.5,
                    q.y - pov_floor(q.y) - 0.5,
                    q.z - pov_floor(q.z) - 0.5,
                );
                m += a * v * quilt_cubic(v.length(), *control0, *control1);
            }
            _ => {
                let d = self.accuracy;
                let k = a * -5.0 * (0.02 / d);
                for c in PYRAMID {
                    let v = self.slope(pl.value_in_pattern_space(q + c * d));
                    m += (v * k) * c;
                }
            }
        }
        pl.normal_to_world(m)
    }

    /// The slope map at `v` (the value itself without one).
    fn slope(&self, v: f64) -> f64 {
        let m = &self.slope_map;
        let Some(first) = m.first() else {
            return v;
        };
        if v <= first.0 {
            return first.1;
        }
        for w in m.windows(2) {
            let ((v0, h0, s0), (v1, h1, s1)) = (w[0], w[1]);
            if v < v1 {
                let t = if v1 > v0 { (v - v0) / (v1 - v0) } else { 1.0 };
                let (tt, ttt) = (t * t, t * t * t);
                return ttt * (s0 + s1 + 2.0 * (h0 - h1)) - tt * (2.0 * s0 + s1 + 3.0 * (h0 - h1))
                    + t * s0
                    + h0;
            }
        }
        m.last().expect("non-empty").1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DAffine3;

    /// A gradient's slope tilts the normal against the direction the
    /// value grows in, by bump_size; a flat pattern leaves it alone.
    #[test]
    fn slopes_tilt_against_the_gradient() {
        let mut place = Placed::new(Pattern::Gradient {
            direction: DVec3::X,
        });
        place.frequency = 0.0;
        let n = Normal::new(place, BumpRule::Slope);
        let got = n.perturb(DVec3::new(0.3, 0.0, 0.0), DVec3::Y);
        // POV-Ray's sum over the tetrahedron: Σ c (c·x) δ · (−5 a 0.02/δ)
        // = −5 a 0.02 · (4/3) x.
        let want = (DVec3::Y + DVec3::X * (-5.0 * 0.5 * 0.02 * 4.0 / 3.0)).normalize();
        assert!((got - want).length() < 1e-6, "{got} vs {want}");
        let flat = Normal::new(Placed::new(Pattern::Planar), BumpRule::Slope);
        let got = flat.perturb(DVec3::new(0.2, 3.0, -0.4), DVec3::Y);
        assert!((got - DVec3::Y).length() < 1e-12, "{got}");
    }

    /// The normal goes into the pattern's space and back: a bump pattern
    /// scaled along x tilts a normal the way the scaled pattern's
    /// gradient says.
    #[test]
    fn normals_follow_the_pattern_transform() {
        let mut place = Placed::new(Pattern::Gradient {
            direction: DVec3::X,
        });
        place.frequency = 0.0;
        place.to_pattern = DAffine3::from_scale(DVec3::new(0.5, 1.0, 1.0));
        let n = Normal::new(place, BumpRule::Slope);
        let got = n.perturb(DVec3::new(0.3, 0.0, 0.0), DVec3::Y);
        assert!(got.x < 0.0 && got.y > 0.9 && got.z.abs() < 1e-9, "{got}");
        assert!((got.length() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bumps_move_by_dnoise() {
        let n = Normal::new(Placed::new(Pattern::Noise), BumpRule::Own);
        let p = DVec3::new(0.3, 0.7, 0.2);
        let want = (DVec3::Y + 0.5 * noise::vector(p)).normalize();
        assert!((n.perturb(p, DVec3::Y) - want).length() < 1e-12);
    }
}

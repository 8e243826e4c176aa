//! Pattern pigments: colours laid out in space, as POV-Ray's pigments are.
//! A pattern gives a value at a point (in the pigment's own space), a wave
//! shapes it, and a colour map turns it into a colour.

use glam::{DAffine3, DVec3};

/// What lays the colours out.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Pattern {
    /// Unit cubes of alternating colours: map entries 0 and 1.
    Checker,
    /// Stripes across `direction` (a unit vector), one per unit.
    Gradient {
        /// The direction the value grows in.
        direction: DVec3,
    },
    /// Concentric spheres about the origin, one per unit.
    Onion,
    /// Concentric cylinders about the z axis, one per unit.
    Wood,
    /// Bands along x.
    Marble,
    /// Regular spots: `((sin x + sin y + sin z) / 3)²`.
    Leopard,
    /// A user's function of the point (a function leaf's language); like
    /// POV-Ray's `function` pattern, its value wraps into [0, 1).
    Function(blobtree_field::Function),
}

/// How a pattern's value in [0, 1) is shaped before the colour map.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Wave {
    /// The value as it is.
    Ramp,
    /// Up and back down.
    Triangle,
    /// `(1 + sin 2πv) / 2`.
    Sine,
    /// `|sin πv|`.
    Scallop,
    /// `3v² − 2v³`.
    Cubic,
    /// `v^e`.
    Poly(f64),
}

/// A pattern pigment.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Pigment {
    /// The pattern.
    pub pattern: Pattern,
    /// `(value, colour)` entries in increasing value; colours blend
    /// linearly between neighbours.
    pub map: Vec<(f64, DVec3)>,
    /// World space to the pattern's space.
    pub to_pattern: DAffine3,
    /// Repeats per unit of the value (0 leaves it as it is).
    pub frequency: f64,
    /// Offset of the value, in repeats.
    pub phase: f64,
    /// The wave.
    pub wave: Wave,
}

impl Pigment {
    /// The colour at world point `p`.
    pub fn colour_at(&self, p: DVec3) -> DVec3 {
        let q = self.to_pattern.transform_point3(p);
        let v = match &self.pattern {
            Pattern::Checker => {
                // POV-Ray nudges the cell edges so that faces on integer
                // planes take one colour.
                let e = 1e-6;
                let s = (q.x + e).floor() + (q.y + e).floor() + (q.z + e).floor();
                return self.entry(if s.rem_euclid(2.0) >= 1.0 { 1 } else { 0 });
            }
            Pattern::Gradient { direction } => q.dot(*direction),
            Pattern::Onion => q.length(),
            Pattern::Wood => (q.x * q.x + q.y * q.y).sqrt(),
            Pattern::Marble => q.x,
            Pattern::Leopard => {
                let s = (q.x.sin() + q.y.sin() + q.z.sin()) / 3.0;
                s * s
            }
            Pattern::Function(f) => match f.compile() {
                Ok(t) => {
                    let v = t.value(q);
                    if v.is_finite() {
                        v - v.floor()
                    } else {
                        0.0
                    }
                }
                // Checked where the pigment was made: unreachable there.
                Err(_) => 0.0,
            },
        };
        self.lookup(self.shape(v))
    }

    /// The value after frequency, phase and wave, as POV-Ray shapes it.
    fn shape(&self, v: f64) -> f64 {
        let mut v = v;
        if self.frequency != 0.0 {
            v = (v * self.frequency + self.phase) % 1.00001;
        }
        if v < 0.0 {
            v -= v.floor();
        }
        match self.wave {
            Wave::Ramp => v,
            Wave::Triangle => {
                let f = v - v.floor();
                if f <= 0.5 {
                    2.0 * f
                } else {
                    2.0 * (1.0 - f)
                }
            }
            Wave::Sine => (1.0 + (v * std::f64::consts::TAU).sin()) * 0.5,
            Wave::Scallop => (v * std::f64::consts::PI).sin().abs(),
            Wave::Cubic => v * v * (3.0 - 2.0 * v),
            Wave::Poly(e) => v.powf(e),
        }
    }

    fn entry(&self, i: usize) -> DVec3 {
        self.map
            .get(i)
            .or(self.map.last())
            .map_or(DVec3::ZERO, |e| e.1)
    }

    /// The colour map at `v`: the end colours outside it, linear between
    /// entries inside.
    fn lookup(&self, v: f64) -> DVec3 {
        let m = &self.map;
        let Some(first) = m.first() else {
            return DVec3::splat(v);
        };
        if v <= first.0 {
            return first.1;
        }
        for w in m.windows(2) {
            let (a, b) = (w[0], w[1]);
            if v < b.0 {
                let t = if b.0 > a.0 {
                    (v - a.0) / (b.0 - a.0)
                } else {
                    1.0
                };
                return a.1.lerp(b.1, t);
            }
        }
        m.last().expect("non-empty").1
    }

    /// A representative colour (the map's mean), for consumers without
    /// positions (mesh colours).
    pub fn mean(&self) -> DVec3 {
        if self.map.is_empty() {
            return DVec3::splat(0.5);
        }
        self.map.iter().map(|e| e.1).sum::<DVec3>() / self.map.len() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pigment(pattern: Pattern, wave: Wave) -> Pigment {
        Pigment {
            pattern,
            map: vec![(0.0, DVec3::ZERO), (1.0, DVec3::ONE)],
            to_pattern: DAffine3::IDENTITY,
            frequency: 1.0,
            phase: 0.0,
            wave,
        }
    }

    #[test]
    fn checker_alternates_by_unit_cube() {
        let p = pigment(Pattern::Checker, Wave::Ramp);
        assert_eq!(p.colour_at(DVec3::new(0.5, 0.5, 0.5)), DVec3::ZERO);
        assert_eq!(p.colour_at(DVec3::new(1.5, 0.5, 0.5)), DVec3::ONE);
        assert_eq!(p.colour_at(DVec3::new(-0.5, 0.5, 0.5)), DVec3::ONE);
        assert_eq!(p.colour_at(DVec3::new(1.5, 1.5, 0.5)), DVec3::ZERO);
        // A face on an integer plane takes the cell above it.
        assert_eq!(p.colour_at(DVec3::new(0.5, 0.0, 0.5)), DVec3::ZERO);
    }

    #[test]
    fn gradient_ramps_and_repeats() {
        let p = pigment(
            Pattern::Gradient {
                direction: DVec3::X,
            },
            Wave::Ramp,
        );
        assert!((p.colour_at(DVec3::new(0.25, 9.0, 0.0)).x - 0.25).abs() < 1e-4);
        assert!((p.colour_at(DVec3::new(2.75, 0.0, 0.0)).x - 0.75).abs() < 1e-4);
        assert!((p.colour_at(DVec3::new(-0.25, 0.0, 0.0)).x - 0.75).abs() < 1e-4);
        let t = pigment(
            Pattern::Gradient {
                direction: DVec3::X,
            },
            Wave::Triangle,
        );
        assert!((t.colour_at(DVec3::new(0.25, 0.0, 0.0)).x - 0.5).abs() < 1e-4);
        assert!((t.colour_at(DVec3::new(0.75, 0.0, 0.0)).x - 0.5).abs() < 1e-4);
    }

    #[test]
    fn colour_maps_blend_between_entries_and_clamp_outside() {
        let mut p = pigment(Pattern::Onion, Wave::Ramp);
        p.map = vec![
            (0.2, DVec3::X),
            (0.6, DVec3::Y),
            (0.6, DVec3::Z),
            (0.8, DVec3::ONE),
        ];
        assert_eq!(p.lookup(0.1), DVec3::X);
        assert!((p.lookup(0.4) - DVec3::new(0.5, 0.5, 0.0)).length() < 1e-12);
        assert!((p.lookup(0.7) - DVec3::new(0.5, 0.5, 1.0)).length() < 1e-12);
        assert_eq!(p.lookup(0.9), DVec3::ONE);
    }

    #[test]
    fn the_pattern_moves_with_its_transform() {
        let mut p = pigment(Pattern::Checker, Wave::Ramp);
        p.to_pattern = DAffine3::from_translation(DVec3::new(1.0, 0.0, 0.0));
        assert_eq!(p.colour_at(DVec3::new(0.5, 0.5, 0.5)), DVec3::ONE);
    }
}

//! Pattern pigments: colours laid out in space, as POV-Ray's pigments are.
//! A pattern gives a value at a point (in the pigment's own space), a wave
//! shapes it, and a colour map turns it into a colour.

use crate::pattern::{Pattern, Placed};
use glam::DVec3;

/// A pattern pigment.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Pigment {
    /// The pattern and where it lies.
    pub place: Placed,
    /// `(value, colour)` entries in increasing value; colours blend
    /// linearly between neighbours. A discrete pattern (checker, hexagon,
    /// brick) takes entry i for its value i.
    pub map: Vec<(f64, DVec3)>,
}

impl Pigment {
    /// A pigment of `pattern` and `map` with nothing else: no transform,
    /// warp or turbulence, frequency 1, the pattern's default wave.
    pub fn new(pattern: Pattern, map: Vec<(f64, DVec3)>) -> Pigment {
        Pigment {
            place: Placed::new(pattern),
            map,
        }
    }

    /// The colour at world point `p`.
    pub fn colour_at(&self, p: DVec3) -> DVec3 {
        let v = self.place.value_at(p);
        if self.place.pattern.is_discrete() {
            return self.entry(v as usize);
        }
        self.lookup(v)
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
    use crate::Wave;
    use glam::DAffine3;

    fn pigment(pattern: Pattern, wave: Wave) -> Pigment {
        let mut p = Pigment::new(pattern, vec![(0.0, DVec3::ZERO), (1.0, DVec3::ONE)]);
        p.place.wave = wave;
        p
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
        p.place.to_pattern = DAffine3::from_translation(DVec3::new(1.0, 0.0, 0.0));
        assert_eq!(p.colour_at(DVec3::new(0.5, 0.5, 0.5)), DVec3::ONE);
    }
}

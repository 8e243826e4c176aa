//! Pattern pigments: colours laid out in space, as POV-Ray's pigments are.
//! A pattern gives a value at a point (in the pigment's own space), a wave
//! shapes it, and a colour map turns it into a colour.

use crate::pattern::{Pattern, Placed};
use glam::DVec3;

/// A colour with POV-Ray's filter and transmit: what a layer lets
/// through, tinted by the colour (filter) or not (transmit).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rgbft {
    /// The colour.
    pub colour: DVec3,
    /// The share let through tinted by the colour.
    pub filter: f64,
    /// The share let through as it is.
    pub transmit: f64,
}

impl Rgbft {
    fn opaque(colour: DVec3) -> Rgbft {
        Rgbft {
            colour,
            ..Rgbft::default()
        }
    }

    fn lerp(self, o: Rgbft, t: f64) -> Rgbft {
        Rgbft {
            colour: self.colour.lerp(o.colour, t),
            filter: self.filter + (o.filter - self.filter) * t,
            transmit: self.transmit + (o.transmit - self.transmit) * t,
        }
    }

    /// What shows through this layer of light `under`: its opaque part's
    /// colour, the filtered and the transmitted light (POV-Ray's rule).
    pub fn over(self, under: DVec3) -> DVec3 {
        let opaque = (1.0 - self.filter - self.transmit).max(0.0);
        self.colour * opaque + under * (self.colour * self.filter + DVec3::splat(self.transmit))
    }
}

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
    /// Filter and transmit of each map entry, when some entry lets light
    /// through (empty: all opaque).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    pub transparency: Vec<[f64; 2]>,
    /// `(value, pigment)` entries (POV-Ray's `pigment_map`): when given,
    /// the pigments' colours at the point blend as a colour map's do.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty")
    )]
    pub pigment_map: Vec<(f64, Pigment)>,
}

impl Pigment {
    /// A pigment of `pattern` and `map` with nothing else: no transform,
    /// warp or turbulence, frequency 1, the pattern's default wave.
    pub fn new(pattern: Pattern, map: Vec<(f64, DVec3)>) -> Pigment {
        Pigment {
            place: Placed::new(pattern),
            map,
            transparency: Vec::new(),
            pigment_map: Vec::new(),
        }
    }

    /// The colour at world point `p`.
    pub fn colour_at(&self, p: DVec3) -> DVec3 {
        self.rgbft_at(p).colour
    }

    /// The colour, filter and transmit at world point `p`.
    pub fn rgbft_at(&self, p: DVec3) -> Rgbft {
        self.rgbft(p, None)
    }

    /// The colour, filter and transmit at world point `p` of a surface
    /// whose outward normal there is `n` (for the slope pattern).
    pub fn rgbft_on(&self, p: DVec3, n: DVec3) -> Rgbft {
        self.rgbft(p, Some(n))
    }

    fn rgbft(&self, p: DVec3, n: Option<DVec3>) -> Rgbft {
        let v = match n {
            Some(n) => self.place.value_on(p, n),
            None => self.place.value_at(p),
        };
        let (i, j, t) = if self.place.pattern.is_discrete() {
            let i = v as usize;
            (i, i, 0.0)
        } else {
            match search(self.entries(), v, |k| self.key(k)) {
                Some(f) => f,
                None => return Rgbft::opaque(DVec3::splat(v)),
            }
        };
        let at = |k: usize| -> Rgbft {
            let k = k.min(self.entries().saturating_sub(1));
            if !self.pigment_map.is_empty() {
                return self.pigment_map[k].1.rgbft(p, n);
            }
            let mut c = Rgbft::opaque(self.map.get(k).map_or(DVec3::ZERO, |e| e.1));
            if let Some([f, tr]) = self.transparency.get(k) {
                c.filter = *f;
                c.transmit = *tr;
            }
            c
        };
        if i == j || t == 0.0 {
            at(i)
        } else {
            at(i).lerp(at(j), t)
        }
    }

    fn entries(&self) -> usize {
        if self.pigment_map.is_empty() {
            self.map.len()
        } else {
            self.pigment_map.len()
        }
    }

    fn key(&self, k: usize) -> f64 {
        if self.pigment_map.is_empty() {
            self.map[k].0
        } else {
            self.pigment_map[k].0
        }
    }

    /// Whether some entry lets light through.
    pub fn may_let_through(&self) -> bool {
        self.transparency.iter().any(|e| e[0] > 0.0 || e[1] > 0.0)
            || self.pigment_map.iter().any(|e| e.1.may_let_through())
    }

    /// A representative colour (the map's mean), for consumers without
    /// positions (mesh colours).
    pub fn mean(&self) -> DVec3 {
        if !self.pigment_map.is_empty() {
            let n = self.pigment_map.len() as f64;
            return self.pigment_map.iter().map(|e| e.1.mean()).sum::<DVec3>() / n;
        }
        if self.map.is_empty() {
            return DVec3::splat(0.5);
        }
        self.map.iter().map(|e| e.1).sum::<DVec3>() / self.map.len() as f64
    }

    /// A pigment of one colour (`rgbft`'s filter and transmit too).
    pub fn constant(colour: DVec3, filter: f64, transmit: f64) -> Pigment {
        let mut p = Pigment::new(Pattern::Planar, vec![(0.0, colour)]);
        if filter != 0.0 || transmit != 0.0 {
            p.transparency = vec![[filter, transmit]];
        }
        p
    }

    /// Moves the pigment, its pigment map's included: `inv` is the
    /// inverse of the transform applied after it.
    pub fn move_by(&mut self, inv: &glam::DAffine3) {
        self.place.to_pattern *= *inv;
        self.pigment_map.iter_mut().for_each(|e| e.1.move_by(inv));
    }

    /// Every colour of the pigment, its maps' included, changed by `f`
    /// (a working gamma decoded, for one).
    pub fn map_colours(&mut self, f: &impl Fn(DVec3) -> DVec3) {
        self.map.iter_mut().for_each(|e| e.1 = f(e.1));
        self.pigment_map.iter_mut().for_each(|e| e.1.map_colours(f));
    }
}

/// Where `v` falls in a map of `n` entries with keys `key(k)` (in
/// increasing order): the two entries to blend and the weight of the
/// second; the end entries outside the map. `None` for an empty map.
pub(crate) fn search(n: usize, v: f64, key: impl Fn(usize) -> f64) -> Option<(usize, usize, f64)> {
    if n == 0 {
        return None;
    }
    if v <= key(0) {
        return Some((0, 0, 0.0));
    }
    for k in 0..n - 1 {
        let (a, b) = (key(k), key(k + 1));
        if v < b {
            let t = if b > a { (v - a) / (b - a) } else { 1.0 };
            return Some((k, k + 1, t));
        }
    }
    Some((n - 1, n - 1, 0.0))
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
        let at = |v: f64| p.colour_at(DVec3::splat(v / 3f64.sqrt()));
        assert_eq!(at(0.1), DVec3::X);
        assert!((at(0.4) - DVec3::new(0.5, 0.5, 0.0)).length() < 1e-9);
        assert!((at(0.7) - DVec3::new(0.5, 0.5, 1.0)).length() < 1e-9);
        assert_eq!(at(0.9), DVec3::ONE);
    }

    /// A layer's opaque part shows its colour, its filter lets the light
    /// below through tinted by it, its transmit untinted.
    #[test]
    fn layers_filter_and_transmit_what_is_below() {
        let under = DVec3::new(0.2, 0.4, 0.8);
        let c = |f, t| Rgbft {
            colour: DVec3::new(1.0, 0.5, 0.0),
            filter: f,
            transmit: t,
        };
        assert_eq!(c(0.0, 0.0).over(under), DVec3::new(1.0, 0.5, 0.0));
        assert_eq!(c(0.0, 1.0).over(under), under);
        assert_eq!(c(1.0, 0.0).over(under), DVec3::new(0.2, 0.2, 0.0));
        let half = c(0.25, 0.25).over(under);
        let want = DVec3::new(0.5, 0.25, 0.0) + DVec3::new(0.05, 0.05, 0.0) + under * 0.25;
        assert!((half - want).length() < 1e-12, "{half}");
    }

    #[test]
    fn the_pattern_moves_with_its_transform() {
        let mut p = pigment(Pattern::Checker, Wave::Ramp);
        p.place.to_pattern = DAffine3::from_translation(DVec3::new(1.0, 0.0, 0.0));
        assert_eq!(p.colour_at(DVec3::new(0.5, 0.5, 0.5)), DVec3::ONE);
    }
}

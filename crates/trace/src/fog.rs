//! Fog: what a ray's way through the air adds and takes, as POV-Ray's
//! `fog` blends it. Over a distance w a fog of `distance` d lets
//! `exp(-w / d)` of the colour behind through (never less than its
//! transmit) and adds the rest of its own colour; ground fog thins with
//! height above its offset as 1 / (1 + h²), h in units of its altitude.

use blobtree_field::noise::{Generator, Turbulence};
use glam::DVec3;

/// A fog filling the scene's air.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Fog {
    /// The distance over which e⁻¹ of what is behind comes through (> 0).
    pub distance: f64,
    /// The fog's colour.
    pub color: DVec3,
    /// How much the fog tints what comes through by its colour.
    #[cfg_attr(feature = "serde", serde(default))]
    pub filter: f64,
    /// The least share of what is behind that always comes through.
    #[cfg_attr(feature = "serde", serde(default))]
    pub transmit: f64,
    /// Ground fog (POV-Ray's `fog_type 2`); constant where unset.
    #[cfg_attr(feature = "serde", serde(default))]
    pub ground: Option<GroundFog>,
    /// Turbulence thinning the fog along the way.
    #[cfg_attr(feature = "serde", serde(default))]
    pub turbulence: Option<FogTurbulence>,
}

/// Where a ground fog lies: full below `offset` along `up`, thinning above.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct GroundFog {
    /// The height, along `up`, below which the fog is full.
    pub offset: f64,
    /// The height scale of its thinning (> 0).
    pub alt: f64,
    /// The unit up direction.
    pub up: DVec3,
}

/// POV-Ray's fog turbulence: the noise sum read at the way's middle,
/// scaled per axis by `scale`, shortens the way by up to `depth` of it.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct FogTurbulence {
    /// The point's scale per axis (POV-Ray's `turbulence <v>`).
    pub scale: DVec3,
    /// How much of the way the noise may take (`turb_depth`).
    pub depth: f64,
    /// Octaves, omega and lambda.
    pub sum: Turbulence,
    /// The noise generator.
    pub generator: Generator,
}

/// How far a ray that meets nothing travels through the fog (POV-Ray's
/// largest depth).
pub const FAR: f64 = 2.0e10;

/// `colour`, seen from `origin` along the unit `dir` over `width`, through
/// every fog in turn (POV-Ray sums them: each takes its share of what
/// comes through and adds its own colour), and the share of it kept.
pub fn through(
    fogs: &[Fog],
    origin: DVec3,
    dir: DVec3,
    width: f64,
    colour: DVec3,
) -> (DVec3, DVec3) {
    let mut kept = DVec3::ONE;
    let mut added = DVec3::ZERO;
    for f in fogs {
        let att = f.attenuation(origin, dir, width).max(f.transmit);
        kept *= att * ((1.0 - f.filter) + f.filter * f.color);
        added += (1.0 - att) * f.color;
    }
    (added + kept * colour, kept)
}

impl Fog {
    /// The share of what is behind that comes through over `width`.
    fn attenuation(&self, origin: DVec3, dir: DVec3, width: f64) -> f64 {
        let mut w = width;
        if let Some(t) = &self.turbulence {
            let p = (origin + dir * (width / 2.0)) * t.scale;
            let k = (-width / self.distance).exp();
            w *= 1.0 - k * (t.sum.scalar(p, t.generator) * t.depth).min(1.0);
        }
        let density = match &self.ground {
            None => 1.0,
            Some(g) => {
                let start = (origin.dot(g.up) - g.offset) / g.alt;
                let end = ((origin + dir * width).dot(g.up) - g.offset) / g.alt;
                ground_density(start, end)
            }
        };
        (-w * density / self.distance).exp()
    }
}

/// The mean over heights `start` to `end` (in altitudes above the offset)
/// of the ground fog's density: 1 below 0, 1 / (1 + h²) above, whose
/// integral is atan h.
fn ground_density(start: f64, end: f64) -> f64 {
    match (start <= 0.0, end <= 0.0) {
        (true, true) => 1.0,
        (true, false) => (end.atan() - start) / (end - start),
        (false, true) => (start.atan() - end) / (start - end),
        (false, false) => {
            let delta = start - end;
            if delta.abs() > 1e-10 {
                (start.atan() - end.atan()) / delta
            } else {
                1.0 / (start * start + 1.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fog(distance: f64) -> Fog {
        Fog {
            distance,
            color: DVec3::new(0.5, 0.5, 1.0),
            filter: 0.0,
            transmit: 0.0,
            ground: None,
            turbulence: None,
        }
    }

    /// A constant fog keeps exp(−w/d) of what is behind and adds the
    /// rest of its colour; its transmit is a floor; a ground fog is full
    /// below its offset and thins above it by its density's mean.
    #[test]
    fn fog_keeps_what_its_distance_lets_through() {
        let f = fog(10.0);
        let (c, kept) = through(
            std::slice::from_ref(&f),
            DVec3::ZERO,
            DVec3::Z,
            10.0,
            DVec3::ONE,
        );
        let k = (-1.0f64).exp();
        assert!((c - (DVec3::splat(k) + (1.0 - k) * f.color)).length() < 1e-12);
        assert!((kept - DVec3::splat(k)).length() < 1e-12);
        let (far, none) = through(
            std::slice::from_ref(&f),
            DVec3::ZERO,
            DVec3::Z,
            FAR,
            DVec3::ONE,
        );
        assert!((far - f.color).length() < 1e-12);
        assert_eq!(none, DVec3::ZERO, "a far background is hidden");
        let floor = Fog {
            transmit: 0.3,
            ..f.clone()
        };
        let (c, _) = through(&[floor], DVec3::ZERO, DVec3::Z, FAR, DVec3::ONE);
        assert!((c - (DVec3::splat(0.3) + 0.7 * f.color)).length() < 1e-12);
        let ground = Fog {
            ground: Some(GroundFog {
                offset: 0.0,
                alt: 1.0,
                up: DVec3::Y,
            }),
            ..f
        };
        // Level at height 1: density 1/2 all the way.
        let a = ground.attenuation(DVec3::Y, DVec3::Z, 10.0);
        assert!((a - (-0.5f64).exp()).abs() < 1e-9, "{a}");
        // Below the offset it is the constant fog.
        let b = ground.attenuation(-DVec3::Y, DVec3::Z, 10.0);
        assert!((b - (-1.0f64).exp()).abs() < 1e-12);
        // Rising from 0 to 1 over the way: the mean of 1/(1+h²) is π/4.
        let dir = DVec3::new(0.0, 0.1, 1.0).normalize();
        let w = 10.0 / dir.y * 0.1;
        let r = ground.attenuation(DVec3::ZERO, dir, w);
        assert!((r - (-w * std::f64::consts::FRAC_PI_4 / 10.0).exp()).abs() < 1e-12);
    }
}

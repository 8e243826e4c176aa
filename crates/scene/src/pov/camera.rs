//! `camera`, `light_source` and `global_settings`.

use super::cursor::{Cursor, Result};
use super::lexer::Tok;
use super::texture::colour;
use super::transform::transform;
use blobtree_trace::{Camera, Light};
use glam::DVec3;

#[derive(Default)]
pub(crate) struct CameraSpec {
    location: Option<DVec3>,
    look_at: Option<DVec3>,
    right: Option<DVec3>,
    up: Option<DVec3>,
    sky: Option<DVec3>,
    direction: Option<DVec3>,
    angle: Option<f64>,
    orthographic: bool,
}

/// A `noise_generator`'s number: 1, 2 or 3.
pub(crate) fn noise_generator(c: &mut Cursor) -> Result<blobtree_field::noise::Generator> {
    let pos = c.pos();
    let n = c.float()?;
    match blobtree_field::noise::Generator::from_number(n) {
        Some(g) => Ok(g),
        None => c.err(pos, format!("expected noise_generator 1, 2 or 3, got {n}")),
    }
}

/// `global_settings`: the working gamma, the noise generator and the
/// trace depth are read; the lighting models (radiosity, photons, ...)
/// are left out with a warning.
pub(crate) fn global_settings(c: &mut Cursor) -> Result<()> {
    c.punct('{')?;
    while !c.eat_punct('}') {
        let pos = c.pos();
        let Some(w) = c.word() else {
            return c.expected("a global setting or `}`");
        };
        c.next();
        match w.as_str() {
            "assumed_gamma" => {
                let g = c.float()?;
                if !(g > 0.0 && g <= 10.0) {
                    return c.err(
                        pos,
                        format!("expected an assumed_gamma in (0, 10], got {g}"),
                    );
                }
                c.s.gamma = g;
            }
            "noise_generator" => c.s.noise_generator = noise_generator(c)?,
            "max_trace_level" => {
                let l = c.float()?;
                if !(1.0..=256.0).contains(&l) {
                    return c.err(
                        pos,
                        format!("expected a max_trace_level from 1 to 256, got {l}"),
                    );
                }
                c.s.max_trace_level = Some(l as u32);
            }
            "adc_bailout" => {
                let b = c.float()?;
                if !(0.0..=1.0).contains(&b) {
                    return c.err(pos, format!("expected an adc_bailout in [0, 1], got {b}"));
                }
                c.s.adc_bailout = Some(b);
            }
            "number_of_waves" | "max_intersections" | "charset" | "hf_gray_16" => {
                if !matches!(c.peek(), Tok::Punct('}')) && !matches!(c.peek(), Tok::Ident(_)) {
                    c.float()?;
                } else if w == "charset" {
                    c.next();
                }
            }
            "ambient_light" | "irid_wavelength" => {
                colour(c)?;
            }
            "radiosity" | "photons" | "subsurface" | "mm_per_unit" => {
                c.warn(pos, format!("the global setting `{w}` is left out"));
                if c.is_punct('{') {
                    c.skip_block()?;
                } else {
                    c.float()?;
                }
            }
            _ => {
                return c.err(
                    pos,
                    format!("the global setting `{w}` is not in the supported POV-Ray subset"),
                )
            }
        }
    }
    Ok(())
}

/// The transform whose keyword `w` was just read.
fn transform_after(c: &mut Cursor, w: &str) -> Result<glam::DAffine3> {
    c.unread(Tok::Ident(w.into()));
    transform(c)
}

impl CameraSpec {
    /// Moves the camera by `m`, as POV-Ray's camera transforms do.
    fn apply(&mut self, m: &glam::DAffine3) {
        let loc = self.location.unwrap_or(DVec3::ZERO);
        let look = self
            .look_at
            .unwrap_or(loc + self.direction.unwrap_or(DVec3::Z));
        self.location = Some(m.transform_point3(loc));
        self.look_at = Some(m.transform_point3(look));
        for d in [
            &mut self.right,
            &mut self.up,
            &mut self.direction,
            &mut self.sky,
        ]
        .into_iter()
        .flatten()
        {
            *d = m.transform_vector3(*d);
        }
        if self.sky.is_none() {
            self.sky = Some(m.transform_vector3(DVec3::Y));
        }
    }

    /// Our camera and whether POV-Ray would make it left-handed.
    pub(crate) fn resolve(&self) -> (Camera, bool) {
        let location = self.location.unwrap_or(DVec3::ZERO);
        let right = self.right.unwrap_or(DVec3::new(4.0 / 3.0, 0.0, 0.0));
        let up = self.up.unwrap_or(DVec3::Y);
        let direction = self.direction.unwrap_or(DVec3::Z);
        // POV-Ray: left-handed only where right points along up × direction;
        // where that is 0 (an `up` along the default direction, as a camera
        // looking down with `up z` has), POV-Ray turns right round.
        let left_handed = up.cross(direction).dot(right) > 0.0;
        let fov = match self.angle {
            Some(a) => a,
            None => {
                2.0 * (0.5 * right.length() / direction.length())
                    .atan()
                    .to_degrees()
            }
        };
        let look_at = self.look_at.unwrap_or(location + direction);
        // The view's shape is |right| : |up|, as POV-Ray frames it.
        let aspect = (up.length() > 0.0).then(|| right.length() / up.length());
        // An orthographic view is |right| wide, or as wide as the angle
        // frames the look-at point.
        let orthographic = self.orthographic.then(|| match self.angle {
            Some(a) => 2.0 * (look_at - location).length() * (0.5 * a.to_radians()).tan(),
            None => right.length(),
        });
        // Looking along the sky (straight down, say), POV-Ray keeps its
        // frame's own up; +z stands in for it.
        let mut sky = self.sky.unwrap_or(DVec3::Y);
        if sky.cross(look_at - location).length_squared() == 0.0 {
            sky = DVec3::Z;
        }
        (
            Camera {
                position: location,
                look_at,
                up: sky,
                fov,
                aspect,
                orthographic,
            },
            left_handed,
        )
    }
}

pub(crate) fn camera(c: &mut Cursor) -> Result<CameraSpec> {
    c.punct('{')?;
    let mut s = CameraSpec::default();
    while !c.eat_punct('}') {
        let pos = c.pos();
        let Some(w) = c.ident().map(str::to_string) else {
            return c.expected("a camera item or `}`");
        };
        c.next();
        match w.as_str() {
            "perspective" => s.orthographic = false,
            "orthographic" => s.orthographic = true,
            "location" => s.location = Some(c.vector()?),
            "look_at" => s.look_at = Some(c.vector()?),
            "right" => s.right = Some(c.vector()?),
            "up" => s.up = Some(c.vector()?),
            "sky" => s.sky = Some(c.vector()?),
            "direction" => s.direction = Some(c.vector()?),
            "angle" => {
                let a = c.float()?;
                if !(a > 0.0 && a < 180.0) {
                    return c.err(pos, format!("expected an angle in (0, 180) degrees, got {a}"));
                }
                s.angle = Some(a);
            }
            _ if super::transform::is_transform(&w) => {
                // `transform` words were read by `next`: put the map back
                // together from the word.
                let m = transform_after(c, &w)?;
                s.apply(&m);
            }
            "aperture" | "blur_samples" | "focal_point" | "confidence" | "variance" => {
                c.warn(pos, format!("the camera item `{w}` (focal blur) is left out"));
                if w == "focal_point" {
                    c.vector()?;
                } else {
                    c.float()?;
                    if w == "blur_samples" && c.eat_punct(',') {
                        c.float()?;
                    }
                }
            }
            "normal" => {
                c.warn(pos, "the camera's `normal` is left out");
                c.skip_block()?;
            }
            _ => {
                return c.err(
                    pos,
                    format!("the camera item `{w}` is not in the supported POV-Ray subset (perspective, location, look_at, right, up, sky, direction, angle, transforms)"),
                )
            }
        }
    }
    Ok(s)
}

pub(crate) fn light(c: &mut Cursor) -> Result<Light> {
    c.punct('{')?;
    let mut position = c.vector()?;
    c.comma();
    let mut color = DVec3::ONE;
    // spotlight: radius 30, falloff 45, tightness 0 and point_at the
    // origin by default, as in POV-Ray.
    let mut spot: Option<(f64, f64, f64)> = None;
    let mut point_at = DVec3::ZERO;
    let mut shadowless = false;
    while !c.eat_punct('}') {
        let pos = c.pos();
        let Some(w) = c.word() else {
            // A bare colour expression (`White * 0.8`).
            color = colour(c)?;
            continue;
        };
        match w.as_str() {
            _ if super::expr::is_colour_word(&w)
                || matches!(c.lookup(&w), Some(super::values::Declared::Value(_))) =>
            {
                color = colour(c)?
            }
            _ if super::transform::is_transform(&w) => {
                let m = transform(c)?;
                position = m.transform_point3(position);
                point_at = m.transform_point3(point_at);
            }
            "spotlight" => {
                c.next();
                spot = Some(spot.unwrap_or((30.0, 45.0, 0.0)));
            }
            "point_at" => {
                c.next();
                point_at = c.vector()?;
            }
            "radius" | "falloff" | "tightness" => {
                c.next();
                let v = c.float()?;
                let s = spot.get_or_insert((30.0, 45.0, 0.0));
                match w.as_str() {
                    "radius" => s.0 = v,
                    "falloff" => s.1 = v,
                    _ => s.2 = v,
                }
            }
            // Softer shadows and fading change how the light looks, not
            // where it is.
            "area_light" | "jitter" | "adaptive" | "circular" | "orient" | "fade_distance"
            | "fade_power" | "media_interaction" | "media_attenuation"
            | "looks_like" | "photons" | "parallel" | "area_illumination" => {
                c.next();
                if w == "area_light" {
                    c.vector()?;
                    c.comma();
                    c.vector()?;
                    c.comma();
                    c.float()?;
                    c.comma();
                    c.float()?;
                } else if w == "looks_like" || w == "photons" {
                    c.eat_ident("object");
                    c.skip_block()?;
                } else if matches!(w.as_str(), "fade_distance" | "fade_power" | "adaptive") {
                    c.float()?;
                } else if !matches!(c.peek(), Tok::Ident(_) | Tok::Punct('}')) {
                    c.optional_bool()?;
                }
                c.warn(pos, format!("the light item `{w}` is left out: the light is a point light"));
            }
            "shadowless" => {
                c.next();
                shadowless = true;
            }
            "cylinder" => {
                return c.err(
                    pos,
                    format!("the light item `{w}` is not in the supported POV-Ray subset (point lights and spotlights)"),
                )
            }
            _ => {
                return c.err(
                    pos,
                    format!("the light item `{w}` is not in the supported POV-Ray subset (a point light with a colour and transforms)"),
                )
            }
        }
    }
    Ok(match spot {
        // POV-Ray clamps the radius to the falloff.
        Some((radius, falloff, tightness)) => Light::Spot {
            position,
            point_at,
            radius: radius.min(falloff).max(0.0),
            falloff: falloff.clamp(0.0, 180.0),
            tightness: tightness.max(0.0),
            color,
            shadowless,
        },
        None => Light::Point {
            position,
            color,
            shadowless,
        },
    })
}

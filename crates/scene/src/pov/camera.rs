//! `camera`, `light_source` and `global_settings`.

use super::cursor::{Cursor, Result};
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
}

pub(crate) fn global_settings(c: &mut Cursor) -> Result<()> {
    c.punct('{')?;
    while !c.eat_punct('}') {
        let pos = c.pos();
        match c.ident() {
            Some("assumed_gamma") => {
                c.next();
                c.float()?;
            }
            Some(w) => {
                return c.err(
                    pos,
                    format!("the global setting `{w}` is not in the supported POV-Ray subset (only assumed_gamma is)"),
                )
            }
            None => return c.expected("`assumed_gamma` or `}`"),
        }
    }
    Ok(())
}

impl CameraSpec {
    /// Our camera and whether POV-Ray would make it left-handed.
    pub(crate) fn resolve(&self) -> (Camera, bool) {
        let location = self.location.unwrap_or(DVec3::ZERO);
        let right = self.right.unwrap_or(DVec3::new(4.0 / 3.0, 0.0, 0.0));
        let up = self.up.unwrap_or(DVec3::Y);
        let direction = self.direction.unwrap_or(DVec3::Z);
        // POV-Ray: left-handed unless right points against up × direction.
        let left_handed = up.cross(direction).dot(right) >= 0.0;
        let fov = match self.angle {
            Some(a) => a,
            None => {
                2.0 * (0.5 * right.length() / direction.length())
                    .atan()
                    .to_degrees()
            }
        };
        let look_at = self.look_at.unwrap_or(location + direction);
        (
            Camera {
                position: location,
                look_at,
                up: self.sky.unwrap_or(DVec3::Y),
                fov,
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
            "perspective" => {}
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
            _ => {
                return c.err(
                    pos,
                    format!("the camera item `{w}` is not in the supported POV-Ray subset (perspective, location, look_at, right, up, sky, direction, angle)"),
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
    while !c.eat_punct('}') {
        let pos = c.pos();
        match c.ident() {
            Some("color" | "colour" | "rgb") => color = colour(c)?,
            Some("translate" | "rotate" | "scale" | "matrix") => {
                let m = transform(c)?;
                position = m.transform_point3(position);
            }
            Some(w) => {
                return c.err(
                    pos,
                    format!("the light item `{w}` is not in the supported POV-Ray subset (a point light with a colour and transforms)"),
                )
            }
            None => return c.expected("a colour or `}`"),
        }
    }
    Ok(Light::Point { position, color })
}

//! The pinhole camera (right-handed, horizontal field of view).

use blobtree_field::Ray;
use glam::DVec3;

/// A pinhole camera.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Camera {
    /// Eye position.
    pub position: DVec3,
    /// The point the camera looks at.
    pub look_at: DVec3,
    /// Up direction (+y by default).
    #[cfg_attr(feature = "serde", serde(default = "default_up"))]
    pub up: DVec3,
    /// Horizontal field of view in degrees.
    pub fov: f64,
}

impl Default for Camera {
    /// Ten units back along −z, looking at the origin, 50° wide: a
    /// model of a few units across fills the picture.
    fn default() -> Self {
        Camera {
            position: DVec3::new(0.0, 0.0, -10.0),
            look_at: DVec3::ZERO,
            up: DVec3::Y,
            fov: 50.0,
        }
    }
}

#[cfg(feature = "serde")]
fn default_up() -> DVec3 {
    DVec3::Y
}

impl Camera {
    /// The ray through image point (x, y) in pixels, y down, (0, 0) the top
    /// left corner of the image: pixel centres are at half-integers.
    /// Screen right is `normalize(forward × up)`.
    pub fn ray(&self, x: f64, y: f64, width: u32, height: u32) -> Ray {
        self.basis().ray(x, y, width, height)
    }

    /// The camera's frame, computed once for many rays.
    pub fn basis(&self) -> CameraBasis {
        let fwd = (self.look_at - self.position).normalize();
        let right = fwd.cross(self.up).normalize();
        let up = right.cross(fwd);
        CameraBasis {
            origin: self.position,
            fwd,
            right,
            up,
            half: (self.fov.to_radians() * 0.5).tan(),
        }
    }
}

/// A camera's origin, axes and half-width of its image plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraBasis {
    origin: DVec3,
    fwd: DVec3,
    right: DVec3,
    up: DVec3,
    half: f64,
}

impl CameraBasis {
    /// See [`Camera::ray`].
    #[inline]
    pub fn ray(&self, x: f64, y: f64, width: u32, height: u32) -> Ray {
        let u = (2.0 * x / f64::from(width) - 1.0) * self.half;
        let v =
            (1.0 - 2.0 * y / f64::from(height)) * self.half * f64::from(height) / f64::from(width);
        Ray {
            origin: self.origin,
            dir: (self.fwd + self.right * u + self.up * v).normalize(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_ray_looks_at_target_and_right_is_right() {
        let c = Camera {
            position: DVec3::new(0.0, 0.0, 5.0),
            look_at: DVec3::ZERO,
            up: DVec3::Y,
            fov: 90.0,
        };
        let r = c.ray(50.0, 25.0, 100, 50);
        assert!((r.dir - DVec3::NEG_Z).length() < 1e-12);
        // Right edge at 45° (horizontal fov 90°), looking down -z: +x.
        let e = c.ray(100.0, 25.0, 100, 50);
        assert!((e.dir - DVec3::new(1.0, 0.0, -1.0).normalize()).length() < 1e-12);
        let top = c.ray(50.0, 0.0, 100, 50);
        assert!(top.dir.y > 0.0);
    }
}

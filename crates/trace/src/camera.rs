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
    /// Horizontal field of view in degrees (perspective).
    pub fov: f64,
    /// Width over height of the view; by default the image's. POV-Ray
    /// takes it from its camera's `right` and `up`, whatever the image.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub aspect: Option<f64>,
    /// Parallel rays over a view this wide (world units), instead of a
    /// pinhole.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub orthographic: Option<f64>,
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
            aspect: None,
            orthographic: None,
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
            half: match self.orthographic {
                Some(w) => 0.5 * w,
                None => (self.fov.to_radians() * 0.5).tan(),
            },
            aspect: self.aspect,
            orthographic: self.orthographic.is_some(),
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
    aspect: Option<f64>,
    orthographic: bool,
}

impl CameraBasis {
    /// See [`Camera::ray`].
    #[inline]
    pub fn ray(&self, x: f64, y: f64, width: u32, height: u32) -> Ray {
        let aspect = self.aspect.unwrap_or(f64::from(width) / f64::from(height));
        let u = (2.0 * x / f64::from(width) - 1.0) * self.half;
        let v = (1.0 - 2.0 * y / f64::from(height)) * self.half / aspect;
        if self.orthographic {
            return Ray {
                origin: self.origin + self.right * u + self.up * v,
                dir: self.fwd,
            };
        }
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
            ..Camera::default()
        };
        let r = c.ray(50.0, 25.0, 100, 50);
        assert!((r.dir - DVec3::NEG_Z).length() < 1e-12);
        // Right edge at 45° (horizontal fov 90°), looking down -z: +x.
        let e = c.ray(100.0, 25.0, 100, 50);
        assert!((e.dir - DVec3::new(1.0, 0.0, -1.0).normalize()).length() < 1e-12);
        let top = c.ray(50.0, 0.0, 100, 50);
        assert!(top.dir.y > 0.0);
    }

    #[test]
    fn aspect_and_orthographic_views() {
        let mut c = Camera {
            position: DVec3::new(0.0, 0.0, 5.0),
            fov: 90.0,
            aspect: Some(1.0),
            ..Camera::default()
        };
        c.look_at = DVec3::ZERO;
        // A square view on a 2:1 image: the top edge is at 45° too.
        let top = c.ray(50.0, 0.0, 100, 50);
        assert!((top.dir - DVec3::new(0.0, 1.0, -1.0).normalize()).length() < 1e-12);
        c.orthographic = Some(4.0);
        let r = c.ray(100.0, 25.0, 100, 50);
        assert!((r.origin - DVec3::new(2.0, 0.0, 5.0)).length() < 1e-12);
        assert!((r.dir - DVec3::NEG_Z).length() < 1e-12);
        let r = c.ray(50.0, 0.0, 100, 50);
        assert!((r.origin - DVec3::new(0.0, 2.0, 5.0)).length() < 1e-12);
    }
}

//! Lights and Blinn-Phong materials.

use glam::DVec3;

/// A light source.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub enum Light {
    /// A point light (no attenuation).
    Point {
        /// Position.
        position: DVec3,
        /// Linear RGB intensity.
        #[cfg_attr(feature = "serde", serde(default = "white"))]
        color: DVec3,
    },
    /// A light at infinity.
    Directional {
        /// Direction the light travels in.
        direction: DVec3,
        /// Linear RGB intensity.
        #[cfg_attr(feature = "serde", serde(default = "white"))]
        color: DVec3,
    },
}

#[cfg(feature = "serde")]
fn white() -> DVec3 {
    DVec3::ONE
}

/// Blinn-Phong surface properties.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Material {
    /// Linear RGB colour.
    pub color: DVec3,
    /// Ambient coefficient.
    pub ambient: f64,
    /// Diffuse coefficient.
    pub diffuse: f64,
    /// Specular coefficient.
    pub specular: f64,
    /// Specular exponent (> 0).
    pub shininess: f64,
    /// Mirror reflectance in [0, 1].
    pub reflection: f64,
    /// A pattern that colours the surface point by point instead of
    /// `color` (which stays the colour of consumers without positions).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub pigment: Option<Box<crate::Pigment>>,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            color: DVec3::splat(0.8),
            ambient: 0.1,
            diffuse: 0.9,
            specular: 0.0,
            shininess: 32.0,
            reflection: 0.0,
            pigment: None,
        }
    }
}

impl Material {
    /// glTF's metallic and roughness for this finish: the mirror
    /// reflectance stands for metalness, and the Phong exponent maps to
    /// roughness by the usual Blinn-Phong to GGX match (α² = 2/(n + 2),
    /// roughness = √α); no specular at all is fully rough.
    pub fn metallic_roughness(&self) -> (f32, f32) {
        let roughness = if self.specular <= 0.0 {
            1.0
        } else {
            (2.0 / (self.shininess + 2.0)).sqrt().sqrt()
        };
        (
            self.reflection.clamp(0.0, 1.0) as f32,
            roughness.clamp(0.0, 1.0) as f32,
        )
    }

    /// This material at world point `p`: its pigment's colour there, and
    /// no pigment.
    pub fn at(&self, p: DVec3) -> Material {
        Material {
            color: self.pigment.as_ref().map_or(self.color, |g| g.colour_at(p)),
            ambient: self.ambient,
            diffuse: self.diffuse,
            specular: self.specular,
            shininess: self.shininess,
            reflection: self.reflection,
            pigment: None,
        }
    }

    /// The weighted mix of materials at `p` (weights need not sum to one).
    pub fn mix_at(parts: &[(f64, &Material)], p: DVec3) -> Material {
        if parts.iter().all(|(_, m)| m.pigment.is_none()) {
            return Material::mix(parts);
        }
        let at: Vec<(f64, Material)> = parts.iter().map(|(w, m)| (*w, m.at(p))).collect();
        let refs: Vec<(f64, &Material)> = at.iter().map(|(w, m)| (*w, m)).collect();
        Material::mix(&refs)
    }

    /// The weighted mix of materials (weights need not sum to one).
    pub fn mix(parts: &[(f64, &Material)]) -> Material {
        let total: f64 = parts.iter().map(|p| p.0).sum();
        if total <= 0.0 {
            return parts.first().map(|p| p.1.clone()).unwrap_or_default();
        }
        let mut m = Material {
            color: DVec3::ZERO,
            ambient: 0.0,
            diffuse: 0.0,
            specular: 0.0,
            shininess: 0.0,
            reflection: 0.0,
            pigment: None,
        };
        for (w, p) in parts {
            let w = w / total;
            m.color += p.color * w;
            m.ambient += p.ambient * w;
            m.diffuse += p.diffuse * w;
            m.specular += p.specular * w;
            m.shininess += p.shininess * w;
            m.reflection += p.reflection * w;
        }
        m
    }
}

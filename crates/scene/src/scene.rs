//! The scene types. Camera, lights and materials live here until the
//! tracer crate takes them over.

use blobtree_field::{Aabb, BlobTree, Node};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Material used by primitives that name none.
pub const DEFAULT_MATERIAL: &str = "default";

/// Largest mesh resolution (samples per axis) a scene may ask for.
pub const MAX_RESOLUTION: u32 = 4096;

/// A whole scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The viewpoint.
    pub camera: Camera,
    /// Light sources.
    #[serde(default)]
    pub lights: Vec<Light>,
    /// Materials by name; primitives without one use [`DEFAULT_MATERIAL`].
    #[serde(default)]
    pub materials: BTreeMap<String, Material>,
    /// Colour of rays that miss (linear RGB).
    #[serde(default = "default_background")]
    pub background: DVec3,
    /// The surface is `F = iso`, inside where `F > iso`.
    pub iso: f64,
    /// The model.
    pub tree: Node,
    /// Polygonizer settings.
    #[serde(default)]
    pub mesh: MeshSettings,
}

fn default_background() -> DVec3 {
    DVec3::new(0.1, 0.12, 0.18)
}

/// A pinhole camera.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    /// Eye position.
    pub position: DVec3,
    /// The point the camera looks at.
    pub look_at: DVec3,
    /// Up direction (+y by default).
    #[serde(default = "default_up")]
    pub up: DVec3,
    /// Horizontal field of view in degrees.
    pub fov: f64,
}

fn default_up() -> DVec3 {
    DVec3::Y
}

/// A light source.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Light {
    /// A point light (no attenuation).
    Point {
        /// Position.
        position: DVec3,
        /// Linear RGB intensity.
        #[serde(default = "white")]
        color: DVec3,
    },
    /// A light at infinity.
    Directional {
        /// Direction the light travels in.
        direction: DVec3,
        /// Linear RGB intensity.
        #[serde(default = "white")]
        color: DVec3,
    },
}

fn white() -> DVec3 {
    DVec3::ONE
}

/// Blinn-Phong surface properties.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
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
        }
    }
}

/// Polygonizer settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeshSettings {
    /// Box to mesh; the field's support when absent.
    pub bounds: Option<Aabb>,
    /// Samples per axis along the longest side.
    pub resolution: u32,
}

impl Default for MeshSettings {
    fn default() -> Self {
        MeshSettings {
            bounds: None,
            resolution: 128,
        }
    }
}

impl Scene {
    /// The model as a [`BlobTree`] (a copy of the tree and iso).
    pub fn blob_tree(&self) -> BlobTree {
        BlobTree {
            root: self.tree.clone(),
            iso: self.iso,
        }
    }

    /// The material of a primitive by its name (or the default).
    pub fn material(&self, name: Option<&str>) -> Material {
        self.materials
            .get(name.unwrap_or(DEFAULT_MATERIAL))
            .cloned()
            .unwrap_or_default()
    }
}

//! The scene file's top level: it composes the kernels' own types
//! (camera, lights and materials from trace, mesh settings from mesh).

use blobtree_field::{BlobTree, Node};
use blobtree_mesh::MeshSettings;
use blobtree_trace::{Camera, Light, Material};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Material used by primitives that name none.
pub const DEFAULT_MATERIAL: &str = "default";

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
    /// How the scene moves; `None` for a still scene.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub animation: Option<crate::Animation>,
    /// POV-Ray's `sky_sphere` (see [`blobtree_trace::Shading::sky`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sky: Vec<blobtree_trace::Pigment>,
    /// The gamma colours are shaded in (POV-Ray's `assumed_gamma`; see
    /// [`blobtree_trace::Shading::working_gamma`]); 1: linear.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub working_gamma: f64,
    /// Fogs in the air (POV-Ray's `fog`; see [`blobtree_trace::Fog`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fog: Vec<blobtree_trace::Fog>,
    /// How many surfaces a path of reflected and transmitted rays meets at
    /// most (POV-Ray's `max_trace_level`); `None`: the renderer's own
    /// limit. See [`Scene::max_depth`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_trace_level: Option<u32>,
    /// The share of a pixel under which a reflected or transmitted ray is
    /// not traced (POV-Ray's `adc_bailout`; see
    /// [`blobtree_trace::Shading::adc_bailout`]); 0: all are.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub adc_bailout: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn one() -> f64 {
    1.0
}

fn is_one(g: &f64) -> bool {
    *g == 1.0
}

fn default_background() -> DVec3 {
    DVec3::new(0.1, 0.12, 0.18)
}

impl Scene {
    /// The [`blobtree_trace::RenderSettings::max_depth`] the scene asks
    /// for: its `max_trace_level` surfaces are the first and this many
    /// more; 4 (POV-Ray's default of 5 levels) when it asks nothing.
    pub fn max_depth(&self) -> u32 {
        self.max_trace_level.map_or(4, |l| l.saturating_sub(1))
    }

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

    /// What the tracer needs to shade this scene.
    pub fn shading(&self) -> blobtree_trace::Shading {
        blobtree_trace::Shading {
            camera: self.camera.clone(),
            lights: self.lights.clone(),
            materials: self.materials.clone(),
            default_material: self.material(None),
            background: self.background,
            sky: self.sky.clone(),
            working_gamma: self.working_gamma,
            fog: self.fog.clone(),
            adc_bailout: self.adc_bailout,
        }
    }

    /// [`Scene::shading`] with linear colours: those shaded in a working
    /// gamma decoded (for meshes' colours, which are linear).
    pub fn linear_shading(&self) -> blobtree_trace::Shading {
        let mut s = self.shading();
        let g = s.working_gamma;
        if g == 1.0 {
            return s;
        }
        let dec = |c: DVec3| c.max(DVec3::ZERO).powf(g);
        for m in s
            .materials
            .values_mut()
            .chain(std::iter::once(&mut s.default_material))
        {
            m.color = dec(m.color);
            if let Some(p) = &mut m.pigment {
                p.map_colours(&dec);
            }
        }
        s.background = dec(s.background);
        s.sky.iter_mut().for_each(|p| p.map_colours(&dec));
        s.working_gamma = 1.0;
        s
    }
}

//! The values a scene binds to names and the specs textures build up:
//! below the cursor, which holds the declared names.

use blobtree_field::Node;
use glam::DVec3;
use std::sync::Arc;
/// A float or a vector of 2 to 5 components.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Val {
    Float(f64),
    Vector(Vec<f64>),
}

/// A value bound by `#declare`.
#[derive(Clone, Debug)]
pub(crate) enum Declared {
    Value(Val),
    Texture(TexSpec, Option<String>),
    Pigment(DVec3),
    Finish(FinishSpec),
    Object(Arc<Node>),
}

impl Declared {
    pub(crate) fn kind(&self) -> &'static str {
        match self {
            Declared::Value(_) => "value",
            Declared::Texture(..) => "texture",
            Declared::Pigment(_) => "pigment",
            Declared::Finish(_) => "finish",
            Declared::Object(_) => "object",
        }
    }
}

/// A finish, each entry unset until given.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct FinishSpec {
    pub(crate) ambient: Option<f64>,
    pub(crate) diffuse: Option<f64>,
    pub(crate) specular: Option<f64>,
    pub(crate) roughness: Option<f64>,
    pub(crate) phong: Option<f64>,
    pub(crate) phong_size: Option<f64>,
    pub(crate) reflection: Option<f64>,
}

impl FinishSpec {
    pub(crate) fn merge(&mut self, o: &FinishSpec) {
        macro_rules! take {
            ($($f:ident),*) => { $( if o.$f.is_some() { self.$f = o.$f; } )* };
        }
        take!(ambient, diffuse, specular, roughness, phong, phong_size, reflection);
    }
}

/// A texture: a pigment colour and a finish, unset parts default.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct TexSpec {
    pub(crate) pigment: Option<DVec3>,
    pub(crate) finish: FinishSpec,
}

impl TexSpec {
    pub(crate) fn is_empty(&self) -> bool {
        *self == TexSpec::default()
    }

    /// Our Blinn-Phong material for POV-Ray's finish: `specular` is a
    /// Blinn highlight of exponent 1/roughness (default 0.05), `phong` a
    /// Phong one of `phong_size` (default 40), about a Blinn exponent 4×
    /// as large. POV-Ray's defaults: black pigment, ambient 0.1, diffuse 0.6.
    pub(crate) fn material(&self) -> blobtree_trace::Material {
        let f = &self.finish;
        let (specular, shininess) = match (f.specular, f.phong) {
            (Some(s), _) if s > 0.0 => (s, 1.0 / f.roughness.unwrap_or(0.05)),
            (_, Some(p)) if p > 0.0 => (p, 4.0 * f.phong_size.unwrap_or(40.0)),
            _ => (0.0, 20.0),
        };
        blobtree_trace::Material {
            color: self.pigment.unwrap_or(DVec3::ZERO),
            ambient: f.ambient.unwrap_or(0.1),
            diffuse: f.diffuse.unwrap_or(0.6),
            specular,
            shininess,
            reflection: f.reflection.unwrap_or(0.0),
        }
    }
}

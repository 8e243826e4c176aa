//! Importer for POV-Ray 3.7 scenes: the blob, CSG, camera, light and
//! texture subset that blob scenes use. Anything outside the subset is an
//! error naming the construct and where it is, never silently skipped.
//!
//! Conventions carried over: a blob's field is `S·(1 − (r/R)²)²` (our
//! `Quartic` potential) with the surface at its threshold, and cylinder
//! components are capsules (our segments). A left-handed camera (POV-Ray's
//! default, `right +x`) is honoured by mirroring the world in z, which is
//! also the usual conversion of POV-Ray coordinates to right-handed y-up.

mod blob;
mod camera;
mod expr;
mod lexer;
mod parser;
mod texture;

use crate::{Scene, SceneError};
use blobtree_field::Node;
use glam::DVec3;
use std::sync::Arc;

/// A value bound by `#declare`.
#[derive(Clone, Debug)]
pub(crate) enum Declared {
    Value(expr::Val),
    Texture(TexSpec, Option<String>),
    Pigment(DVec3),
    Finish(FinishSpec),
    Object(Arc<Node>),
}

impl Declared {
    fn kind(&self) -> &'static str {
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
    ambient: Option<f64>,
    diffuse: Option<f64>,
    specular: Option<f64>,
    roughness: Option<f64>,
    phong: Option<f64>,
    phong_size: Option<f64>,
    reflection: Option<f64>,
}

impl FinishSpec {
    fn merge(&mut self, o: &FinishSpec) {
        macro_rules! take {
            ($($f:ident),*) => { $( if o.$f.is_some() { self.$f = o.$f; } )* };
        }
        take!(ambient, diffuse, specular, roughness, phong, phong_size, reflection);
    }
}

/// A texture: a pigment colour and a finish, unset parts default.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct TexSpec {
    pigment: Option<DVec3>,
    finish: FinishSpec,
}

impl TexSpec {
    fn is_empty(&self) -> bool {
        *self == TexSpec::default()
    }

    /// Our Blinn-Phong material for POV-Ray's finish: `specular` is a
    /// Blinn highlight of exponent 1/roughness (default 0.05), `phong` a
    /// Phong one of `phong_size` (default 40), about a Blinn exponent 4×
    /// as large. POV-Ray's defaults: black pigment, ambient 0.1, diffuse 0.6.
    fn material(&self) -> blobtree_trace::Material {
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

/// Parses POV-Ray SDL text into a validated scene; `file` names it in
/// errors.
pub fn parse_pov(text: &str, file: &str) -> Result<Scene, SceneError> {
    let located = |pos: lexer::Pos, message: String| SceneError::Parse {
        file: file.to_string(),
        line: pos.line,
        column: pos.column,
        message,
    };
    let toks = lexer::tokenize(text).map_err(|e| located(e.pos, e.message))?;
    let (scene, camera_pos) = parser::parse(toks).map_err(|e| located(e.pos, e.message))?;
    crate::validate::validate(&scene).map_err(|e| {
        let pos = if e.path.starts_with("camera") {
            camera_pos
        } else {
            lexer::Pos { line: 1, column: 1 }
        };
        located(pos, format!("{}: {}", e.path, e.message))
    })?;
    Ok(scene)
}

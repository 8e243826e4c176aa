//! What the POV-Ray importer's tests share: a scene's head (a
//! right-handed camera) and import, ok and err on a body.

#![allow(dead_code)]

use blobtree_field::{Node, Shape, ShapeLeaf};
use blobtree_scene::{parse_pov_with, PovImport, PovOptions, Scene, SceneError};

/// A right-handed camera: the tree is not mirrored.
pub const HEAD: &str =
    "#version 3.7;\ncamera { location <0, 0, -5> look_at <0, 0, 0> right -x*4/3 }\n";

pub fn import(body: &str, options: &PovOptions) -> Result<PovImport, SceneError> {
    parse_pov_with(&format!("{HEAD}{body}"), "t.pov", options)
}

pub fn ok(body: &str) -> Scene {
    import(body, &PovOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
        .scene
}

pub fn err(body: &str) -> String {
    match import(body, &PovOptions::default()) {
        Ok(_) => panic!("expected an error for {body}"),
        Err(e) => e.to_string(),
    }
}

/// The first message importing `body` gives (a warning, mostly).
pub fn first_message(body: &str) -> String {
    import(body, &PovOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
        .messages
        .first()
        .map(|m| m.message.clone())
        .unwrap_or_default()
}

/// The first pattern pigment among a scene's materials.
pub fn pattern_pigment(s: &Scene) -> &blobtree_trace::Pigment {
    s.materials
        .values()
        .find_map(|m| m.pigment.as_deref())
        .expect("a pattern pigment")
}

/// The sphere leaves of the tree, in order: (centre, radius).
pub fn spheres(s: &Scene) -> Vec<(glam::DVec3, f64)> {
    fn walk(n: &Node, out: &mut Vec<(glam::DVec3, f64)>) {
        match n {
            Node::Shape(ShapeLeaf {
                shape: Shape::Sphere { center, radius },
                ..
            }) => out.push((*center, *radius)),
            Node::Union { children }
            | Node::Intersection { children }
            | Node::Difference { children }
            | Node::Clip { children }
            | Node::Blend { children } => children.iter().for_each(|c| walk(c, out)),
            Node::Transform { child, .. } => walk(child, out),
            Node::Complement { child } => walk(child, out),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(&s.tree, &mut out);
    out
}

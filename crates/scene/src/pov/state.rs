//! What the parser carries from statement to statement (the scene so far,
//! its materials) and the modifiers every object takes: transforms,
//! textures, `inverse`.

use super::camera::CameraSpec;
use super::cursor::{Cursor, Result};
use super::lexer::Pos;
use super::texture::{finish_body, pigment_body, texture_body};
use super::transform::transform;
use super::values::TexSpec;
use blobtree_field::{Node, Transform};
use blobtree_trace::{Light, Material};
use glam::{DAffine3, DVec3};
use std::sync::Arc;
/// Threshold of the first blob: the scene's iso. Later blobs are rescaled.
pub(crate) struct State {
    pub iso: Option<f64>,
    pub materials: Vec<(String, Material)>,
    pub lights: Vec<Light>,
    pub background: DVec3,
    pub camera: Option<(CameraSpec, Pos)>,
    pub objects: Vec<Node>,
    /// Objects open around the one being read.
    pub depth: usize,
}

/// What follows an object's own arguments: transforms, texture, inverse.
#[derive(Default)]
pub(crate) struct Mods {
    pub transform: Option<DAffine3>,
    pub texture: TexSpec,
    pub texture_name: Option<String>,
    pub inverse: bool,
}

/// Parses an object modifier if the next token starts one.
pub(crate) fn modifier(c: &mut Cursor, m: &mut Mods) -> Result<bool> {
    match c.ident() {
        Some("translate" | "rotate" | "scale" | "matrix") => {
            let t = transform(c)?;
            m.transform = Some(t * m.transform.unwrap_or(DAffine3::IDENTITY));
        }
        Some("texture") => {
            c.next();
            let (t, n) = texture_body(c)?;
            m.texture = t;
            m.texture_name = n;
        }
        Some("pigment") => {
            c.next();
            m.texture.pigment = Some(pigment_body(c)?);
            m.texture_name = None;
        }
        Some("finish") => {
            c.next();
            let f = finish_body(c)?;
            m.texture.finish.merge(&f);
            m.texture_name = None;
        }
        Some("inverse") => {
            c.next();
            m.inverse = !m.inverse;
        }
        _ => return Ok(false),
    }
    Ok(true)
}

/// Applies the modifiers: texture to leaves without one, then inverse,
/// then the transform.
pub(crate) fn finish_object(s: &mut State, mut node: Node, mods: Mods) -> Node {
    if !mods.texture.is_empty() {
        let name = material_name(s, &mods.texture, mods.texture_name.as_deref());
        fill_material(&mut node, &name);
    }
    if mods.inverse {
        node = Node::Complement {
            child: Box::new(node),
        };
    }
    // A bare `object { Name }` keeps its identity transform: it shares.
    match mods.transform {
        Some(m) => transformed(node, &m),
        None => node,
    }
}

/// `node` under the map `m` (folded into an existing transform node).
pub(crate) fn transformed(mut node: Node, m: &DAffine3) -> Node {
    let (inner, child) = match &mut node {
        Node::Transform { transform, child } => (transform.to_affine(), child.clone()),
        _ => (DAffine3::IDENTITY, Arc::new(node)),
    };
    Node::Transform {
        transform: Transform::from_affine(&(*m * inner)),
        child,
    }
}

/// The name of a texture's material: its declared name, or a shared name
/// for equal anonymous textures.
pub(crate) fn material_name(s: &mut State, t: &TexSpec, declared: Option<&str>) -> String {
    let m = t.material();
    if let Some(n) = declared {
        if let Some((_, existing)) = s.materials.iter().find(|(k, _)| k == n) {
            if *existing == m {
                return n.to_string();
            }
        } else {
            s.materials.push((n.to_string(), m));
            return n.to_string();
        }
    }
    if let Some((k, _)) = s
        .materials
        .iter()
        .find(|(k, e)| *e == m && k.starts_with("texture"))
    {
        return k.clone();
    }
    let name = format!("texture{}", s.materials.len() + 1);
    s.materials.push((name.clone(), m));
    name
}

/// Gives `name` to every leaf that has no material yet.
fn fill_material(n: &mut Node, name: &str) {
    match n {
        Node::Primitive(p) => {
            if p.material.is_none() {
                p.material = Some(name.to_string());
            }
        }
        Node::Shape(l) => {
            if l.material.is_none() {
                l.material = Some(name.to_string());
            }
        }
        Node::Blend { children }
        | Node::Union { children }
        | Node::Intersection { children }
        | Node::Difference { children }
        | Node::SmoothUnion { children, .. } => {
            children.iter_mut().for_each(|c| fill_material(c, name))
        }
        Node::Complement { child } => fill_material(child, name),
        Node::Transform { child, .. } | Node::Warp { child, .. } => {
            fill_material(Arc::make_mut(child), name)
        }
    }
}

//! Questions about a declared object: `min_extent(object)` and
//! `max_extent(object)`, the corners of its bounding box as POV-Ray gives
//! them (its bounding box, not the tightest one: a blob's components'
//! reach, a difference's first part); and `inside(object, point)`, which
//! the compiled field answers.

use super::cursor::{Cursor, Result};
use super::values::{Declared, Val};
use blobtree_field::{Aabb, BlobTree, Field, Node};
use glam::DVec3;
use std::sync::Arc;

/// The box that holds the object's solid.
pub(crate) fn extent(n: &Node) -> Aabb {
    let all = |c: &[Node]| c.iter().fold(Aabb::EMPTY, |a, k| a.union(&extent(k)));
    match n {
        Node::Shape(l) => l.shape.bounds(),
        Node::Primitive(p) => p.support(),
        Node::Blend { children }
        | Node::Union { children }
        | Node::SmoothUnion { children, .. } => all(children),
        Node::Intersection { children } => children
            .iter()
            .fold(Aabb::INFINITE, |a, k| a.intersection(&extent(k))),
        Node::Difference { children } => children.first().map_or(Aabb::EMPTY, extent),
        Node::Complement { .. } => Aabb::INFINITE,
        Node::Transform { transform, child } => {
            let b = extent(child);
            if b.is_finite() && !b.is_empty() {
                b.transform(&transform.to_affine())
            } else {
                b
            }
        }
        // POV-Ray scenes make no warps; a RON one's child box is a guess.
        Node::Warp { child, .. } => extent(child),
    }
}

impl Cursor {
    /// `inside(name, point)`, after the name: 1 where the point is inside
    /// the declared object, else 0. Each object's field is compiled once
    /// (scenes ask in loops: biscuit.pov scatters 5000 points in a logo).
    pub(crate) fn inside_call(&mut self) -> Result<Val> {
        self.punct('(')?;
        let node = self.declared_object()?;
        self.punct(',')?;
        let at = self.pos();
        let p = self.vector()?;
        self.punct(')')?;
        let key = Arc::as_ptr(&node) as usize;
        let field = match self.fields.get(&key) {
            Some((_, f)) => f.clone(),
            None => {
                let tree = BlobTree {
                    root: node.as_ref().clone(),
                    iso: self.s.iso.unwrap_or(0.5),
                };
                let f = match Field::compile(&tree) {
                    Ok(f) => f,
                    Err(e) => return self.err(at, format!("`inside` cannot ask the object: {e}")),
                };
                // The entry keeps the object alive, so its address names it.
                self.fields.insert(key, (node, f.clone()));
                f
            }
        };
        let p = DVec3::new(p[0], p[1], p[2]);
        Ok(Val::Float(f64::from(u8::from(
            field.value(p) > field.iso(),
        ))))
    }

    /// A declared object's name (after `(`), resolved.
    fn declared_object(&mut self) -> Result<Arc<Node>> {
        let (o, opos) = self.raw_name("a declared object's name")?;
        match self.lookup(&o) {
            Some(Declared::Object(n)) => Ok(n.clone()),
            Some(d @ Declared::Unsupported { .. }) => {
                let d = d.clone();
                self.err(opos, super::objects::unsupported_use(self, &o, &d))
            }
            Some(d) => {
                let kind = d.kind();
                self.err(
                    opos,
                    format!("`{o}` is a declared {kind}, expected an object"),
                )
            }
            None => self.err(
                opos,
                format!("`{o}` is not declared: expected a declared object"),
            ),
        }
    }

    /// `min_extent(name)` (`min`) or `max_extent(name)`, after the name.
    pub(crate) fn extent_call(&mut self, min: bool) -> Result<Val> {
        self.punct('(')?;
        let b = extent(&*self.declared_object()?);
        self.punct(')')?;
        // POV-Ray's answer for an empty or unbounded box is its huge bound,
        // ±1e10 a side.
        let v = if min { b.min } else { b.max };
        let v = v.clamp(DVec3::splat(-1e10), DVec3::splat(1e10));
        Ok(Val::Vector(v.to_array().to_vec()))
    }
}

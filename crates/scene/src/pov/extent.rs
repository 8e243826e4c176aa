//! `min_extent(object)` and `max_extent(object)`: the corners of a declared
//! object's bounding box, as POV-Ray gives them (its bounding box, not the
//! tightest one: a blob's components' reach, a difference's first part).

use super::cursor::{Cursor, Result};
use super::values::{Declared, Val};
use blobtree_field::{Aabb, Node};
use glam::DVec3;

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
    /// `min_extent(name)` (`min`) or `max_extent(name)`, after the name.
    pub(crate) fn extent_call(&mut self, min: bool) -> Result<Val> {
        self.punct('(')?;
        let (o, opos) = self.raw_name("a declared object's name")?;
        let b = match self.lookup(&o) {
            Some(Declared::Object(n)) => extent(n),
            Some(d @ Declared::Unsupported { .. }) => {
                let d = d.clone();
                return self.err(opos, super::objects::unsupported_use(self, &o, &d));
            }
            Some(d) => {
                let kind = d.kind();
                return self.err(
                    opos,
                    format!("`{o}` is a declared {kind}, expected an object"),
                );
            }
            None => {
                return self.err(
                    opos,
                    format!("`{o}` is not declared: expected a declared object"),
                )
            }
        };
        self.punct(')')?;
        // POV-Ray's answer for an empty or unbounded box is its huge bound,
        // ±1e10 a side.
        let v = if min { b.min } else { b.max };
        let v = v.clamp(DVec3::splat(-1e10), DVec3::splat(1e10));
        Ok(Val::Vector(v.to_array().to_vec()))
    }
}

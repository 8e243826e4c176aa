//! Questions about a declared object: `min_extent(object)` and
//! `max_extent(object)`, the corners of its bounding box as POV-Ray gives
//! them (its bounding box, not the tightest one: a blob's components'
//! reach, a difference's first part); `inside(object, point)`, which
//! the compiled field answers; and `trace(object, start, direction [,
//! normal])`, which the tracer answers.

use super::cursor::{Cursor, Result};
use super::values::{Declared, Val};
use blobtree_field::{Aabb, BlobTree, Field, Node, Ray};
use blobtree_trace::Tracer;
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
        Node::Intersection { children } | Node::Clip { children } => children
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

    /// `trace(name, start, direction [, normal])`, after the name: the
    /// first point where the ray from `start` along `direction` crosses
    /// the object's surface, entering or leaving it, as POV-Ray's `trace`
    /// (a ray from inside meets the far side). The declared vector
    /// `normal` is set to the outward unit normal there. A ray that meets
    /// nothing gives ⟨0, 0, 0⟩ and a zero normal, as in POV-Ray. Each
    /// object's tracer is built once: scenes trace in loops (isocacti.pov
    /// drops 750 rocks and thousands of spines on isosurfaces).
    pub(crate) fn trace_call(&mut self) -> Result<Val> {
        self.punct('(')?;
        let at = self.pos();
        let node = self.declared_object()?;
        self.punct(',')?;
        let start = self.vector()?;
        self.punct(',')?;
        let dpos = self.pos();
        let dir = self.vector()?;
        if dir.length_squared() == 0.0 {
            return self.err(dpos, "`trace` needs a direction that is not zero");
        }
        let normal = if self.eat_punct(',') {
            let (name, npos) = self.raw_name("a declared vector's name")?;
            if self.lookup(&name).is_none() {
                return self.err(
                    npos,
                    format!(
                        "`{name}` is not declared: `trace` sets a declared vector to the normal"
                    ),
                );
            }
            Some(name)
        } else {
            None
        };
        self.punct(')')?;
        let key = Arc::as_ptr(&node) as usize;
        let tracer = match self.tracers.get(&key) {
            Some((_, t)) => t.clone(),
            None => {
                let tree = BlobTree {
                    root: node.as_ref().clone(),
                    iso: self.s.iso.unwrap_or(0.5),
                };
                let t = match Tracer::new(&tree) {
                    Ok(t) => Arc::new(t),
                    Err(e) => return self.err(at, format!("`trace` cannot ask the object: {e}")),
                };
                // The entry keeps the object alive, so its address names it.
                self.tracers.insert(key, (node, t.clone()));
                t
            }
        };
        let ray = Ray { origin: start, dir };
        let (point, n) = match tracer.next_crossing(&ray, 0.0, f64::INFINITY) {
            Some(h) => (ray.at(h.t), h.normal),
            None => (DVec3::ZERO, DVec3::ZERO),
        };
        if let Some(name) = normal {
            self.declare(
                name,
                Declared::Value(Val::Vector(n.to_array().to_vec())),
                false,
            );
        }
        Ok(Val::Vector(point.to_array().to_vec()))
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

//! The naive evaluator: a direct recursive walk of the tree. It is the
//! reference the compiled field is tested against, not a fast path.

use crate::ops;
use crate::{Aabb, BlobTree, Interval, Node};
use glam::DVec3;

/// Evaluates a [`BlobTree`] by walking it. Slow and obviously right.
#[derive(Clone, Debug)]
pub struct Reference<'a> {
    tree: &'a BlobTree,
}

impl<'a> Reference<'a> {
    /// Wraps a tree (which should have passed validation).
    pub fn new(tree: &'a BlobTree) -> Self {
        Reference { tree }
    }

    /// The iso value.
    pub fn iso(&self) -> f64 {
        self.tree.iso
    }

    /// Field value at `x`.
    pub fn value(&self, x: DVec3) -> f64 {
        value(&self.tree.root, x, self.tree.iso)
    }

    /// Gradient by central differences of [`Reference::value`].
    pub fn gradient(&self, x: DVec3) -> DVec3 {
        let h = 1e-6;
        let d = |e: DVec3| (self.value(x + e * h) - self.value(x - e * h)) / (2.0 * h);
        DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z))
    }

    /// Conservative bound over a box, by recursive interval arithmetic.
    pub fn bound(&self, b: &Aabb) -> Interval {
        bound(&self.tree.root, b, self.tree.iso)
    }
}

fn value(n: &Node, x: DVec3, iso: f64) -> f64 {
    match n {
        Node::Primitive(p) => p.value(x),
        Node::Shape(s) => s.value(x, iso),
        Node::Blend { children } => children.iter().fold(0.0, |s, c| s + value(c, x, iso)),
        Node::Union { children } => ops::fold_max(children.iter().map(|c| value(c, x, iso))),
        Node::Intersection { children } | Node::Clip { children } => {
            ops::fold_min(children.iter().map(|c| value(c, x, iso)))
        }
        Node::Difference { children } => {
            ops::fold_difference(children.iter().map(|c| value(c, x, iso)), iso)
        }
        Node::SmoothUnion { n, children } => {
            ops::smooth_union(children.iter().map(|c| value(c, x, iso)), *n)
        }
        Node::Transform { transform, child } => {
            let inv = transform.to_affine().inverse();
            value(child, inv.transform_point3(x), iso)
        }
        Node::Warp { warp, child } => value(child, warp.inverse(x), iso),
        Node::Complement { child } => 2.0 * iso - value(child, x, iso),
    }
}

fn bound(n: &Node, b: &Aabb, iso: f64) -> Interval {
    match n {
        Node::Primitive(p) => p.bound(b),
        Node::Shape(s) => s.bound(b, iso),
        Node::Blend { children } => children
            .iter()
            .fold(Interval::point(0.0), |s, c| s + bound(c, b, iso)),
        Node::Union { children } => ops::bound_max(children.iter().map(|c| bound(c, b, iso))),
        Node::Intersection { children } | Node::Clip { children } => {
            ops::bound_min(children.iter().map(|c| bound(c, b, iso)))
        }
        Node::Difference { children } => {
            ops::bound_difference(children.iter().map(|c| bound(c, b, iso)), iso)
        }
        Node::SmoothUnion { n, children } => {
            ops::bound_smooth_union(children.iter().map(|c| bound(c, b, iso)), *n)
        }
        Node::Transform { transform, child } => {
            let inv = transform.to_affine().inverse();
            bound(child, &b.transform(&inv), iso)
        }
        Node::Warp { warp, child } => bound(child, &warp.inverse_box(b), iso),
        Node::Complement { child } => bound(child, b, iso).sub_from(2.0 * iso),
    }
}

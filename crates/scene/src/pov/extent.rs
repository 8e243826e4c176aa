//! `min_extent(object)` and `max_extent(object)`: the corners of a declared
//! object's bounding box, as POV-Ray gives them (its bounding box, not the
//! tightest one: a blob's components' reach, a difference's first part).

use blobtree_field::{Aabb, Node};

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

//! A read-only view of a compiled field's nodes, for crates that build
//! their own structure over the model: the tracer walks the compiled
//! `Field` (one compiler) and takes its robust pieces as subfields
//! ([`Field::at`]) that share the tape instead of compiling a subtree again.

use crate::compile::{Item, Nary, Op};
use crate::{Aabb, Field, Primitive, ShapeLeaf, Warp};
use glam::DAffine3;

/// A node of a compiled [`Field`]. Shared subtrees (instancing) compile to
/// one node, so a node's id is also the key for sharing what is built on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub(crate) u32);

/// How an n-ary node combines its children's values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// The sum of the children (a blend).
    Blend,
    /// Their maximum.
    Union,
    /// Their minimum.
    Intersection,
    /// Their minimum, of which a tracer draws the first child's surface
    /// only ([`crate::Node::Clip`]).
    Clip,
    /// The first child with the others removed.
    Difference,
    /// Ricci's smooth union with this exponent.
    SmoothUnion(f64),
}

/// A child of an n-ary node.
#[derive(Clone, Copy, Debug)]
pub enum Child<'a> {
    /// A skeletal primitive, compiled inline.
    Primitive(&'a Primitive),
    /// Another node.
    Node(NodeId),
}

/// What one compiled node is.
#[derive(Clone, Debug)]
pub enum NodeView<'a> {
    /// The same value everywhere. A complement compiles to the difference
    /// of its child from the constant `f64::MAX` (inside everywhere).
    Constant(f64),
    /// An analytic shape, a mesh, a function or a user's leaf.
    Shape(&'a ShapeLeaf),
    /// Children combined by a rule, in order.
    Combine {
        /// The combining rule.
        rule: Rule,
        /// The children.
        children: Vec<Child<'a>>,
    },
    /// The child moved: `fwd` maps child space to this node's space.
    Transform {
        /// Child space to parent space.
        fwd: DAffine3,
        /// Parent space to child space (the very bits the field uses).
        inv: DAffine3,
        /// The moved node.
        child: NodeId,
    },
    /// The child warped.
    Warp {
        /// The warp.
        warp: &'a Warp,
        /// The warped node.
        child: NodeId,
    },
}

impl Field {
    /// The node this field evaluates.
    pub fn root(&self) -> NodeId {
        NodeId(self.root)
    }

    /// What node `id` is. Ids come from [`Field::root`] and from the
    /// children of earlier views of the same field.
    pub fn node(&self, id: NodeId) -> NodeView<'_> {
        let t = &self.tape;
        match &t.nodes[id.0 as usize].op {
            Op::Const(c) => NodeView::Constant(*c),
            Op::Shape(s) => NodeView::Shape(&t.shapes[*s as usize]),
            Op::Nary {
                kind, start, end, ..
            } => NodeView::Combine {
                rule: match *kind {
                    Nary::Blend => Rule::Blend,
                    Nary::Union => Rule::Union,
                    Nary::Intersection => Rule::Intersection,
                    Nary::Clip => Rule::Clip,
                    Nary::Difference => Rule::Difference,
                    Nary::SmoothUnion(n) => Rule::SmoothUnion(n),
                },
                children: t.items[*start as usize..*end as usize]
                    .iter()
                    .map(|it| match *it {
                        Item::Prim(i) => Child::Primitive(&t.prims[i as usize]),
                        Item::Node(n) => Child::Node(NodeId(n)),
                    })
                    .collect(),
            },
            Op::Transform {
                fwd, inv, child, ..
            } => NodeView::Transform {
                fwd: *fwd,
                inv: *inv,
                child: NodeId(*child),
            },
            Op::Warp { warp, child } => NodeView::Warp {
                warp,
                child: NodeId(*child),
            },
        }
    }

    /// A box outside of which node `id`'s value is a known constant.
    pub fn support_of(&self, id: NodeId) -> Aabb {
        self.tape.nodes[id.0 as usize].support
    }

    /// Calls `f` with the material name of every primitive and shape
    /// (each compiled leaf once).
    pub fn for_each_material(&self, f: &mut dyn FnMut(Option<&str>)) {
        let t = &self.tape;
        self.reachable(self.root, &mut |n| match n.op {
            Op::Shape(s) => f(t.shapes[s as usize].material.as_deref()),
            Op::Nary { start, end, .. } => {
                for it in &t.items[start as usize..end as usize] {
                    if let Item::Prim(i) = it {
                        f(t.prims[*i as usize].material.as_deref());
                    }
                }
            }
            _ => {}
        });
    }
}

#[cfg(test)]
mod tests {
    use crate::{BlobTree, Field, Node, Primitive, Transform};
    use glam::DVec3;
    use std::sync::Arc;

    use super::{Child, NodeView, Rule};

    #[test]
    fn a_view_names_the_compiled_nodes_and_a_subfield_is_its_node() {
        let ball = Arc::new(Node::Primitive(Primitive::point(DVec3::ZERO, 2.0)));
        let moved = |x: f64| Node::Transform {
            transform: Transform::translate(DVec3::new(x, 0.0, 0.0)),
            child: ball.clone(),
        };
        let tree = BlobTree {
            root: Node::Union {
                children: vec![moved(-3.0), moved(3.0)],
            },
            iso: 0.5,
        };
        let f = Field::compile(&tree).unwrap();
        let NodeView::Combine { rule, children } = f.node(f.root()) else {
            panic!("a union compiles to an n-ary node")
        };
        assert_eq!(rule, Rule::Union);
        let kids: Vec<_> = children
            .iter()
            .map(|c| {
                match (
                    c,
                    f.node(match c {
                        Child::Node(n) => *n,
                        Child::Primitive(_) => panic!("transforms are nodes"),
                    }),
                ) {
                    (_, NodeView::Transform { fwd, child, .. }) => (fwd.translation.x, child),
                    _ => panic!("each child is a transform"),
                }
            })
            .collect();
        // The instanced ball compiles once: both transforms share it.
        assert_eq!(kids[0].1, kids[1].1);
        assert_eq!(kids[0].0, -3.0);
        let NodeView::Combine { rule, children } = f.node(kids[0].1) else {
            panic!("a lone primitive is a blend of one")
        };
        assert_eq!(rule, Rule::Blend);
        assert!(matches!(children[..], [Child::Primitive(p)] if p.radius == 2.0));
        // The subfield of the moved ball is that ball, from the same tape.
        let sub = f.at(children_id(&f));
        let p = DVec3::new(-2.5, 0.3, 0.0);
        assert_eq!(sub.value(p), f.value(p));
        assert_eq!(sub.value(DVec3::new(3.0, 0.0, 0.0)), 0.0);
        // Its feature is its own primitive's support, 4 wide (padded).
        assert!((sub.feature_size() - 4.0).abs() < 1e-6);
        assert_eq!(sub.primitive_count(), 1);
        assert!(sub.support().max.x < 0.0);
    }

    /// The first child of the root (the ball moved to -3).
    fn children_id(f: &Field) -> super::NodeId {
        match f.node(f.root()) {
            NodeView::Combine { children, .. } => match children[0] {
                Child::Node(n) => n,
                Child::Primitive(_) => unreachable!(),
            },
            _ => unreachable!(),
        }
    }
}

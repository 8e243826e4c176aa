//! The authoring form of a BlobTree: plain, serde-able data.

use crate::{Potential, ShapeLeaf, Skeleton, Warp};
use glam::{DAffine3, DMat3, DQuat, DVec3, EulerRot};
use std::collections::BTreeMap;
use std::sync::Arc;

/// Deepest nesting of nodes accepted (the root is at depth 1). Keeps every
/// recursive walk of a tree far from the stack's limit.
pub const MAX_DEPTH: usize = 64;

/// A skeletal primitive: field `strength · p(d(x) / radius)`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Primitive {
    /// The skeleton whose distance drives the field.
    pub skeleton: Skeleton,
    /// The falloff function.
    pub potential: Potential,
    /// Radius of influence R (> 0).
    pub radius: f64,
    /// Strength; negative strengths remove material.
    #[cfg_attr(feature = "serde", serde(default = "one"))]
    pub strength: f64,
    /// Name of the primitive's material, if any.
    #[cfg_attr(feature = "serde", serde(default))]
    pub material: Option<String>,
}

#[cfg(feature = "serde")]
fn one() -> f64 {
    1.0
}

/// An affine transform given as scale, then rotation (degrees about x, then
/// y, then z), then translation; or as a full 3×4 row-major `matrix`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Transform {
    /// Translation.
    pub translate: DVec3,
    /// Rotation in degrees about x, then y, then z.
    pub rotate: DVec3,
    /// Per-axis scale.
    pub scale: DVec3,
    /// A full affine matrix, rows of (m00 m01 m02 t0); excludes the others.
    pub matrix: Option<[f64; 12]>,
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            translate: DVec3::ZERO,
            rotate: DVec3::ZERO,
            scale: DVec3::ONE,
            matrix: None,
        }
    }
}

impl Transform {
    /// A pure translation.
    pub fn translate(t: DVec3) -> Self {
        Transform {
            translate: t,
            ..Default::default()
        }
    }

    /// A transform given by its affine map (as a `matrix`).
    pub fn from_affine(a: &DAffine3) -> Self {
        let r = |i: usize| a.matrix3.row(i);
        let t = a.translation;
        Transform {
            matrix: Some([
                r(0).x,
                r(0).y,
                r(0).z,
                t.x,
                r(1).x,
                r(1).y,
                r(1).z,
                t.y,
                r(2).x,
                r(2).y,
                r(2).z,
                t.z,
            ]),
            ..Default::default()
        }
    }

    /// The map from child space to parent space.
    pub fn to_affine(&self) -> DAffine3 {
        if let Some(m) = self.matrix {
            return DAffine3 {
                matrix3: DMat3::from_cols(
                    DVec3::new(m[0], m[4], m[8]),
                    DVec3::new(m[1], m[5], m[9]),
                    DVec3::new(m[2], m[6], m[10]),
                ),
                translation: DVec3::new(m[3], m[7], m[11]),
            };
        }
        let r = self.rotate * (std::f64::consts::PI / 180.0);
        DAffine3::from_scale_rotation_translation(
            self.scale,
            DQuat::from_euler(EulerRot::ZYX, r.z, r.y, r.x),
            self.translate,
        )
    }
}

/// A node of the BlobTree. The surface is `F(x) = iso`, inside where `F > iso`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub enum Node {
    /// A skeletal primitive (leaf).
    Primitive(Primitive),
    /// An analytic shape (leaf): field `iso − clamp(sd, −w, w)`.
    Shape(ShapeLeaf),
    /// Sum of the children's fields: the classic metaball blend.
    Blend {
        /// Blended children.
        children: Vec<Node>,
    },
    /// Max of the children's fields.
    Union {
        /// United children.
        children: Vec<Node>,
    },
    /// Min of the children's fields.
    Intersection {
        /// Intersected children.
        children: Vec<Node>,
    },
    /// The first child cut to the others, as POV-Ray's `clipped_by`: as a
    /// field it is their intersection (the solid that meshing, CSG and
    /// inside tests see), but a tracer draws only the first child's own
    /// surface where it lies inside all the others, open, with no caps.
    /// With no others, the whole surface is drawn open: a sheet that
    /// hides nothing behind or inside it.
    Clip {
        /// The object, then the solids that clip it.
        children: Vec<Node>,
    },
    /// The first child minus the others: `min(F₀, 2·iso − Fᵢ …)`.
    Difference {
        /// The first child, then the parts removed from it.
        children: Vec<Node>,
    },
    /// Ricci's smooth union `(Σ max(Fᵢ, 0)ⁿ)^(1/n)`, n ≥ 1 (n → ∞ is max).
    SmoothUnion {
        /// Blend exponent n ≥ 1.
        n: f64,
        /// Smoothly united children.
        children: Vec<Node>,
    },
    /// The complement of a child: `2·iso − F`, inside where it is outside
    /// (POV-Ray's `inverse`).
    Complement {
        /// The complemented subtree.
        child: Box<Node>,
    },
    /// An affine transform of a child; `Arc` lets many transforms share one
    /// child (instancing).
    Transform {
        /// Child space to parent space.
        transform: Transform,
        /// The transformed subtree.
        child: Arc<Node>,
    },
    /// A global deformation of a child.
    Warp {
        /// The deformation.
        warp: Warp,
        /// The deformed subtree.
        child: Arc<Node>,
    },
}

impl Node {
    /// A short name of the node kind, for reports.
    pub fn kind(&self) -> &'static str {
        match self {
            Node::Primitive(_) => "primitive",
            Node::Shape(_) => "shape",
            Node::Blend { .. } => "blend",
            Node::Union { .. } => "union",
            Node::Intersection { .. } => "intersection",
            Node::Clip { .. } => "clip",
            Node::Difference { .. } => "difference",
            Node::SmoothUnion { .. } => "smooth-union",
            Node::Complement { .. } => "complement",
            Node::Transform { .. } => "transform",
            Node::Warp { .. } => "warp",
        }
    }

    /// Nesting depth (a leaf is 1), counted without recursion up to
    /// [`MAX_DEPTH`] + 1 and no further: enough to refuse a tree built in
    /// code too deep for the recursive passes (serde, `Clone`).
    pub fn depth(&self) -> usize {
        let mut stack = vec![(self, 1usize)];
        let mut max = 0;
        while let Some((n, d)) = stack.pop() {
            max = max.max(d);
            if d <= MAX_DEPTH {
                stack.extend(n.children().into_iter().map(|c| (c, d + 1)));
            }
        }
        max
    }

    /// The children of an inner node (empty for a primitive).
    pub fn children(&self) -> Vec<&Node> {
        match self {
            Node::Primitive(_) | Node::Shape(_) => vec![],
            Node::Blend { children }
            | Node::Union { children }
            | Node::Intersection { children }
            | Node::Clip { children }
            | Node::Difference { children }
            | Node::SmoothUnion { children, .. } => children.iter().collect(),
            Node::Transform { child, .. } | Node::Warp { child, .. } => vec![child.as_ref()],
            Node::Complement { child } => vec![child.as_ref()],
        }
    }
}

/// A whole model: the root node and the iso value of its surface.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct BlobTree {
    /// The root node.
    pub root: Node,
    /// The iso value: the surface is `F = iso`.
    pub iso: f64,
}

/// Counts over a tree, for reports. Shared subtrees count once per use.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TreeStats {
    /// Primitives by skeleton kind.
    pub skeletons: BTreeMap<&'static str, usize>,
    /// Primitives by potential kind.
    pub potentials: BTreeMap<&'static str, usize>,
    /// Shapes by kind.
    pub shapes: BTreeMap<&'static str, usize>,
    /// Inner nodes by kind.
    pub nodes: BTreeMap<&'static str, usize>,
    /// Deepest nesting (a lone primitive has depth 1).
    pub depth: usize,
    /// Subtrees used by more than one transform or warp (instanced).
    pub shared_subtrees: usize,
}

impl BlobTree {
    /// Counts by kind and the depth of the tree.
    pub fn stats(&self) -> TreeStats {
        let mut s = TreeStats::default();
        let mut seen = std::collections::HashMap::new();
        walk(&self.root, 1, &mut s, &mut seen);
        s.shared_subtrees = seen.values().filter(|&&uses| uses > 1).count();
        s
    }
}

fn walk(
    n: &Node,
    depth: usize,
    s: &mut TreeStats,
    seen: &mut std::collections::HashMap<*const Node, usize>,
) {
    s.depth = s.depth.max(depth);
    if depth > MAX_DEPTH {
        return;
    }
    match n {
        Node::Primitive(p) => {
            *s.skeletons.entry(p.skeleton.kind()).or_default() += 1;
            *s.potentials.entry(p.potential.kind()).or_default() += 1;
        }
        Node::Shape(l) => *s.shapes.entry(l.shape.kind()).or_default() += 1,
        _ => *s.nodes.entry(n.kind()).or_default() += 1,
    }
    if let Node::Transform { child, .. } | Node::Warp { child, .. } = n {
        *seen.entry(Arc::as_ptr(child)).or_default() += 1;
    }
    for c in n.children() {
        walk(c, depth + 1, s, seen);
    }
}

/// Drops a tree of any depth without recursion: the default drop glue
/// recurses once per level, and a tree built in code a million levels deep
/// would overflow the stack. Children move onto a heap stack first; a
/// shared (`Arc`) child is only taken apart by its last owner.
impl Drop for Node {
    fn drop(&mut self) {
        if !has_grandchildren(self) {
            return;
        }
        let mut stack = Vec::new();
        take_children(self, &mut stack);
        while let Some(mut n) = stack.pop() {
            take_children(&mut n, &mut stack);
        }
    }
}

/// A node that owns nothing, left where a child was taken.
const EMPTY: Node = Node::Blend {
    children: Vec::new(),
};

fn has_children(n: &Node) -> bool {
    match n {
        Node::Primitive(_) | Node::Shape(_) => false,
        Node::Blend { children }
        | Node::Union { children }
        | Node::Intersection { children }
        | Node::Clip { children }
        | Node::Difference { children }
        | Node::SmoothUnion { children, .. } => !children.is_empty(),
        Node::Complement { .. } | Node::Transform { .. } | Node::Warp { .. } => true,
    }
}

/// Whether dropping `n` the usual way could go more than two levels deep.
fn has_grandchildren(n: &Node) -> bool {
    match n {
        Node::Primitive(_) | Node::Shape(_) => false,
        Node::Blend { children }
        | Node::Union { children }
        | Node::Intersection { children }
        | Node::Clip { children }
        | Node::Difference { children }
        | Node::SmoothUnion { children, .. } => children.iter().any(has_children),
        Node::Complement { child } => has_children(child),
        Node::Transform { child, .. } | Node::Warp { child, .. } => has_children(child),
    }
}

fn take_children(n: &mut Node, out: &mut Vec<Node>) {
    match n {
        Node::Primitive(_) | Node::Shape(_) => {}
        Node::Blend { children }
        | Node::Union { children }
        | Node::Intersection { children }
        | Node::Clip { children }
        | Node::Difference { children }
        | Node::SmoothUnion { children, .. } => out.append(children),
        Node::Complement { child } => out.push(std::mem::replace(&mut **child, EMPTY)),
        Node::Transform { child, .. } | Node::Warp { child, .. } => {
            if let Some(c) = Arc::get_mut(child) {
                out.push(std::mem::replace(c, EMPTY));
            }
        }
    }
}

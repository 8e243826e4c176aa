//! Tree -> tape: flattens the tree into arrays of nodes, items and
//! primitives. Shared subtrees (the same `Arc`) compile once, so instancing
//! costs memory per distinct model, not per instance.

use crate::bvh::ItemBvh;
use crate::view::NodeId;
use crate::{ops, Aabb, BlobTree, ModelError, Node, Primitive, ShapeLeaf, Warp};
use glam::{DAffine3, DMat3};
use std::collections::HashMap;
use std::sync::Arc;

/// Why a tree could not be compiled.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompileError {
    /// The tree failed semantic validation.
    #[error(transparent)]
    Invalid(#[from] ModelError),
}

/// An entry of an n-ary node: a primitive or another node.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Item {
    Prim(u32),
    Node(u32),
}

/// The combining rule of an n-ary node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Nary {
    Blend,
    Union,
    Intersection,
    /// An intersection whose first child's surface alone is drawn.
    Clip,
    Difference,
    SmoothUnion(f64),
}

// Transforms carry their matrices inline: nodes are few, and the hot path
// avoids a pointer chase.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub(crate) enum Op {
    Const(f64),
    /// An analytic shape: index into `Tape::shapes`.
    Shape(u32),
    Nary {
        kind: Nary,
        start: u32,
        end: u32,
        bvh: Option<u32>,
    },
    Transform {
        /// Child space to parent space.
        fwd: DAffine3,
        /// Parent space to child space.
        inv: DAffine3,
        /// Transpose of `inv`'s linear part: maps child gradients to parent.
        grad: DMat3,
        child: u32,
    },
    Warp {
        warp: Warp,
        child: u32,
    },
}

#[derive(Clone, Debug)]
pub(crate) struct CNode {
    pub op: Op,
    /// Outside this box the node's value is exactly `outside`.
    pub support: Aabb,
    pub outside: f64,
}

/// The compiled form: flat arrays, children before parents.
#[derive(Clone, Default)]
pub(crate) struct Tape {
    pub nodes: Vec<CNode>,
    pub items: Vec<Item>,
    pub prims: Vec<Primitive>,
    pub prim_support: Vec<Aabb>,
    pub shapes: Vec<ShapeLeaf>,
    /// Each shape's clamp width ([`ShapeLeaf::clamp_width`]), derived once
    /// from its bounds instead of at every point.
    pub shape_w: Vec<f64>,
    pub bvhs: Vec<ItemBvh>,
    pub root: u32,
    pub iso: f64,
    /// The median extent of the primitives' supports (see
    /// [`Field::feature_size`]).
    pub feature: f64,
}

impl Tape {
    /// Sets the root and the feature size once the tape is complete.
    pub fn finish(&mut self, root: u32) {
        self.root = root;
        self.feature = feature_size(self.prim_support.iter(), self.nodes[root as usize].support);
    }
}

/// The median extent of the finite primitive supports; the extent of the
/// node's `support` when there are none (infinite when that is unbounded).
fn feature_size<'a>(prims: impl Iterator<Item = &'a Aabb>, support: Aabb) -> f64 {
    let mut ext: Vec<f64> = prims
        .filter(|b| b.is_finite() && !b.is_empty())
        .map(|b| b.size().max_element())
        .collect();
    if ext.is_empty() {
        if support.is_finite() && !support.is_empty() {
            support.size().max_element()
        } else {
            f64::INFINITY
        }
    } else {
        let mid = ext.len() / 2;
        *ext.select_nth_unstable_by(mid, f64::total_cmp).1
    }
}

/// A compiled BlobTree: immutable, `Send + Sync`, cheap to clone.
///
/// ```
/// use blobtree_field::{BlobTree, Field, Node, Potential, Primitive, Skeleton};
/// use glam::DVec3;
/// let tree = BlobTree {
///     root: Node::Primitive(Primitive {
///         skeleton: Skeleton::Point { center: DVec3::ZERO },
///         potential: Potential::Quartic,
///         radius: 2.0,
///         strength: 1.0,
///         material: None,
///     }),
///     iso: 0.5,
/// };
/// let f = Field::compile(&tree)?;
/// assert_eq!(f.value(DVec3::new(1.0, 0.0, 0.0)), 0.75 * 0.75);
/// # Ok::<(), blobtree_field::CompileError>(())
/// ```
#[derive(Clone)]
pub struct Field {
    pub(crate) tape: Arc<Tape>,
    /// The node this field is: the tape's root, or a subtree's node
    /// ([`Field::at`]), whose field shares the tape.
    pub(crate) root: u32,
    /// See [`Field::feature_size`]: the tape's, or the subtree's.
    feature: f64,
    /// The primitives and nodes reachable from `root`.
    counts: (usize, usize),
}

impl std::fmt::Debug for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Field")
            .field("nodes", &self.counts.1)
            .field("primitives", &self.counts.0)
            .field("iso", &self.tape.iso)
            .finish()
    }
}

impl Field {
    /// Validates and compiles a tree.
    pub fn compile(tree: &BlobTree) -> Result<Field, CompileError> {
        tree.validate_at("tree")?;
        let mut b = Builder::new(tree.iso);
        let root = b.node(&tree.root);
        b.tape.finish(root);
        Ok(Field::whole(b.tape))
    }

    /// The field of a finished tape's root.
    pub(crate) fn whole(tape: Tape) -> Field {
        Field {
            root: tape.root,
            feature: tape.feature,
            counts: (tape.prims.len(), tape.nodes.len()),
            tape: Arc::new(tape),
        }
    }

    /// The field of one of this field's nodes: the same tape (nothing is
    /// compiled again), evaluated from `id`. The tracer's robust pieces
    /// are such subfields.
    pub fn at(&self, id: NodeId) -> Field {
        let mut ext = Vec::new();
        let mut nodes = 0;
        self.reachable(id.0, &mut |n| {
            nodes += 1;
            if let Op::Nary { start, end, .. } = n.op {
                for it in &self.tape.items[start as usize..end as usize] {
                    if let Item::Prim(i) = it {
                        ext.push(self.tape.prim_support[*i as usize]);
                    }
                }
            }
        });
        Field {
            tape: self.tape.clone(),
            root: id.0,
            feature: feature_size(ext.iter(), self.tape.nodes[id.0 as usize].support),
            counts: (ext.len(), nodes),
        }
    }

    /// Calls `f` once with every node reachable from `id`.
    pub(crate) fn reachable(&self, id: u32, f: &mut dyn FnMut(&CNode)) {
        let t = &self.tape;
        let mut seen = vec![false; t.nodes.len()];
        let mut stack = vec![id];
        while let Some(i) = stack.pop() {
            if std::mem::replace(&mut seen[i as usize], true) {
                continue;
            }
            let n = &t.nodes[i as usize];
            f(n);
            match n.op {
                Op::Const(_) | Op::Shape(_) => {}
                Op::Nary { start, end, .. } => stack.extend(
                    t.items[start as usize..end as usize]
                        .iter()
                        .filter_map(|it| match it {
                            Item::Node(c) => Some(*c),
                            Item::Prim(_) => None,
                        }),
                ),
                Op::Transform { child, .. } | Op::Warp { child, .. } => stack.push(child),
            }
        }
    }

    /// Whether the surface may have sharp creases or corners: the tree
    /// holds an analytic shape (clip boxes and CSG of shapes make edges) or
    /// a union, intersection or difference of several children. Sums,
    /// smooth unions and warps of smooth fields stay smooth.
    pub fn has_creases(&self) -> bool {
        let mut any = false;
        self.reachable(self.root, &mut |n| {
            any |= match n.op {
                Op::Shape(_) => true,
                Op::Nary {
                    kind: Nary::Union | Nary::Intersection | Nary::Clip | Nary::Difference,
                    start,
                    end,
                    ..
                } => end - start >= 2,
                _ => false,
            }
        });
        any
    }

    /// The iso value of the surface.
    pub fn iso(&self) -> f64 {
        self.tape.iso
    }

    /// Number of distinct compiled primitives.
    pub fn primitive_count(&self) -> usize {
        self.counts.0
    }

    /// The work of one point evaluation, in steps: the nodes and
    /// primitives reachable from the root and the instructions of their
    /// function leaves' tapes. A pruned view ([`Field::prune`]) whose box
    /// decides a function's branches takes fewer: callers compare the two
    /// to tell whether a view pays.
    pub fn work(&self) -> usize {
        let t = &self.tape;
        let mut steps = self.counts.0;
        self.reachable(self.root, &mut |n| {
            steps += 1;
            if let Op::Shape(s) = n.op {
                if let crate::Shape::Function(f) = &t.shapes[s as usize].shape {
                    steps += crate::shape::tape(f).len();
                }
            }
        });
        steps
    }

    /// Number of compiled nodes.
    pub fn node_count(&self) -> usize {
        self.counts.1
    }

    /// A box outside of which the field is the constant [`Field::outside`].
    pub fn support(&self) -> Aabb {
        self.tape.nodes[self.root as usize].support
    }

    /// The size of the model's features: the median extent of its
    /// primitives' supports (the whole support when it has none; infinite
    /// when that is unbounded). Robust ray walks start from pieces this long.
    pub fn feature_size(&self) -> f64 {
        self.feature
    }

    /// The field's value outside [`Field::support`].
    pub fn outside(&self) -> f64 {
        self.tape.nodes[self.root as usize].outside
    }

    /// `Some(c)` when the field is the constant `c` everywhere.
    pub fn as_constant(&self) -> Option<f64> {
        match self.tape.nodes[self.root as usize].op {
            Op::Const(c) => Some(c),
            _ => None,
        }
    }
}

pub(crate) struct Builder {
    pub tape: Tape,
    memo: HashMap<*const Node, u32>,
}

impl Builder {
    pub fn new(iso: f64) -> Self {
        Builder {
            tape: Tape {
                iso,
                ..Default::default()
            },
            memo: HashMap::new(),
        }
    }

    fn item(&mut self, n: &Node) -> Item {
        match n {
            Node::Primitive(p) => self.prim(p.clone(), None),
            _ => Item::Node(self.node(n)),
        }
    }

    pub fn prim(&mut self, p: Primitive, support: Option<Aabb>) -> Item {
        let s = support.unwrap_or_else(|| p.support());
        self.tape.prims.push(p);
        self.tape.prim_support.push(s);
        Item::Prim(self.tape.prims.len() as u32 - 1)
    }

    fn shared(&mut self, child: &Arc<Node>) -> u32 {
        let key = Arc::as_ptr(child);
        if let Some(&id) = self.memo.get(&key) {
            return id;
        }
        let id = match child.as_ref() {
            Node::Primitive(_) => {
                let it = self.item(child);
                self.nary(Nary::Blend, vec![it])
            }
            n => self.node(n),
        };
        self.memo.insert(key, id);
        id
    }

    fn node(&mut self, n: &Node) -> u32 {
        let nary = |b: &mut Builder, kind, children: &Vec<Node>| {
            let items = children.iter().map(|c| b.item(c)).collect();
            b.nary(kind, items)
        };
        match n {
            Node::Primitive(_) => {
                let it = self.item(n);
                self.nary(Nary::Blend, vec![it])
            }
            Node::Shape(s) => self.shape(s.clone()),
            Node::Blend { children } => nary(self, Nary::Blend, children),
            Node::Union { children } => nary(self, Nary::Union, children),
            Node::Intersection { children } => nary(self, Nary::Intersection, children),
            Node::Clip { children } => nary(self, Nary::Clip, children),
            Node::Difference { children } => nary(self, Nary::Difference, children),
            Node::SmoothUnion { n, children } => nary(self, Nary::SmoothUnion(*n), children),
            Node::Transform { transform, child } => {
                let c = self.shared(child);
                let fwd = transform.to_affine();
                self.transform(fwd, fwd.inverse(), c)
            }
            Node::Warp { warp, child } => {
                let c = self.shared(child);
                self.warp(*warp, c)
            }
            Node::Complement { child } => {
                // min(+max, 2·iso − F) = 2·iso − F: a difference from everything.
                let all = self.constant(f64::MAX);
                let it = self.item(child);
                self.nary(Nary::Difference, vec![Item::Node(all), it])
            }
        }
    }

    pub fn push(&mut self, node: CNode) -> u32 {
        self.tape.nodes.push(node);
        self.tape.nodes.len() as u32 - 1
    }

    pub fn constant(&mut self, c: f64) -> u32 {
        self.push(CNode {
            op: Op::Const(c),
            support: Aabb::EMPTY,
            outside: c,
        })
    }

    pub fn shape(&mut self, s: ShapeLeaf) -> u32 {
        let support = s.support();
        let outside = s.outside(self.tape.iso);
        self.tape.shape_w.push(s.clamp_width());
        self.tape.shapes.push(s);
        self.push(CNode {
            op: Op::Shape(self.tape.shapes.len() as u32 - 1),
            support,
            outside,
        })
    }

    pub fn item_support(&self, it: Item) -> (Aabb, f64) {
        match it {
            Item::Prim(i) => (self.tape.prim_support[i as usize], 0.0),
            Item::Node(i) => {
                let n = &self.tape.nodes[i as usize];
                (n.support, n.outside)
            }
        }
    }

    pub fn nary(&mut self, kind: Nary, items: Vec<Item>) -> u32 {
        let start = self.tape.items.len() as u32;
        let mut support = Aabb::EMPTY;
        let mut outs = Vec::with_capacity(items.len());
        let mut triples = Vec::with_capacity(items.len());
        for (k, it) in items.iter().enumerate() {
            let (s, o) = self.item_support(*it);
            support = support.union(&s);
            outs.push(o);
            triples.push((k as u32, s, o == 0.0));
        }
        let outside = combine(kind, outs.into_iter(), self.tape.iso);
        self.tape.items.extend(items);
        let bvh = ItemBvh::build(&triples).map(|b| {
            self.tape.bvhs.push(b);
            self.tape.bvhs.len() as u32 - 1
        });
        self.push(CNode {
            op: Op::Nary {
                kind,
                start,
                end: self.tape.items.len() as u32,
                bvh,
            },
            support,
            outside,
        })
    }

    /// A transform node; `inv` is passed in so that pruned copies keep the
    /// very same bits.
    pub fn transform(&mut self, fwd: DAffine3, inv: DAffine3, child: u32) -> u32 {
        let c = &self.tape.nodes[child as usize];
        let support = pad(c.support.transform(&fwd));
        let outside = c.outside;
        self.push(CNode {
            op: Op::Transform {
                fwd,
                inv,
                grad: inv.matrix3.transpose(),
                child,
            },
            support,
            outside,
        })
    }

    pub fn warp(&mut self, warp: Warp, child: u32) -> u32 {
        let c = &self.tape.nodes[child as usize];
        let support = pad(warp.forward_box(&c.support));
        let outside = c.outside;
        self.push(CNode {
            op: Op::Warp { warp, child },
            support,
            outside,
        })
    }
}

/// Pads a derived support box so rounding in the maps never escapes it.
fn pad(b: Aabb) -> Aabb {
    if b.is_empty() || !b.is_finite() {
        return b;
    }
    b.expand(1e-9 * (1.0 + b.min.abs().max(b.max.abs()).max_element()))
}

/// Combines item values by a node's rule, in order (the one definition all
/// evaluators share).
#[inline]
pub(crate) fn combine(kind: Nary, it: impl Iterator<Item = f64>, iso: f64) -> f64 {
    match kind {
        Nary::Blend => it.fold(0.0, |s, v| s + v),
        Nary::Union => ops::fold_max(it),
        Nary::Intersection | Nary::Clip => ops::fold_min(it),
        Nary::Difference => ops::fold_difference(it, iso),
        Nary::SmoothUnion(n) => ops::smooth_union(it, n),
    }
}

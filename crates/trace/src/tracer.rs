//! The traceable form of a model: exact blends where the potentials allow,
//! robust field pieces elsewhere, CSG nodes combining interval lists, and
//! transforms that move the ray (shared subtrees stay shared: instancing).

use crate::bounded::MAX_GROUPS;
use crate::cells::Cells;
use crate::exact::{ExactBlend, PolyPrim, Scratch};
use crate::intervals::{self, End, Span, Spans};
use crate::robust;
use blobtree_field::{
    split_outliers, Aabb, BlobTree, Bvh, Child, CompileError, Field, Hit, Node, NodeId, NodeView,
    Ray, RaySurface, Rule, Shape, ShapeLeaf, Split,
};
use glam::{DAffine3, DMat3, DVec3};
use std::collections::HashMap;
use std::sync::Arc;

enum TNode {
    Exact(ExactBlend),
    Robust(Field, Aabb, Option<Cells>),
    Shape(ShapeLeaf),
    Fractal(ShapeLeaf),
    Union(Vec<TNode>, Option<Tlas>),
    Intersection(Vec<TNode>),
    /// The first child's open surface inside the others: sheets
    /// ([`intervals::sheets`]).
    Clip(Vec<TNode>),
    Difference(Vec<TNode>),
    /// A constant field: inside everywhere, or nowhere. A complement is
    /// the difference of its child from everywhere.
    Everywhere(bool),
    Transform {
        inv: DAffine3,
        /// Maps child-space normals to parent space: (M⁻¹)ᵀ.
        normal: DMat3,
        support: Aabb,
        child: Arc<TNode>,
    },
}

/// Unions of at least this many children get a top-level BVH.
const TLAS_MIN: usize = 16;

/// The top level of a two-level BVH: a wide [`Bvh`] over a union's
/// children's world boxes. Each child keeps its own structures (a blend's
/// BVH over its supports, in the child's space behind its transform): the
/// bottom level, shared by every instance of it, which sees the ray in its
/// own space.
struct Tlas {
    bvh: Bvh,
    /// Children with unbounded support: tested on every ray.
    always: Vec<u32>,
    /// Each child's support, computed once (a shape's is derived from its
    /// parameters: a cone's from its discs).
    supports: Vec<Aabb>,
}

impl Tlas {
    fn new(children: &[TNode]) -> Option<Tlas> {
        if children.len() < TLAS_MIN {
            return None;
        }
        let supports: Vec<Aabb> = children.iter().map(support).collect();
        // Huge outliers are tested by every ray rather than built in.
        let Split { held, always } = split_outliers(&supports);
        if held.is_empty() {
            return None;
        }
        let boxes: Vec<Aabb> = held
            .iter()
            .map(|&i| {
                let s = &supports[i as usize];
                s.expand(1e-6 * (1.0 + s.size().max_element()))
            })
            .collect();
        let bvh = Bvh::for_rays(&boxes, &held, 3)?;
        Some(Tlas {
            bvh,
            always,
            supports,
        })
    }

    /// Children whose boxes the ray meets in `[t0, t1]`, by entry.
    fn candidates(&self, ray: &Ray, t0: f64, t1: f64) -> Vec<(f64, u32)> {
        let mut out: Vec<(f64, u32)> = self.always.iter().map(|&i| (t0, i)).collect();
        self.bvh.along(ray, t0, t1, |i| {
            if let Some((a, _)) = robust::clip_to_box(ray, &self.supports[i as usize], t0, t1) {
                out.push((a, i));
            }
        });
        out.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        out
    }
}

/// A model ready for ray queries: `Send + Sync`, built once per scene.
pub struct Tracer {
    root: TNode,
    materials: Vec<Option<String>>,
    iso: f64,
    field: Field,
    size: f64,
}

impl Tracer {
    /// Compiles a tree for tracing: the field, then per node the fastest
    /// exact way to meet a ray (blend spans, closed-form shapes, interval
    /// brackets).
    ///
    /// ```
    /// use blobtree_field::glam::DVec3;
    /// use blobtree_field::{BlobTree, Node, Primitive, Ray, RaySurface};
    /// use blobtree_trace::Tracer;
    ///
    /// // One point primitive of radius 2, iso 0.5 (the (1 - r²)² potential).
    /// let tree = BlobTree { root: Node::Primitive(Primitive::point(DVec3::ZERO, 2.0)), iso: 0.5 };
    /// let tracer = Tracer::new(&tree)?;
    /// let ray = Ray::new(DVec3::new(0.0, 0.0, -5.0), DVec3::Z);
    /// let hit = tracer.first_inside(&ray, 0.0, 10.0).expect("the ray meets the ball");
    /// // The surface is where (1 - (r/2)²)² = 0.5: r = 2·sqrt(1 - sqrt(0.5)).
    /// let r = 2.0 * (1.0 - 0.5f64.sqrt()).sqrt();
    /// assert!((hit.t - (5.0 - r)).abs() < 1e-9);
    /// // A bad model is refused with a message that says why.
    /// let bad = BlobTree { root: Node::Primitive(Primitive::point(DVec3::ZERO, -1.0)), iso: 0.5 };
    /// assert!(Tracer::new(&bad).is_err());
    /// # Ok::<(), blobtree_field::CompileError>(())
    /// ```
    pub fn new(tree: &BlobTree) -> Result<Tracer, CompileError> {
        Tracer::of_field(Field::compile(tree)?)
    }

    /// The tracer of a compiled field, built over its nodes: per node the
    /// fastest exact way to meet a ray; robust pieces are subfields of the
    /// same tape.
    pub fn of_field(field: Field) -> Result<Tracer, CompileError> {
        let mut memo = HashMap::new();
        let root = build(&field, field.root(), &mut memo)?;
        let s = field.support();
        let size = if s.is_finite() {
            s.size().max_element().max(1e-9)
        } else {
            1.0
        };
        let mut materials = std::collections::BTreeSet::new();
        field.for_each_material(&mut |m| {
            materials.insert(m.map(str::to_string));
        });
        Ok(Tracer {
            root,
            materials: materials.into_iter().collect(),
            iso: field.iso(),
            field,
            size,
        })
    }

    /// The whole model's compiled field (for materials and checks).
    pub fn field(&self) -> &Field {
        &self.field
    }

    /// Calls `f` with the material name of every primitive.
    pub fn for_each_material(&self, f: &mut dyn FnMut(Option<&str>)) {
        self.materials.iter().for_each(|m| f(m.as_deref()));
    }

    /// The model's extent, the unit of tolerances (1 when unbounded).
    pub fn size(&self) -> f64 {
        self.size
    }

    /// The solid's volume inside `b` by ray quadrature: `n × n` rays along z
    /// through the box, each adding its exact inside length (the interval
    /// list) times its cell's area. Independent of any mesh: the reference
    /// for meshed volumes. Rows run in parallel and add in order.
    pub fn volume(&self, b: &Aabb, n: usize) -> f64 {
        use rayon::prelude::*;
        let (hx, hy) = (b.size().x / n as f64, b.size().y / n as f64);
        let rows: Vec<f64> = (0..n)
            .into_par_iter()
            .map(|j| {
                (0..n)
                    .map(|i| {
                        let ray = Ray {
                            origin: glam::DVec3::new(
                                b.min.x + (i as f64 + 0.5) * hx,
                                b.min.y + (j as f64 + 0.5) * hy,
                                b.min.z - 1.0,
                            ),
                            dir: glam::DVec3::Z,
                        };
                        self.spans(&ray, 1.0, b.size().z + 1.0)
                            .iter()
                            .map(|s| s.exit.t - s.enter.t)
                            .sum::<f64>()
                    })
                    .sum::<f64>()
            })
            .collect();
        rows.iter().sum::<f64>() * hx * hy
    }

    /// All inside intervals along the ray within `[t0, t1]`.
    pub fn spans(&self, ray: &Ray, t0: f64, t1: f64) -> Spans {
        let mut s = Scratch::default();
        spans(&self.root, ray, t0, t1, self.iso, false, &mut s)
    }

    /// The first surface crossing in `(t0, t1)` (entering the solid).
    pub fn first_hit(&self, ray: &Ray, t0: f64, t1: f64) -> Option<Hit> {
        thread_local! {
            static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
        }
        let s =
            SCRATCH.with(|s| first_span(&self.root, ray, t0, t1, self.iso, &mut s.borrow_mut()))?;
        let t = s.enter.t;
        if !(t > t0 && t < t1) {
            return None;
        }
        let mut n = s.enter.normal;
        if n.length_squared() == 0.0 || !n.is_finite() {
            n = -self.field.gradient(ray.at(t));
        }
        let n = n.normalize_or_zero();
        Some(Hit { t, normal: n })
    }
}

impl Tracer {
    /// The first surface crossing in `(t0, t1)`, entering or leaving the
    /// solid (a ray inside a transparent object meets the far side), with
    /// the outward normal.
    pub fn next_crossing(&self, ray: &Ray, t0: f64, t1: f64) -> Option<Hit> {
        thread_local! {
            static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
        }
        // The first span is enough: the ray leaves it, or enters it.
        let spans =
            SCRATCH.with(|s| spans(&self.root, ray, t0, t1, self.iso, true, &mut s.borrow_mut()));
        let end = spans
            .iter()
            .flat_map(|s| [s.enter, s.exit])
            .find(|e| e.t > t0 && e.t < t1)?;
        let mut n = end.normal;
        if n.length_squared() == 0.0 || !n.is_finite() {
            n = -self.field.gradient(ray.at(end.t));
        }
        Some(Hit {
            t: end.t,
            normal: n.normalize_or_zero(),
        })
    }

    /// Whether the ray meets the solid in `(t0, t1)`: [`Tracer::first_hit`]
    /// without the normal, for shadow rays (robust fields and fractals
    /// then skip the gradient at the crossing).
    pub fn blocked(&self, ray: &Ray, t0: f64, t1: f64) -> bool {
        thread_local! {
            static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new({
                let mut s = Scratch::default();
                s.skip_normals = true;
                s
            });
        }
        SCRATCH
            .with(|s| first_span(&self.root, ray, t0, t1, self.iso, &mut s.borrow_mut()))
            .is_some_and(|s| s.enter.t > t0 && s.enter.t < t1)
    }
}

impl RaySurface for Tracer {
    fn first_inside(&self, ray: &Ray, t0: f64, t1: f64) -> Option<Hit> {
        let s = *self.spans(ray, t0, t1).first()?;
        if s.enter.t <= t0 {
            return Some(Hit {
                t: t0,
                normal: glam::DVec3::ZERO,
            });
        }
        let mut n = s.enter.normal;
        if n.length_squared() == 0.0 || !n.is_finite() {
            n = -self.field.gradient(ray.at(s.enter.t));
        }
        Some(Hit {
            t: s.enter.t,
            normal: n.normalize_or_zero(),
        })
    }
}

/// The traceable form of node `id` of the compiled field: one compiler
/// (the field's), with robust pieces as subfields of its tape.
fn build(
    f: &Field,
    id: NodeId,
    memo: &mut HashMap<NodeId, Arc<TNode>>,
) -> Result<TNode, CompileError> {
    let kids = |c: &[Child], memo: &mut HashMap<_, _>| -> Result<Vec<TNode>, CompileError> {
        c.iter()
            .map(|k| match *k {
                Child::Node(n) => build(f, n, memo),
                Child::Primitive(p) => Ok(match PolyPrim::new(p) {
                    Some(pp) => TNode::Exact(ExactBlend::new(vec![pp])),
                    // The field holds a lone child primitive of a union
                    // inline, with no node of its own: one that is not
                    // polynomial gets the field of itself alone.
                    None => robust(Field::compile(&BlobTree {
                        root: Node::Primitive(p.clone()),
                        iso: f.iso(),
                    })?),
                }),
            })
            .collect()
    };
    Ok(match f.node(id) {
        NodeView::Constant(c) => TNode::Everywhere(c > f.iso()),
        NodeView::Shape(l) => match l.shape {
            // Traced through their monotone bounds.
            Shape::Superellipsoid { .. }
            | Shape::SuperToroid { .. }
            | Shape::SuperHyperboloid { .. }
            | Shape::RatioEllipsoid { .. }
            | Shape::Function(_) => robust_node(f, id),
            // Every `Leaf`: through its bounds.
            ref s if s.leaf().is_some() => robust_node(f, id),
            Shape::Mandelbulb { .. } | Shape::Julia { .. } => TNode::Fractal(l.clone()),
            _ => TNode::Shape(l.clone()),
        },
        NodeView::Combine { rule, children } => match rule {
            Rule::Blend => {
                let exact: Option<Vec<PolyPrim>> = children
                    .iter()
                    .map(|c| match c {
                        Child::Primitive(p) => PolyPrim::new(p),
                        Child::Node(_) => None,
                    })
                    .collect();
                match exact {
                    Some(prims) => TNode::Exact(ExactBlend::new(prims)),
                    None => robust_node(f, id),
                }
            }
            Rule::Union => {
                let c = kids(&children, memo)?;
                let tlas = Tlas::new(&c);
                TNode::Union(c, tlas)
            }
            Rule::Intersection => TNode::Intersection(kids(&children, memo)?),
            Rule::Clip => TNode::Clip(kids(&children, memo)?),
            Rule::Difference => TNode::Difference(kids(&children, memo)?),
            Rule::SmoothUnion(e) => match smooth_sweep(f, &children) {
                Some(prims) => TNode::Exact(ExactBlend::smooth(prims, e)),
                None => robust_node(f, id),
            },
        },
        NodeView::Warp { .. } => robust_node(f, id),
        NodeView::Transform { fwd, inv, child } => {
            let c = match memo.get(&child) {
                Some(c) => c.clone(),
                None => {
                    let c = Arc::new(build(f, child, memo)?);
                    memo.insert(child, c.clone());
                    c
                }
            };
            let support = support(&c).transform(&fwd);
            TNode::Transform {
                inv,
                normal: inv.matrix3.transpose(),
                support,
                child: c,
            }
        }
    })
}

/// The primitives of a smooth union of plain blends (or single primitives)
/// that sweeps take, each in its child's group.
fn smooth_sweep(f: &Field, children: &[Child]) -> Option<Vec<PolyPrim>> {
    if children.len() > MAX_GROUPS {
        return None;
    }
    let mut out = Vec::new();
    for (g, c) in children.iter().enumerate() {
        let prims = match *c {
            Child::Primitive(_) => vec![*c],
            Child::Node(n) => match f.node(n) {
                NodeView::Combine {
                    rule: Rule::Blend,
                    children,
                } => children,
                _ => return None,
            },
        };
        for p in prims {
            let Child::Primitive(p) = p else { return None };
            out.push(PolyPrim::new(p)?.in_group(g as u32));
        }
    }
    Some(out)
}

fn robust_node(f: &Field, id: NodeId) -> TNode {
    robust(f.at(id))
}

fn robust(field: Field) -> TNode {
    let region = robust::walk_region(&field);
    let cells = Cells::build(&field, &region);
    TNode::Robust(field, region, cells)
}

fn support(n: &TNode) -> Aabb {
    match n {
        TNode::Exact(e) => e.support,
        TNode::Robust(f, ..) => f.support(),
        TNode::Shape(l) | TNode::Fractal(l) => l.support(),
        TNode::Everywhere(true) => Aabb::INFINITE,
        TNode::Everywhere(false) => Aabb::EMPTY,
        TNode::Union(c, _) | TNode::Intersection(c) | TNode::Clip(c) | TNode::Difference(c) => {
            c.iter().fold(Aabb::EMPTY, |a, k| a.union(&support(k)))
        }
        TNode::Transform { support, .. } => *support,
    }
}

/// The whole of `[t0, t1]` as one span, without normals.
fn whole(t0: f64, t1: f64) -> Span {
    let end = |t| End {
        t,
        normal: DVec3::ZERO,
    };
    Span {
        enter: end(t0),
        exit: end(t1),
    }
}

/// The first inside span, the vector it came in handed back to `s`.
fn first_span(n: &TNode, ray: &Ray, t0: f64, t1: f64, iso: f64, s: &mut Scratch) -> Option<Span> {
    let v = spans(n, ray, t0, t1, iso, true, s);
    let first = v.first().copied();
    s.spare = v;
    first
}

fn spans(n: &TNode, ray: &Ray, t0: f64, t1: f64, iso: f64, first: bool, s: &mut Scratch) -> Spans {
    match n {
        TNode::Exact(e) => match robust::clip_to_box(ray, &e.support, t0, t1) {
            // Outside every support the sum is 0: inside only when iso < 0.
            None if 0.0 > iso => vec![Span {
                enter: intervals::End {
                    t: t0,
                    normal: glam::DVec3::ZERO,
                },
                exit: intervals::End {
                    t: t1,
                    normal: glam::DVec3::ZERO,
                },
            }],
            None => vec![],
            Some((a, b)) => {
                let mut v = e.spans(ray, a, b, iso, first, s);
                intervals::clip(&mut v, t0, t1);
                v
            }
        },
        TNode::Robust(f, region, cells) => robust::spans(
            f,
            region,
            cells.as_ref(),
            ray,
            t0,
            t1,
            first,
            !s.skip_normals,
        ),
        TNode::Shape(l) => crate::shapes::spans(l, ray, t0, t1).unwrap_or_default(),
        TNode::Fractal(l) => crate::fractal::spans(l, ray, t0, t1, first, !s.skip_normals),
        TNode::Everywhere(inside) => match inside {
            true => vec![whole(t0, t1)],
            false => vec![],
        },
        TNode::Union(c, None) => c.iter().fold(Spans::new(), |acc, k| {
            intervals::union(&acc, &spans(k, ray, t0, t1, iso, first, s))
        }),
        TNode::Union(c, Some(tlas)) => {
            let mut acc = Spans::new();
            for (enter, i) in tlas.candidates(ray, t0, t1) {
                // A child entered later cannot enter first.
                if first && acc.first().is_some_and(|f| f.enter.t <= enter) {
                    break;
                }
                acc = intervals::union(&acc, &spans(&c[i as usize], ray, t0, t1, iso, first, s));
            }
            acc
        }
        TNode::Clip(c) => {
            let surface = spans(&c[0], ray, t0, t1, iso, false, s);
            if surface.is_empty() {
                return surface;
            }
            let Some(first) = c.get(1) else {
                // No clip: the whole surface, open.
                return intervals::sheets(&surface, &[whole(t0, t1)], t0, t1);
            };
            let mut clip = spans(first, ray, t0, t1, iso, false, s);
            for k in &c[2..] {
                if clip.is_empty() {
                    break;
                }
                clip = intervals::intersection(&clip, &spans(k, ray, t0, t1, iso, false, s));
            }
            intervals::sheets(&surface, &clip, t0, t1)
        }
        TNode::Intersection(c) | TNode::Difference(c) => {
            // Both shrink the first child's intervals: stop once none are left.
            let op = match n {
                TNode::Intersection(_) => intervals::intersection,
                _ => intervals::difference,
            };
            let cut = |a: f64, b: f64, s: &mut Scratch| {
                let mut acc = spans(&c[0], ray, a, b, iso, false, s);
                for k in &c[1..] {
                    if acc.is_empty() {
                        break;
                    }
                    acc = op(&acc, &spans(k, ray, a, b, iso, false, s));
                }
                acc
            };
            // For the first hit, windows from the front (set operations on
            // interval lists are local in t): most rays settle in the first,
            // instead of every interval along the ray.
            // Only large sweeps pay for it: shapes and small blends solve the
            // whole ray at once.
            let large = match &c[0] {
                TNode::Exact(e) if first && e.is_large() => Some(e.support),
                _ => None,
            };
            let Some(sup) = large else {
                return cut(t0, t1, s);
            };
            let w = sup.size().max_element() / 8.0 / ray.dir.length();
            let clip = robust::clip_to_box(ray, &sup, t0, t1);
            let (Some((start, end)), true) = (clip, w.is_finite() && w > 0.0) else {
                return cut(t0, t1, s);
            };
            // The first window also holds everything before the support.
            let mut a = t0;
            let mut b = start + w;
            loop {
                if b >= end {
                    b = t1;
                }
                let v = cut(a, b, s);
                if !v.is_empty() || b >= t1 {
                    return v;
                }
                a = b;
                b = a + w;
            }
        }
        TNode::Transform {
            inv,
            normal,
            support,
            child,
        } => {
            let Some((a, b)) = robust::clip_to_box(ray, support, t0, t1) else {
                return vec![];
            };
            let local = Ray {
                origin: inv.transform_point3(ray.origin),
                dir: inv.transform_vector3(ray.dir),
            };
            let mut v = spans(child, &local, a, b, iso, first, s);
            for sp in v.iter_mut() {
                sp.enter.normal = *normal * sp.enter.normal;
                sp.exit.normal = *normal * sp.exit.normal;
            }
            v
        }
    }
}

//! Evaluation of the compiled tape: point values, analytic gradients,
//! batches over slices, and conservative bounds over boxes.

use crate::compile::{combine, Item, Nary, Op, Tape};
use crate::{ops, Aabb, Field, Interval, Potential, Primitive, Skeleton};
use glam::DVec3;

impl Field {
    /// Field value at `x`.
    #[inline]
    pub fn value(&self, x: DVec3) -> f64 {
        self.tape.value(self.root, x)
    }

    /// Analytic gradient at `x`.
    pub fn gradient(&self, x: DVec3) -> DVec3 {
        self.tape.value_and_gradient(self.root, x).1
    }

    /// Value and analytic gradient at `x`.
    pub fn value_and_gradient(&self, x: DVec3) -> (f64, DVec3) {
        self.tape.value_and_gradient(self.root, x)
    }

    /// Values at many points: `out[i] = value(points[i])`, bit for bit.
    ///
    /// Panics if the slices differ in length (a programming error, not a
    /// data error).
    pub fn values(&self, points: &[DVec3], out: &mut [f64]) {
        assert_eq!(points.len(), out.len(), "points and out differ in length");
        self.tape.values(self.root, points, out);
    }

    /// A conservative bound of the field over a box: every value at a point
    /// of the box lies in it.
    pub fn bound(&self, b: &Aabb) -> Interval {
        self.tape.bound(self.root, b)
    }
}

impl Tape {
    #[inline]
    fn item_value(&self, it: Item, x: DVec3) -> f64 {
        match it {
            Item::Prim(i) => self.prims[i as usize].value(x),
            Item::Node(i) => self.value(i, x),
        }
    }

    pub(crate) fn value(&self, id: u32, x: DVec3) -> f64 {
        match &self.nodes[id as usize].op {
            Op::Const(c) => *c,
            Op::Shape(s) => {
                self.shapes[*s as usize].value_with(x, self.iso, self.shape_w[*s as usize])
            }
            Op::Nary {
                kind, start, end, ..
            } => {
                let items = &self.items[*start as usize..*end as usize];
                combine(
                    *kind,
                    items.iter().map(|&it| self.item_value(it, x)),
                    self.iso,
                )
            }
            Op::Transform { inv, child, .. } => self.value(*child, inv.transform_point3(x)),
            Op::Warp { warp, child } => self.value(*child, warp.inverse(x)),
        }
    }

    fn item_value_and_gradient(&self, it: Item, x: DVec3) -> (f64, DVec3) {
        match it {
            Item::Prim(i) => {
                let p = &self.prims[i as usize];
                (p.value(x), p.gradient(x))
            }
            Item::Node(i) => self.value_and_gradient(i, x),
        }
    }

    pub(crate) fn value_and_gradient(&self, id: u32, x: DVec3) -> (f64, DVec3) {
        match &self.nodes[id as usize].op {
            Op::Const(c) => (*c, DVec3::ZERO),
            Op::Shape(s) => self.shapes[*s as usize].value_and_gradient(x, self.iso),
            Op::Nary {
                kind: Nary::Blend,
                start,
                end,
                ..
            } => {
                // A sum needs no list of the parts (the hot case: meshing).
                self.items[*start as usize..*end as usize].iter().fold(
                    (0.0, DVec3::ZERO),
                    |(v, g), &it| {
                        let (a, b) = self.item_value_and_gradient(it, x);
                        (v + a, g + b)
                    },
                )
            }
            Op::Nary {
                kind, start, end, ..
            } => {
                let items = &self.items[*start as usize..*end as usize];
                let vg: Vec<(f64, DVec3)> = items
                    .iter()
                    .map(|&it| self.item_value_and_gradient(it, x))
                    .collect();
                combine_gradient(*kind, &vg, self.iso)
            }
            Op::Transform {
                inv, grad, child, ..
            } => {
                let (v, g) = self.value_and_gradient(*child, inv.transform_point3(x));
                (v, *grad * g)
            }
            Op::Warp { warp, child } => {
                let (v, g) = self.value_and_gradient(*child, warp.inverse(x));
                (v, warp.inverse_jacobian(x).transpose() * g)
            }
        }
    }

    pub(crate) fn values(&self, id: u32, pts: &[DVec3], out: &mut [f64]) {
        match &self.nodes[id as usize].op {
            Op::Const(c) => out.fill(*c),
            Op::Shape(s) => self.shapes[*s as usize].values(pts, self.iso, out),
            Op::Nary {
                kind, start, end, ..
            } => {
                let items = &self.items[*start as usize..*end as usize];
                let mut tmp = Vec::new();
                match kind {
                    Nary::Blend => {
                        out.fill(0.0);
                        for &it in items {
                            match it {
                                Item::Prim(i) => add_prim_values(&self.prims[i as usize], pts, out),
                                Item::Node(i) => {
                                    tmp.resize(pts.len(), 0.0);
                                    self.values(i, pts, &mut tmp);
                                    out.iter_mut().zip(&tmp).for_each(|(o, v)| *o += v);
                                }
                            }
                        }
                    }
                    Nary::SmoothUnion(n) => {
                        out.fill(0.0);
                        tmp.resize(pts.len(), 0.0);
                        for &it in items {
                            self.item_values(it, pts, &mut tmp);
                            out.iter_mut()
                                .zip(&tmp)
                                .for_each(|(o, v)| *o += ops::pow_n(v.max(0.0), *n));
                        }
                        out.iter_mut().for_each(|o| *o = ops::root_n(*o, *n));
                    }
                    _ => {
                        self.item_values(items[0], pts, out);
                        tmp.resize(pts.len(), 0.0);
                        let iso2 = 2.0 * self.iso;
                        for &it in &items[1..] {
                            self.item_values(it, pts, &mut tmp);
                            let z = out.iter_mut().zip(&tmp);
                            match kind {
                                Nary::Union => z.for_each(|(o, v)| *o = o.max(*v)),
                                Nary::Intersection | Nary::Clip => {
                                    z.for_each(|(o, v)| *o = o.min(*v))
                                }
                                _ => z.for_each(|(o, v)| *o = o.min(iso2 - v)),
                            }
                        }
                    }
                }
            }
            Op::Transform { inv, child, .. } => {
                let local: Vec<DVec3> = pts.iter().map(|p| inv.transform_point3(*p)).collect();
                self.values(*child, &local, out);
            }
            Op::Warp { warp, child } => {
                let local: Vec<DVec3> = pts.iter().map(|p| warp.inverse(*p)).collect();
                self.values(*child, &local, out);
            }
        }
    }

    fn item_values(&self, it: Item, pts: &[DVec3], out: &mut [f64]) {
        match it {
            Item::Prim(i) => {
                out.fill(0.0);
                let p = &self.prims[i as usize];
                out.iter_mut().zip(pts).for_each(|(o, x)| *o = p.value(*x));
            }
            Item::Node(i) => self.values(i, pts, out),
        }
    }

    /// The offsets, in item order, of a blend's items whose supports meet
    /// `b` (by its BVH `h`), with those the BVH does not hold.
    pub(crate) fn candidates(&self, h: u32, b: &Aabb) -> Vec<u32> {
        let h = &self.bvhs[h as usize];
        let mut cand = Vec::new();
        h.query(b, &mut cand);
        cand.extend_from_slice(&h.always);
        cand.sort_unstable();
        cand
    }

    fn item_bound(&self, it: Item, b: &Aabb) -> Interval {
        match it {
            Item::Prim(i) => {
                if self.prim_support[i as usize].intersects(b) {
                    self.prims[i as usize].bound(b)
                } else {
                    Interval::point(0.0)
                }
            }
            Item::Node(i) => self.bound(i, b),
        }
    }

    pub(crate) fn bound(&self, id: u32, b: &Aabb) -> Interval {
        let node = &self.nodes[id as usize];
        if !node.support.intersects(b) {
            return Interval::point(node.outside);
        }
        match &node.op {
            Op::Const(c) => Interval::point(*c),
            Op::Shape(s) => self.shapes[*s as usize].bound(b, self.iso),
            Op::Nary {
                kind,
                start,
                end,
                bvh: Some(h),
            } if *kind == Nary::Blend => {
                // Large blends: only the items the BVH finds can be non-zero.
                let items = &self.items[*start as usize..*end as usize];
                self.candidates(*h, b)
                    .iter()
                    .map(|&o| self.item_bound(items[o as usize], b))
                    .fold(Interval::point(0.0), |s, v| s + v)
            }
            Op::Nary {
                kind, start, end, ..
            } => {
                let items = &self.items[*start as usize..*end as usize];
                let it = items.iter().map(|&i| self.item_bound(i, b));
                match kind {
                    Nary::Blend => it.fold(Interval::point(0.0), |s, v| s + v),
                    Nary::Union => ops::bound_max(it),
                    Nary::Intersection | Nary::Clip => ops::bound_min(it),
                    Nary::Difference => ops::bound_difference(it, self.iso),
                    Nary::SmoothUnion(n) => ops::bound_smooth_union(it, *n),
                }
            }
            Op::Transform { inv, child, .. } => self.bound(*child, &b.transform(inv)),
            Op::Warp { warp, child } => self.bound(*child, &warp.inverse_box(b)),
        }
    }
}

/// `out[i] += prim.value(pts[i])`, with the common point + quartic case
/// written out so that the loop vectorises. Same arithmetic as
/// [`Primitive::value`], so the same bits.
fn add_prim_values(p: &Primitive, pts: &[DVec3], out: &mut [f64]) {
    let k = p.inv_radius_squared();
    let s = p.strength;
    match (&p.skeleton, p.potential) {
        (Skeleton::Point { center }, Potential::Quartic) => {
            let c = *center;
            for (o, x) in out.iter_mut().zip(pts) {
                let q = (*x - c).length_squared() * k;
                if q < 1.0 {
                    let t = 1.0 - q;
                    *o += s * (t * t);
                }
            }
        }
        _ => {
            for (o, x) in out.iter_mut().zip(pts) {
                *o += p.value(*x);
            }
        }
    }
}

/// A leaf near a point, as [`Tape::leaves`] reports it.
enum Near<'a> {
    /// A primitive's material and its contribution there.
    Prim(Option<&'a str>, f64),
    /// A shape's material and its distance to the point.
    Shape(Option<&'a str>, f64),
}

impl Field {
    /// Calls `f` with the material of each primitive whose support holds
    /// `x` and its contribution there (in the primitive's own, possibly
    /// transformed, space), and with each shape whose surface passes
    /// through `x` (to 1e-6 relative) and a weight of 1. Used to blend
    /// materials by contribution. Inner nodes other than blends report all
    /// of their children.
    pub fn contributions(&self, x: DVec3, f: &mut dyn FnMut(Option<&str>, f64)) {
        let tol = 1e-6 * (1.0 + x.abs().max_element());
        self.tape.leaves(self.root, x, tol, &mut |n| match n {
            Near::Prim(m, v) => f(m, v),
            Near::Shape(m, _) => f(m, 1.0),
        });
    }

    /// The material of the leaf that makes the surface at `x`, a point
    /// within `tol` of it (a mesh vertex or a triangle's centre): the shape
    /// whose surface is nearest, when one is within `tol`, else the
    /// primitive that contributes most. `None`: no leaf names one there.
    pub fn material_near(&self, x: DVec3, tol: f64) -> Option<&str> {
        let mut shape: Option<(f64, Option<&str>)> = None;
        let mut prim: Option<(f64, Option<&str>)> = None;
        self.tape.leaves(self.root, x, tol, &mut |n| match n {
            Near::Shape(m, d) if shape.is_none_or(|(best, _)| d < best) => shape = Some((d, m)),
            Near::Prim(m, v) if v > 0.0 && prim.is_none_or(|(best, _)| v > best) => {
                prim = Some((v, m))
            }
            _ => {}
        });
        shape.or(prim).and_then(|(_, m)| m)
    }
}

impl Tape {
    /// The primitives whose support holds `x` and the shapes whose surface
    /// is within `tol` of it.
    fn leaves<'a>(&'a self, id: u32, x: DVec3, tol: f64, f: &mut dyn FnMut(Near<'a>)) {
        let node = &self.nodes[id as usize];
        let reach = Aabb::new(
            node.support.min - DVec3::splat(tol),
            node.support.max + DVec3::splat(tol),
        );
        if !reach.contains(x) {
            return;
        }
        match &node.op {
            Op::Const(_) => {}
            Op::Shape(s) => {
                let s = &self.shapes[*s as usize];
                let d = s.shape.surface_distance(x);
                if d <= tol {
                    f(Near::Shape(s.material.as_deref(), d));
                }
            }
            Op::Nary {
                start, end, bvh, ..
            } => {
                let items = &self.items[*start as usize..*end as usize];
                let mut visit = |it: Item| match it {
                    Item::Prim(i) => {
                        if self.prim_support[i as usize].contains(x) {
                            let p = &self.prims[i as usize];
                            f(Near::Prim(p.material.as_deref(), p.value(x)));
                        }
                    }
                    Item::Node(i) => self.leaves(i, x, tol, f),
                };
                match bvh {
                    Some(h) => {
                        let h = &self.bvhs[*h as usize];
                        let mut cand = Vec::new();
                        h.query(&Aabb::new(x, x), &mut cand);
                        cand.extend_from_slice(&h.always);
                        cand.sort_unstable();
                        for off in cand {
                            visit(items[off as usize]);
                        }
                    }
                    None => items.iter().for_each(|&it| visit(it)),
                }
            }
            Op::Transform { inv, child, .. } => {
                self.leaves(*child, inv.transform_point3(x), tol, f)
            }
            Op::Warp { warp, child } => self.leaves(*child, warp.inverse(x), tol, f),
        }
    }
}

/// Value and gradient of an n-ary node from its children's.
pub(crate) fn combine_gradient(kind: Nary, vg: &[(f64, DVec3)], iso: f64) -> (f64, DVec3) {
    let v = combine(kind, vg.iter().map(|p| p.0), iso);
    let g = match kind {
        Nary::Blend => vg.iter().fold(DVec3::ZERO, |g, p| g + p.1),
        Nary::Union | Nary::Intersection | Nary::Clip => {
            // The child that attains the max / min.
            vg.iter().find(|p| p.0 == v).map_or(DVec3::ZERO, |p| p.1)
        }
        Nary::Difference => {
            if vg[0].0 == v {
                vg[0].1
            } else {
                let iso2 = 2.0 * iso;
                vg[1..]
                    .iter()
                    .find(|p| iso2 - p.0 == v)
                    .map_or(DVec3::ZERO, |p| -p.1)
            }
        }
        Nary::SmoothUnion(n) => ops::smooth_union_gradient(vg, n),
    };
    (v, g)
}

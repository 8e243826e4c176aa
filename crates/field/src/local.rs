//! The field near one block of a grid: the evaluator the mesher uses for
//! every tree. The field is pruned to the block; transforms and n-ary
//! nodes whose other children are constants there are peeled off as
//! wrappers; what is left (the core) is, when it is a plain sum of
//! primitives, binned by `BIN³` cells so that a value near a cell sums only
//! the primitives that reach it, and sampled primitive by primitive over
//! only the samples in its support (separably for points under a
//! translation). A core that is an n-ary node (smooth union, union, CSG)
//! of such sums and constants gets the same treatment per sum, combined
//! per sample. Anything else is evaluated through the pruned tape.
//!
//! Samples are the same bits as [`Field::value`], so neighbouring blocks
//! agree on the samples they share whatever their pruned views look like.

use crate::bins::Bins;
use crate::compile::{combine, Item, Nary, Op, Tape};
use crate::eval::combine_gradient;
use crate::terms::{boxed_prim, separable_point, PointTerm};
use crate::{ops, Aabb, Field, Grid, Interval, Potential, Skeleton};
use glam::{DAffine3, DMat3, DVec3, UVec3};
use std::sync::OnceLock;

/// A field restricted to the cells `[lo, hi)` of a grid (samples `lo..=hi`).
pub struct BlockField {
    view: Field,
    grid: Grid,
    lo: UVec3,
    hi: UVec3,
    /// Outermost first.
    wraps: Vec<Wrap>,
    core: Core,
}

// Wrappers are few per block; the matrices stay inline.
#[allow(clippy::large_enum_variant)]
enum Wrap {
    /// A transform: child space is `inv · x`; gradients map by `grad`.
    Affine {
        fwd: DAffine3,
        inv: DAffine3,
        grad: DMat3,
        /// `inv`'s linear part is exactly the identity.
        translation: bool,
    },
    /// An n-ary node whose children are constants but one (`None`).
    Combine { kind: Nary, slots: Vec<Option<f64>> },
}

/// A sum of primitives (indices into the view's tape), binned; `points`
/// when every one is a point primitive, unpacked.
struct Sum {
    prims: Vec<u32>,
    points: Option<Vec<PointTerm>>,
    quartic: bool,
    /// Core space to world space, for the bins.
    fwd: DAffine3,
    /// Every wrapper is a translation (or a combine).
    translation: bool,
    /// Made on the first value near a cell: most blocks are only sampled
    /// (or skipped by their bound), and sampling needs no bins.
    bins: OnceLock<Bins>,
}

enum Core {
    Sum(Sum),
    /// An n-ary node of sums and constants, in the node's order.
    Nary {
        kind: Nary,
        slots: Vec<Slot>,
    },
    /// Any other node of the view's tape.
    Node(u32),
}

enum Slot {
    Const(f64),
    /// Boxed: a sum is large (its transform, its bins' cell).
    Sum(Box<Sum>),
}

/// What the peeling stopped at.
enum Found {
    Sum(Vec<u32>),
    /// Per child: a constant, or the primitives of a sum.
    Nary(Nary, Vec<Result<f64, Vec<u32>>>),
    Node,
}

impl Field {
    /// The field near the cells `[lo, hi)` of `grid` (its samples with
    /// indices `lo..=hi`).
    pub fn block(&self, grid: &Grid, lo: UVec3, hi: UVec3) -> BlockField {
        let bx = Aabb::new(grid.point(lo.x, lo.y, lo.z), grid.point(hi.x, hi.y, hi.z));
        BlockField::of_view(self.prune(&bx), grid, lo, hi)
    }
}

impl BlockField {
    /// The evaluator of a view already pruned to the cells `[lo, hi)`.
    pub(crate) fn of_view(view: Field, grid: &Grid, lo: UVec3, hi: UVec3) -> BlockField {
        let t = &view.tape;
        let mut wraps = Vec::new();
        let mut id = view.root;
        // Peel wrappers down to the core.
        let found = loop {
            match &t.nodes[id as usize].op {
                Op::Transform {
                    fwd,
                    inv,
                    grad,
                    child,
                } => {
                    wraps.push(Wrap::Affine {
                        fwd: *fwd,
                        inv: *inv,
                        grad: *grad,
                        translation: inv.matrix3 == DMat3::IDENTITY,
                    });
                    id = *child;
                }
                Op::Nary {
                    kind: Nary::Blend,
                    start,
                    end,
                    ..
                } if t.items[*start as usize..*end as usize]
                    .iter()
                    .all(|it| matches!(it, Item::Prim(_))) =>
                {
                    break Found::Sum(t.blend_prims(id).expect("all primitives"));
                }
                Op::Nary {
                    kind, start, end, ..
                } => {
                    let items = &t.items[*start as usize..*end as usize];
                    let constant = |it: &Item| match it {
                        Item::Node(n) => match t.nodes[*n as usize].op {
                            Op::Const(c) => Some(c),
                            _ => None,
                        },
                        Item::Prim(_) => None,
                    };
                    let open: Vec<&Item> =
                        items.iter().filter(|it| constant(it).is_none()).collect();
                    if open.len() != 1 {
                        // Children that are all sums or constants: the core.
                        let slots: Option<Vec<_>> = items
                            .iter()
                            .map(|it| match (constant(it), it) {
                                (Some(c), _) => Some(Ok(c)),
                                (None, Item::Prim(i)) => Some(Err(vec![*i])),
                                (None, Item::Node(n)) => t.blend_prims(*n).map(Err),
                            })
                            .collect();
                        break slots.map_or(Found::Node, |s| Found::Nary(*kind, s));
                    }
                    wraps.push(Wrap::Combine {
                        kind: *kind,
                        slots: items.iter().map(constant).collect(),
                    });
                    match open[0] {
                        Item::Node(n) => id = *n,
                        Item::Prim(i) => break Found::Sum(vec![*i]),
                    }
                }
                _ => break Found::Node,
            }
        };
        let sum = |prims| sum_core(t, prims, &wraps);
        let core = match found {
            Found::Sum(prims) => Core::Sum(sum(prims)),
            Found::Nary(kind, slots) => Core::Nary {
                kind,
                slots: slots
                    .into_iter()
                    .map(|s| s.map_or_else(|p| Slot::Sum(Box::new(sum(p))), Slot::Const))
                    .collect(),
            },
            Found::Node => Core::Node(id),
        };
        BlockField {
            view,
            grid: *grid,
            lo,
            hi,
            wraps,
            core,
        }
    }
}

/// Unpacks a core sum of primitives (its bins wait for [`Sum::bins`]).
fn sum_core(t: &Tape, prims: Vec<u32>, wraps: &[Wrap]) -> Sum {
    let translation = wraps.iter().all(|w| match w {
        Wrap::Affine { translation, .. } => *translation,
        Wrap::Combine { .. } => true,
    });
    let fwd: DAffine3 = wraps.iter().fold(DAffine3::IDENTITY, |m, w| match w {
        Wrap::Affine { fwd, .. } => m * *fwd,
        Wrap::Combine { .. } => m,
    });
    let points: Option<Vec<PointTerm>> = prims
        .iter()
        .map(|&i| {
            let p = &t.prims[i as usize];
            match p.skeleton {
                Skeleton::Point { center } => Some(PointTerm {
                    center,
                    radius: p.radius,
                    inv_r2: p.inv_radius_squared(),
                    strength: p.strength,
                    potential: p.potential,
                }),
                _ => None,
            }
        })
        .collect();
    let quartic = points
        .as_ref()
        .is_some_and(|p| p.iter().all(|t| t.potential == Potential::Quartic));
    Sum {
        prims,
        points,
        quartic,
        fwd,
        translation,
        bins: OnceLock::new(),
    }
}

impl Sum {
    /// The primitives near each bin of the cells `[lo, hi)` of `g`.
    fn bins(&self, t: &Tape, g: &Grid, lo: UVec3, hi: UVec3) -> &Bins {
        self.bins.get_or_init(|| {
            let boxes: Vec<Aabb> = self
                .prims
                .iter()
                .map(|&i| t.prim_support[i as usize].transform(&self.fwd))
                .collect();
            // A point's field is zero beyond its reach: bins out of reach
            // (with a margin far above rounding) drop it. Kept to
            // translations, where the ball stays a ball of the same radius.
            let ball = |k: usize| -> Option<(DVec3, f64)> {
                let pts = self.points.as_ref()?;
                if !self.translation {
                    return None;
                }
                let p = &t.prims[self.prims[k] as usize];
                let r = p.potential.support()? * p.radius * (1.0 + 1e-9);
                Some((self.fwd.transform_point3(pts[k].center), r))
            };
            Bins::new(&boxes, g, lo, hi, ball)
        })
    }
}

impl Tape {
    /// The primitives of node `id` when it is a sum of primitives only.
    fn blend_prims(&self, id: u32) -> Option<Vec<u32>> {
        let Op::Nary {
            kind: Nary::Blend,
            start,
            end,
            ..
        } = &self.nodes[id as usize].op
        else {
            return None;
        };
        self.items[*start as usize..*end as usize]
            .iter()
            .map(|it| match it {
                Item::Prim(i) => Some(*i),
                Item::Node(_) => None,
            })
            .collect()
    }
}

impl BlockField {
    /// A bound of the field over the block's box.
    pub fn bound(&self) -> Interval {
        let (lo, hi) = (self.lo, self.hi);
        let g = &self.grid;
        self.view.bound(&Aabb::new(
            g.point(lo.x, lo.y, lo.z),
            g.point(hi.x, hi.y, hi.z),
        ))
    }

    /// Values at the samples `lo..=hi`, x fastest: [`Field::value`] there,
    /// bit for bit but for the sign of a zero. Panics if `out` has not one entry per sample.
    pub fn sample(&self, out: &mut [f64]) {
        let n = self.hi - self.lo + UVec3::ONE;
        assert_eq!(
            out.len(),
            (n.x * n.y * n.z) as usize,
            "one value per sample"
        );
        let rows = (n.x as usize, (n.x * n.y) as usize);
        self.sample_into(self.lo, self.hi + UVec3::ONE, out, rows);
    }

    /// Samples `[lo, hi)` into `out`, row `(j, k)` starting at
    /// `(j − lo.y) · rows.0 + (k − lo.z) · rows.1`.
    pub(crate) fn sample_into(&self, lo: UVec3, hi: UVec3, out: &mut [f64], rows: (usize, usize)) {
        let t = &self.view.tape;
        let g = &self.grid;
        let row = |j: u32, k: u32| (j - lo.y) as usize * rows.0 + (k - lo.z) as usize * rows.1;
        let to_core = |p: DVec3| {
            self.wraps.iter().fold(p, |p, w| match w {
                Wrap::Affine { inv, .. } => inv.transform_point3(p),
                Wrap::Combine { .. } => p,
            })
        };
        let nx = (hi.x - lo.x) as usize;
        let translation = self.wraps.iter().all(|w| match w {
            Wrap::Affine { translation, .. } => *translation,
            Wrap::Combine { .. } => true,
        });
        // An identity linear part maps each axis on its own, with the very
        // operations of the tape's transforms: core coordinates per axis.
        let axes = || -> [Vec<f64>; 3] {
            let axis = |a: usize, l: u32, h: u32| -> Vec<f64> {
                (l..h)
                    .map(|i| {
                        let mut c = [lo.x, lo.y, lo.z];
                        c[a] = i;
                        to_core(g.point(c[0], c[1], c[2]))[a]
                    })
                    .collect()
            };
            [
                axis(0, lo.x, hi.x),
                axis(1, lo.y, hi.y),
                axis(2, lo.z, hi.z),
            ]
        };
        match &self.core {
            Core::Sum(sum) if translation => {
                let xs = axes();
                let zero = |out: &mut [f64]| {
                    for k in lo.z..hi.z {
                        for j in lo.y..hi.y {
                            out[row(j, k)..row(j, k) + nx].fill(0.0);
                        }
                    }
                };
                zero(out);
                sum.add_separable(t, &xs, out, rows);
            }
            Core::Nary { kind, slots } if translation => {
                let xs = axes();
                // Child by child into `out`, through one buffer laid out
                // like it.
                let mut buf = vec![0.0; out.len()];
                for (c, slot) in slots.iter().enumerate() {
                    if let Slot::Sum(sum) = slot {
                        for k in lo.z..hi.z {
                            for j in lo.y..hi.y {
                                buf[row(j, k)..row(j, k) + nx].fill(0.0);
                            }
                        }
                        sum.add_separable(t, &xs, &mut buf, rows);
                    }
                    for k in lo.z..hi.z {
                        for j in lo.y..hi.y {
                            let r = row(j, k)..row(j, k) + nx;
                            let (o, b) = (&mut out[r.clone()], &buf[r]);
                            match (slot, kind) {
                                (Slot::Sum(_), Nary::SmoothUnion(n)) if c > 0 => {
                                    for (o, v) in o.iter_mut().zip(b) {
                                        *o += ops::pow_n(v.max(0.0), *n);
                                    }
                                }
                                (Slot::Sum(_), _) => {
                                    for (o, v) in o.iter_mut().zip(b) {
                                        *o = fold_child(*kind, c == 0, *o, *v, t.iso);
                                    }
                                }
                                (Slot::Const(v), _) => {
                                    for o in o.iter_mut() {
                                        *o = fold_child(*kind, c == 0, *o, *v, t.iso);
                                    }
                                }
                            }
                        }
                    }
                }
                if let Nary::SmoothUnion(n) = kind {
                    for k in lo.z..hi.z {
                        for j in lo.y..hi.y {
                            for o in &mut out[row(j, k)..row(j, k) + nx] {
                                *o = ops::root_n(*o, *n);
                            }
                        }
                    }
                }
            }
            _ => {
                let mut pts = Vec::with_capacity(out.len());
                for k in lo.z..hi.z {
                    for j in lo.y..hi.y {
                        for i in lo.x..hi.x {
                            pts.push(to_core(g.point(i, j, k)));
                        }
                    }
                }
                let mut vals = vec![0.0; pts.len()];
                match &self.core {
                    Core::Sum(sum) => sum.add_values(t, &pts, &mut vals),
                    Core::Nary { kind, slots } => {
                        let parts: Vec<Result<f64, Vec<f64>>> = slots
                            .iter()
                            .map(|s| match s {
                                Slot::Const(c) => Ok(*c),
                                Slot::Sum(sum) => {
                                    let mut b = vec![0.0; pts.len()];
                                    sum.add_values(t, &pts, &mut b);
                                    Err(b)
                                }
                            })
                            .collect();
                        for (i, v) in vals.iter_mut().enumerate() {
                            let it = parts.iter().map(|p| match p {
                                Ok(c) => *c,
                                Err(b) => b[i],
                            });
                            *v = combine(*kind, it, t.iso);
                        }
                    }
                    Core::Node(id) => t.values(*id, &pts, &mut vals),
                }
                let mut v = vals.iter();
                for k in lo.z..hi.z {
                    for j in lo.y..hi.y {
                        for o in &mut out[row(j, k)..row(j, k) + nx] {
                            *o = *v.next().expect("one value per point");
                        }
                    }
                }
            }
        }
        // The wrappers' constants, innermost first.
        for w in self.wraps.iter().rev() {
            if let Wrap::Combine { kind, slots } = w {
                for k in lo.z..hi.z {
                    for j in lo.y..hi.y {
                        for o in &mut out[row(j, k)..row(j, k) + nx] {
                            let v = *o;
                            *o = combine(*kind, slots.iter().map(|s| s.unwrap_or(v)), t.iso);
                        }
                    }
                }
            }
        }
    }

    /// The block's cells, for the many values a block's vertices ask: the
    /// block's form is resolved (and its bins made) once here, a cell's
    /// bin once per [`Cells::at`], not per value.
    pub fn cells(&self) -> Cells<'_> {
        let form = match &self.core {
            Core::Sum(sum) if self.wraps.is_empty() => match &sum.points {
                Some(pts) => {
                    let bins = sum.bins(&self.view.tape, &self.grid, self.lo, self.hi);
                    if sum.quartic {
                        CellsForm::Quartic(pts, bins)
                    } else {
                        CellsForm::Points(pts, bins)
                    }
                }
                None => CellsForm::Block(self),
            },
            _ => CellsForm::Block(self),
        };
        Cells { form }
    }

    /// Value and gradient at `x`, which lies in the cell with block-local
    /// coordinates `cell` (or on its faces).
    pub fn value_and_gradient(&self, x: DVec3, cell: UVec3) -> (f64, DVec3) {
        let t = &self.view.tape;
        let local = self.wraps.iter().fold(x, |p, w| match w {
            Wrap::Affine { inv, .. } => inv.transform_point3(p),
            Wrap::Combine { .. } => p,
        });
        let at = |sum: &Sum| {
            let near = sum.bins(t, &self.grid, self.lo, self.hi).near(cell);
            sum.value_and_gradient(t, local, near)
        };
        let (mut v, mut g) = match &self.core {
            Core::Sum(sum) => at(sum),
            Core::Nary { kind, slots } => {
                let part = |s: &Slot| match s {
                    Slot::Const(c) => (*c, DVec3::ZERO),
                    Slot::Sum(sum) => at(sum),
                };
                // Few children: on the stack.
                let mut few = [(0.0, DVec3::ZERO); 4];
                if slots.len() <= few.len() {
                    for (f, s) in few.iter_mut().zip(slots) {
                        *f = part(s);
                    }
                    combine_gradient(*kind, &few[..slots.len()], t.iso)
                } else {
                    let vg: Vec<(f64, DVec3)> = slots.iter().map(part).collect();
                    combine_gradient(*kind, &vg, t.iso)
                }
            }
            Core::Node(id) => t.value_and_gradient(*id, local),
        };
        for w in self.wraps.iter().rev() {
            match w {
                Wrap::Affine { grad, .. } => g = *grad * g,
                Wrap::Combine { kind, slots } => {
                    let inner = v;
                    v = combine(*kind, slots.iter().map(|s| s.unwrap_or(inner)), t.iso);
                    let at = slots.iter().position(Option::is_none).unwrap_or(0);
                    g = match kind {
                        Nary::Blend => g,
                        Nary::Union | Nary::Intersection | Nary::Clip if v == inner => g,
                        Nary::Difference if at == 0 && v == inner => g,
                        Nary::Difference if at > 0 && v == 2.0 * t.iso - inner => -g,
                        Nary::SmoothUnion(n) => {
                            let vals: Vec<(f64, DVec3)> = slots
                                .iter()
                                .map(|s| s.map_or((inner, g), |c| (c, DVec3::ZERO)))
                                .collect();
                            ops::smooth_union_gradient(&vals, *n)
                        }
                        _ => DVec3::ZERO,
                    };
                }
            }
        }
        (v, g)
    }
}

/// A block's cells ([`BlockField::cells`]).
pub struct Cells<'a> {
    form: CellsForm<'a>,
}

enum CellsForm<'a> {
    Quartic(&'a [PointTerm], &'a Bins),
    Points(&'a [PointTerm], &'a Bins),
    Block(&'a BlockField),
}

impl<'a> Cells<'a> {
    /// The field near the cell with block-local coordinates `cell`.
    #[inline(always)]
    pub fn at(&self, cell: UVec3) -> CellField<'a> {
        let form = match self.form {
            CellsForm::Quartic(pts, bins) => CellForm::Quartic(pts, bins.near(cell)),
            CellsForm::Points(pts, bins) => CellForm::Points(pts, bins.near(cell)),
            CellsForm::Block(b) => CellForm::Block(b, cell),
        };
        CellField { form }
    }
}

/// The field near one cell of a block ([`Cells::at`]): the same values and
/// gradients as [`BlockField::value_and_gradient`] there.
pub struct CellField<'a> {
    form: CellForm<'a>,
}

enum CellForm<'a> {
    /// A plain sum of quartic points: the bin's terms, written out.
    Quartic(&'a [PointTerm], &'a [u32]),
    /// A plain sum of other points.
    Points(&'a [PointTerm], &'a [u32]),
    /// Anything else: the block's own evaluation.
    Block(&'a BlockField, UVec3),
}

impl CellField<'_> {
    /// Value and gradient at `x`, in or on the cell.
    #[inline(always)]
    pub fn value_and_gradient(&self, x: DVec3) -> (f64, DVec3) {
        match self.form {
            CellForm::Quartic(pts, near) => PointTerm::sum::<true>(pts, near, x),
            CellForm::Points(pts, near) => PointTerm::sum::<false>(pts, near, x),
            CellForm::Block(b, cell) => b.value_and_gradient(x, cell),
        }
    }
}

/// [`combine`] one child at a time: the accumulator after child `v`, the
/// first when `first`, with the very operations of `combine` (a smooth
/// union's root is left to the caller).
#[inline]
fn fold_child(kind: Nary, first: bool, acc: f64, v: f64, iso: f64) -> f64 {
    match kind {
        Nary::Blend if first => 0.0 + v,
        Nary::Blend => acc + v,
        Nary::SmoothUnion(n) if first => 0.0 + ops::pow_n(v.max(0.0), n),
        Nary::SmoothUnion(n) => acc + ops::pow_n(v.max(0.0), n),
        _ if first => v,
        Nary::Union => acc.max(v),
        Nary::Intersection | Nary::Clip => acc.min(v),
        Nary::Difference => acc.min(2.0 * iso - v),
    }
}

impl Sum {
    /// Adds the sum's values at the samples with core coordinates
    /// `xs[axis][index]` (a translated grid) to `out`.
    fn add_separable(&self, t: &Tape, xs: &[Vec<f64>; 3], out: &mut [f64], rows: (usize, usize)) {
        match &self.points {
            Some(pts) => pts.iter().for_each(|p| separable_point(p, xs, out, rows)),
            None => {
                for &i in &self.prims {
                    let (p, s) = (&t.prims[i as usize], &t.prim_support[i as usize]);
                    boxed_prim(p, s, xs, out, rows);
                }
            }
        }
    }

    /// Adds the sum's values at `pts` to `out`.
    fn add_values(&self, t: &Tape, pts: &[DVec3], out: &mut [f64]) {
        for &i in &self.prims {
            let p = &t.prims[i as usize];
            let s = t.prim_support[i as usize];
            // Outside its support a primitive adds exact zeros.
            for (v, x) in out.iter_mut().zip(pts) {
                if s.contains(*x) {
                    *v += p.value(*x);
                }
            }
        }
    }

    /// Value and gradient at core point `x` from the primitives `near`
    /// (a bin's, from [`Sum::bins`]).
    fn value_and_gradient(&self, t: &Tape, x: DVec3, near: &[u32]) -> (f64, DVec3) {
        match &self.points {
            Some(pts) if self.quartic => PointTerm::sum::<true>(pts, near, x),
            Some(pts) => PointTerm::sum::<false>(pts, near, x),
            None => near.iter().fold((0.0, DVec3::ZERO), |(v, gr), &k| {
                let (pv, pg) = t.prims[self.prims[k as usize] as usize].value_and_gradient(x);
                (v + pv, gr + pg)
            }),
        }
    }
}

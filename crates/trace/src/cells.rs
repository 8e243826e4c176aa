//! A robust field's space sorted once, before any ray: a grid over its
//! walk region whose cells are surely outside, surely inside, or may hold
//! surface, by the field's own interval bounds. Without it every ray
//! splits the same big pieces again until their bounds settle (for a
//! julia fractal most bound evaluations were spent there); with it a ray
//! steps through the grid and walks only the cells that may hold surface.
//!
//! The cells are classified coarse to fine, an octree over the grid: a
//! block whose bound settles fills all its cells at once, so only the
//! blocks along the surface are split. The build stops refining when the
//! next level would cost more than [`BUDGET`] bounds, so a field that is
//! surface everywhere (a dense gyroid) keeps a coarse grid, not a slow
//! start.

use blobtree_field::{Aabb, Field, Interval, Ray};
use glam::DVec3;
use rayon::prelude::*;
use std::sync::OnceLock;

/// The finest grid: cells per axis.
const MAX_CELLS: usize = 64;
/// The most bounds spent refining one level.
const BUDGET: usize = 300_000;
/// Fields with at least this many primitives keep the plain walk: their
/// bounds cost more, and the walk prunes them per piece instead.
pub(crate) const MAX_PRIMITIVES: usize = 16;

/// What a cell holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Class {
    Outside,
    Inside,
    /// The bound straddles iso: the surface may pass here.
    Surface,
}

/// Surface cells sampled at build for whether the field knows slopes,
/// and whether pruned views pay.
const PROBES: usize = 8;
/// Cells per side of a block that shares one pruned view of the field.
const BLOCK: usize = 4;
/// The biggest blocks a ray crosses in one step when all their cells are
/// of one class: 2^MAX_SKIP cells a side (empty space is most of many
/// grids, and a ray there takes a step per block, not per cell).
const MAX_SKIP: u32 = 4;

/// A uniform grid of classified cells over a box.
#[derive(Debug)]
pub(crate) struct Cells {
    bounds: Aabb,
    /// Cells per axis (a power of 2).
    n: usize,
    class: Vec<Class>,
    /// Per row of cells along x: the surface cells in the rows before it,
    /// and the row's surface cells as bits. A surface cell's slot in
    /// `grads` is their rank, without a slot per cell.
    row_base: Vec<u32>,
    row_bits: Vec<u64>,
    /// Per surface cell, its gradient bound ([`Field::bound_gradient`]),
    /// computed at the first ray's visit: every ray through the cell then
    /// has its slope for a few multiplications instead of a bound of its
    /// own. The value does not depend on which thread asks first, so
    /// images are the same on any thread count. Empty for a field that
    /// knows no slopes (analytic shapes).
    grads: Vec<OnceLock<Option<[Interval; 3]>>>,
    /// Blocks per axis, and per block the field pruned to it
    /// ([`Field::prune`]: the same values there, with the branches of a
    /// function that the block decides dropped; fidget's simplification),
    /// made at the first ray's visit. Empty where the probes showed that
    /// views do not pay (nothing to drop).
    blocks_per_axis: usize,
    views: Vec<OnceLock<Field>>,
    /// Per cell, the level `l` of the biggest aligned block of `2^l`
    /// cells a side around it (up to [`MAX_SKIP`]) whose cells all share
    /// its class; 0 for a surface cell. An octree's leaves, stored flat.
    skip: Vec<u8>,
}

impl Cells {
    /// The grid for `field` over `region`, or `None` where none helps (an
    /// unbounded or empty region, a big field).
    pub(crate) fn build(field: &Field, region: &Aabb) -> Option<Cells> {
        if !region.is_finite()
            || region.is_empty()
            || field.primitive_count() >= MAX_PRIMITIVES
            || region.size().min_element() <= 0.0
        {
            return None;
        }
        let iso = field.iso();
        // Blocks still open at the current level, as (corner, size) in
        // cells of the finest grid.
        let n = MAX_CELLS;
        let mut class = vec![Class::Surface; n * n * n];
        let mut open: Vec<[usize; 3]> = vec![[0, 0, 0]];
        let mut size = n;
        let cell = region.size() / n as f64;
        let block_box = |c: [usize; 3], s: usize| {
            let lo = region.min + DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64) * cell;
            let b = Aabb::new(lo, lo + cell * s as f64);
            // Grown for the rays' own rounding at the cell walls.
            b.expand(1e-7 * cell.max_element() + 1e-12 * (1.0 + lo.abs().max_element()))
        };
        let mut finest = n;
        while !open.is_empty() {
            // Classify the open blocks at this size.
            let classes: Vec<Class> = open
                .par_iter()
                .map(|&c| {
                    let v = field.bound(&block_box(c, size));
                    if v.lo > iso {
                        Class::Inside
                    } else if v.hi <= iso {
                        Class::Outside
                    } else {
                        Class::Surface
                    }
                })
                .collect();
            let mut next = Vec::new();
            for (&c, &k) in open.iter().zip(&classes) {
                if k != Class::Surface {
                    fill(&mut class, n, c, size, k);
                } else if size > 1 {
                    let h = size / 2;
                    for i in 0..8 {
                        next.push([
                            c[0] + h * (i & 1),
                            c[1] + h * ((i >> 1) & 1),
                            c[2] + h * (i >> 2),
                        ]);
                    }
                }
            }
            if size == 1 || next.len() > BUDGET {
                finest = size;
                break;
            }
            size /= 2;
            open = next;
        }
        // Coarser than the grid where the budget stopped it: keep the grid
        // at that size (its cells are whole blocks).
        let m = n / finest;
        let class = if m == n {
            class
        } else {
            let mut c = vec![Class::Surface; m * m * m];
            for z in 0..m {
                for y in 0..m {
                    for x in 0..m {
                        c[(z * m + y) * m + x] =
                            class[((z * finest) * n + y * finest) * n + x * finest];
                    }
                }
            }
            c
        };
        // A grid with surface everywhere sorts nothing.
        if class.iter().all(|&k| k == Class::Surface) {
            return None;
        }
        let mut row_base = Vec::with_capacity(m * m);
        let mut row_bits = Vec::with_capacity(m * m);
        let mut count = 0u32;
        for row in class.chunks(m) {
            let bits = row
                .iter()
                .enumerate()
                .fold(0u64, |b, (x, &k)| b | (u64::from(k == Class::Surface) << x));
            row_base.push(count);
            row_bits.push(bits);
            count += bits.count_ones();
        }
        let mut cells = Cells {
            bounds: *region,
            n: m,
            class,
            row_base,
            row_bits,
            grads: Vec::new(),
            blocks_per_axis: (m / BLOCK).max(1),
            views: Vec::new(),
            skip: Vec::new(),
        };
        cells.skip = skip_levels(&cells.class, m);
        // Cache gradients only where they tell: probe a few surface cells
        // spread through the grid. A gradient box that holds the zero
        // vector makes no ray through its cell monotone (a fractal's cells,
        // analytic shapes that know no slope): then rays keep their own
        // bounds, and the cache is not built.
        let surface: Vec<usize> = (0..cells.class.len())
            .filter(|&i| cells.class[i] == Class::Surface)
            .collect();
        let probes = PROBES.min(surface.len());
        let probed: Vec<usize> = (0..probes)
            .map(|k| surface[k * surface.len() / probes])
            .collect();
        // Views pay where one of the probes' blocks drops a quarter of the
        // work.
        let work = field.work();
        if probed
            .iter()
            .any(|&i| 4 * field.prune(&cells.block_box(cells.block(i))).work() <= 3 * work)
        {
            cells.views = (0..cells.blocks_per_axis.pow(3))
                .map(|_| OnceLock::new())
                .collect();
        }
        let telling = probed
            .iter()
            .filter(|&&i| {
                cells
                    .view(field, i)
                    .bound_gradient(&cells.cell_box(i))
                    .is_some_and(|g| g.iter().any(|c| c.lo > 0.0 || c.hi < 0.0))
            })
            .count();
        if 2 * telling >= probes && probes > 0 {
            cells.grads = (0..count).map(|_| OnceLock::new()).collect();
        }
        Some(cells)
    }

    /// The box of cell `i`, grown for the rays' rounding at its walls (as
    /// the build's blocks are).
    fn cell_box(&self, i: usize) -> Aabb {
        let n = self.n;
        let cell = self.bounds.size() / n as f64;
        let c = DVec3::new((i % n) as f64, ((i / n) % n) as f64, (i / (n * n)) as f64);
        let lo = self.bounds.min + c * cell;
        Aabb::new(lo, lo + cell)
            .expand(1e-7 * cell.max_element() + 1e-12 * (1.0 + lo.abs().max_element()))
    }

    /// The block that holds cell `i`.
    fn block(&self, i: usize) -> usize {
        // Powers of two: shifts and masks, not divisions, on the hot path.
        let (shift, b) = (self.n.trailing_zeros(), self.blocks_per_axis);
        let side = (self.n / b).trailing_zeros();
        let mask = self.n - 1;
        let (x, y, z) = (i & mask, (i >> shift) & mask, i >> (2 * shift));
        (((z >> side) * b + (y >> side)) * b) + (x >> side)
    }

    /// The box of block `k`, grown further than its cells' boxes (so that
    /// each lies inside its block's).
    fn block_box(&self, k: usize) -> Aabb {
        let b = self.blocks_per_axis;
        let side = self.bounds.size() / b as f64;
        let c = DVec3::new((k % b) as f64, ((k / b) % b) as f64, (k / (b * b)) as f64);
        let lo = self.bounds.min + c * side;
        let scale = self
            .bounds
            .min
            .abs()
            .max(self.bounds.max.abs())
            .max_element();
        let cell = self.bounds.size().max_element() / self.n as f64;
        Aabb::new(lo, lo + side).expand(1e-6 * cell + 1e-11 * (1.0 + scale))
    }

    /// The field as cell `i` sees it: pruned to the cell's block where
    /// views pay (equal values there), else `field` itself.
    pub(crate) fn view<'a>(&'a self, field: &'a Field, i: usize) -> &'a Field {
        if self.views.is_empty() {
            return field;
        }
        let k = self.block(i);
        self.views[k].get_or_init(|| field.prune(&self.block_box(k)))
    }

    /// The gradient bound over surface cell `i` (from [`Cells::walk`]),
    /// computed once from the cell's view; `None` where the field knows no
    /// slope there.
    pub(crate) fn gradient(&self, field: &Field, i: usize) -> Option<[Interval; 3]> {
        if self.grads.is_empty() {
            return None;
        }
        let (row, x) = (i >> self.n.trailing_zeros(), i & (self.n - 1));
        let below = self.row_bits[row] & ((1u64 << x) - 1);
        let slot = self.row_base[row] as usize + below.count_ones() as usize;
        *self.grads[slot].get_or_init(|| self.view(field, i).bound_gradient(&self.cell_box(i)))
    }

    /// Calls `f(class, a, b, cell)` for the runs of cells of one class
    /// along the ray within `[t0, t1]`, in order (3-D DDA, Amanatides &
    /// Woo). Each surface cell is a run of its own, and `cell` is its
    /// index (for [`Cells::gradient`]). `[t0, t1]` is already clipped to
    /// the grid's box (the robust walk clips to it first).
    pub(crate) fn walk(
        &self,
        ray: &Ray,
        t0: f64,
        t1: f64,
        mut f: impl FnMut(Class, f64, f64, usize) -> bool,
    ) {
        if t0 > t1 || t0.is_nan() || t1.is_nan() {
            return;
        }
        let n = self.n as i64;
        let cell = self.bounds.size() / self.n as f64;
        let start = ray.at(t0);
        let rel = (start - self.bounds.min) / cell;
        let mut idx = [0i64; 3];
        let mut step = [0i64; 3];
        let mut t_max = [f64::INFINITY; 3];
        let mut t_delta = [f64::INFINITY; 3];
        let d = ray.dir.to_array();
        // The ray meets the walls `min + e·cell` of axis k at
        // `base[k] + e·per[k]`: one multiply-add per wall, no division on
        // the walk (and `1/per` maps a time back to a cell).
        let mut base = [0.0; 3];
        let mut per = [0.0; 3];
        let mut inv_per = [0.0; 3];
        for k in 0..3 {
            idx[k] = floor(rel[k]).clamp(0, n - 1);
            if d[k] != 0.0 {
                base[k] = (self.bounds.min[k] - ray.origin[k]) / d[k];
                per[k] = cell[k] / d[k];
                inv_per[k] = d[k] / cell[k];
                step[k] = if d[k] > 0.0 { 1 } else { -1 };
                let edge = if d[k] > 0.0 { idx[k] + 1 } else { idx[k] };
                t_max[k] = base[k] + edge as f64 * per[k];
                t_delta[k] = per[k].abs();
            }
        }
        let mut a = t0;
        let mut run: Option<(Class, f64, usize)> = None;
        loop {
            let i = ((idx[2] * n + idx[1]) * n + idx[0]) as usize;
            // In a block of one class the ray leaves by the block's walls.
            let level = self.skip[i];
            let k = self.class[i];
            let (axis, wall) = match level {
                0 => {
                    let axis = if t_max[0] <= t_max[1] && t_max[0] <= t_max[2] {
                        0
                    } else if t_max[1] <= t_max[2] {
                        1
                    } else {
                        2
                    };
                    (axis, t_max[axis])
                }
                _ => {
                    let sk = 1i64 << level;
                    let (mut axis, mut tw) = (0, f64::INFINITY);
                    for j in 0..3 {
                        if step[j] != 0 {
                            let lo = idx[j] & !(sk - 1);
                            let edge = if step[j] > 0 { lo + sk } else { lo };
                            let w = base[j] + edge as f64 * per[j];
                            if w < tw {
                                (axis, tw) = (j, w);
                            }
                        }
                    }
                    (axis, tw)
                }
            };
            let b = wall.min(t1).max(a);
            match run {
                Some((c, ..)) if c == k && k != Class::Surface => {}
                Some((c, s, j)) => {
                    if !f(c, s, a, j) {
                        return;
                    }
                    run = Some((k, a, i));
                }
                None => run = Some((k, a, i)),
            }
            a = b;
            if b >= t1 {
                break;
            }
            if level == 0 {
                idx[axis] += step[axis];
                if idx[axis] < 0 || idx[axis] >= n {
                    break;
                }
                t_max[axis] += t_delta[axis];
                continue;
            }
            // Past the block: the next cell along the exit axis, and on the
            // others the cell that holds the exit point (within the block).
            let sk = 1i64 << level;
            for j in 0..3 {
                let lo = idx[j] & !(sk - 1);
                idx[j] = if j == axis {
                    if step[j] > 0 {
                        lo + sk
                    } else {
                        lo - 1
                    }
                } else {
                    // The cell that holds the exit point (a still axis keeps its).
                    match step[j] {
                        0 => idx[j],
                        _ => floor((b - base[j]) * inv_per[j]).clamp(lo, lo + sk - 1),
                    }
                };
            }
            if idx[axis] < 0 || idx[axis] >= n {
                break;
            }
            for j in 0..3 {
                if step[j] != 0 {
                    let edge = if step[j] > 0 { idx[j] + 1 } else { idx[j] };
                    t_max[j] = base[j] + edge as f64 * per[j];
                }
            }
        }
        if let Some((c, s, j)) = run {
            f(c, s, t1, j);
        }
    }
}

/// `⌊x⌋` as an integer, saturating, without a call into libm (x86-64's
/// baseline has no rounding instruction): the walk takes one per block.
#[inline]
fn floor(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t - 1
    } else {
        t
    }
}

/// Per cell of an `m`³ grid, the level of the biggest aligned block
/// around it (`2^l` cells a side, `l ≤ MAX_SKIP`) whose cells all share
/// its class, surface cells excepted (level 0): built bottom up, a block
/// uniform when its eight halves are and agree.
fn skip_levels(class: &[Class], m: usize) -> Vec<u8> {
    let mut skip = vec![0u8; class.len()];
    // `same[b]`: the class all cells of block b share at this level.
    let mut same: Vec<Option<Class>> = class
        .iter()
        .map(|&k| (k != Class::Surface).then_some(k))
        .collect();
    let mut side = m;
    for level in 1..=MAX_SKIP {
        if side < 2 {
            break;
        }
        let half = side / 2;
        let next: Vec<Option<Class>> = (0..half * half * half)
            .map(|b| {
                let (x, y, z) = (
                    2 * (b % half),
                    2 * ((b / half) % half),
                    2 * (b / (half * half)),
                );
                let first = same[(z * side + y) * side + x]?;
                (0..8)
                    .all(|c| {
                        let (dx, dy, dz) = (c & 1, (c >> 1) & 1, c >> 2);
                        same[((z + dz) * side + y + dy) * side + x + dx] == Some(first)
                    })
                    .then_some(first)
            })
            .collect();
        let s = 1usize << level;
        for (b, k) in next.iter().enumerate() {
            if k.is_some() {
                let (x, y, z) = (b % half, (b / half) % half, b / (half * half));
                fill(&mut skip, m, [x * s, y * s, z * s], s, level as u8);
            }
        }
        same = next;
        side = half;
    }
    skip
}

/// Sets the cells of the block at `c` of `s` cells a side to `k`.
fn fill<T: Copy>(class: &mut [T], n: usize, c: [usize; 3], s: usize, k: T) {
    for z in c[2]..c[2] + s {
        for y in c[1]..c[1] + s {
            let row = (z * n + y) * n;
            class[row + c[0]..row + c[0] + s].fill(k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use blobtree_field::{BlobTree, Node, Shape, ShapeLeaf};

    fn ball() -> Field {
        Field::compile(&BlobTree {
            root: Node::Shape(ShapeLeaf {
                shape: Shape::Superellipsoid { e: 0.5, n: 0.5 },
                material: None,
            }),
            iso: 0.5,
        })
        .unwrap()
    }

    #[test]
    fn cells_agree_with_the_field_where_settled() {
        let f = ball();
        let region = Aabb::cube(DVec3::ZERO, 1.0);
        let cells = Cells::build(&f, &region).unwrap();
        let m = cells.n;
        assert!(m >= 32, "grid of {m}");
        let cell = region.size() / m as f64;
        let mut surface = 0;
        for (i, &k) in cells.class.iter().enumerate() {
            let (x, y, z) = (i % m, (i / m) % m, i / (m * m));
            let c = region.min + (DVec3::new(x as f64, y as f64, z as f64) + 0.5) * cell;
            let inside = f.value(c) > f.iso();
            match k {
                Class::Inside => assert!(inside),
                Class::Outside => assert!(!inside),
                Class::Surface => surface += 1,
            }
        }
        assert!(surface < m * m * m / 4, "{surface} surface cells");
    }

    /// iso.pov's gyroid shell in a ball, as a function leaf.
    fn gyroid() -> Field {
        // Inside where the function is below 0 (as a shape's distance).
        let f = blobtree_field::Function::new(
            "max(sqrt(x*x + y*y + z*z) - 1.8, abs(sin(3*x)*cos(3*y) + sin(3*y)*cos(3*z) \
             + sin(3*z)*cos(3*x)) - 0.35)",
        )
        .with_clip(Some(Aabb::cube(DVec3::ZERO, 2.0)));
        Field::compile(&BlobTree {
            root: Node::Shape(ShapeLeaf {
                shape: Shape::Function(f),
                material: None,
            }),
            iso: 0.5,
        })
        .unwrap()
    }

    #[test]
    fn cell_gradients_hold_the_field_gradient_and_only_where_they_tell() {
        let f = gyroid();
        let region = crate::robust::walk_region(&f);
        let cells = Cells::build(&f, &region).unwrap();
        assert!(
            !cells.grads.is_empty(),
            "a smooth function caches its gradients"
        );
        let m = cells.n;
        let cell = region.size() / m as f64;
        let (mut checked, mut telling) = (0, 0);
        let surface = (0..m * m * m).filter(|&i| cells.class[i] == Class::Surface);
        for i in surface.step_by(97) {
            let Some(g) = cells.gradient(&f, i) else {
                continue;
            };
            telling += usize::from(g.iter().any(|c| c.lo > 0.0 || c.hi < 0.0));
            let lo = region.min
                + DVec3::new((i % m) as f64, ((i / m) % m) as f64, (i / (m * m)) as f64) * cell;
            for k in 0..27 {
                let u = DVec3::new((k % 3) as f64, ((k / 3) % 3) as f64, (k / 9) as f64) * 0.5;
                let p = lo + u * cell;
                let (_, grad) = f.value_and_gradient(p);
                for a in 0..3 {
                    assert!(g[a].contains(grad[a]), "cell {i} at {p}: {g:?} vs {grad}");
                }
                checked += 1;
            }
            // Asked again, the same box (computed once).
            assert_eq!(cells.gradient(&f, i), Some(g));
        }
        assert!(
            checked > 1000 && 2 * telling > checked / 27,
            "{checked} {telling}"
        );
        // A shape that knows no slope keeps no cache.
        let b = ball();
        let cells = Cells::build(&b, &Aabb::cube(DVec3::ZERO, 1.0)).unwrap();
        assert!(cells.grads.is_empty());
        assert_eq!(cells.gradient(&b, 0), None);
    }

    /// A sum of six blobs written out: each block drops the terms it is
    /// out of reach of (fidget's simplification), and its view gives the
    /// field's values bit for bit there.
    #[test]
    fn block_views_drop_far_terms_and_keep_the_values() {
        let centres = [
            (-1.0, 0.0, 0.0),
            (1.0, 0.2, 0.0),
            (0.0, 1.1, 0.3),
            (0.2, -1.0, -0.4),
            (0.0, 0.0, 1.2),
            (-0.3, 0.1, -1.1),
        ];
        let terms: Vec<String> = centres
            .iter()
            .map(|(x, y, z)| format!("b(x - {x:?}, y - {y:?}, z - {z:?})"))
            .collect();
        let f = blobtree_field::Function::new(format!("0.5 - ({})", terms.join(" + ")))
            .with_param("R", 0.9)
            .with_function("b(p, q, s) = max(1 - (p*p + q*q + s*s) / (R*R), 0)^2")
            .with_clip(Some(Aabb::cube(DVec3::ZERO, 2.2)));
        let field = Field::compile(&BlobTree {
            root: Node::Shape(ShapeLeaf {
                shape: Shape::Function(f),
                material: None,
            }),
            iso: 0.5,
        })
        .unwrap();
        let region = crate::robust::walk_region(&field);
        let cells = Cells::build(&field, &region).unwrap();
        assert!(!cells.views.is_empty(), "views pay for a sum of far terms");
        let m = cells.n;
        let cell = region.size() / m as f64;
        let mut shorter = 0;
        let surface = (0..m * m * m).filter(|&i| cells.class[i] == Class::Surface);
        for i in surface.step_by(53) {
            let view = cells.view(&field, i);
            shorter += usize::from(view.work() < field.work());
            let lo = region.min
                + DVec3::new((i % m) as f64, ((i / m) % m) as f64, (i / (m * m)) as f64) * cell;
            for k in 0..27 {
                let u = DVec3::new((k % 3) as f64, ((k / 3) % 3) as f64, (k / 9) as f64) * 0.5;
                let p = lo + u * cell;
                assert_eq!(
                    view.value(p).to_bits(),
                    field.value(p).to_bits(),
                    "cell {i} at {p}"
                );
                assert_eq!(view.gradient(p), field.gradient(p), "cell {i} at {p}");
            }
        }
        assert!(shorter > 10, "{shorter} shorter views");
    }

    #[test]
    fn the_walk_covers_the_ray_in_order() {
        let f = ball();
        let region = Aabb::cube(DVec3::ZERO, 1.0);
        let cells = Cells::build(&f, &region).unwrap();
        for (o, d) in [
            (DVec3::new(-3.0, 0.1, 0.2), DVec3::X),
            (DVec3::new(2.0, 2.5, -1.5), DVec3::new(-1.0, -1.2, 0.7)),
            (DVec3::new(0.3, -4.0, 0.0), DVec3::Y * 2.0),
            (DVec3::ZERO, DVec3::new(0.0, 0.0, -1.0)),
        ] {
            let ray = Ray { origin: o, dir: d };
            let (a0, b0) = region.clip_ray(&ray, 0.0, 100.0).unwrap();
            let mut t = a0;
            let mut saw_inside = false;
            cells.walk(&ray, a0, b0, |k, a, b, _| {
                assert!((a - t).abs() < 1e-12 && b >= a, "{a} after {t}");
                t = b;
                saw_inside |= k == Class::Inside;
                true
            });
            assert!((t - b0).abs() < 1e-12, "ended at {t}, not {b0}");
            assert!(saw_inside);
        }
    }

    /// Skipped blocks hold one class, and every run the walk reports has
    /// the class of the cells it crosses (sampled along it), on rays in
    /// all directions through a grid with big empty blocks.
    #[test]
    fn skipped_blocks_hold_one_class_and_runs_match_their_cells() {
        let f = ball();
        let region = Aabb::cube(DVec3::new(0.4, 0.0, 0.0), 1.6);
        let cells = Cells::build(&f, &region).unwrap();
        let n = cells.n;
        assert!(cells.skip.iter().any(|&l| l >= 3), "no big blocks");
        for (i, &l) in cells.skip.iter().enumerate() {
            let s = 1usize << l;
            let c = [i % n, (i / n) % n, i / (n * n)].map(|c| c & !(s - 1));
            for j in 0..s * s * s {
                let (x, y, z) = (c[0] + j % s, c[1] + (j / s) % s, c[2] + j / (s * s));
                assert_eq!(cells.class[(z * n + y) * n + x], cells.class[i]);
            }
        }
        let class_at = |p: DVec3| {
            let r = (p - region.min) / (region.size() / n as f64);
            let [x, y, z] = r.to_array().map(|v| (v.floor() as usize).min(n - 1));
            cells.class[(z * n + y) * n + x]
        };
        let mut rng = blobtree_testing::Rng(12345);
        for _ in 0..300 {
            let o = rng.vec(4.0);
            let d = rng.vec(1.0);
            let ray = Ray { origin: o, dir: d };
            let Some((a0, b0)) = region.clip_ray(&ray, 0.0, 100.0) else {
                continue;
            };
            let mut t = a0;
            cells.walk(&ray, a0, b0, |k, a, b, _| {
                assert!((a - t).abs() < 1e-9 && b >= a);
                t = b;
                // Away from the walls, where rounding picks either cell.
                let margin = 1e-6 * (b0 - a0);
                for q in 1..8 {
                    let u = a + (b - a) * q as f64 / 8.0;
                    if u - a > margin && b - u > margin {
                        assert_eq!(class_at(ray.at(u)), k, "at t = {u} in [{a}, {b}]");
                    }
                }
                true
            });
            assert!((t - b0).abs() < 1e-9);
        }
    }
}

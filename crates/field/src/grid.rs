//! Sampling a regular grid with hierarchical pruning: each block of the
//! grid is evaluated against only the primitives whose support meets it,
//! and blocks no primitive reaches are filled with a constant.

use crate::{Aabb, Field};
use glam::{DVec3, UVec3};

/// A regular grid of sample points `origin + step · (i, j, k)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// The sample at index (0, 0, 0).
    pub origin: DVec3,
    /// Spacing per axis.
    pub step: DVec3,
    /// Samples per axis.
    pub dims: UVec3,
}

impl Grid {
    /// A grid of `n` samples along the longest side of `b` (at least 2),
    /// with equal spacing on every axis, covering `b`.
    pub fn covering(b: &Aabb, n: u32) -> Grid {
        let n = n.max(2);
        let h = b.size().max_element() / f64::from(n - 1);
        let dims = (b.size() / h).round().as_uvec3() + UVec3::ONE;
        Grid {
            origin: b.min,
            step: DVec3::splat(h),
            dims: dims.max(UVec3::splat(2)),
        }
    }

    /// Total number of samples.
    pub fn len(&self) -> usize {
        self.dims.x as usize * self.dims.y as usize * self.dims.z as usize
    }

    /// True for a grid without samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The sample point at index (i, j, k).
    #[inline]
    pub fn point(&self, i: u32, j: u32, k: u32) -> DVec3 {
        self.origin + self.step * DVec3::new(f64::from(i), f64::from(j), f64::from(k))
    }

    /// Linear index of (i, j, k): x fastest.
    #[inline]
    pub fn index(&self, i: u32, j: u32, k: u32) -> usize {
        i as usize + self.dims.x as usize * (j as usize + self.dims.y as usize * k as usize)
    }

    /// The box spanned by the samples with indices in `[lo, hi)`.
    fn block_box(&self, lo: UVec3, hi: UVec3) -> Aabb {
        Aabb::new(
            self.point(lo.x, lo.y, lo.z),
            self.point(hi.x - 1, hi.y - 1, hi.z - 1),
        )
    }
}

/// Blocks at or below this many samples are evaluated as one batch.
const LEAF_SAMPLES: u32 = 512;

impl Field {
    /// Values at every point of `grid`, x fastest: `out[grid.index(i, j, k)]
    /// = value(grid.point(i, j, k))`, bit for bit, at the cost of pruned
    /// evaluation. Panics if `out.len() != grid.len()`.
    pub fn values_on_grid(&self, grid: &Grid, out: &mut [f64]) {
        assert_eq!(
            out.len(),
            grid.len(),
            "output length differs from the grid's"
        );
        let mut scratch = Scratch::default();
        fill(self, grid, UVec3::ZERO, grid.dims, out, &mut scratch);
    }
}

impl Field {
    /// Values at the samples with indices in `[lo, hi)` of `grid`, x
    /// fastest within the block: bit for bit `value(grid.point(i, j, k))`,
    /// so neighbouring blocks agree on the samples they share. A plain sum
    /// of point primitives takes the separable path. Panics if `out` does
    /// not have one entry per sample.
    pub fn values_on_block(&self, grid: &Grid, lo: UVec3, hi: UVec3, out: &mut [f64]) {
        let n = hi - lo;
        assert_eq!(
            out.len(),
            (n.x * n.y * n.z) as usize,
            "output length differs from the block's"
        );
        let mut s = Scratch::default();
        match self.point_primitives() {
            Some(prims) => {
                let rows = (n.x as usize, (n.x * n.y) as usize);
                separable_points(prims, grid, lo, hi, out, &mut s, rows);
            }
            None => {
                let mut pts = Vec::with_capacity(out.len());
                for k in lo.z..hi.z {
                    for j in lo.y..hi.y {
                        for i in lo.x..hi.x {
                            pts.push(grid.point(i, j, k));
                        }
                    }
                }
                self.values(&pts, out);
            }
        }
    }
}

#[derive(Default)]
struct Scratch {
    pts: Vec<DVec3>,
    vals: Vec<f64>,
    dx2: Vec<f64>,
    dy2: Vec<f64>,
    dz2: Vec<f64>,
}

/// A block whose field is a plain sum of point primitives: on a grid the
/// squared distance separates, d² = (dx² + dy²) + dz², with the same
/// operations in the same order as [`crate::Primitive::value`], so the same
/// bits, at two additions per sample and primitive.
/// Row `(j, k)`'s samples `(lo.x.., j, k)` start in `out` at
/// `(j - lo.y) · rows.0 + (k - lo.z) · rows.1`.
fn separable_points(
    prims: &[crate::Primitive],
    g: &Grid,
    lo: UVec3,
    hi: UVec3,
    out: &mut [f64],
    s: &mut Scratch,
    rows: (usize, usize),
) {
    let row = |j: u32, k: u32| (j - lo.y) as usize * rows.0 + (k - lo.z) as usize * rows.1;
    let nx = (hi.x - lo.x) as usize;
    for k in lo.z..hi.z {
        for j in lo.y..hi.y {
            let row = row(j, k);
            out[row..row + nx].fill(0.0);
        }
    }
    for p in prims {
        let crate::Skeleton::Point { center: c } = p.skeleton else {
            unreachable!("point_primitives returns points only")
        };
        let axis = |v: &mut Vec<f64>, a: u32, b: u32, o: f64, h: f64, c: f64| {
            v.clear();
            v.extend((a..b).map(|i| {
                let d = (o + h * f64::from(i)) - c;
                d * d
            }));
        };
        axis(&mut s.dx2, lo.x, hi.x, g.origin.x, g.step.x, c.x);
        axis(&mut s.dy2, lo.y, hi.y, g.origin.y, g.step.y, c.y);
        axis(&mut s.dz2, lo.z, hi.z, g.origin.z, g.step.z, c.z);
        let kr = p.inv_radius_squared();
        let st = p.strength;
        let quartic = p.potential == crate::Potential::Quartic;
        // A compact potential adds exactly zero where q >= 1: only the
        // samples of the support's box, plus one on each side, are
        // visited. Beyond them q exceeds 1 by far more than rounding, so
        // the sums keep their bits.
        let span = |a: usize| -> (usize, usize) {
            let (l, h) = (lo[a], hi[a]);
            match p.potential.support() {
                Some(r) => {
                    let r = r * p.radius;
                    let at = |x: f64| (x - g.origin[a]) / g.step[a];
                    let i0 = (at(c[a] - r).floor() - 1.0).max(f64::from(l));
                    let i1 = (at(c[a] + r).ceil() + 2.0).min(f64::from(h));
                    if i0 >= i1 {
                        (0, 0)
                    } else {
                        ((i0 as u32 - l) as usize, (i1 as u32 - l) as usize)
                    }
                }
                None => (0, (h - l) as usize),
            }
        };
        let (x0, x1) = span(0);
        let (y0, y1) = span(1);
        let (z0, z1) = span(2);
        let dx2 = &s.dx2[x0..x1];
        // A row whose (dy² + dz²) alone is past the support adds zeros.
        let past = p
            .potential
            .support()
            .map_or(f64::INFINITY, |r| (r * p.radius).powi(2) * (1.0 + 1e-9));
        for (kk, dz2) in s.dz2.iter().enumerate().take(z1).skip(z0) {
            for (jj, dy2) in s.dy2.iter().enumerate().take(y1).skip(y0) {
                if dy2 + dz2 > past {
                    continue;
                }
                let row = row(lo.y + jj as u32, lo.z + kk as u32);
                let o = &mut out[row + x0..row + x1];
                if quartic {
                    for (o, dx2) in o.iter_mut().zip(dx2) {
                        let q = ((dx2 + dy2) + dz2) * kr;
                        let t = (1.0 - q).max(0.0);
                        *o += st * (t * t);
                    }
                } else {
                    for (o, dx2) in o.iter_mut().zip(dx2) {
                        *o += st * p.potential.value_q(((dx2 + dy2) + dz2) * kr);
                    }
                }
            }
        }
    }
}

fn fill(f: &Field, g: &Grid, lo: UVec3, hi: UVec3, out: &mut [f64], s: &mut Scratch) {
    let view = f.prune(&g.block_box(lo, hi));
    let n = hi - lo;
    if let Some(c) = view.as_constant() {
        for k in lo.z..hi.z {
            for j in lo.y..hi.y {
                let row = g.index(lo.x, j, k);
                out[row..row + n.x as usize].fill(c);
            }
        }
        return;
    }
    if n.x * n.y * n.z <= LEAF_SAMPLES || n.max_element() == 1 {
        if let Some(points) = view.point_primitives() {
            let base = g.index(lo.x, lo.y, lo.z);
            let rows = (g.dims.x as usize, (g.dims.x * g.dims.y) as usize);
            separable_points(points, g, lo, hi, &mut out[base..], s, rows);
            return;
        }
        s.pts.clear();
        for k in lo.z..hi.z {
            for j in lo.y..hi.y {
                for i in lo.x..hi.x {
                    s.pts.push(g.point(i, j, k));
                }
            }
        }
        s.vals.resize(s.pts.len(), 0.0);
        view.values(&s.pts, &mut s.vals);
        let mut v = s.vals.iter();
        for k in lo.z..hi.z {
            for j in lo.y..hi.y {
                let row = g.index(lo.x, j, k);
                for o in &mut out[row..row + n.x as usize] {
                    *o = *v.next().expect("one value per point");
                }
            }
        }
        return;
    }
    // Split the longest axes in half.
    let mid = lo + n / 2;
    let split = n.cmpge(UVec3::splat(2).max(n.max_element().div_ceil(2) * UVec3::ONE));
    for oct in 0..8u32 {
        let mut a = lo;
        let mut b = hi;
        let mut skip = false;
        for axis in 0..3 {
            let upper = oct & (1 << axis) != 0;
            if split.test(axis) {
                if upper {
                    a[axis] = mid[axis];
                } else {
                    b[axis] = mid[axis];
                }
            } else if upper {
                skip = true;
            }
        }
        if !skip {
            fill(&view, g, a, b, out, s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BlobTree, Node, Potential, Primitive, Skeleton};

    #[test]
    fn grid_values_equal_point_values() {
        let mut children = Vec::new();
        for i in 0..40 {
            let t = i as f64;
            children.push(Node::Primitive(Primitive {
                skeleton: Skeleton::Point {
                    center: DVec3::new(
                        (t * 0.37).sin() * 3.0,
                        (t * 0.71).cos() * 3.0,
                        (t * 1.3).sin() * 3.0,
                    ),
                },
                potential: if i % 3 == 0 {
                    Potential::Wyvill
                } else {
                    Potential::Quartic
                },
                radius: 0.8 + (i % 5) as f64 * 0.2,
                strength: if i % 10 == 7 { -0.6 } else { 1.0 },
                material: None,
            }));
        }
        let f = Field::compile(&BlobTree {
            root: Node::Blend { children },
            iso: 0.5,
        })
        .unwrap();
        let g = Grid::covering(
            &Aabb::new(DVec3::splat(-4.5), DVec3::new(4.5, 4.0, 3.0)),
            37,
        );
        let mut out = vec![f64::NAN; g.len()];
        f.values_on_grid(&g, &mut out);
        let mut nonzero = 0;
        for k in 0..g.dims.z {
            for j in 0..g.dims.y {
                for i in 0..g.dims.x {
                    let v = out[g.index(i, j, k)];
                    assert_eq!(
                        v.to_bits(),
                        f.value(g.point(i, j, k)).to_bits(),
                        "({i}, {j}, {k})"
                    );
                    nonzero += usize::from(v != 0.0);
                }
            }
        }
        assert!(nonzero > g.len() / 10);
        // Blocks of a pruned view: the separable path, bit for bit; and a
        // sum over only the terms whose boxes meet a point equals it too.
        let (lo, hi) = (UVec3::new(3, 5, 2), UVec3::new(20, 19, 30));
        let b = Aabb::new(
            g.point(lo.x, lo.y, lo.z),
            g.point(hi.x - 1, hi.y - 1, hi.z - 1),
        );
        let view = f.prune(&b);
        let n = hi - lo;
        let mut block = vec![f64::NAN; (n.x * n.y * n.z) as usize];
        view.values_on_block(&g, lo, hi, &mut block);
        let (prims, boxes) = view.blend_terms().expect("a plain sum");
        for k in lo.z..hi.z {
            for j in lo.y..hi.y {
                for i in lo.x..hi.x {
                    let p = g.point(i, j, k);
                    let want = f.value(p).to_bits();
                    let at = ((i - lo.x) + n.x * ((j - lo.y) + n.y * (k - lo.z))) as usize;
                    assert_eq!(block[at].to_bits(), want, "({i}, {j}, {k})");
                    let near = (0..prims.len())
                        .filter(|&q| boxes[q].contains(p))
                        .fold(0.0, |s, q| s + prims[q].value(p));
                    assert_eq!(near.to_bits(), want, "({i}, {j}, {k})");
                }
            }
        }
    }
}

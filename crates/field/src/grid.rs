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
    /// The grid as one line of text, `origin X Y Z step X Y Z dims I J K`,
    /// exact (shortest round-trip decimals): what mesh files record so that
    /// a later check measures on the grid the mesh was made on.
    pub fn to_record(&self) -> String {
        let (o, s, d) = (self.origin, self.step, self.dims);
        format!(
            "origin {:?} {:?} {:?} step {:?} {:?} {:?} dims {} {} {}",
            o.x, o.y, o.z, s.x, s.y, s.z, d.x, d.y, d.z
        )
    }

    /// Reads [`Grid::to_record`]'s line back; `None` unless it is one, with
    /// finite values, positive steps and at least 2 samples per axis.
    pub fn from_record(line: &str) -> Option<Grid> {
        let w: Vec<&str> = line.split_whitespace().collect();
        if w.len() != 12 || w[0] != "origin" || w[4] != "step" || w[8] != "dims" {
            return None;
        }
        let f = |i: usize| w[i].parse::<f64>().ok().filter(|v| v.is_finite());
        let u = |i: usize| w[i].parse::<u32>().ok().filter(|&v| v >= 2);
        let g = Grid {
            origin: DVec3::new(f(1)?, f(2)?, f(3)?),
            step: DVec3::new(f(5)?, f(6)?, f(7)?),
            dims: UVec3::new(u(9)?, u(10)?, u(11)?),
        };
        (g.step.min_element() > 0.0).then_some(g)
    }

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
        fill(self, grid, UVec3::ZERO, grid.dims, out);
    }
}

fn fill(f: &Field, g: &Grid, lo: UVec3, hi: UVec3, out: &mut [f64]) {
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
        // The block evaluator's sampling: separable for points.
        let base = g.index(lo.x, lo.y, lo.z);
        let rows = (g.dims.x as usize, (g.dims.x * g.dims.y) as usize);
        crate::BlockField::of_view(view, g, lo, hi - UVec3::ONE).sample_into(
            lo,
            hi,
            &mut out[base..],
            rows,
        );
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
            fill(&view, g, a, b, out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BlobTree, Node, Potential, Primitive, Skeleton};

    #[test]
    fn records_round_trip() {
        let g = Grid::covering(
            &Aabb::new(DVec3::new(-1.1, 0.3, -7.0), DVec3::new(2.0, 1.0 / 3.0, 5.5)),
            97,
        );
        assert_eq!(Grid::from_record(&g.to_record()), Some(g));
        for bad in [
            "",
            "origin 0 0 0 step 1 1 1 dims 2 2",
            "origin 0 0 NaN step 1 1 1 dims 2 2 2",
            "origin 0 0 0 step 1 0 1 dims 2 2 2",
            "origin 0 0 0 step 1 1 1 dims 2 1 2",
            "origin 0 0 0 steps 1 1 1 dims 2 2 2",
        ] {
            assert_eq!(Grid::from_record(bad), None, "{bad}");
        }
    }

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
        // Sums under an n-ary node (smooth union, union, CSG), with a
        // segment (no separable path) and under a translation and a
        // rotation: the block evaluator's cores of several sums.
        let half = |r: std::ops::Range<usize>| Node::Blend {
            children: children[r].to_vec(),
        };
        let segment = Node::Primitive(Primitive {
            skeleton: Skeleton::Segment {
                a: DVec3::new(-2.0, 0.0, 0.0),
                b: DVec3::new(2.0, 1.0, 0.5),
            },
            potential: Potential::Quartic,
            radius: 1.2,
            strength: 1.0,
            material: None,
        });
        let moved = |child: Node, t: crate::Transform| Node::Transform {
            transform: t,
            child: std::sync::Arc::new(child),
        };
        let smooth = Node::SmoothUnion {
            n: 3.0,
            children: vec![half(0..20), half(20..40), segment.clone()],
        };
        let roots = [
            Node::Blend {
                children: children.clone(),
            },
            smooth.clone(),
            Node::SmoothUnion {
                n: 2.5,
                children: vec![half(0..25), half(25..40)],
            },
            Node::Union {
                // A capsule whose ends meet (a point, by the segment path).
                children: vec![
                    half(0..20),
                    half(20..40),
                    Node::Primitive(Primitive::segment(
                        DVec3::splat(0.7),
                        DVec3::splat(0.7),
                        1.1,
                    )),
                ],
            },
            Node::Difference {
                children: vec![half(0..30), segment],
            },
            moved(
                smooth.clone(),
                crate::Transform::translate(DVec3::new(0.3, -0.2, 0.1)),
            ),
            moved(
                smooth,
                crate::Transform::from_affine(&glam::DAffine3::from_rotation_z(0.4)),
            ),
        ];
        for root in roots {
            let kind = root.kind();
            samples_equal_point_values(&BlobTree { root, iso: 0.5 }, kind);
        }
    }

    /// Grid and block samples are the bits of `Field::value`; block values
    /// and gradients equal the field's.
    fn samples_equal_point_values(tree: &BlobTree, kind: &str) {
        let f = Field::compile(tree).unwrap();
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
                        "{kind}: ({i}, {j}, {k})"
                    );
                    nonzero += usize::from(v != 0.0);
                }
            }
        }
        assert!(nonzero > g.len() / 10, "{kind}: {nonzero}");
        // A block's evaluator: samples bit for bit, and values and
        // gradients near each cell from its bins equal the field's.
        let (lo, hi) = (UVec3::new(3, 5, 2), UVec3::new(19, 18, 29));
        let blk = f.block(&g, lo, hi);
        let n = hi - lo + UVec3::ONE;
        let mut block = vec![f64::NAN; (n.x * n.y * n.z) as usize];
        blk.sample(&mut block);
        for k in lo.z..=hi.z {
            for j in lo.y..=hi.y {
                for i in lo.x..=hi.x {
                    let p = g.point(i, j, k);
                    let want = f.value(p).to_bits();
                    let at = ((i - lo.x) + n.x * ((j - lo.y) + n.y * (k - lo.z))) as usize;
                    assert_eq!(block[at].to_bits(), want, "{kind}: ({i}, {j}, {k})");
                    let cell = (UVec3::new(i, j, k) - lo).min(hi - lo - UVec3::ONE);
                    let (v, gr) = blk.value_and_gradient(p, cell);
                    assert_eq!(v.to_bits(), want, "{kind}: ({i}, {j}, {k})");
                    let e = (gr - f.gradient(p)).length();
                    assert!(
                        e <= 1e-12 * (1.0 + gr.length()),
                        "{kind}: ({i}, {j}, {k}) {e}"
                    );
                }
            }
        }
    }
}

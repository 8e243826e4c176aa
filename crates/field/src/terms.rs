//! The block evaluator's inner loops over primitives: a point primitive
//! sampled separably over a translated grid, any primitive over its
//! support box, and the sum of unpacked point terms near a cell. Each
//! does the operations of [`crate::Primitive::value`] (and its gradient)
//! in the same order, so the bits are the tape's.

use crate::{Aabb, Potential};
use glam::DVec3;

/// Adds one point primitive's values to a block of samples whose core-space
/// coordinates are `xs[axis][index]`: d² = (dx² + dy²) + dz², with the
/// same operations in the same order as [`crate::Primitive::value`], so the same
/// bits, at two additions per sample, over only the samples of its
/// support's box (plus one on each side) and the rows it reaches.
pub(crate) fn separable_point(
    p: &PointTerm,
    xs: &[Vec<f64>; 3],
    out: &mut [f64],
    rows: (usize, usize),
) {
    let c = p.center;
    let reach = p.potential.support().map(|r| r * p.radius);
    let span = |a: usize| -> (usize, usize) {
        let v = &xs[a];
        match reach {
            Some(r) => {
                let i0 = v.partition_point(|x| *x < c[a] - r).saturating_sub(1);
                let i1 = (v.partition_point(|x| *x <= c[a] + r) + 1).min(v.len());
                (i0, i1.max(i0))
            }
            None => (0, v.len()),
        }
    };
    let (x0, x1) = span(0);
    let (y0, y1) = span(1);
    let (z0, z1) = span(2);
    if x0 >= x1 || y0 >= y1 || z0 >= z1 {
        return;
    }
    // The squared distances along each axis over the span, on the stack
    // for a block's few samples (this runs once per point and block).
    let mut stack = [[0.0f64; SQUARES_ON_STACK]; 3];
    let mut heap: [Vec<f64>; 3] = Default::default();
    let [sx, sy, sz] = &mut stack;
    let [hx, hy, hz] = &mut heap;
    let dx2 = squares(&xs[0][x0..x1], c.x, sx, hx);
    let dy2 = squares(&xs[1][y0..y1], c.y, sy, hy);
    let dz2 = squares(&xs[2][z0..z1], c.z, sz, hz);
    // A row whose (dy² + dz²) alone is past the support adds zeros.
    let past = reach.map_or(f64::INFINITY, |r| r * r * (1.0 + 1e-9));
    let (kr, st) = (p.inv_r2, p.strength);
    let quartic = p.potential == Potential::Quartic;
    for (kk, dz2) in (z0..).zip(dz2) {
        for (jj, dy2) in (y0..).zip(dy2) {
            if dy2 + dz2 > past {
                continue;
            }
            let row = jj * rows.0 + kk * rows.1;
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

/// Samples per axis whose squared distances [`separable_point`] keeps on
/// the stack.
const SQUARES_ON_STACK: usize = 64;

/// `(x − c)²` for each `x`, in `stack` when they fit, else in `heap`.
fn squares<'a>(
    xs: &[f64],
    c: f64,
    stack: &'a mut [f64; SQUARES_ON_STACK],
    heap: &'a mut Vec<f64>,
) -> &'a [f64] {
    let sq = xs.iter().map(|x| {
        let d = x - c;
        d * d
    });
    if xs.len() <= SQUARES_ON_STACK {
        let s = &mut stack[..xs.len()];
        for (o, d) in s.iter_mut().zip(sq) {
            *o = d;
        }
        s
    } else {
        *heap = sq.collect();
        heap
    }
}

/// Adds one primitive's values to the samples (core coordinates
/// `xs[axis][index]`) inside its support box: outside it adds exact zeros,
/// so the sums keep the bits of [`crate::Primitive::value`] summed over all.
pub(crate) fn boxed_prim(
    p: &crate::Primitive,
    s: &Aabb,
    xs: &[Vec<f64>; 3],
    out: &mut [f64],
    rows: (usize, usize),
) {
    let span = |a: usize| {
        let v = &xs[a];
        (
            v.partition_point(|x| *x < s.min[a]),
            v.partition_point(|x| *x <= s.max[a]),
        )
    };
    let ((x0, x1), (y0, y1), (z0, z1)) = (span(0), span(1), span(2));
    if let crate::Skeleton::Segment { a, b } = p.skeleton {
        // A capsule: the segment's own terms hoisted out of the loop, the
        // same operations per sample as `Skeleton::closest_point` and
        // `Primitive::value`, so the same bits.
        let ab = b - a;
        let l2 = ab.length_squared();
        let (k, st) = (p.inv_radius_squared(), p.strength);
        for kk in z0..z1 {
            for j in y0..y1 {
                let row = j * rows.0 + kk * rows.1;
                for i in x0..x1 {
                    let x = DVec3::new(xs[0][i], xs[1][j], xs[2][kk]);
                    let c = if l2 == 0.0 {
                        a
                    } else {
                        a + ab * ((x - a).dot(ab) / l2).clamp(0.0, 1.0)
                    };
                    out[row + i] += st * p.potential.value_q((x - c).length_squared() * k);
                }
            }
        }
        return;
    }
    for k in z0..z1 {
        for j in y0..y1 {
            let row = j * rows.0 + k * rows.1;
            for i in x0..x1 {
                out[row + i] += p.value(DVec3::new(xs[0][i], xs[1][j], xs[2][k]));
            }
        }
    }
}

/// One point primitive, unpacked for the inner loops: the same operations
/// as [`crate::Primitive::value_and_gradient`], without the skeleton's dispatch.
#[derive(Clone, Copy)]
pub(crate) struct PointTerm {
    pub center: DVec3,
    pub radius: f64,
    pub inv_r2: f64,
    pub strength: f64,
    pub potential: Potential,
}

impl PointTerm {
    /// The sum over `near` of the terms' values and gradients at `x`. With
    /// `QUARTIC` every term is [`Potential::Quartic`], written out.
    #[inline(always)]
    pub(crate) fn sum<const QUARTIC: bool>(
        terms: &[PointTerm],
        near: &[u32],
        x: DVec3,
    ) -> (f64, DVec3) {
        let (mut v, mut g) = (0.0, DVec3::ZERO);
        for &k in near {
            let t = &terms[k as usize];
            if QUARTIC {
                // Branch-free: out of reach, s = 0 adds exact zeros.
                let d = x - t.center;
                let q = d.length_squared() * t.inv_r2;
                let s = (1.0 - q).max(0.0);
                v += t.strength * (s * s);
                g += 2.0 * d * (t.strength * (-2.0 * s) * t.inv_r2);
            } else {
                let d = x - t.center;
                let q = d.length_squared() * t.inv_r2;
                v += t.strength * t.potential.value_q(q);
                g += 2.0 * d * (t.strength * t.potential.derivative_q(q) * t.inv_r2);
            }
        }
        (v, g)
    }
}

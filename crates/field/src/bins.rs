//! The primitives near each bin of `BIN³` cells of a block: what the block
//! evaluator sums for a value and gradient near a cell.

use crate::{Aabb, Grid};
use glam::{DVec3, UVec3};

/// Cells per side of the bins that list the primitives near a point.
const BIN: u32 = 4;

/// The primitives whose boxes meet each bin of `BIN³` cells of a block, in
/// evaluation order (a compressed row per bin).
pub(crate) struct Bins {
    dims: UVec3,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Bins {
    /// `ball(k)`, when given, is a ball outside of which primitive `k` is
    /// exactly zero: bins its box meets but its ball does not drop it.
    pub(crate) fn new(
        boxes: &[Aabb],
        g: &Grid,
        lo: UVec3,
        hi: UVec3,
        ball: impl Fn(usize) -> Option<(DVec3, f64)>,
    ) -> Bins {
        let cells = hi - lo;
        let dims = UVec3::new(
            cells.x.div_ceil(BIN).max(1),
            cells.y.div_ceil(BIN).max(1),
            cells.z.div_ceil(BIN).max(1),
        );
        // Bin boundaries per axis: bin t spans [edge[a][t], edge[a][t + 1]].
        let edge: [Vec<f64>; 3] = std::array::from_fn(|a| {
            (0..=dims[a])
                .map(|t| {
                    let mut c = lo;
                    c[a] = (lo[a] + t * BIN).min(hi[a]);
                    g.point(c.x, c.y, c.z)[a]
                })
                .collect()
        });
        let mut d2: [Vec<f64>; 3] = std::array::from_fn(|a| vec![0.0; dims[a] as usize]);
        // (bin, primitive) pairs, primitives in order within each bin.
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for (k, b) in boxes.iter().enumerate() {
            // Per axis, the bins the box meets, and each one's squared
            // distance from the ball's centre (zero when it holds it).
            let mut range = [(0u32, 0u32); 3];
            let c = ball(k);
            let mut empty = false;
            for a in 0..3 {
                let e = &edge[a];
                let first = (0..dims[a]).find(|&t| b.min[a] <= e[t as usize + 1]);
                let last = (0..dims[a]).rev().find(|&t| b.max[a] >= e[t as usize]);
                match (first, last) {
                    (Some(f), Some(l)) if f <= l => range[a] = (f, l),
                    _ => empty = true,
                }
                for t in range[a].0..=range[a].1 {
                    d2[a][t as usize] = match c {
                        Some((cc, _)) => {
                            let (s0, s1) = (e[t as usize], e[t as usize + 1]);
                            let d = (s0 - cc[a]).max(cc[a] - s1).max(0.0);
                            d * d
                        }
                        None => 0.0,
                    };
                }
            }
            if empty {
                continue;
            }
            let r2 = c.map_or(f64::INFINITY, |(_, r)| r * r);
            for z in range[2].0..=range[2].1 {
                for y in range[1].0..=range[1].1 {
                    let dyz = d2[2][z as usize] + d2[1][y as usize];
                    for x in range[0].0..=range[0].1 {
                        if dyz + d2[0][x as usize] <= r2 {
                            pairs.push((x + dims.x * (y + dims.y * z), k as u32));
                        }
                    }
                }
            }
        }
        let nbins = (dims.x * dims.y * dims.z) as usize;
        let mut count = vec![0u32; nbins + 1];
        for &(b, _) in &pairs {
            count[b as usize + 1] += 1;
        }
        for b in 0..nbins {
            count[b + 1] += count[b];
        }
        let mut fill = count.clone();
        let mut items = vec![0u32; pairs.len()];
        for &(b, k) in &pairs {
            items[fill[b as usize] as usize] = k;
            fill[b as usize] += 1;
        }
        Bins {
            dims,
            start: count,
            items,
        }
    }

    /// The primitives near the cell with block-local coordinates `p`.
    #[inline]
    pub(crate) fn near(&self, p: UVec3) -> &[u32] {
        let b = (p / BIN).min(self.dims - UVec3::ONE);
        let b = (b.x + self.dims.x * (b.y + self.dims.y * b.z)) as usize;
        &self.items[self.start[b] as usize..self.start[b + 1] as usize]
    }
}

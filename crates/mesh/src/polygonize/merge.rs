//! The blocks joined into one mesh, in block order.

use crate::Mesh;
use glam::DVec3;
use rayon::prelude::*;

/// One block's share of the mesh.
#[derive(Default)]
pub(super) struct BlockOut {
    /// Vertices: the block's own edge vertices (by ascending edge key),
    /// then copies of the vertices on its upper faces (its neighbours'),
    /// then its loop centres.
    pub(super) pos: Vec<DVec3>,
    /// Unit outward normals (f32: the exports' precision, and a smaller
    /// peak while thousands of blocks wait for the merge).
    pub(super) normal: Vec<glam::Vec3>,
    pub(super) own_edges: u32,
    /// Per copy: its edge key and the block that owns it.
    pub(super) foreign: Vec<(u64, u32)>,
    /// Own vertices on the block's lower faces, as (edge key, index), by
    /// key: where the neighbours below find their copies.
    pub(super) lower: Vec<(u64, u32)>,
    /// Triangles over the indices of `pos`.
    pub(super) triangles: Vec<[u32; 3]>,
    /// The feature vertices among the loop centres (indices of `pos`).
    pub(super) features: Vec<u32>,
}

impl BlockOut {
    /// Vertices this block adds to the mesh.
    fn added(&self) -> usize {
        self.pos.len() - self.foreign.len()
    }
}

/// Joins the blocks in block order, so the mesh is the same for any
/// thread count. Each block adds its own vertices (those on edges whose
/// lower end lies in it, below its upper faces) and its loop centres; a
/// vertex on an upper face is the neighbour's, found in the neighbour's
/// lower-face table. No global sort or hash: the cost is linear. Returns
/// the mesh and its feature vertices, in order.
pub(super) fn merge(blocks: Vec<BlockOut>) -> (Mesh, Vec<u32>) {
    let mut base = Vec::with_capacity(blocks.len() + 1);
    base.push(0usize);
    for b in &blocks {
        base.push(base.last().copied().unwrap_or(0) + b.added());
    }
    // Each copied vertex's index in the mesh. A copy its owner lacks
    // cannot happen while neighbours sample alike (`values_on_block` is
    // bit for bit); should it, the copy is added after all blocks, at its
    // unrefined start, rather than leave a hole.
    let found: Vec<Vec<Option<u32>>> = blocks
        .par_iter()
        .map(|b| {
            b.foreign
                .iter()
                .map(|&(key, owner)| {
                    let o = &blocks[owner as usize];
                    let at = o.lower.binary_search_by_key(&key, |&(k, _)| k).ok()?;
                    Some((base[owner as usize] + o.lower[at].1 as usize) as u32)
                })
                .collect()
        })
        .collect();
    let mut orphans: Vec<(DVec3, glam::Vec3)> = Vec::new();
    let mut next = base[blocks.len()];
    let remote: Vec<Vec<u32>> = blocks
        .iter()
        .zip(found)
        .map(|(b, r)| {
            r.into_iter()
                .enumerate()
                .map(|(j, ix)| {
                    ix.unwrap_or_else(|| {
                        let l = b.own_edges as usize + j;
                        orphans.push((b.pos[l], b.normal[l]));
                        next += 1;
                        (next - 1) as u32
                    })
                })
                .collect()
        })
        .collect();
    let vertices = next;
    let features: Vec<u32> = blocks
        .iter()
        .zip(&base)
        .flat_map(|(b, &base)| {
            let copies = b.foreign.len();
            b.features
                .iter()
                .map(move |&i| (base + i as usize - copies) as u32)
        })
        .collect();
    let triangles: usize = blocks.iter().map(|b| b.triangles.len()).sum();
    let mut mesh = Mesh {
        positions: vec![DVec3::ZERO; vertices],
        normals: vec![glam::Vec3::ZERO; vertices],
        colors: Vec::new(),
        triangles: vec![[0; 3]; triangles],
        grid: None,
        materials: Vec::new(),
        triangle_materials: Vec::new(),
    };
    {
        let mut pos_rest = &mut mesh.positions[..];
        let mut nrm_rest = &mut mesh.normals[..];
        let mut tri_rest = &mut mesh.triangles[..];
        let mut parts = Vec::with_capacity(blocks.len());
        for (bi, (b, r)) in blocks.into_iter().zip(remote).enumerate() {
            let (p, pr) = pos_rest.split_at_mut(b.added());
            let (n, nr) = nrm_rest.split_at_mut(b.added());
            let (t, tr) = tri_rest.split_at_mut(b.triangles.len());
            (pos_rest, nrm_rest, tri_rest) = (pr, nr, tr);
            parts.push((b, r, base[bi], p, n, t));
        }
        for ((p, n), (op, on)) in pos_rest.iter_mut().zip(nrm_rest).zip(&orphans) {
            *p = *op;
            *n = *on;
        }
        parts.into_par_iter().for_each(|(b, r, base, p, n, t)| {
            let own = b.own_edges as usize;
            let copies = b.foreign.len();
            let kept = b.pos[..own].iter().chain(&b.pos[own + copies..]);
            let kept_n = b.normal[..own].iter().chain(&b.normal[own + copies..]);
            for ((d, dn), (s, sn)) in p.iter_mut().zip(n.iter_mut()).zip(kept.zip(kept_n)) {
                *d = *s;
                *dn = *sn;
            }
            let map = |i: u32| {
                let i = i as usize;
                if i < own {
                    (base + i) as u32
                } else if i < own + copies {
                    r[i - own]
                } else {
                    (base + i - copies) as u32
                }
            };
            for (d, s) in t.iter_mut().zip(&b.triangles) {
                *d = [map(s[0]), map(s[1]), map(s[2])];
            }
        });
    }
    (mesh, features)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn v(x: f64) -> DVec3 {
        DVec3::splat(x)
    }

    #[test]
    fn merge_resolves_copies_and_keeps_an_orphan() {
        // Block 0: own vertices 0 and 1, copies of keys 7 (block 1 owns it)
        // and 9 (block 1 lacks it), one centre.
        let b0 = BlockOut {
            pos: vec![v(0.0), v(1.0), v(7.0), v(9.0), v(5.0)],
            normal: vec![glam::Vec3::X; 5],
            own_edges: 2,
            foreign: vec![(7, 1), (9, 1)],
            lower: vec![],
            triangles: vec![[0, 1, 2], [1, 3, 4]],
            features: vec![4],
        };
        // Block 1: own vertices with keys 3 and 7 on its lower face.
        let b1 = BlockOut {
            pos: vec![v(3.0), v(7.5)],
            normal: vec![glam::Vec3::Y; 2],
            own_edges: 2,
            foreign: vec![],
            lower: vec![(3, 0), (7, 1)],
            triangles: vec![[0, 1, 0]],
            features: vec![],
        };
        let (m, features) = merge(vec![b0, b1]);
        assert_eq!(features, vec![2]);
        // Block 0 adds 0, 1 and its centre; block 1 adds 3 and 7.5; the
        // orphan copy of key 9 comes last, where it was.
        assert_eq!(
            m.positions,
            vec![v(0.0), v(1.0), v(5.0), v(3.0), v(7.5), v(9.0)]
        );
        assert_eq!(m.normals[5], glam::Vec3::X);
        assert_eq!(m.triangles, vec![[0, 1, 4], [1, 5, 2], [3, 4, 3]]);
    }
}

//! An obvhs BVH over the supports of a node's items, so that pruning a
//! node with thousands of compact primitives costs O(log n + k).

use crate::Aabb;
use obvhs::bvh2::{builder::build_bvh2, Bvh2};
use obvhs::BvhBuildParams;

/// Below this many bounded items a linear scan is as fast as the tree.
pub(crate) const BVH_MIN_ITEMS: usize = 16;

/// A BVH over some of a node's items (by their offset in the node).
#[derive(Clone)]
pub(crate) struct ItemBvh {
    bvh: Bvh2,
    /// Node-local item offset of each BVH primitive.
    offsets: Vec<u32>,
    /// Items that the BVH does not hold: unbounded, or not zero outside.
    pub always: Vec<u32>,
}

impl ItemBvh {
    /// Builds over `(offset, support, zero_outside)` triples.
    pub fn build(items: &[(u32, Aabb, bool)]) -> Option<ItemBvh> {
        let (bounded, always): (Vec<_>, Vec<_>) =
            items.iter().partition(|(_, b, zero)| *zero && b.fits_f32());
        if bounded.len() < BVH_MIN_ITEMS {
            return None;
        }
        let boxes: Vec<obvhs::aabb::Aabb> =
            bounded.iter().map(|(_, b, _)| b.to_f32_outward()).collect();
        let mut t = std::time::Duration::ZERO;
        let bvh = build_bvh2(&boxes, BvhBuildParams::fast_build(), &mut t);
        Some(ItemBvh {
            bvh,
            offsets: bounded.iter().map(|(o, _, _)| *o).collect(),
            always: always.iter().map(|(o, _, _)| *o).collect(),
        })
    }

    /// Offsets of the BVH items whose f32 box meets `region` (a superset of
    /// those whose f64 support does), unsorted.
    pub fn query(&self, region: &Aabb, out: &mut Vec<u32>) {
        let q = region.to_f32_outward();
        self.bvh.aabb_traverse(q, |bvh, node_index| {
            let node = &bvh.nodes[node_index as usize];
            let first = node.first_index as usize;
            for i in first..first + node.prim_count as usize {
                out.push(self.offsets[bvh.primitive_indices[i] as usize]);
            }
            true
        });
    }
}

//! An obvhs BVH over the supports of a node's items, so that pruning a
//! node with thousands of compact primitives costs O(log n + k).

use crate::Aabb;
use obvhs::bvh2::{builder::build_bvh2, Bvh2};
use obvhs::BvhBuildParams;

/// A box this many times the median size is an outlier a BVH leaves out.
const OUTLIER: f64 = 1e4;

/// The box size above which a BVH over boxes of these `sizes` (their
/// largest sides) should leave a box out and test it every time: a few
/// boxes vastly larger than the rest (one blob of radius 1e20 among ten
/// thousand of radius 1, found by fuzzing) stretch the Morton grid the
/// builder sorts on until every small box shares one code, and the build
/// goes quadratic. Infinite below [`BVH_MIN_ITEMS`] boxes.
pub fn outlier_limit(sizes: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = sizes.collect();
    if v.len() < BVH_MIN_ITEMS {
        return f64::INFINITY;
    }
    let mid = v.len() / 2;
    let median = *v.select_nth_unstable_by(mid, f64::total_cmp).1;
    OUTLIER * median.max(f64::MIN_POSITIVE)
}

/// Below this many bounded items a linear scan is as fast as the tree.
pub const BVH_MIN_ITEMS: usize = 16;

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
        let (mut bounded, mut always): (Vec<_>, Vec<_>) =
            items.iter().partition(|(_, b, zero)| *zero && b.fits_f32());
        let limit = outlier_limit(bounded.iter().map(|(_, b, _)| b.size().max_element()));
        let (kept, huge): (Vec<_>, Vec<_>) = bounded
            .into_iter()
            .partition(|(_, b, _)| b.size().max_element() <= limit);
        bounded = kept;
        always.extend(huge);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_outliers_are_left_out_of_the_tree() {
        let sizes = || (0..100).map(|i| 1.0 + 0.01 * f64::from(i)).chain([1e20]);
        let limit = outlier_limit(sizes());
        assert!(limit > 2.0 && limit < 1e20, "{limit}");
        assert_eq!(sizes().filter(|&s| s > limit).count(), 1);
        assert_eq!(outlier_limit([1.0, 1e30].into_iter()), f64::INFINITY);
        // In a node's BVH the outlier is among the items always tested.
        let mut items: Vec<(u32, Aabb, bool)> = (0..100)
            .map(|i| {
                let c = glam::DVec3::new(f64::from(i), 0.0, 0.0);
                (i, Aabb::new(c - 1.0, c + 1.0), true)
            })
            .collect();
        items.push((
            100,
            Aabb::new(glam::DVec3::splat(-1e20), glam::DVec3::splat(1e20)),
            true,
        ));
        let bvh = ItemBvh::build(&items).expect("a tree");
        assert_eq!(bvh.always, vec![100]);
        let mut hits = Vec::new();
        bvh.query(
            &Aabb::new(glam::DVec3::splat(-0.5), glam::DVec3::splat(0.5)),
            &mut hits,
        );
        // Leaves hand back their neighbours too; never the outlier.
        assert!(hits.contains(&0) && !hits.contains(&100), "{hits:?}");
    }
}

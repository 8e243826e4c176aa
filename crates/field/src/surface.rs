//! Where the surface is: octree refinement with the interval bound.

use crate::{Aabb, Field};

impl Field {
    /// Calls `f` with every cell of a `2^depth`-per-axis octree over
    /// `domain` whose bound straddles iso (the cells that can hold
    /// surface), pruning the field as it descends.
    pub fn surface_cells(&self, domain: &Aabb, depth: u32, f: &mut dyn FnMut(&Aabb)) {
        refine(&self.prune(domain), domain, depth, f);
    }

    /// A box holding the surface `F = iso` within `domain`: the union of
    /// [`Field::surface_cells`] at `depth`. `None` when no cell can hold
    /// surface.
    ///
    /// A cell inside the box found so far cannot widen it and is skipped,
    /// so the search visits the cells near the box's faces, not every
    /// surface cell: the same box, found in far less time on a big scene.
    pub fn surface_bounds(&self, domain: &Aabb, depth: u32) -> Option<Aabb> {
        let mut out = Aabb::EMPTY;
        extent(self, domain, depth, 0, &mut out);
        (!out.is_empty()).then_some(out)
    }
}

fn inside(c: &Aabb, out: &Aabb) -> bool {
    c.min.cmpge(out.min).all() && c.max.cmple(out.max).all()
}

/// Levels between re-prunes in [`extent`]: a pruned copy rebuilds its BVHs,
/// so pruning at every level of a million-primitive scene costs more than
/// the bounds it saves; between prunes the bound's own BVH query keeps each
/// cell at O(log n + k).
const PRUNE_EVERY: u32 = 3;

fn extent(f: &Field, b: &Aabb, depth: u32, level: u32, out: &mut Aabb) {
    if inside(b, out) {
        return;
    }
    let iso = f.iso();
    let iv = f.bound(b);
    if iv.lo > iso || iv.hi <= iso {
        return;
    }
    if depth == 0 {
        *out = out.union(b);
        return;
    }
    let view = if f.primitive_count() > 8 && level % PRUNE_EVERY == PRUNE_EVERY - 1 {
        f.prune(b)
    } else {
        f.clone()
    };
    for o in b.octants() {
        extent(&view, &o, depth - 1, level + 1, out);
    }
}

fn refine(f: &Field, b: &Aabb, depth: u32, out: &mut dyn FnMut(&Aabb)) {
    let iso = f.iso();
    let iv = f.bound(b);
    if iv.lo > iso || iv.hi <= iso {
        return;
    }
    if depth == 0 {
        out(b);
        return;
    }
    // Re-prune while the view is large; a small one is cheaper as it is.
    let view = if f.primitive_count() > 8 {
        f.prune(b)
    } else {
        f.clone()
    };
    for o in b.octants() {
        refine(&view, &o, depth - 1, out);
    }
}

#[cfg(test)]
mod tests {
    use crate::{Aabb, BlobTree, Field, Node, Potential, Primitive, Skeleton};
    use glam::DVec3;

    #[test]
    fn sphere_bounds_are_tight() {
        let tree = BlobTree {
            root: Node::Primitive(Primitive {
                skeleton: Skeleton::Point {
                    center: DVec3::new(1.0, 0.0, 0.0),
                },
                potential: Potential::Quartic,
                radius: 2.0,
                strength: 1.0,
                material: None,
            }),
            iso: 0.25,
        };
        // (1 - r²)² = 1/4 at r² = 1/2: a sphere of radius 2·√½ ≈ 1.414.
        let f = Field::compile(&tree).unwrap();
        let b = f.surface_bounds(&Aabb::cube(DVec3::ZERO, 4.0), 7).unwrap();
        let r = 2.0 * 0.5f64.sqrt();
        let cell = 8.0 / 128.0;
        assert!((b.min - DVec3::new(1.0 - r, -r, -r)).abs().max_element() <= cell);
        assert!((b.max - DVec3::new(1.0 + r, r, r)).abs().max_element() <= cell);
        assert!(b.contains(DVec3::new(1.0 + r, 0.0, 0.0)));
        assert!(f
            .surface_bounds(&Aabb::cube(DVec3::splat(10.0), 1.0), 5)
            .is_none());
    }

    /// The skipping search gives exactly the union of all surface cells.
    #[test]
    fn bounds_are_the_union_of_the_surface_cells() {
        let children = (0..40)
            .map(|i| {
                let t = f64::from(i);
                Node::Primitive(Primitive::point(
                    DVec3::new(
                        (t * 1.7).sin() * 5.0,
                        (t * 0.9).cos() * 4.0,
                        (t * 2.3).sin() * 3.0,
                    ),
                    1.0 + 0.01 * t,
                ))
            })
            .collect();
        let f = Field::compile(&BlobTree {
            root: Node::Blend { children },
            iso: 0.4,
        })
        .unwrap();
        let domain = f.support();
        let mut all = Aabb::EMPTY;
        f.surface_cells(&domain, 6, &mut |c| all = all.union(c));
        let b = f.surface_bounds(&domain, 6).unwrap();
        assert_eq!((b.min, b.max), (all.min, all.max));
    }
}

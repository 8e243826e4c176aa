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
    pub fn surface_bounds(&self, domain: &Aabb, depth: u32) -> Option<Aabb> {
        let mut out = Aabb::EMPTY;
        self.surface_cells(domain, depth, &mut |c| out = out.union(c));
        (!out.is_empty()).then_some(out)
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
}

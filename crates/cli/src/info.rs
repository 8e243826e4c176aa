//! `blobtree info`: what a scene holds and where its surface is.

use blobtree_field::{Aabb, Field};
use glam::DVec3;
use std::path::Path;

/// Octree depth of the surface-bounds search (cells of 1/256 of the domain).
const SURFACE_DEPTH: u32 = 8;
/// Samples per axis for the field's sampled range.
const RANGE_SAMPLES: usize = 48;

pub(crate) fn run(path: Option<&Path>) -> anyhow::Result<()> {
    let (name, scene) = crate::load_scene(path)?;
    let tree = scene.blob_tree();
    let field = Field::compile(&tree)?;
    let stats = tree.stats();
    let total: usize = stats.skeletons.values().sum();
    say!("scene: {name}");
    say!(
        "primitives: {total} ({} compiled{})",
        field.primitive_count(),
        if stats.shared_subtrees > 0 {
            format!(", {} shared subtrees", stats.shared_subtrees)
        } else {
            String::new()
        }
    );
    say!("  by skeleton: {}", list(&stats.skeletons));
    say!("  by potential: {}", list(&stats.potentials));
    if !stats.shapes.is_empty() {
        say!("shapes: {}", list(&stats.shapes));
    }
    say!("nodes: {}", list(&stats.nodes));
    say!("depth: {}", stats.depth);
    say!("iso: {}", tree.iso);
    let support = field.support();
    let domain = if support.is_finite() {
        say!("support: {}", show_box(&support));
        support
    } else if let Some(b) = scene.mesh.bounds {
        say!("support: unbounded; using mesh.bounds {}", show_box(&b));
        b
    } else {
        say!("support: unbounded and no mesh.bounds: surface bounds not computed");
        return Ok(());
    };
    let Some(surface) = field.surface_bounds(&domain, SURFACE_DEPTH) else {
        say!("surface: none inside {}", show_box(&domain));
        return Ok(());
    };
    let cell = domain.size().max_element() / f64::from(1u32 << SURFACE_DEPTH);
    say!("surface bounds: {} (within {cell:.3})", show_box(&surface));
    let (lo, hi) = sampled_range(&field, &surface);
    let iv = field.bound(&surface);
    say!(
        "field over surface bounds: sampled [{lo:.6}, {hi:.6}] on {RANGE_SAMPLES}^3 points; bound [{:.6}, {:.6}]",
        iv.lo, iv.hi
    );
    Ok(())
}

fn list(m: &std::collections::BTreeMap<&str, usize>) -> String {
    if m.is_empty() {
        return "none".into();
    }
    m.iter()
        .map(|(k, v)| format!("{k} {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn show_box(b: &Aabb) -> String {
    let v = |p: DVec3| format!("({:.3}, {:.3}, {:.3})", p.x, p.y, p.z);
    format!("{} .. {}", v(b.min), v(b.max))
}

fn sampled_range(f: &Field, b: &Aabb) -> (f64, f64) {
    let n = RANGE_SAMPLES;
    let step = b.size() / (n - 1) as f64;
    let mut pts = Vec::with_capacity(n * n);
    let mut vals = vec![0.0; n * n];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..n {
        pts.clear();
        for j in 0..n {
            for i in 0..n {
                pts.push(b.min + step * DVec3::new(i as f64, j as f64, k as f64));
            }
        }
        let slab = Aabb::from_points(pts.iter().copied());
        f.prune(&slab).values(&pts, &mut vals);
        for v in &vals {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    (lo, hi)
}

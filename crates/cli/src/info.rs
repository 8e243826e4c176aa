//! `blobtree info`: what a scene holds and where its surface is.

use blobtree_field::{Aabb, Field};
use glam::DVec3;
use rayon::prelude::*;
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
    // The eight octants on the worker threads: the union of their boxes is
    // the whole domain's, whatever the thread count.
    let surface = domain
        .octants()
        .par_iter()
        .filter_map(|o| field.surface_bounds(o, SURFACE_DEPTH - 1))
        .reduce_with(|a, b| a.union(&b));
    let Some(surface) = surface else {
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

/// The least and greatest value on an `n`^3 lattice over `b`, in tiles of
/// `TILE`^3 points on the worker threads, each evaluated by the field
/// pruned to its tile: a slab of a big scene would keep every primitive
/// near a whole plane.
fn sampled_range(f: &Field, b: &Aabb) -> (f64, f64) {
    const TILE: usize = 8;
    let n = RANGE_SAMPLES;
    let step = b.size() / (n - 1) as f64;
    let at = |i: usize, j: usize, k: usize| b.min + step * DVec3::new(i as f64, j as f64, k as f64);
    let starts: Vec<[usize; 3]> = (0..n)
        .step_by(TILE)
        .flat_map(|k| {
            (0..n)
                .step_by(TILE)
                .flat_map(move |j| (0..n).step_by(TILE).map(move |i| [i, j, k]))
        })
        .collect();
    starts
        .par_iter()
        .map(|&[i0, j0, k0]| {
            let mut pts = Vec::with_capacity(TILE * TILE * TILE);
            for k in k0..(k0 + TILE).min(n) {
                for j in j0..(j0 + TILE).min(n) {
                    for i in i0..(i0 + TILE).min(n) {
                        pts.push(at(i, j, k));
                    }
                }
            }
            let mut vals = vec![0.0; pts.len()];
            let tile = Aabb::from_points(pts.iter().copied());
            f.prune(&tile).values(&pts, &mut vals);
            vals.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                })
        })
        .reduce(
            || (f64::INFINITY, f64::NEG_INFINITY),
            |a, b| (a.0.min(b.0), a.1.max(b.1)),
        )
}

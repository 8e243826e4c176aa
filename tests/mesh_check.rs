//! The mesh against the traced surface on blobs_N100 at 128³: RMS ≤ 0.02
//! cell, max ≤ 0.25 cell (over rays not grazing the surface), silhouette
//! disagreements ≤ 0.1 % of rays.

use blobtree::mesh::{check, polygonize, random_rays};
use blobtree::trace::Tracer;
use std::path::Path;

#[test]
fn blobs_n100_mesh_matches_the_traced_surface() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/blobs_N100.ron");
    let scene = blobtree::scene::load(&path).unwrap();
    let tree = scene.blob_tree();
    let tracer = Tracer::new(&tree).unwrap();
    let bounds = scene.mesh.bounds.unwrap();
    let mesh = polygonize(tracer.field(), &bounds, 128, None, &|_, _| {}).unwrap();
    let cell = bounds.size().max_element() / 127.0;
    // The camera's rays, then random rays through the domain.
    let cam = scene.camera.basis();
    let mut rays: Vec<_> = (0..120 * 160)
        .map(|i| {
            let r = cam.ray((i % 160) as f64 + 0.5, (i / 160) as f64 + 0.5, 160, 120);
            (r.origin, r.dir)
        })
        .collect();
    rays.extend(random_rays(&bounds, 20_000, 7));
    let oracle = |o, d| {
        tracer
            .first_hit(
                &blobtree::trace::Ray { origin: o, dir: d },
                0.0,
                f64::INFINITY,
            )
            .map(|h| (h.t, h.normal))
    };
    let r = check(&mesh, &rays, &oracle, cell);
    println!("{r:?}, silhouette {:.4} %", r.silhouette_fraction() * 100.0);
    assert!(r.topology.is_closed_manifold());
    assert!(r.compared > 10_000, "{r:?}");
    assert!(r.rms <= 0.02, "rms {} cells", r.rms);
    assert!(r.max <= 0.25, "max {} cells", r.max);
    // Grazing rays are few, and reported rather than hidden.
    assert!(r.grazing * 50 < r.compared, "{} grazing rays", r.grazing);
    assert!(
        r.silhouette_fraction() <= 0.001,
        "silhouette {:.4} %",
        r.silhouette_fraction() * 100.0
    );
}

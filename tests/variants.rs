//! The tree variants of blobs_N1000 (data/scenes/variants, from
//! tools/variants.py) mesh closed and manifold at the scenes' own 256
//! through the field crate's block evaluator, and each mesh matches the
//! traced surface over rays that do not graze it: RMS ≤ 0.025 cell, max ≤
//! 0.4 cell, silhouette disagreements ≤ 0.1 % of rays. Measured: RMS
//! 0.0138-0.0209 (inverse square the highest: its cap and cut-off are
//! kinks), max 0.126-0.357 (segments the highest), silhouette ≤ 0.1 %.

use blobtree::mesh::{polygonize, random_rays};
use blobtree::Tracer;
use rayon::prelude::*;
use std::path::Path;

const RESOLUTION: u32 = 256;

#[test]
fn variants_mesh_closed_and_match_the_traced_surface() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/variants");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    names.sort();
    assert_eq!(names.len(), 10, "{names:?}");
    names.par_iter().for_each(|path| {
        let scene = blobtree::scene::load(path).unwrap();
        let tracer = Tracer::new(&scene.blob_tree()).unwrap();
        let bounds = scene.mesh.bounds.unwrap();
        let mesh = polygonize(tracer.field(), &bounds, RESOLUTION, None, &|_, _| {}).unwrap();
        let rays = random_rays(&bounds, 4000, 11);
        let r = mesh.check_against(&tracer, &rays).unwrap();
        let name = path.file_name().unwrap().to_string_lossy();
        println!(
            "{name}: rms {:.4}, max {:.4}, silhouette {:.3} %, {} compared, {} grazing",
            r.rms,
            r.max,
            r.silhouette_fraction() * 100.0,
            r.compared,
            r.grazing
        );
        assert!(r.topology.is_closed_manifold(), "{name}: {:?}", r.topology);
        // Deterministic: rays compared, grazing, triangles, pinned.
        let want = match &*name {
            // Unions and differences of blobs have creases: sharp by default.
            "difference.ron" => (3335, 15, 1786340),
            "gaussian.ron" => (3199, 31, 1617158),
            "inverse_square.ron" => (3518, 23, 1653358),
            "nishimura.ron" => (3179, 30, 1639024),
            "segment.ron" => (3372, 23, 1688084),
            "smooth_union.ron" => (3307, 26, 1863638),
            "transform.ron" => (3335, 15, 1746968),
            "union.ron" => (3335, 15, 1784028),
            "twist.ron" => (3305, 15, 1748432),
            "wyvill.ron" => (3283, 18, 1738484),
            _ => panic!("{name}: no pinned counts"),
        };
        assert_eq!(
            (r.compared, r.grazing, r.topology.triangles),
            want,
            "{name}"
        );
        assert!(r.rms <= 0.025, "{name}: rms {} cells", r.rms);
        assert!(r.max <= 0.4, "{name}: max {} cells", r.max);
        assert!(
            r.silhouette_fraction() <= 0.001,
            "{name}: silhouette {:.4} %",
            r.silhouette_fraction() * 100.0
        );
    });
}

//! The mesh against the traced surface on blobs_N100 at 128³: RMS ≤ 0.02
//! cell, max ≤ 0.25 cell (over rays not grazing the surface), silhouette
//! disagreements ≤ 0.1 % of rays.

use blobtree::mesh::{polygonize, random_rays};
use blobtree::Tracer;
use std::path::Path;

#[test]
fn blobs_n100_mesh_matches_the_traced_surface() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/blobs_N100.ron");
    let scene = blobtree::scene::load(&path).unwrap();
    let tree = scene.blob_tree();
    let tracer = Tracer::new(&tree).unwrap();
    let bounds = scene.mesh.bounds.unwrap();
    let mesh = polygonize(tracer.field(), &bounds, 128, None, &|_, _| {}).unwrap();
    // The camera's rays, then random rays through the domain.
    let cam = scene.camera.basis();
    let mut rays: Vec<_> = (0..120 * 160)
        .map(|i| cam.ray((i % 160) as f64 + 0.5, (i / 160) as f64 + 0.5, 160, 120))
        .collect();
    rays.extend(random_rays(&bounds, 20_000, 7));
    let r = mesh.check_against(&tracer, &rays).unwrap();
    println!("{r:?}, silhouette {:.4} %", r.silhouette_fraction() * 100.0);
    assert!(r.topology.is_closed_manifold());
    assert_eq!(
        (r.compared, r.grazing, r.topology.triangles),
        (16624, 106, 170048)
    );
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

/// The solid's volume inside the scene's mesh box by a `n × n` ray
/// quadrature ([`Tracer::volume`]).
fn traced_volume(name: &str, n: usize) -> f64 {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("data/scenes/{name}.ron"));
    let scene = blobtree::scene::load(&path).unwrap();
    let tracer = Tracer::new(&scene.blob_tree()).unwrap();
    tracer.volume(&scene.mesh.bounds.unwrap(), n)
}

/// The mesh's volume converges to the traced solid's from below (its
/// vertices are on the surface, so it is inscribed): blobs_N100 at 256³
/// within 0.05 % of a 768² ray quadrature (measured: 123.4722 against
/// 123.5026, 0.025 %).
#[test]
fn blobs_n100_mesh_volume_matches_the_traced_volume() {
    let traced = traced_volume("blobs_N100", 768);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/blobs_N100.ron");
    let scene = blobtree::scene::load(&path).unwrap();
    let field = blobtree::Field::compile(&scene.blob_tree()).unwrap();
    let mesh = polygonize(&field, &scene.mesh.bounds.unwrap(), 256, None, &|_, _| {}).unwrap();
    let v = mesh.topology().volume;
    println!("blobs_N100: traced volume {traced:.4}, mesh at 256³ {v:.4}");
    assert!(
        v < traced && (traced - v) / traced < 5e-4,
        "mesh {v} vs traced {traced}"
    );
}

/// The blobs_N1000 volume, stated against the true volume rather than the
/// band (1272.2–1273.2) where linearly interpolating peers land: our
/// vertices lie on the surface, so the mesh is inscribed and converges from
/// below (1270.663 at 128, 1271.759 at 256, 1272.043 at 512), while the
/// traced solid is 1272.135–1272.139 from 512² to 2048² rays (`cargo bench
/// --bench volume_study`). At 256 the mesh is within 0.05 % below it.
#[test]
fn blobs_n1000_mesh_volume_matches_the_traced_volume() {
    let traced = traced_volume("blobs_N1000", 512);
    assert!((traced - 1272.14).abs() < 0.01, "traced {traced}");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/blobs_N1000.ron");
    let scene = blobtree::scene::load(&path).unwrap();
    let field = blobtree::Field::compile(&scene.blob_tree()).unwrap();
    let mesh = polygonize(&field, &scene.mesh.bounds.unwrap(), 256, None, &|_, _| {}).unwrap();
    let t = mesh.topology();
    assert!(t.is_closed_manifold(), "{t:?}");
    assert!(
        t.volume < traced && (traced - t.volume) / traced < 5e-4,
        "mesh {} vs traced {traced}",
        t.volume
    );
}

/// Sharp creases on a CSG part (data/scenes/part.ron, every edge a crease,
/// none thinner than a cell) at its own 80: the fidelity of blobs, where
/// plain marching cubes' sawtooth is 8 times the RMS and 30 times the
/// silhouette disagreements. Measured: sharp RMS 0.0067, max 0.37 cell,
/// silhouette 0.015 %; plain RMS 0.057, max 0.89, silhouette 0.51 %.
#[test]
fn a_csg_part_meshes_sharp_to_the_fidelity_of_blobs() {
    use blobtree::mesh::{polygonize_as, Extraction};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/part.ron");
    let scene = blobtree::scene::load(&path).unwrap();
    let tracer = Tracer::new(&scene.blob_tree()).unwrap();
    let bounds = scene.mesh.bounds.unwrap();
    let cam = scene.camera.basis();
    let mut rays: Vec<_> = (0..120 * 160)
        .map(|i| cam.ray((i % 160) as f64 + 0.5, (i / 160) as f64 + 0.5, 160, 120))
        .collect();
    rays.extend(random_rays(&bounds, 20_000, 7));
    let report = |ex| {
        let mesh = polygonize_as(tracer.field(), &bounds, 80, ex, None, &|_, _| {}).unwrap();
        assert_eq!(mesh.self_intersections(), 0, "{ex:?}");
        let r = mesh.check_against(&tracer, &rays).unwrap();
        assert!(r.topology.is_closed_manifold(), "{ex:?}");
        println!(
            "{ex:?}: {r:?}, silhouette {:.4} %",
            r.silhouette_fraction() * 100.0
        );
        r
    };
    let (sharp, plain) = (report(Extraction::Sharp), report(Extraction::MarchingCubes));
    assert!(sharp.rms <= 0.02, "sharp rms {} cells", sharp.rms);
    assert!(sharp.max <= 0.4, "sharp max {} cells", sharp.max);
    assert!(sharp.silhouette_fraction() <= 0.001);
    assert!(plain.rms > 4.0 * sharp.rms, "plain rms {}", plain.rms);
    assert!(plain.silhouette_fraction() > 10.0 * sharp.silhouette_fraction());
}

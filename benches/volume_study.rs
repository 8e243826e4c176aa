//! The measurements behind the blobs_N1000 volume band (the ignored test
//! `blobs_n1000_volume_at_256` in crates/mesh/tests/known_answers.rs): the
//! meshed volume at growing resolutions and the traced solid's volume by
//! ray quadrature at growing ray counts. A study, not a timing: it prints
//! its table (a few minutes in release).
//!
//! Run with `cargo bench --bench volume_study`.

use blobtree::mesh::polygonize;
use blobtree::Tracer;
use std::path::Path;

fn main() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/blobs_N1000.ron");
    let scene = blobtree::scene::load(&path).expect("the scene loads");
    let tracer = Tracer::new(&scene.blob_tree()).expect("the scene compiles");
    let b = scene.mesh.bounds.expect("the scene has a mesh box");
    for n in [128, 256, 384, 512] {
        let t = polygonize(tracer.field(), &b, n, None, &|_, _| {})
            .expect("meshes")
            .topology();
        println!(
            "mesh at {n}: volume {:.4}, area {:.2}, {} triangles, Euler {}",
            t.volume, t.area, t.triangles, t.euler
        );
    }
    for n in [512, 1024, 2048] {
        println!("traced volume at {n}² rays: {:.4}", tracer.volume(&b, n));
    }
}

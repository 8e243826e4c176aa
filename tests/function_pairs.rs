//! A function leaf that writes out a built-in leaf's formula is that leaf:
//! data/scenes/function_pairs/ holds a sphere, a torus and a sum of 12
//! blobs as built-ins and as functions (tools/function_pairs.py). The
//! function's mesh measured against the built-in's traced surface deviates
//! by at most 0.02 cells RMS and is closed and manifold, and the two
//! renders agree (the same pixels hit, nearly the same colours).
//! benches/peers/function_vs_builtin.sh times the pairs.

use blobtree::mesh::{polygonize_with, random_rays};
use blobtree::trace::{render, RenderSettings, Tracer};
use std::path::Path;

fn load(name: &str) -> blobtree::scene::Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("data/scenes/function_pairs/{name}.ron"));
    blobtree::scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn each_function_is_its_builtin() {
    for pair in ["sphere", "torus", "blobs"] {
        let (builtin, function) = (
            load(&format!("{pair}_builtin")),
            load(&format!("{pair}_function")),
        );
        let reference = Tracer::new(&builtin.blob_tree()).unwrap();
        let traced = Tracer::new(&function.blob_tree()).unwrap();
        // The mesh, against the other model's surface.
        let mesh = polygonize_with(traced.field(), &function.mesh).unwrap();
        let rays = random_rays(&traced.field().support(), 3000, 5);
        let report = mesh.check_against(&reference, &rays).unwrap();
        assert!(
            report.topology.is_closed_manifold(),
            "{pair}: {:?}",
            report.topology
        );
        assert!(
            report.rms <= 0.02 && report.max <= 0.1,
            "{pair}: RMS {}, max {}",
            report.rms,
            report.max
        );
        // The pictures.
        let settings = RenderSettings {
            width: 120,
            height: 90,
            samples: 1,
            max_depth: 2,
            threads: None,
            region: None,
        };
        let a = render(&reference, &builtin.shading(), &settings).unwrap();
        let b = render(&traced, &function.shading(), &settings).unwrap();
        let mut differ = 0;
        let mut sum = 0.0f64;
        for i in 0..a.depth.len() {
            differ += usize::from(a.depth[i].is_finite() != b.depth[i].is_finite());
            for c in 0..3 {
                sum += f64::from((a.color[i][c] - b.color[i][c]).abs());
            }
        }
        let hits = a.depth.iter().filter(|d| d.is_finite()).count();
        let mean = sum / (3 * a.depth.len()) as f64;
        assert!(hits > 1000, "{pair}: {hits} hits");
        assert!(
            differ == 0 && mean < 1e-4,
            "{pair}: {differ} pixels differ in hit, mean |diff| {mean}"
        );
    }
}

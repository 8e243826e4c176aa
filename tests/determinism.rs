//! Every scene in data/ renders and meshes to the same bytes on 1 and 2
//! threads: pixels, depths and the mesh file. Small sizes keep it quick;
//! the tiles and blocks are the same kind as at full size.

use blobtree::mesh::{polygonize, Format};
use blobtree::trace::{render, Encoding, RenderSettings, Tracer};
use std::path::{Path, PathBuf};

/// Files under data/ that are errors on purpose (outside the POV-Ray subset).
fn scenes() -> Vec<PathBuf> {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    let mut out = Vec::new();
    for dir in [
        "scenes",
        "scenes/variants",
        "scenes/animated",
        "scenes/function_pairs",
        "pov",
        "pov/animated",
    ] {
        for e in std::fs::read_dir(data.join(dir)).unwrap() {
            let p = e.unwrap().path();
            let ext = p.extension().and_then(|x| x.to_str());
            if matches!(ext, Some("ron" | "pov")) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The image's bytes and the mesh file's bytes on `threads` threads.
fn run(path: &Path, threads: usize) -> (Vec<u8>, Vec<u32>, Vec<u8>) {
    let scene = blobtree::scene::load(path).unwrap();
    // An animated scene at a frame in the middle, where the keys move it.
    let scene = scene.at(scene.time_of(scene.frame_count() / 2)).unwrap();
    let tracer = Tracer::new(&scene.blob_tree()).unwrap();
    let settings = RenderSettings {
        width: 48,
        height: 36,
        samples: 1,
        max_depth: 2,
        threads: Some(threads),
        region: None,
    };
    let img = render(&tracer, &scene.shading(), &settings).unwrap();
    let depth = img.depth.iter().map(|d| d.to_bits()).collect();
    let field = tracer.field();
    let mut bounds = scene.mesh.bounds.unwrap_or(field.support());
    if !bounds.is_finite() {
        // A plane: mesh the part around what the camera looks at.
        bounds = blobtree::Aabb::cube(scene.camera.look_at, 10.0);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mesh = pool
        .install(|| polygonize(field, &bounds, 24, None, &|_, _| {}))
        .unwrap();
    (img.rgb8(Encoding::Srgb), depth, mesh.encode(Format::Ply))
}

#[test]
fn every_data_scene_is_the_same_on_one_and_two_threads() {
    let all = scenes();
    // data/scenes (12), its variants (10), animated (3), function pairs
    // (6), data/pov (26 scenes) and its animated one.
    assert_eq!(all.len(), 59, "{all:?}");
    for p in &all {
        let name = p.file_name().unwrap().to_string_lossy();
        let (a, b) = (run(p, 1), run(p, 2));
        assert!(a.0 == b.0, "{name}: the image differs");
        assert!(a.1 == b.1, "{name}: the depths differ");
        assert!(a.2 == b.2, "{name}: the mesh bytes differ");
    }
}

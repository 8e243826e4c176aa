//! Load scene files, a blobtree .ron and a POV-Ray .pov, and render them:
//! a scene carries the tree, the camera, the lights and the materials.
//!
//! Run with `cargo run --example load_scene [SCENE ...]`.

use blobtree::{render, Encoding, RenderSettings, Tracer};
use std::path::{Path, PathBuf};

fn main() -> Result<(), blobtree::Error> {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    let mut paths: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    if paths.is_empty() {
        paths = vec![
            data.join("scenes/blobs_N100.ron"),
            data.join("pov/blobs_N10.pov"),
        ];
    }
    for path in paths {
        // Errors name the file, line and column.
        let scene = blobtree::scene::load(&path)?;
        let tracer = Tracer::new(&scene.blob_tree())?;
        let settings = RenderSettings {
            width: 160,
            height: 120,
            ..Default::default()
        };
        let image = render(&tracer, &scene.shading(), &settings)?;
        let out = path.with_extension("png");
        let out = Path::new(out.file_name().expect("a file name"));
        image.write_png(out, Encoding::Srgb)?;
        println!(
            "{}: {} primitives, rendered to {}",
            path.display(),
            tracer.field().primitive_count(),
            out.display()
        );
    }
    Ok(())
}

#[test]
fn loads_ron_and_pov() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    let ron = blobtree::scene::load(&data.join("scenes/blobs_N100.ron")).unwrap();
    let count = |s: &blobtree::Scene| {
        Tracer::new(&s.blob_tree())
            .unwrap()
            .field()
            .primitive_count()
    };
    assert_eq!(count(&ron), 100);
    let pov = blobtree::scene::load(&data.join("pov/blobs_N10.pov")).unwrap();
    assert_eq!(count(&pov), 10);
    // A located error for a bad file.
    let e = blobtree::scene::parse("(camera: oops)", blobtree::scene::Format::Ron, "bad.ron")
        .unwrap_err();
    assert!(e.to_string().starts_with("bad.ron:1:"), "{e}");
}

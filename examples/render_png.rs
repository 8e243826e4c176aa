//! Build a model in code, trace it and write a PNG: the picture of two
//! blended metaballs and a capsule under the default camera and light.
//!
//! Run with `cargo run --example render_png [OUT.png]`.

use blobtree::glam::DVec3;
use blobtree::{render, BlobTree, Encoding, Node, Primitive, RenderSettings, Shading, Tracer};

fn main() -> Result<(), blobtree::Error> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "render_png.png".into());
    let tree = BlobTree {
        root: Node::Blend {
            children: vec![
                Node::Primitive(Primitive::point(DVec3::new(-1.0, 0.0, 0.0), 2.0)),
                Node::Primitive(Primitive::point(DVec3::new(1.0, 0.3, 0.0), 1.8)),
                Node::Primitive(Primitive::segment(
                    DVec3::new(-2.0, -1.2, 0.0),
                    DVec3::new(2.0, -1.2, 0.0),
                    1.0,
                )),
            ],
        },
        iso: 0.5,
    };
    let tracer = Tracer::new(&tree)?;
    let settings = RenderSettings {
        width: 160,
        height: 120,
        ..Default::default()
    };
    let image = render(&tracer, &Shading::default(), &settings)?;
    image.write_png(out.as_ref(), Encoding::Srgb)?;
    let hits = image.depth.iter().filter(|d| d.is_finite()).count();
    println!(
        "{out}: {}x{}, {hits} pixels on the model",
        image.width, image.height
    );
    Ok(())
}

#[test]
fn renders_the_model() {
    let dir = std::env::temp_dir().join(format!("blobtree-example-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("render_png.png");
    let tree = BlobTree {
        root: Node::Primitive(Primitive::point(DVec3::ZERO, 2.0)),
        iso: 0.5,
    };
    let image = render(
        &Tracer::new(&tree).unwrap(),
        &Shading::default(),
        &RenderSettings {
            width: 64,
            height: 48,
            ..Default::default()
        },
    )
    .unwrap();
    // The quartic's iso-0.5 surface is the sphere r = R·√(1 − √0.5): the
    // middle pixel's depth is that sphere's hit along its ray; the corner
    // misses.
    let at = |x: usize, y: usize| image.depth[y * 64 + x];
    assert!(!at(0, 0).is_finite());
    let r = 2.0 * (1.0 - 0.5f64.sqrt()).sqrt();
    let ray = blobtree::Camera::default().ray(32.5, 24.5, 64, 48);
    let d = ray.dir.normalize();
    let b = -ray.origin.dot(d);
    let t = b - (b * b - (ray.origin.length_squared() - r * r)).sqrt();
    let depth = f64::from(at(32, 24)) * ray.dir.length();
    assert!((depth - t).abs() < 1e-5, "{depth} vs {t}");
    image.write_png(&out, Encoding::Srgb).unwrap();
    assert!(std::fs::read(&out).unwrap().starts_with(b"\x89PNG"));
    std::fs::remove_dir_all(&dir).unwrap();
}

//! Mesh a model, write it for Blender or MeshLab, and check the mesh
//! against the traced surface.
//!
//! Run with `cargo run --example mesh_and_check [OUT.glb]`.

use blobtree::glam::DVec3;
use blobtree::mesh::random_rays;
use blobtree::{BlobTree, MeshSettings, Node, Primitive, Tracer};

fn main() -> Result<(), blobtree::Error> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "mesh_and_check.glb".into());
    let tree = BlobTree {
        root: Node::Blend {
            children: vec![
                Node::Primitive(Primitive::point(DVec3::new(-0.8, 0.0, 0.0), 1.5)),
                Node::Primitive(Primitive::point(DVec3::new(0.8, 0.0, 0.0), 1.5)),
            ],
        },
        iso: 0.5,
    };
    let tracer = Tracer::new(&tree)?;
    let settings = MeshSettings {
        resolution: 64,
        ..Default::default()
    };
    let mesh = blobtree::polygonize_with(tracer.field(), &settings)?;
    // The format follows the extension: .glb, .gltf, .obj, .ply or .stl.
    mesh.write(out.as_ref())?;
    let rays = random_rays(&tracer.field().support(), 2000, 1);
    let report = mesh.check_against(&tracer, &rays)?;
    println!(
        "{out}: {} triangles, closed and manifold: {}; deviation from the traced surface RMS {:.4}, max {:.4} cells",
        mesh.triangle_count(),
        report.topology.is_closed_manifold(),
        report.rms,
        report.max
    );
    Ok(())
}

#[test]
fn meshes_and_checks() {
    let tree = BlobTree {
        root: Node::Primitive(Primitive::point(DVec3::ZERO, 2.0)),
        iso: 0.5,
    };
    let tracer = Tracer::new(&tree).unwrap();
    let mesh = blobtree::polygonize_with(tracer.field(), &MeshSettings::default()).unwrap();
    let rays = random_rays(&tracer.field().support(), 2000, 1);
    let r = mesh.check_against(&tracer, &rays).unwrap();
    assert!(r.topology.is_closed_manifold(), "{:?}", r.topology);
    // One sphere: one component, Euler characteristic 2.
    assert_eq!((r.topology.components, r.topology.euler), (1, 2));
    // Its radius is R·√(1 − √0.5); the inscribed mesh's volume is just below.
    let radius = 2.0 * (1.0 - 0.5f64.sqrt()).sqrt();
    let ball = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
    assert!(r.topology.volume < ball && r.topology.volume > 0.999 * ball);
    assert!(r.rms < 0.02 && r.silhouette_fraction() < 0.001, "{r:?}");
}

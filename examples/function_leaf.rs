//! A user's own formula as a solid: a torus written out as a function
//! leaf, blended with a blob by union, traced and meshed like any built-in
//! leaf. Its mesh is checked against the built-in torus: the same surface.
//!
//! Run with `cargo run --example function_leaf [OUT.glb]`.

use blobtree::glam::DVec3;
use blobtree::mesh::random_rays;
use blobtree::{Aabb, BlobTree, Function, MeshSettings, Node, Primitive, Shape, ShapeLeaf, Tracer};

/// A torus about +y, `f = 0` on its surface and `f < 0` inside, with its
/// radii as parameters (an animation track could drive them).
fn torus_function(major: f64, minor: f64) -> Function {
    Function::new("sqrt((hypot(x, z) - R)^2 + y^2) - r")
        .with_param("R", major)
        .with_param("r", minor)
        // A box around it gives the leaf a finite support, like a shape's.
        .with_clip(Some(Aabb::new(
            DVec3::new(-major - minor, -minor, -major - minor) * 1.01,
            DVec3::new(major + minor, minor, major + minor) * 1.01,
        )))
}

fn leaf(shape: Shape) -> Node {
    Node::Shape(ShapeLeaf {
        shape,
        material: None,
    })
}

fn main() -> Result<(), blobtree::Error> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "function_leaf.glb".into());
    // The function leaf blends with blobs and shapes like any other leaf.
    let tree = BlobTree {
        root: Node::Union {
            children: vec![
                leaf(Shape::Function(torus_function(1.2, 0.4))),
                Node::Primitive(Primitive::point(DVec3::ZERO, 1.6)),
            ],
        },
        iso: 0.5,
    };
    let tracer = Tracer::new(&tree)?;
    let settings = MeshSettings {
        resolution: 96,
        ..Default::default()
    };
    let mesh = blobtree::polygonize_with(tracer.field(), &settings)?;
    mesh.write(out.as_ref())?;
    println!("{out}: {} triangles", mesh.triangle_count());

    // The written-out torus against the built-in one.
    let (rms, max) = against_builtin(1.2, 0.4, 64)?;
    println!("function torus vs built-in torus: RMS {rms:.4}, max {max:.4} cells");
    Ok(())
}

/// Meshes the function torus and measures it against the built-in torus's
/// traced surface: RMS and max deviation in cells.
fn against_builtin(major: f64, minor: f64, resolution: u32) -> Result<(f64, f64), blobtree::Error> {
    let function = BlobTree {
        root: leaf(Shape::Function(torus_function(major, minor))),
        iso: 0.5,
    };
    let builtin = BlobTree {
        root: leaf(Shape::Torus { major, minor }),
        iso: 0.5,
    };
    let f = Tracer::new(&function)?;
    let settings = MeshSettings {
        resolution,
        ..Default::default()
    };
    let mesh = blobtree::polygonize_with(f.field(), &settings)?;
    let reference = Tracer::new(&builtin)?;
    let rays = random_rays(&f.field().support(), 2000, 7);
    let report = mesh.check_against(&reference, &rays)?;
    assert!(
        report.topology.is_closed_manifold(),
        "{:?}",
        report.topology
    );
    Ok((report.rms, report.max))
}

#[test]
fn the_function_torus_is_the_builtin_torus() {
    let (rms, max) = against_builtin(1.2, 0.4, 128).unwrap();
    assert!(rms <= 0.02 && max <= 0.5, "RMS {rms}, max {max}");
}

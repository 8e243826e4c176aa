//! Mesh a CSG part with sharp creases, then with fewer triangles where it
//! is flat, and check both against the traced surface.
//!
//! Run with `cargo run --example sharp_mesh [OUT.glb]`.

use blobtree::glam::DVec3;
use blobtree::mesh::{polygonize_as, random_rays, Extraction};
use blobtree::{Aabb, BlobTree, Node, Shape, ShapeLeaf, Tracer};

/// A box with a hole through it, tilted off the grid's axes.
fn part() -> BlobTree {
    let shape = |s| {
        Node::Shape(ShapeLeaf {
            shape: s,
            material: None,
        })
    };
    let drilled = Node::Difference {
        children: vec![
            shape(Shape::Box {
                min: DVec3::new(-1.0, -0.4, -0.7),
                max: DVec3::new(1.0, 0.4, 0.7),
            }),
            shape(Shape::Cylinder {
                base: DVec3::new(0.0, -1.0, 0.0),
                cap: DVec3::new(0.0, 1.0, 0.0),
                radius: 0.3,
            }),
        ],
    };
    BlobTree {
        root: Node::Transform {
            transform: blobtree::Transform {
                rotate: DVec3::new(15.0, 25.0, 0.0),
                ..Default::default()
            },
            child: std::sync::Arc::new(drilled),
        },
        iso: 0.5,
    }
}

fn main() -> Result<(), blobtree::Error> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "sharp_mesh.glb".into());
    let tracer = Tracer::new(&part())?;
    let bounds = Aabb::cube(DVec3::ZERO, 1.5);
    let rays = random_rays(&bounds, 4000, 1);
    for ex in [Extraction::MarchingCubes, Extraction::Sharp] {
        let mesh = polygonize_as(tracer.field(), &bounds, 64, ex, None, &|_, _| {})?;
        let r = mesh.check_against(&tracer, &rays)?;
        println!(
            "{ex:?}: {} triangles, RMS {:.4}, max {:.3} cells",
            mesh.triangle_count(),
            r.rms,
            r.max
        );
    }
    // Sharp, then simplified within half a cell of the surface.
    let mut mesh = polygonize_as(
        tracer.field(),
        &bounds,
        64,
        Extraction::Sharp,
        None,
        &|_, _| {},
    )?;
    let cell = mesh.grid.map_or(0.0, |g| g.step.x);
    let s = mesh.simplify(0.5 * cell);
    mesh.write(out.as_ref())?;
    println!(
        "{out}: {} -> {} triangles, closed and manifold: {}",
        s.before,
        s.after,
        mesh.topology().is_closed_manifold()
    );
    Ok(())
}

#[test]
fn sharp_beats_plain_and_simplifying_keeps_it_closed() {
    let tracer = Tracer::new(&part()).unwrap();
    let bounds = Aabb::cube(DVec3::ZERO, 1.5);
    let rays = random_rays(&bounds, 4000, 1);
    let rms = |ex| {
        let mesh = polygonize_as(tracer.field(), &bounds, 48, ex, None, &|_, _| {}).unwrap();
        mesh.check_against(&tracer, &rays).unwrap().rms
    };
    let (plain, sharp) = (rms(Extraction::MarchingCubes), rms(Extraction::Sharp));
    assert!(sharp < 0.5 * plain, "RMS sharp {sharp}, plain {plain}");
    let mut mesh = polygonize_as(
        tracer.field(),
        &bounds,
        48,
        Extraction::Sharp,
        None,
        &|_, _| {},
    )
    .unwrap();
    let s = mesh.simplify(0.5 * mesh.grid.unwrap().step.x);
    assert!(s.after * 2 < s.before, "{s:?}");
    assert!(mesh.topology().is_closed_manifold());
}

//! Build a BlobTree in code, compile it and evaluate it: the library used
//! from another crate through the `blobtree` facade.
//!
//! Run with `cargo run --example build_and_eval`.

use blobtree::glam::DVec3;
use blobtree::{Aabb, BlobTree, Field, Node, Potential, Primitive, Skeleton};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // A capsule (segment skeleton) with a ball blended onto one end and a
    // negative ball carving a dimple into the other.
    let prim = |skeleton, radius, strength| {
        Node::Primitive(Primitive {
            skeleton,
            potential: Potential::Wyvill,
            radius,
            strength,
            material: None,
        })
    };
    let tree = BlobTree {
        root: Node::Blend {
            children: vec![
                prim(
                    Skeleton::Segment {
                        a: DVec3::new(-1.0, 0.0, 0.0),
                        b: DVec3::new(1.0, 0.0, 0.0),
                    },
                    1.0,
                    1.0,
                ),
                prim(
                    Skeleton::Point {
                        center: DVec3::new(1.2, 0.0, 0.0),
                    },
                    1.6,
                    1.0,
                ),
                prim(
                    Skeleton::Point {
                        center: DVec3::new(-1.6, 0.0, 0.0),
                    },
                    0.6,
                    -1.0,
                ),
            ],
        },
        iso: 0.5,
    };
    let field = Field::compile(&tree)?;

    // On the segment, far from the other two, only the capsule counts: a
    // soft object is 1 at distance 0, so the value there is exactly 1.
    let mid = field.value(DVec3::new(-0.6, 0.0, 0.0));
    assert_eq!(mid, 1.0);
    // The capsule's surface, away from the balls, lies at R/2 = 0.5 where
    // Wyvill's potential is 0.5: the field equals iso there.
    let side = field.value(DVec3::new(-0.6, 0.5, 0.0));
    assert!(
        (side - 0.5).abs() < 1e-3,
        "field on the capsule's side: {side}"
    );
    // The dimple: the negative ball pulls the field below iso at the tip.
    assert!(field.value(DVec3::new(-1.45, 0.0, 0.0)) < field.iso());

    // A conservative bound over a box, and a pruned view that equals the
    // field inside it.
    let region = Aabb::new(DVec3::new(0.5, -0.5, -0.5), DVec3::new(2.5, 0.5, 0.5));
    let bound = field.bound(&region);
    let view = field.prune(&region);
    for p in [DVec3::new(1.0, 0.1, 0.0), DVec3::new(2.0, -0.3, 0.2)] {
        assert!(bound.contains(field.value(p)));
        assert_eq!(view.value(p), field.value(p));
    }
    assert!(view.primitive_count() < field.primitive_count());

    let g = field.gradient(DVec3::new(-0.6, 0.5, 0.0));
    println!(
        "field at the middle: {mid}, on the side: {side:.4}, outward gradient there: {g:.3}; bound over {region:?}: [{:.3}, {:.3}]",
        bound.lo, bound.hi
    );
    assert!(g.y < 0.0, "the field falls off outward");
    Ok(())
}

#[test]
fn example_runs() {
    main().unwrap();
}

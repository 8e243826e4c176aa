//! A tree built in code far deeper than any file allows is an error from
//! every entry point of the library, not a stack overflow.

use blobtree::glam::DVec3;
use blobtree::{BlobTree, Field, Node, Primitive, Tracer};

fn deep(n: usize) -> BlobTree {
    let mut node = Node::Primitive(Primitive::point(DVec3::ZERO, 1.0));
    for _ in 0..n {
        node = Node::Blend {
            children: vec![node],
        };
    }
    BlobTree {
        root: node,
        iso: 0.5,
    }
}

#[test]
fn deep_trees_are_errors_everywhere() {
    let t = deep(1_000_000);
    assert!(Tracer::new(&t).is_err());
    assert!(Field::compile(&t).is_err());
    assert!(t.validate_at("tree").is_err());
    let _ = t.stats();
}

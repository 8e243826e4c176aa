//! A tree built in code may be nested far deeper than any file allows:
//! compiling it is a located error, and dropping it does not overflow the
//! stack.

use blobtree_field::{BlobTree, Field, Node, Primitive};
use glam::DVec3;
use std::sync::Arc;

fn deep(n: usize) -> Node {
    let mut node = Node::Primitive(Primitive::point(DVec3::ZERO, 1.0));
    for i in 0..n {
        node = match i % 3 {
            0 => Node::Complement {
                child: Box::new(node),
            },
            1 => Node::Blend {
                children: vec![node],
            },
            _ => Node::Transform {
                transform: Default::default(),
                child: Arc::new(node),
            },
        };
    }
    node
}

#[test]
fn a_million_levels_are_refused_and_dropped() {
    let tree = BlobTree {
        root: deep(1_000_000),
        iso: 0.5,
    };
    let Err(e) = Field::compile(&tree) else {
        panic!("too deep to compile")
    };
    assert!(e.to_string().contains("nesting deeper"), "{e}");
    assert!(tree.validate_at("tree").is_err());
    assert!(tree.stats().depth > blobtree_field::MAX_DEPTH);
    assert_eq!(tree.root.depth(), blobtree_field::MAX_DEPTH + 1);
    drop(tree);
}

#[test]
fn the_depth_limit_itself_compiles_and_a_shared_deep_child_drops_once() {
    let ok = BlobTree {
        root: deep(blobtree_field::MAX_DEPTH - 1),
        iso: 0.5,
    };
    let f = Field::compile(&ok).expect("within the limit");
    assert_eq!(ok.root.depth(), blobtree_field::MAX_DEPTH);
    assert!(f.value(DVec3::ZERO).is_finite());
    // Two owners of one deep subtree: the first drop leaves it whole for
    // the second.
    let shared = Arc::new(deep(300_000));
    let a = Node::Transform {
        transform: Default::default(),
        child: shared.clone(),
    };
    drop(a);
    assert_eq!(Arc::strong_count(&shared), 1);
    assert!(matches!(
        *shared,
        Node::Complement { .. } | Node::Blend { .. } | Node::Transform { .. }
    ));
    let d = BlobTree {
        root: Node::Transform {
            transform: Default::default(),
            child: shared,
        },
        iso: 0.5,
    }
    .stats()
    .depth;
    assert!(d > blobtree_field::MAX_DEPTH, "{d}");
}

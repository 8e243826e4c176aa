//! Random trees of every node kind with one number replaced by NaN, an
//! infinity, zero, a huge or a tiny value, anywhere in the tree: the
//! library's public calls return `Err` or a value and never panic, and a
//! non-finite number is always refused.

use blobtree::glam::DVec3;
use blobtree::{Field, MeshSettings, Node, Ray, Tracer};
use blobtree_testing::{node_model, Rng, NODE_KINDS};
use proptest::prelude::*;

const POISONS: [&str; 7] = ["NaN", "inf", "-inf", "0.0", "1e300", "-1e300", "1e-300"];

/// The tree's RON with its `k`-th number (mod the count) replaced.
fn poisoned(tree: &Node, k: usize, poison: &str) -> Option<Node> {
    let text = ron::to_string(tree).ok()?;
    let b = text.as_bytes();
    // Numbers: a digit or sign not inside a name, up to the next delimiter.
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = (b[i].is_ascii_digit() || b[i] == b'-')
            && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'));
        if starts {
            let j = (i + 1..b.len())
                .find(|&j| !(b[j].is_ascii_alphanumeric() || b"+-.".contains(&b[j])))
                .unwrap_or(b.len());
            spans.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    let (a, z) = *spans.get(k % spans.len().max(1))?;
    let text = format!("{}{poison}{}", &text[..a], &text[z..]);
    ron::from_str(&text).ok()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn poisoned_trees_are_refused_or_work(kind in 0..NODE_KINDS.len(), seed in any::<u64>(), k in any::<usize>(), p in 0..POISONS.len()) {
        let mut r = Rng(seed);
        let tree = node_model(NODE_KINDS[kind], &mut r);
        // A whole number (a count, an index) may not take a float: skip.
        let Some(root) = poisoned(&tree.root, k, POISONS[p]) else { return Ok(()) };
        let tree = blobtree::BlobTree { root, iso: tree.iso };
        let field = Field::compile(&tree);
        // Non-finite numbers, and magnitudes past blobtree_field's limit
        // of 1e100 (their squares would overflow), are refused.
        if POISONS[p] != "0.0" && POISONS[p] != "1e-300" {
            prop_assert!(field.is_err(), "{} accepted in {}", POISONS[p], NODE_KINDS[kind]);
        }
        let Ok(field) = field else { return Ok(()) };
        let _ = field.value_and_gradient(DVec3::new(0.2, -0.1, 0.3));
        let s = field.support();
        if s.is_finite() {
            let _ = field.bound(&s);
        }
        let tracer = Tracer::new(&tree).expect("a field that compiles traces");
        let ray = Ray::new(DVec3::new(0.1, 0.2, -8.0), DVec3::Z);
        let _ = tracer.first_hit(&ray, 0.0, 20.0);
        let settings = MeshSettings { bounds: Some(blobtree::Aabb::cube(DVec3::ZERO, 3.0)), resolution: 8, sharp: None, simplify: None };
        let _ = blobtree::polygonize_with(&field, &settings);
    }
}

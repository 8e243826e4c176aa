//! The tracer's first hit equals a dense reference (10⁵ samples along the
//! ray, then bisection) for random models of every skeleton × potential
//! pair and every node type: no missed hits, |Δt| ≤ 1e-6 × scene size.

use blobtree_field::Ray;
use blobtree_field::{BlobTree, Field, ALL_POTENTIALS};
use blobtree_testing::{node_model, pair_model, Rng, NODE_KINDS, SKELETON_KINDS};
use blobtree_trace::Tracer;
use glam::DVec3;

const SAMPLES: usize = 100_000;

/// First crossing into the solid along the ray in [t0, t1], by dense
/// sampling and bisection.
fn reference_hit(f: &Field, ray: &Ray, t0: f64, t1: f64) -> Option<f64> {
    let pts: Vec<DVec3> = (0..=SAMPLES)
        .map(|i| ray.at(t0 + (t1 - t0) * i as f64 / SAMPLES as f64))
        .collect();
    let mut vals = vec![0.0; pts.len()];
    f.values(&pts, &mut vals);
    let iso = f.iso();
    let k = (1..vals.len()).find(|&i| vals[i - 1] <= iso && vals[i] > iso)?;
    let (mut a, mut b) = (
        t0 + (t1 - t0) * (k - 1) as f64 / SAMPLES as f64,
        t0 + (t1 - t0) * k as f64 / SAMPLES as f64,
    );
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if f.value(ray.at(m)) > iso {
            b = m
        } else {
            a = m
        }
    }
    Some(0.5 * (a + b))
}

/// The field really enters the solid at t (for hits the sampling missed).
fn crosses_at(f: &Field, ray: &Ray, t: f64, size: f64) -> bool {
    let h = 1e-7 * size;
    f.value(ray.at(t - h)) <= f.iso() && f.value(ray.at(t + h)) > f.iso()
}

fn check(tree: &BlobTree, label: &str, rays: usize, r: &mut Rng) -> (usize, f64) {
    let tracer = Tracer::new(tree).unwrap();
    let f = tracer.field();
    let size = 6.0;
    let mut hits = 0;
    let mut worst: f64 = 0.0;
    for _ in 0..rays {
        let origin = r.unit_vec() * 9.0;
        if f.value(origin) > f.iso() {
            continue;
        }
        let target = r.vec(1.5);
        let ray = Ray {
            origin,
            dir: (target - origin).normalize(),
        };
        let (t0, t1) = (0.0, 18.0);
        let want = reference_hit(f, &ray, t0, t1);
        let got = tracer.first_hit(&ray, t0, t1).map(|h| h.t);
        match (want, got) {
            (Some(w), Some(g)) => {
                let d = (w - g).abs();
                if d > 1e-6 * size {
                    // An earlier hit is fine when it is real (a feature
                    // thinner than the sampling step).
                    assert!(
                        g < w && crosses_at(f, &ray, g, size),
                        "{label}: hit {g} vs reference {w} on {ray:?}"
                    );
                } else {
                    worst = worst.max(d);
                }
                hits += 1;
            }
            (Some(w), None) => panic!("{label}: missed the hit at {w} on {ray:?}"),
            (None, Some(g)) => assert!(
                crosses_at(f, &ray, g, size),
                "{label}: extra hit {g} on {ray:?}"
            ),
            (None, None) => {}
        }
    }
    (hits, worst)
}

#[test]
fn every_skeleton_potential_pair() {
    let mut r = Rng(0x7ace);
    let (mut hits, mut worst) = (0, 0.0f64);
    for kind in SKELETON_KINDS {
        for pot in ALL_POTENTIALS {
            let (h, w) = check(
                &pair_model(kind, pot, &mut r),
                &format!("{kind} × {}", pot.kind()),
                12,
                &mut r,
            );
            hits += h;
            worst = worst.max(w);
        }
    }
    println!("pairs: {hits} hits compared, worst |Δt| {worst:e}");
    assert_eq!(hits, 426);
}

#[test]
fn every_node_type() {
    let mut r = Rng(0xface);
    let (mut hits, mut worst) = (0, 0.0f64);
    for kind in NODE_KINDS {
        for _ in 0..3 {
            let (h, w) = check(&node_model(kind, &mut r), kind, 12, &mut r);
            hits += h;
            worst = worst.max(w);
        }
    }
    println!("node types: {hits} hits compared, worst |Δt| {worst:e}");
    assert_eq!(hits, 266);
}

/// Function leaves, whose small fields are walked through a grid of cells
/// that caches each cell's gradient bound: iso.pov's gyroid shell in a
/// ball (a smooth function whose cells tell), and the testing crate's
/// users' functions (kinks, branches, clips).
#[test]
fn function_leaves() {
    use blobtree_field::{Aabb, Function, Node, Shape, ShapeLeaf};
    let leaf = |shape: Shape| BlobTree {
        root: Node::Shape(ShapeLeaf {
            shape,
            material: None,
        }),
        iso: 0.5,
    };
    let gyroid = Function::new(
        "max(sqrt(x*x + y*y + z*z) - 1.8, abs(sin(3*x)*cos(3*y) + sin(3*y)*cos(3*z) \
         + sin(3*z)*cos(3*x)) - 0.35)",
    )
    .with_clip(Some(Aabb::cube(DVec3::ZERO, 2.0)));
    let mut r = Rng(0xf00d);
    let (mut hits, mut worst) = check(&leaf(Shape::Function(gyroid)), "gyroid", 60, &mut r);
    for k in 0..10 {
        let (h, w) = check(
            &leaf(blobtree_testing::shape("function", &mut r)),
            &format!("function {k}"),
            8,
            &mut r,
        );
        hits += h;
        worst = worst.max(w);
    }
    println!("function leaves: {hits} hits compared, worst |Δt| {worst:e}");
    assert_eq!(hits, 71);
}

//! The swept blends (exact polynomial spans, and the bounded spans of the
//! other potentials) against the robust interval walk and a dense march,
//! for every skeleton × potential pair, alone and as two blends in a smooth
//! union, on whole interval lists: the same
//! number of inside intervals, and every well-conditioned crossing within
//! 1e-9 of the scene size. The robust path is reached by wrapping the same
//! blend in a twist of rate 0 (the identity, which only the robust walk
//! traces), so both see the very same field.

use blobtree_field::Ray;
use blobtree_field::{BlobTree, Field, Node, Warp, ALL_POTENTIALS};
use blobtree_testing::{pair_model, Rng, SKELETON_KINDS};
use blobtree_trace::Tracer;
use std::sync::Arc;

const SAMPLES: usize = 20_000;
const SIZE: f64 = 6.0;

/// Every crossing of iso along the ray in [t0, t1], by dense sampling and
/// bisection.
fn dense_crossings(f: &Field, ray: &Ray, t0: f64, t1: f64) -> Vec<f64> {
    let iso = f.iso();
    let at = |i: usize| t0 + (t1 - t0) * i as f64 / SAMPLES as f64;
    let inside = |t: f64| f.value(ray.at(t)) > iso;
    let mut out = Vec::new();
    let mut prev = inside(t0);
    for i in 1..=SAMPLES {
        let now = inside(at(i));
        if now != prev {
            let (mut a, mut b) = (at(i - 1), at(i));
            for _ in 0..80 {
                let m = 0.5 * (a + b);
                if inside(m) == prev {
                    a = m
                } else {
                    b = m
                }
            }
            out.push(0.5 * (a + b));
            prev = now;
        }
    }
    out
}

/// The interval ends strictly inside (t0, t1), in order.
fn ends(tracer: &Tracer, ray: &Ray, t0: f64, t1: f64) -> Vec<f64> {
    let mut v = Vec::new();
    for s in tracer.spans(ray, t0, t1) {
        for t in [s.enter.t, s.exit.t] {
            if t > t0 && t < t1 {
                v.push(t);
            }
        }
    }
    v
}

/// |dF/dt| at t, scaled by the size: small means a grazing, ill-conditioned
/// crossing whose position double precision cannot pin to 1e-9.
fn steepness(f: &Field, ray: &Ray, t: f64) -> f64 {
    let h = 1e-5;
    ((f.value(ray.at(t + h)) - f.value(ray.at(t - h))) / (2.0 * h)).abs() * SIZE
}

#[test]
fn swept_spans_match_robust_and_dense() {
    let mut r = Rng(0x5eed11);
    let (mut compared, mut worst, mut grazing) = (0usize, 0.0f64, 0usize);
    let mut smooth = 0;
    for kind in SKELETON_KINDS {
        for (pot, union) in ALL_POTENTIALS.iter().flat_map(|&p| [(p, false), (p, true)]) {
            let mut tree = pair_model(kind, pot, &mut r);
            let mut label = format!("{kind} × {}", pot.kind());
            if union {
                // Two blends (the second a mixed one) in a smooth union.
                let n = [1.0, 2.0, 3.0, 4.5][smooth % 4];
                smooth += 1;
                let other = pair_model(SKELETON_KINDS[smooth % SKELETON_KINDS.len()], pot, &mut r);
                label = format!("smooth union n = {n} of {label} and {}", other.root.kind());
                tree.root = Node::SmoothUnion {
                    n,
                    children: vec![tree.root, other.root],
                };
            }
            let swept = Tracer::new(&tree).unwrap();
            let robust = Tracer::new(&BlobTree {
                root: Node::Warp {
                    warp: Warp::Twist { rate: 0.0 },
                    child: Arc::new(tree.root.clone()),
                },
                iso: tree.iso,
            })
            .unwrap();
            let f = swept.field();
            for _ in 0..10 {
                let origin = r.unit_vec() * 9.0;
                let ray = Ray {
                    origin,
                    dir: (r.vec(1.5) - origin).normalize(),
                };
                let (t0, t1) = (0.0, 18.0);
                let a = ends(&swept, &ray, t0, t1);
                let b = ends(&robust, &ray, t0, t1);
                let d = dense_crossings(f, &ray, t0, t1);
                assert_eq!(
                    a.len(),
                    b.len(),
                    "{label}: swept {a:?} robust {b:?} on {ray:?}"
                );
                // The march may step over a pair of crossings closer than
                // its spacing, never the other way round.
                assert!(
                    d.len() <= a.len() && (a.len() - d.len()) % 2 == 0,
                    "{label}: swept {a:?} dense {d:?} on {ray:?}"
                );
                for (x, y) in a.iter().zip(&b) {
                    let e = (x - y).abs();
                    if steepness(f, &ray, *x) < 1e-3 {
                        grazing += 1;
                        assert!(e < 1e-5 * SIZE, "{label}: {x} vs {y} on {ray:?}");
                        continue;
                    }
                    assert!(e <= 1e-9 * SIZE, "{label}: swept {x} robust {y} on {ray:?}");
                    worst = worst.max(e);
                    compared += 1;
                }
                if d.len() == a.len() {
                    for (x, y) in a.iter().zip(&d) {
                        if steepness(f, &ray, *x) >= 1e-3 {
                            let e = (x - y).abs();
                            assert!(e <= 1e-9 * SIZE, "{label}: swept {x} dense {y} on {ray:?}");
                        }
                    }
                }
            }
        }
    }
    println!("{compared} crossings within {worst:e} of the robust walk; {grazing} grazing");
    assert_eq!((compared, grazing), (1816, 0));
}

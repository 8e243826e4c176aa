//! One suite, every evaluator: the reference walk, the compiled tape, its
//! batch form and its pruned views must agree on values, gradients and
//! bounds, for every skeleton × potential pair and every node type.

use blobtree_field::{Aabb, BlobTree, Field, Interval, Reference, ALL_POTENTIALS};
use blobtree_testing::{node_model, pair_model, Rng, NODE_KINDS, SKELETON_KINDS};
use glam::DVec3;

/// What every evaluator offers.
trait Evaluator {
    fn name(&self) -> &'static str;
    fn value(&self, x: DVec3) -> f64;
    fn gradient(&self, x: DVec3) -> DVec3;
    fn bound(&self, b: &Aabb) -> Interval;
}

struct Ref<'a>(Reference<'a>);
impl Evaluator for Ref<'_> {
    fn name(&self) -> &'static str {
        "reference"
    }
    fn value(&self, x: DVec3) -> f64 {
        self.0.value(x)
    }
    fn gradient(&self, x: DVec3) -> DVec3 {
        self.0.gradient(x)
    }
    fn bound(&self, b: &Aabb) -> Interval {
        self.0.bound(b)
    }
}

struct Compiled(Field);
impl Evaluator for Compiled {
    fn name(&self) -> &'static str {
        "compiled"
    }
    fn value(&self, x: DVec3) -> f64 {
        self.0.value(x)
    }
    fn gradient(&self, x: DVec3) -> DVec3 {
        self.0.gradient(x)
    }
    fn bound(&self, b: &Aabb) -> Interval {
        self.0.bound(b)
    }
}

/// The batch path, one point at a time (batches are tested in bulk below).
struct Batch(Field);
impl Evaluator for Batch {
    fn name(&self) -> &'static str {
        "batch"
    }
    fn value(&self, x: DVec3) -> f64 {
        let mut out = [0.0; 3];
        self.0.values(&[x, x * 0.5, x], &mut out);
        assert_eq!(out[0].to_bits(), out[2].to_bits());
        out[0]
    }
    fn gradient(&self, x: DVec3) -> DVec3 {
        self.0.gradient(x)
    }
    fn bound(&self, b: &Aabb) -> Interval {
        self.0.bound(b)
    }
}

/// A view pruned to a box around each query (so every query is inside it).
struct Pruned(Field);
impl Pruned {
    fn around(&self, x: DVec3) -> Field {
        let b = Aabb::new(x - DVec3::new(0.3, 0.1, 0.2), x + DVec3::new(0.1, 0.4, 0.2));
        self.0.prune(&b)
    }
}
impl Evaluator for Pruned {
    fn name(&self) -> &'static str {
        "pruned"
    }
    fn value(&self, x: DVec3) -> f64 {
        self.around(x).value(x)
    }
    fn gradient(&self, x: DVec3) -> DVec3 {
        self.around(x).gradient(x)
    }
    fn bound(&self, b: &Aabb) -> Interval {
        self.0.prune(b).bound(b)
    }
}

fn evaluators(tree: &BlobTree) -> Vec<Box<dyn Evaluator + '_>> {
    let f = Field::compile(tree).expect("test models are valid");
    vec![
        Box::new(Ref(Reference::new(tree))),
        Box::new(Compiled(f.clone())),
        Box::new(Batch(f.clone())),
        Box::new(Pruned(f)),
    ]
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    a == b || (a - b).abs() <= rel * a.abs().max(b.abs())
}

const DOMAIN: f64 = 2.5;

/// Values equal the reference within 1e-12 relative at `n` random points.
fn check_values(tree: &BlobTree, label: &str, n: usize, r: &mut Rng) {
    let reference = Reference::new(tree);
    let pts: Vec<DVec3> = (0..n).map(|_| r.vec(DOMAIN)).collect();
    let want: Vec<f64> = pts.iter().map(|p| reference.value(*p)).collect();
    let nonzero = want.iter().filter(|w| **w != 0.0).count();
    assert!(
        nonzero >= n / 100,
        "{label}: too few points inside the support ({nonzero})"
    );
    for e in evaluators(tree).iter().skip(1) {
        // The pruned view rebuilds per point; sample it more sparsely.
        let step = if e.name() == "pruned" { 10 } else { 1 };
        for (p, w) in pts.iter().zip(&want).step_by(step) {
            let v = e.value(*p);
            assert!(
                close(v, *w, 1e-12),
                "{label} {}: at {p}: {v} vs reference {w}",
                e.name()
            );
        }
    }
    // A whole batch at once equals point evaluation bit for bit.
    let f = Field::compile(tree).unwrap();
    let mut out = vec![0.0; pts.len()];
    f.values(&pts, &mut out);
    for (p, v) in pts.iter().zip(&out) {
        assert_eq!(v.to_bits(), f.value(*p).to_bits(), "{label} batch at {p}");
    }
}

/// Analytic gradients agree with central differences wherever the field is
/// smooth (points where two step sizes disagree are kinks and are skipped).
fn check_gradients(tree: &BlobTree, label: &str, n: usize, r: &mut Rng) {
    for e in evaluators(tree) {
        let mut tested = 0;
        let mut tried = 0;
        let reference = Reference::new(tree);
        for _ in 0..n {
            // Points where the field is not constant zero.
            let p = (0..1000)
                .map(|_| r.vec(DOMAIN))
                .find(|p| reference.value(*p) != 0.0)
                .expect("the model has a support");
            let cd = |h: f64| {
                let d = |u: DVec3| (e.value(p + u * h) - e.value(p - u * h)) / (2.0 * h);
                DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z))
            };
            let (g1, g2) = (cd(1e-5), cd(2e-6));
            tried += 1;
            let scale = g1.length().max(1e-3);
            if (g1 - g2).length() > 1e-5 * scale {
                continue;
            }
            tested += 1;
            let g = e.gradient(p);
            assert!(
                (g - g2).length() <= 1e-4 * scale,
                "{label} {}: gradient at {p}: {g} vs differences {g2}",
                e.name()
            );
        }
        assert!(
            tested * 2 >= tried,
            "{label} {}: only {tested} of {tried} points smooth",
            e.name()
        );
    }
}

/// Every sampled value in a random box lies inside the bound over it.
fn check_bounds(tree: &BlobTree, label: &str, boxes: usize, r: &mut Rng) {
    let reference = Reference::new(tree);
    for e in evaluators(tree) {
        for _ in 0..boxes {
            let c = r.vec(DOMAIN);
            let h = DVec3::new(r.range(0.01, 1.5), r.range(0.01, 1.5), r.range(0.01, 1.5));
            let b = Aabb::new(c - h, c + h);
            let iv = e.bound(&b);
            for _ in 0..40 {
                let t = DVec3::new(r.unit(), r.unit(), r.unit());
                let p = b.min + t * b.size();
                let v = reference.value(p);
                assert!(
                    iv.contains(v),
                    "{label} {}: value {v} at {p} outside bound [{}, {}] of {b:?}",
                    e.name(),
                    iv.lo,
                    iv.hi
                );
            }
        }
    }
}

/// A view pruned to a box equals the full field at points in the box.
fn check_pruned(tree: &BlobTree, label: &str, boxes: usize, r: &mut Rng) {
    let f = Field::compile(tree).unwrap();
    for _ in 0..boxes {
        let c = r.vec(DOMAIN);
        let h = DVec3::new(r.range(0.05, 1.0), r.range(0.05, 1.0), r.range(0.05, 1.0));
        let b = Aabb::new(c - h, c + h);
        let view = f.prune(&b);
        assert!(view.primitive_count() <= f.primitive_count() * 4);
        for _ in 0..50 {
            let t = DVec3::new(r.unit(), r.unit(), r.unit());
            let p = b.min + t * b.size();
            let (a, v) = (f.value(p), view.value(p));
            assert!(
                close(a, v, 0.0),
                "{label}: pruned {v} vs full {a} at {p} in {b:?}"
            );
        }
    }
}

/// A seed per case from its name (FNV-1a), so that a case's models do not
/// depend on which other cases run.
fn seed(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

/// One skeleton with every potential.
fn skeleton_case(kind: &str) {
    let mut r = Rng(seed(kind));
    for pot in ALL_POTENTIALS {
        let tree = pair_model(kind, pot, &mut r);
        let label = format!("{kind} × {}", pot.kind());
        check_values(&tree, &label, 10_000, &mut r);
        check_gradients(&tree, &label, 300, &mut r);
        check_bounds(&tree, &label, 60, &mut r);
        check_pruned(&tree, &label, 40, &mut r);
    }
}

/// Three random models of one node type.
fn node_case(kind: &str) {
    let mut r = Rng(seed(kind));
    for _ in 0..3 {
        let tree = node_model(kind, &mut r);
        check_values(&tree, kind, 10_000, &mut r);
        check_gradients(&tree, kind, 300, &mut r);
        check_bounds(&tree, kind, 60, &mut r);
        check_pruned(&tree, kind, 60, &mut r);
    }
}

/// One `#[test]` per case, so that a failure names its case.
macro_rules! cases {
    ($run:ident, $list:expr; $($name:ident => $kind:literal),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                $run($kind);
            }
        )*

        #[test]
        fn every_kind_has_a_case() {
            assert_eq!([$($kind),*], $list, "one test per case");
        }
    };
}

mod skeletons {
    use super::*;
    cases!(skeleton_case, SKELETON_KINDS;
        point => "point",
        segment => "segment",
        triangle => "triangle",
        polygon => "polygon",
        disc => "disc",
        circle => "circle",
        ellipsoid => "ellipsoid",
        plane => "plane",
        box_ => "box",
    );
}

mod nodes {
    use super::*;
    cases!(node_case, NODE_KINDS;
        blend => "blend",
        blend_many => "blend-many",
        union => "union",
        union_many => "union-many",
        intersection => "intersection",
        difference => "difference",
        smooth_union => "smooth-union",
        transform_instanced => "transform-instanced",
        warp_twist => "warp-twist",
        warp_taper_bend => "warp-taper-bend",
        shapes => "shapes",
        complement => "complement",
    );
}

#[test]
fn pruning_drops_far_primitives() {
    let mut r = Rng(42);
    let tree = node_model("blend-many", &mut r);
    let f = Field::compile(&tree).unwrap();
    let b = Aabb::cube(DVec3::ZERO, 0.05);
    let view = f.prune(&b);
    assert!(
        view.primitive_count() < f.primitive_count() / 3,
        "{} of {}",
        view.primitive_count(),
        f.primitive_count()
    );
    // Far from everything the view is an exact constant.
    let far = f.prune(&Aabb::cube(DVec3::splat(50.0), 1.0));
    assert_eq!(far.as_constant(), Some(0.0));
}

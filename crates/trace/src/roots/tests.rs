use super::*;
use proptest::prelude::*;

fn assert_roots(found: &[f64], want: &[f64], tol: f64) {
    for w in want {
        assert!(
            found
                .iter()
                .any(|f| (f - w).abs() <= tol * w.abs().max(1e-300)),
            "root {w} not found in {found:?}"
        );
    }
}

#[test]
fn closed_forms_on_known_polynomials() {
    assert_eq!(quadratic(&[2.0, -3.0, 1.0]).to_vec(), vec![1.0, 2.0]);
    // Cancellation-prone: roots 1e-8 and 1e8.
    let r = quadratic(&[1.0, -(1e8 + 1e-8), 1.0]);
    assert!(
        (r[0] - 1e-8).abs() < 1e-22 && (r[1] - 1e8).abs() < 1e-6,
        "{r:?}"
    );
    let c = from_roots(&[-2.0, 0.5, 3.0], 2.0);
    assert_roots(&cubic(&c), &[-2.0, 0.5, 3.0], 1e-12);
    let c = from_roots(&[-1.5, 0.25, 2.0, 7.0], -3.0);
    assert_roots(&quartic(&c), &[-1.5, 0.25, 2.0, 7.0], 1e-10);
    // Quartic with a complex pair.
    let c = with_complex_pair(&from_roots(&[1.0, 4.0], 1.0), 2.0, 3.0);
    let r = real_roots(&c, -10.0, 10.0);
    assert_eq!(r.len(), 2, "{r:?}");
    assert_roots(&r, &[1.0, 4.0], 1e-12);
}

#[test]
fn laguerre_degree_seven() {
    let want = [-3.0, -1.0, 0.5, 2.0, 2.5, 8.0, 11.0];
    let c = from_roots(&want, 0.7);
    let z = laguerre_all(&c);
    assert_eq!(z.len(), 7);
    assert_roots(&real_roots(&c, -20.0, 20.0), &want, 1e-10);
}

#[test]
fn sturm_counts_distinct_roots() {
    let c = from_roots(&[-1.0, 1.0, 1.0, 3.0], 1.0);
    assert_eq!(sturm_count(&c, -5.0, 5.0), 3);
    assert_eq!(sturm_count(&c, 0.0, 2.0), 1);
    assert_eq!(sturm_count(&c, 3.5, 9.0), 0);
}

#[test]
fn span_limits_are_respected() {
    let c = from_roots(&[0.1, 0.5, 0.9, 1.5], 1.0);
    assert_eq!(real_roots(&c, 0.0, 1.0).len(), 3);
    assert_eq!(real_roots(&c, 0.2, 0.8).len(), 1);
}

#[test]
fn general_refiners_find_sign_changes() {
    let f = |x: f64| x.cos() - x;
    let r = 0.739_085_133_215_160_6;
    assert!((bisect(f, 0.0, 1.0, 1e-15) - r).abs() < 1e-14);
    assert!((regula_falsi(f, 0.0, 1.0, 1e-15) - r).abs() < 1e-14);
    let g = |x: f64| (x - 2.0).powi(3) * 1e-3;
    assert!((regula_falsi(g, 0.0, 5.0, 1e-13) - 2.0).abs() < 1e-9);
}

/// The guarded secant brackets every root to its tolerance, on smooth,
/// flat, steep, kinked and stepped crossings, in no more evaluations than
/// it took when written (regula_falsi_from took 9, 6, 124, 11, 92, 14 and
/// 11 at 1e-12): a few on smooth ones, bisection's count on a step.
#[test]
fn secant_root_brackets_to_its_tolerance_in_few_evaluations() {
    use std::cell::Cell;
    type F = fn(f64) -> f64;
    let cases: [(&str, F, f64, f64, f64, usize); 7] = [
        (
            "cos x - x",
            |x| x.cos() - x,
            0.0,
            1.0,
            0.739_085_133_215_160_6,
            7,
        ),
        (
            "near-linear",
            |x| 2.0 * x - 0.3 + 1e-3 * x * x,
            -1.0,
            1.0,
            0.149_988_751_687_183_65,
            5,
        ),
        ("cubic flat", |x| (x - 2.0).powi(3), 0.0, 5.0, 2.0, 60),
        ("steep", |x| (50.0 * (x - 0.3)).tanh(), 0.0, 1.0, 0.3, 11),
        (
            "kink",
            |x| if x < 0.7 { x - 0.7 } else { 10.0 * (x - 0.7) },
            0.0,
            1.0,
            0.7,
            50,
        ),
        (
            "step",
            |x| if x < 0.25 { -1.0 } else { 1.0 },
            0.0,
            1.0,
            0.25,
            42,
        ),
        ("sqrt", |x| x.sqrt() - 0.5, 0.0, 1.0, 0.25, 9),
    ];
    for (name, f, a, b, root, most) in cases {
        for tol in [1e-6, 1e-12] {
            let n = Cell::new(0usize);
            let g = |x: f64| {
                n.set(n.get() + 1);
                f(x)
            };
            let r = secant_root(g, (a, f(a)), (b, f(b)), tol);
            // Within tol of the root, or (flat cubic) where f is zero.
            assert!(
                (r - root).abs() <= tol || f(r) == 0.0,
                "{name}, tol {tol}: {r} vs {root}"
            );
            assert!(
                n.get() <= most,
                "{name}, tol {tol}: {} evaluations",
                n.get()
            );
        }
    }
}

/// A set of real roots with the structures the issue names.
fn root_set() -> impl Strategy<Value = (Vec<f64>, usize)> {
    let mag = prop_oneof![
        // Spread over six orders of magnitude.
        (1e-3f64..1e3, any::<bool>()).prop_map(|(m, s)| if s { m } else { -m }),
        -10.0f64..10.0,
    ];
    (prop::collection::vec(mag, 1..=8), 0usize..4, 0usize..3).prop_map(|(mut r, pairs, mode)| {
        r.retain(|x| x.abs() >= 1e-3);
        if r.is_empty() {
            r.push(1.5);
        }
        match mode {
            // A double root.
            1 => r.push(r[0]),
            // A cluster.
            2 => r.push(r[0] * (1.0 + 1e-6)),
            _ => {}
        }
        r.truncate(10);
        (r, pairs)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Every real root is found to 1e-9 relative, or it is ill-conditioned
    /// by the stated criterion (κ · ε > 1e-10).
    #[test]
    fn finds_every_real_root((roots, pairs) in root_set(), lead in 0.1f64..10.0, re in -5.0f64..5.0, im in 0.1f64..5.0) {
        let mut c = from_roots(&roots, lead);
        let mut pairs = pairs;
        while pairs > 0 && c.len() + 2 <= 11 {
            c = with_complex_pair(&c, re * pairs as f64, im);
            pairs -= 1;
        }
        let bound = roots.iter().fold(0.0f64, |m, r| m.max(r.abs())) * 1.5 + 1.0;
        let found = real_roots(&c, -bound, bound);
        for r in &roots {
            if is_ill_conditioned(&c, *r) {
                continue;
            }
            let ok = found.iter().any(|f| (f - r).abs() <= 1e-9 * r.abs());
            prop_assert!(ok, "root {} (κ = {:e}) not found in {:?} for roots {:?}", r, condition(&c, *r), found, roots);
        }
        // No spurious roots: each found root is near a true one or is an
        // ill-conditioned neighbour of one.
        for f in &found {
            let near = roots.iter().any(|r| (f - r).abs() <= 1e-6 * r.abs().max(1.0) || is_ill_conditioned(&c, *r));
            prop_assert!(near, "spurious root {} for {:?}", f, roots);
        }
    }
}

/// A ball's distance along rays, cut into cells as the robust walk cuts
/// it, with the crossing anywhere in the cell: few evaluations on every
/// one, with no tail (a secant that landed on the root once counted as a
/// step out of the bracket, and bisection from the far end took 26 to 28
/// on 2-3 % of them). Over 80354 such crossings the finder took 4.14 on
/// average and 13 at most (grazing rays); the old one 5.94 and 28.
#[test]
fn secant_root_has_no_tail_on_smooth_crossings() {
    use std::cell::Cell;
    let mut rng = blobtree_testing::Rng(3);
    let (mut total, mut most, mut runs) = (0usize, 0usize, 0usize);
    for _ in 0..3000 {
        let (ox, oy) = (rng.range(-1.48, 1.48), rng.range(-1.48, 1.48));
        let f = |t: f64| (ox * ox + oy * oy + (6.0 - t) * (6.0 - t)).sqrt() - 1.5;
        let Some(root) =
            (ox * ox + oy * oy <= 2.25).then(|| 6.0 - (2.25 - ox * ox - oy * oy).sqrt())
        else {
            continue;
        };
        let a = root - rng.range(0.0, 0.05);
        let b = a + 0.05;
        if (f(a) > 0.0) == (f(b) > 0.0) {
            // A grazing ray whose cell holds both crossings: no bracket
            // (the walk splits such a cell by its bounds instead).
            continue;
        }
        let n = Cell::new(0usize);
        let g = |t: f64| {
            n.set(n.get() + 1);
            f(t)
        };
        let tol = 3.2e-12;
        let r = secant_root(g, (a, f(a)), (b, f(b)), tol);
        assert!((r - root).abs() <= 2.0 * tol, "{r} vs {root}");
        total += n.get();
        most = most.max(n.get());
        runs += 1;
    }
    let mean = total as f64 / runs as f64;
    assert!(
        runs > 2000 && mean <= 4.5 && most <= 16,
        "mean {mean}, most {most} over {runs}"
    );
}

//! Polynomials on [0, 1] in Bernstein form: the convex-hull sign test,
//! Descartes' bound on the root count, and root isolation by halving.

use super::eval_deriv;

/// Highest degree handled (the tracer's span polynomials).
const MAX_DEGREE: usize = 6;

/// Bernstein coefficients on [0, 1] of a polynomial of degree ≤ 6:
/// `b_i = Σ_{j ≤ i} C(i, j) / C(n, j) a_j`. The polynomial's values lie in
/// their convex hull.
pub(crate) fn bernstein(a: &[f64]) -> ([f64; MAX_DEGREE + 1], usize) {
    let n = a.len() - 1;
    let mut b = [0.0; MAX_DEGREE + 1];
    for (i, bi) in b.iter_mut().enumerate().take(n + 1) {
        *bi = a
            .iter()
            .enumerate()
            .take(i + 1)
            .map(|(j, aj)| binom(i, j) / binom(n, j) * aj)
            .sum();
    }
    (b, n + 1)
}

/// Sign changes of the Bernstein coefficients on [0, 1].
pub(crate) fn bernstein_variations(a: &[f64]) -> usize {
    let (b, len) = bernstein(a);
    let mut last = 0.0f64;
    let mut v = 0;
    for &x in &b[..len] {
        if x != 0.0 {
            if last != 0.0 && (x < 0.0) != (last < 0.0) {
                v += 1;
            }
            last = x;
        }
    }
    v
}

/// `Some(true)` when all Bernstein coefficients on [0, 1] are > 0,
/// `Some(false)` when all are < 0, else `None` (a root is possible).
pub(crate) fn bernstein_sign(a: &[f64]) -> Option<bool> {
    let (b, len) = bernstein(a);
    let b = &b[..len];
    if b.iter().all(|&x| x > 0.0) {
        Some(true)
    } else if b.iter().all(|&x| x < 0.0) {
        Some(false)
    } else {
        None
    }
}

fn binom(n: usize, k: usize) -> f64 {
    const T: [[f64; 7]; 7] = [
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 2.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 3.0, 3.0, 1.0, 0.0, 0.0, 0.0],
        [1.0, 4.0, 6.0, 4.0, 1.0, 0.0, 0.0],
        [1.0, 5.0, 10.0, 10.0, 5.0, 1.0, 0.0],
        [1.0, 6.0, 15.0, 20.0, 15.0, 6.0, 1.0],
    ];
    T[n][k]
}

/// Every real root of `poly` (power form, degree ≤ 6) in [0, 1],
/// ascending, by Descartes' rule on the Bernstein coefficients: a part
/// with no sign change has no root, one with one sign change has exactly
/// one (refined by Newton kept inside the bracket), others are halved by
/// de Casteljau. `None` when a part is still ambiguous after deep halving
/// (a multiple or tightly clustered root): the caller certifies another way.
pub fn isolate_unit(poly: &[f64]) -> Option<Vec<f64>> {
    let (b, len) = bernstein(poly);
    let mut out = Vec::new();
    isolate(poly, &b[..len], 0.0, 1.0, 0, &mut out)?;
    Some(out)
}

/// Deepest halving before giving up (parts of width 2⁻²⁴).
const MAX_SPLIT: u32 = 24;

fn isolate(
    poly: &[f64],
    b: &[f64],
    lo: f64,
    hi: f64,
    depth: u32,
    out: &mut Vec<f64>,
) -> Option<()> {
    match variations(b) {
        0 => {
            // A zero end coefficient is a root at that end.
            if b[0] == 0.0 && out.last() != Some(&lo) {
                out.push(lo);
            }
            Some(())
        }
        1 if b[0] != 0.0 && b[b.len() - 1] != 0.0 => {
            out.push(refine(poly, lo, hi, b[0] > 0.0));
            Some(())
        }
        _ if depth >= MAX_SPLIT => None,
        _ => {
            let (l, r) = split(b);
            let mid = 0.5 * (lo + hi);
            isolate(poly, &l[..b.len()], lo, mid, depth + 1, out)?;
            isolate(poly, &r[..b.len()], mid, hi, depth + 1, out)
        }
    }
}

/// Sign changes of a coefficient list, zeros skipped.
fn variations(b: &[f64]) -> usize {
    let mut last = 0.0f64;
    let mut v = 0;
    for &x in b {
        if x != 0.0 {
            if last != 0.0 && (x < 0.0) != (last < 0.0) {
                v += 1;
            }
            last = x;
        }
    }
    v
}

/// de Casteljau at 1/2: the Bernstein coefficients of both halves.
pub(crate) fn split(b: &[f64]) -> ([f64; MAX_DEGREE + 1], [f64; MAX_DEGREE + 1]) {
    let n = b.len();
    let mut w = [0.0; MAX_DEGREE + 1];
    w[..n].copy_from_slice(b);
    let mut l = [0.0; MAX_DEGREE + 1];
    let mut r = [0.0; MAX_DEGREE + 1];
    for k in 0..n {
        l[k] = w[0];
        r[n - 1 - k] = w[n - 1 - k];
        for j in 0..n - 1 - k {
            w[j] = 0.5 * (w[j] + w[j + 1]);
        }
    }
    (l, r)
}

/// The one root of `poly` in `[lo, hi]`, where the sign goes from
/// `positive_at_lo` to the other: Newton steps, replaced by bisection
/// whenever they leave the bracket, until the bracket stops shrinking.
fn refine(poly: &[f64], mut lo: f64, mut hi: f64, positive_at_lo: bool) -> f64 {
    let mut x = 0.5 * (lo + hi);
    for _ in 0..100 {
        let (p, d) = eval_deriv(poly, x);
        if p == 0.0 {
            return x;
        }
        if (p > 0.0) == positive_at_lo {
            lo = x;
        } else {
            hi = x;
        }
        let nx = x - p / d;
        let next = if nx > lo && nx < hi {
            nx
        } else {
            0.5 * (lo + hi)
        };
        if next == x || hi - lo <= 4.0 * f64::EPSILON * hi.abs().max(1e-300) {
            return next;
        }
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::roots::from_roots;

    #[test]
    fn isolates_chosen_roots() {
        let cases: [&[f64]; 5] = [
            &[0.1, 0.35, 0.6, 0.62, 0.9, 1.7],
            &[-0.5, 0.25, 0.5, 0.75, 1.5, 2.0],
            &[0.001, 0.002, 0.5, 0.998, 3.0, -1.0],
            &[0.3, 0.3000001, 2.0, 3.0, 4.0, 5.0],
            &[0.2, 0.4, 0.6, 0.8, 1.2, -0.2],
        ];
        for rs in cases {
            let p = from_roots(rs, 1.7);
            let got = isolate_unit(&p).expect("simple roots isolate");
            let mut want: Vec<f64> = rs
                .iter()
                .copied()
                .filter(|r| (0.0..=1.0).contains(r))
                .collect();
            want.sort_by(f64::total_cmp);
            assert_eq!(got.len(), want.len(), "{rs:?}: {got:?}");
            // Roots 1e-7 apart are conditioned to about ε / 1e-7.
            let tol = if rs[1] - rs[0] < 1e-6 { 1e-9 } else { 1e-12 };
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < tol, "{rs:?}: {g} vs {w}");
            }
        }
        // A double root is left to the certified path.
        let p = from_roots(&[0.5, 0.5, 2.0, 3.0, 4.0, 5.0], 1.0);
        assert!(isolate_unit(&p).is_none_or(|r| r.iter().all(|x| (x - 0.5).abs() < 1e-6)));
    }

    #[test]
    fn halves_match_the_whole() {
        let p = [0.3, -1.2, 0.7, 2.0, -0.4, 0.1, 0.05];
        let (b, n) = bernstein(&p);
        let (l, r) = split(&b[..n]);
        // The left half's ends are p(0) and p(1/2); the right's p(1/2), p(1).
        let at = |x: f64| eval_deriv(&p, x).0;
        assert!((l[0] - at(0.0)).abs() < 1e-14);
        assert!((l[n - 1] - at(0.5)).abs() < 1e-14);
        assert!((r[0] - at(0.5)).abs() < 1e-14);
        assert!((r[n - 1] - at(1.0)).abs() < 1e-14);
    }
}

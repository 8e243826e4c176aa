//! Real roots of polynomials and of general functions.
//!
//! Polynomials are coefficient slices, lowest degree first:
//! `c[0] + c[1] x + c[2] x² + …`. [`real_roots`] is the entry point: closed forms below
//! degree 5, Laguerre's method above, every root polished by Newton on the
//! original polynomial, and the count certified by a Sturm sequence (with
//! Sturm isolation as the fallback), so no real root in the span is missed.
//!
//! A root's relative condition number is
//! `κ(r) = Σ|cₖ||r|ᵏ / |r p'(r)|` ([`condition`]); a root is
//! *ill-conditioned* when `κ(r) · 2⁻⁵² > 1e-10`, i.e. when double
//! precision cannot promise 1e-9 relative accuracy (multiple roots have
//! κ = ∞).

pub(crate) mod bernstein;
mod closed;
mod complex;
mod laguerre;
mod scalar;
mod sturm;

pub use closed::{cubic, quadratic, quartic, Roots};
pub use complex::Complex;
pub use laguerre::laguerre_all;
pub use scalar::{bisect, newton_polish, regula_falsi, regula_falsi_from, secant_root};
pub use sturm::{sturm_count, sturm_roots, SturmChain};

/// Threshold of [`is_ill_conditioned`]: κ · ε above this cannot promise
/// 1e-9 relative accuracy.
pub const ILL_CONDITIONED: f64 = 1e-10;

/// p(x) by Horner's rule.
#[inline]
pub fn eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &a| acc * x + a)
}

/// p(x) and p'(x) together.
#[inline]
pub fn eval_deriv(c: &[f64], x: f64) -> (f64, f64) {
    let mut p = 0.0;
    let mut d = 0.0;
    for &a in c.iter().rev() {
        d = d * x + p;
        p = p * x + a;
    }
    (p, d)
}

/// Degree after dropping zero leading coefficients (0 for constants).
pub fn degree(c: &[f64]) -> usize {
    c.iter().rposition(|&a| a != 0.0).unwrap_or(0)
}

/// Relative condition number κ(r) of the root `r` (see the module docs).
pub fn condition(c: &[f64], r: f64) -> f64 {
    let (_, d) = eval_deriv(c, r);
    let mag: f64 = c
        .iter()
        .enumerate()
        .map(|(k, a)| a.abs() * r.abs().powi(k as i32))
        .sum();
    mag / (r.abs() * d.abs())
}

/// True when double precision cannot promise 1e-9 relative accuracy.
pub fn is_ill_conditioned(c: &[f64], r: f64) -> bool {
    let k = condition(c, r);
    k.is_nan() || k * f64::EPSILON > ILL_CONDITIONED
}

/// Every real root of `c` in `[a, b]`, ascending, each once (a multiple
/// root appears once).
pub fn real_roots(c: &[f64], a: f64, b: f64) -> Vec<f64> {
    let roots = polished_roots(c, a, b);
    let n = degree(c);
    if n == 0 {
        return roots;
    }
    let c = &c[..=n];
    // Certify the count; fall back to Sturm isolation when it disagrees.
    let chain = SturmChain::new(c);
    let want = chain.count(a, b);
    if want != roots.len() {
        let mut s = sturm_roots(&chain, c, a, b);
        s.sort_by(f64::total_cmp);
        // Keep whichever finds more: a cluster the chain resolves as one
        // root may be two closed-form roots, and vice versa.
        if s.len() >= roots.len() {
            return s;
        }
    }
    roots
}

/// The closed-form (degree < 5) or Laguerre (degree ≥ 5) real roots in
/// `[a, b]`, polished by Newton, ascending and deduplicated, but not
/// certified: [`real_roots`] adds the Sturm check. Callers that certify the
/// count another way (a Bernstein sign count) use this directly.
pub fn polished_roots(c: &[f64], a: f64, b: f64) -> Vec<f64> {
    let n = degree(c);
    let c = &c[..=n];
    if n <= 4 {
        return polished_closed(c, a, b).to_vec();
    }
    let mut roots: Vec<f64> = laguerre_all(c)
        .into_iter()
        .filter(|z| z.im.abs() <= 1e-7 * (1.0 + z.re.abs()))
        .map(|z| newton_polish(c, z.re))
        .collect();
    roots.retain(|r| r.is_finite() && *r >= a && *r <= b);
    roots.sort_by(f64::total_cmp);
    dedupe(&mut roots, dedupe_tol(a, b));
    roots
}

/// [`polished_roots`] of a polynomial of degree at most 4, held in place
/// (the span solver calls it once per span of every ray).
pub fn polished_closed(c: &[f64], a: f64, b: f64) -> Roots {
    let n = degree(c);
    let c = &c[..=n];
    let roots = match n {
        0 => return Roots::default(),
        1 => Roots::of(&[-c[0] / c[1]]),
        2 => quadratic(c),
        3 => cubic(c),
        4 => quartic(c),
        _ => panic!("polished_closed takes degree 4 at most, got {n}"),
    };
    roots.polished(c, a, b, dedupe_tol(a, b))
}

/// Roots of `[a, b]` closer than this are one root.
fn dedupe_tol(a: f64, b: f64) -> f64 {
    (b - a).abs().max(a.abs()).max(b.abs()) * 1e-12
}

fn dedupe(v: &mut Vec<f64>, tol: f64) {
    v.dedup_by(|x, y| (*x - *y).abs() <= tol);
}

/// Polynomial from its roots (for tests): ∏ (x − rᵢ), scaled by `lead`.
pub fn from_roots(roots: &[f64], lead: f64) -> Vec<f64> {
    let mut c = vec![lead];
    for &r in roots {
        let mut n = vec![0.0; c.len() + 1];
        for (k, a) in c.iter().enumerate() {
            n[k + 1] += a;
            n[k] -= a * r;
        }
        c = n;
    }
    c
}

/// Polynomial with the complex pair `re ± i·im` as extra roots.
pub fn with_complex_pair(c: &[f64], re: f64, im: f64) -> Vec<f64> {
    // Multiply by x² − 2 re x + (re² + im²).
    let q = [re * re + im * im, -2.0 * re, 1.0];
    let mut n = vec![0.0; c.len() + 2];
    for (i, a) in c.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            n[i + j] += a * b;
        }
    }
    n
}

#[cfg(test)]
mod tests;

//! Sturm sequences: certified counts of distinct real roots in an
//! interval, and isolation by bisection of those counts.

use super::{bisect, eval, newton_polish};

/// The Sturm chain p₀ = p, p₁ = p', pₖ₊₁ = −(pₖ₋₁ mod pₖ).
#[derive(Clone, Debug)]
pub struct SturmChain {
    polys: Vec<Vec<f64>>,
}

impl SturmChain {
    /// The chain of `c` (low coefficients first). Remainders that are tiny
    /// relative to their inputs are taken as zero (the chain then ends at a
    /// common factor: multiple roots count once).
    pub fn new(c: &[f64]) -> SturmChain {
        let n = super::degree(c);
        let p0: Vec<f64> = c[..=n].to_vec();
        let p1: Vec<f64> = (1..=n).map(|k| c[k] * k as f64).collect();
        let mut polys = vec![p0, p1];
        while polys.last().is_some_and(|p| super::degree(p) > 0) {
            let k = polys.len();
            let r = remainder(&polys[k - 2], &polys[k - 1]);
            let scale = polys[k - 2].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let rmax = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if rmax <= 1e-13 * scale || r.is_empty() {
                break;
            }
            polys.push(r.into_iter().map(|v| -v).collect());
        }
        SturmChain { polys }
    }

    fn changes(&self, x: f64) -> usize {
        let mut n = 0;
        let mut last = 0.0f64;
        for p in &self.polys {
            let v = eval(p, x);
            if v != 0.0 {
                if last != 0.0 && (v < 0.0) != (last < 0.0) {
                    n += 1;
                }
                last = v;
            }
        }
        n
    }

    /// Number of distinct real roots in `(a, b]`.
    pub fn count(&self, a: f64, b: f64) -> usize {
        self.changes(a).saturating_sub(self.changes(b))
    }
}

/// Remainder of `a / b` (both low coefficients first).
fn remainder(a: &[f64], b: &[f64]) -> Vec<f64> {
    let db = super::degree(b);
    let mut r = a.to_vec();
    let lead = b[db];
    while super::degree(&r) >= db && r.iter().any(|&v| v != 0.0) {
        let dr = super::degree(&r);
        let f = r[dr] / lead;
        for k in 0..=db {
            r[dr - db + k] -= f * b[k];
        }
        r[dr] = 0.0;
        if dr == 0 {
            break;
        }
    }
    r.truncate(db.max(1));
    r
}

/// Count of distinct real roots of `c` in `(a, b]`.
pub fn sturm_count(c: &[f64], a: f64, b: f64) -> usize {
    SturmChain::new(c).count(a, b)
}

/// Isolates each distinct real root in `[a, b]` by bisecting Sturm counts,
/// then refines it: bisection on a sign change, else (even multiplicity)
/// the isolating interval's midpoint, polished by Newton.
pub fn sturm_roots(chain: &SturmChain, c: &[f64], a: f64, b: f64) -> Vec<f64> {
    let mut out = Vec::new();
    // Include a root exactly at a.
    if eval(c, a) == 0.0 {
        out.push(a);
    }
    let mut stack = vec![(a, b, chain.count(a, b), 0u32)];
    let tol = (b - a).abs().max(a.abs()).max(b.abs()) * 1e-15;
    while let Some((lo, hi, n, depth)) = stack.pop() {
        if n == 0 {
            continue;
        }
        if n == 1 || hi - lo <= tol || depth > 200 {
            let (flo, fhi) = (eval(c, lo), eval(c, hi));
            let r = if (flo < 0.0) != (fhi < 0.0) {
                bisect(|x| eval(c, x), lo, hi, tol)
            } else {
                newton_polish(c, 0.5 * (lo + hi))
            };
            if !out.contains(&r) {
                out.push(r);
            }
            continue;
        }
        let m = 0.5 * (lo + hi);
        let left = chain.count(lo, m);
        stack.push((m, hi, n.saturating_sub(left), depth + 1));
        stack.push((lo, m, left, depth + 1));
    }
    out
}

//! Laguerre's method over the complex numbers, after Numerical Recipes'
//! `laguer` / `zroots`: each root found on the deflated polynomial is
//! polished on the original one.

use super::Complex;

const MAX_ITER: usize = 80;
/// Break limit cycles every `CYCLE` steps with a fractional step.
const CYCLE: usize = 10;
const FRAC: [f64; 9] = [0.5, 0.25, 0.75, 0.13, 0.38, 0.62, 0.88, 1.0, 0.5];

/// One root of the polynomial `a` (complex coefficients, low first), from
/// the start `x`. Stops when |p(x)| is within the rounding error bound of
/// its own evaluation (NR's stopping rule) or when the step vanishes.
fn laguer(a: &[Complex], mut x: Complex) -> Complex {
    let m = a.len() - 1;
    let mf = m as f64;
    for iter in 1..=MAX_ITER {
        let mut b = a[m];
        let mut err = b.abs();
        let mut d = Complex::default();
        let mut f = Complex::default();
        let abx = x.abs();
        for j in (0..m).rev() {
            f = x * f + d;
            d = x * d + b;
            b = x * b + a[j];
            err = b.abs() + abx * err;
        }
        err *= f64::EPSILON;
        if b.abs() <= err {
            return x;
        }
        let g = d / b;
        let g2 = g * g;
        let h = g2 - (f / b).scale(2.0);
        let sq = ((h.scale(mf) - g2).scale(mf - 1.0)).sqrt();
        let gp = g + sq;
        let gm = g - sq;
        let (abp, abm) = (gp.abs(), gm.abs());
        let gp = if abp < abm { gm } else { gp };
        let dx = if abp.max(abm) > 0.0 {
            Complex::real(mf) / gp
        } else {
            let t = iter as f64;
            Complex::new(t.cos(), t.sin()).scale(1.0 + abx)
        };
        let x1 = x - dx;
        if x1 == x {
            return x;
        }
        x = if iter % CYCLE != 0 {
            x1
        } else {
            x - dx.scale(FRAC[(iter / CYCLE - 1).min(FRAC.len() - 1)])
        };
    }
    x
}

/// All complex roots of a real polynomial (low coefficients first, leading
/// coefficient non-zero).
pub fn laguerre_all(c: &[f64]) -> Vec<Complex> {
    let orig: Vec<Complex> = c.iter().map(|&v| Complex::real(v)).collect();
    let mut ad = orig.clone();
    let m = c.len() - 1;
    let mut roots = Vec::with_capacity(m);
    for j in (1..=m).rev() {
        let mut x = laguer(&ad[..=j], Complex::default());
        if x.im.abs() <= 2.0 * f64::EPSILON * x.re.abs() {
            x.im = 0.0;
        }
        // Polish on the undeflated polynomial.
        x = laguer(&orig, x);
        roots.push(x);
        // Deflate by synthetic division.
        let mut b = ad[j];
        for jj in (0..j).rev() {
            let t = ad[jj];
            ad[jj] = b;
            b = x * b + t;
        }
        ad.truncate(j);
    }
    roots
}

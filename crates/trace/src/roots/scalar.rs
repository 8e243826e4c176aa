//! Root refinement for general functions and polynomial polishing.

use super::eval_deriv;

/// Newton steps on the polynomial from `x`, kept only while they reduce
/// the residual (so a root is never made worse).
pub fn newton_polish(c: &[f64], mut x: f64) -> f64 {
    let (mut px, _) = eval_deriv(c, x);
    for _ in 0..8 {
        let (p, d) = eval_deriv(c, x);
        if d == 0.0 || p == 0.0 {
            break;
        }
        let nx = x - p / d;
        let (np, _) = eval_deriv(c, nx);
        if np.abs() >= px.abs() || np.is_nan() {
            break;
        }
        x = nx;
        px = np;
    }
    x
}

/// Bisection of a sign change of `f` on `[a, b]` down to `tol` or until
/// the midpoint stops moving.
pub fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> f64 {
    let mut fa = f(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if (b - a).abs() <= tol || m == a || m == b {
            return m;
        }
        let fm = f(m);
        if fm == 0.0 {
            return m;
        }
        if (fm < 0.0) == (fa < 0.0) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Regula falsi with the Illinois modification on a sign change of `f` on
/// `[a, b]`, falling back to bisection steps when it stalls. Returns the
/// root to within `tol`.
pub fn regula_falsi(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    let (fa, fb) = (f(a), f(b));
    regula_falsi_from(f, (a, fa), (b, fb), tol)
}

/// [`regula_falsi`] from ends whose values the caller already has (a walk
/// that found the sign change by evaluating them): the same root, two
/// evaluations fewer.
pub fn regula_falsi_from(
    f: impl Fn(f64) -> f64,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    tol: f64,
) -> f64 {
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let mut side = 0i8;
    for i in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let mut x = (a * fb - b * fa) / (fb - fa);
        // Every fourth step bisect, guaranteeing linear convergence.
        let inside = x > a.min(b) && x < a.max(b);
        if !inside || i % 4 == 3 {
            x = 0.5 * (a + b);
        }
        let fx = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == (fb < 0.0) {
            b = x;
            fb = fx;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = x;
            fa = fx;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
        if x == a && x == b {
            break;
        }
    }
    if fa.abs() < fb.abs() {
        a
    } else {
        b
    }
}

/// The root of a sign change of `f` on `[a, b]` whose ends' values the
/// caller has, bracketed to within `tol`, in few evaluations: regula falsi
/// with Anderson and Björck's weighting, guarded as Brent guards his method (a step
/// that does not halve the one before it, or leaves the bracket, becomes a
/// bisection) and closed as Dekker closes his: once the steps are under
/// `tol / 2`, a probe that far past the newest point toward the other end
/// lands across the root, and the bracket is done. A smooth crossing takes
/// about four evaluations where [`regula_falsi_from`], which keeps one end
/// until its halvings move it and bisects every fourth step, takes eight.
pub fn secant_root(
    f: impl Fn(f64) -> f64,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    tol: f64,
) -> f64 {
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    // `b` is the newest point, `a` the other end; `wa` is `fa` as weighted
    // by the Illinois halvings.
    let mut wa = fa;
    let h = 0.5 * tol;
    let mut last_step = f64::INFINITY;
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let (lo, hi) = (a.min(b), a.max(b));
        let mut x = (a * fb - b * wa) / (fb - wa);
        // The close comes first: a step that lands on `b` itself (a
        // converged secant) is a probe across the root, not a step out of
        // the bracket to bisect (which restarted from the far end and
        // took up to 28 evaluations).
        if (x - b).abs() < h {
            x = b + h.copysign(a - b);
        } else if !(x > lo && x < hi) || (x - b).abs() > 0.5 * last_step {
            x = 0.5 * (a + b);
        }
        last_step = (x - b).abs();
        let fx = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == (fb < 0.0) {
            // The bracket is [a, x]: `a` stays, and weighs less, by
            // Anderson and Björck's factor 1 − f(x)/f(b) (the Illinois
            // half where that is not positive): the next secant then
            // lands past the root about as the parabola through the three
            // points would.
            let m = 1.0 - fx / fb;
            wa *= if m > 0.0 { m } else { 0.5 };
        } else {
            // The bracket is [b, x].
            (a, fa, wa) = (b, fb, fb);
        }
        (b, fb) = (x, fx);
        if x == a {
            break;
        }
    }
    if fa.abs() < fb.abs() {
        a
    } else {
        b
    }
}

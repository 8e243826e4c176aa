//! Vertex placement on the true surface: the start on a crossed edge (the
//! cubic through its four samples), the safeguarded Newton refinement
//! along the edge, and the projection of loop centres onto the surface.

use glam::DVec3;

/// Newton steps along the gradient onto `F = iso`, kept within the cell.
pub(crate) fn project(f: impl Fn(DVec3) -> (f64, DVec3), mut x: DVec3, iso: f64, h: f64) -> DVec3 {
    let start = x;
    for _ in 0..8 {
        let (v, g) = f(x);
        let g2 = g.length_squared();
        if g2 == 0.0 || (v - iso).abs() <= 1e-12 * g2.sqrt() * h {
            break;
        }
        let next = x - g * ((v - iso) / g2);
        if (next - start).length() > h {
            break;
        }
        x = next;
    }
    x
}

/// The root in (0, 1) of the cubic through `(-1, m)`, `(0, a)`, `(1, b)`,
/// `(2, p)` (`a` and `b` of opposite signs), by two Newton steps from the
/// linear estimate; the linear estimate when they leave the edge. Only a
/// start: [`refine`] settles the root on the true field.
pub(crate) fn cubic_root(m: f64, a: f64, b: f64, p: f64) -> f64 {
    let lin = a / (a - b);
    let c1 = -m / 3.0 - a / 2.0 + b - p / 6.0;
    let c2 = m / 2.0 - a + b / 2.0;
    let c3 = (p - m) / 6.0 + (a - b) / 2.0;
    let mut u = lin;
    for _ in 0..2 {
        let v = a + u * (c1 + u * (c2 + u * c3));
        let dv = c1 + u * (2.0 * c2 + u * 3.0 * c3);
        u -= v / dv;
    }
    if u > 0.0 && u < 1.0 {
        u
    } else {
        lin
    }
}

/// The crossing of `F = iso` between an inside point and an outside one,
/// on the true field, and the gradient there: Newton steps from the start
/// `t0` (in edge units), kept inside a shrinking bracket (a bisection when a
/// step leaves it). A step under 1e-5 of the edge is the last: Newton's
/// error after it is of the order of its square, far below the 1e-6 of a
/// cell asked for. The result stays 1e-7 of the edge away from its ends,
/// so that no triangle collapses when a corner value equals iso.
#[inline(always)]
pub(crate) fn refine(
    f: impl Fn(DVec3) -> (f64, DVec3),
    xin: DVec3,
    xout: DVec3,
    t0: f64,
    iso: f64,
) -> (DVec3, DVec3) {
    let d = xout - xin;
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let mut t = t0;
    if !(t > a && t < b) {
        t = 0.5;
    }
    let (mut v, mut grad) = f(xin + d * t);
    for _ in 0..60 {
        let gt = v - iso;
        if gt == 0.0 {
            break;
        }
        if gt > 0.0 {
            a = t;
        } else {
            b = t;
        }
        let step = gt / grad.dot(d);
        let next = t - step;
        if next > a && next < b {
            if step.abs() <= 1e-5 {
                t = next;
                break;
            }
            t = next;
        } else if b - a <= 1e-9 {
            break;
        } else {
            t = 0.5 * (a + b);
        }
        (v, grad) = f(xin + d * t);
    }
    let t = t.clamp(1e-7, 1.0 - 1e-7);
    (xin + d * t, grad)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_start_finds_a_cubic_root() {
        // f(u) = (u - 0.3)(u + 2)(u - 4) through -1, 0, 1, 2.
        let f = |u: f64| (u - 0.3) * (u + 2.0) * (u - 4.0);
        let u = cubic_root(f(-1.0), f(0.0), f(1.0), f(2.0));
        assert!((u - 0.3).abs() < 1e-6, "{u}");
        // Outer samples that send Newton off the edge: the line's root.
        assert_eq!(cubic_root(1e9, 1.0, -1.0, 5.0), 0.5);
        assert_eq!(cubic_root(1e3, 1.0, -3.0, -1e3), 0.25);
    }
}

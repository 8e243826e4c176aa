//! POV-Ray's `bicubic_patch { type t [flatness f] [u_steps n] [v_steps n]
//! p₁ … p₁₆ [uv_vectors ...] }`: a Bézier patch over a 4×4 grid of control
//! points (four rows of four), a surface, not a solid.
//!
//! It becomes a mesh leaf of [`STEPS`]² quads on the patch (more where
//! `u_steps`/`v_steps` ask for more), shaded with the patch's own normals,
//! so it lies within a chord's sag of the true surface. POV-Ray's own
//! tessellation (type 1) or subdivision to `flatness` (type 0) draws the
//! same surface to its own tolerance; both settings are read and the
//! finer of the two tessellations is kept.

use super::cursor::{Cursor, Result};
use super::lexer::Pos;
// A number before the points: `u_steps 5 <...>` is 5 and a point, not a
// comparison (POV-Ray reads it so).
use super::mesh::{count, Soup};
use blobtree_field::Node;
use glam::DVec3;

/// Quads along each parameter, at least.
const STEPS: usize = 16;
/// And at most (POV-Ray's u_steps stop at 5: 32 rows).
const MAX_STEPS: usize = 32;

/// The body of `bicubic_patch` after its `{`, up to its modifiers.
pub(crate) fn bicubic_patch(c: &mut Cursor, pos: Pos) -> Result<Node> {
    let mut steps = [STEPS; 2];
    loop {
        let here = c.pos();
        if c.eat_ident("type") {
            let t = count(c)?;
            if t != 0.0 && t != 1.0 {
                return c.err(here, format!("a bicubic_patch type is 0 or 1, got {t}"));
            }
        } else if c.eat_ident("flatness") || c.eat_ident("accuracy") {
            count(c)?;
        } else if let Some(axis) = ["u_steps", "v_steps"].iter().position(|w| c.eat_ident(w)) {
            let n = count(c)?;
            if !(0.0..=64.0).contains(&n) {
                return c.err(here, format!("expected 0 to 64 steps, got {n}"));
            }
            // POV-Ray cuts the patch into 2^n rows.
            steps[axis] = (1usize << (n as u32).min(5)).clamp(STEPS, MAX_STEPS);
        } else {
            break;
        }
        c.eat_punct(',');
    }
    let mut p = [DVec3::ZERO; 16];
    for (i, q) in p.iter_mut().enumerate() {
        if i > 0 {
            c.eat_punct(',');
        }
        *q = c.vector()?;
    }
    if c.eat_ident("uv_vectors") {
        for i in 0..4 {
            if i > 0 {
                c.eat_punct(',');
            }
            c.vector()?;
        }
    }
    let at = |u: f64, v: f64| point(&p, u, v);
    let normal = |u: f64, v: f64| {
        // At a corner where a row of points meets (a teapot's lid) the
        // partials vanish; the normal is the limit from just inside.
        let n = tangents(&p, u, v);
        if n.length_squared() > 1e-24 * (1.0 + p[0].length_squared()) {
            return n.normalize();
        }
        let (u2, v2) = (u.clamp(1e-4, 1.0 - 1e-4), v.clamp(1e-4, 1.0 - 1e-4));
        tangents(&p, u2, v2).normalize_or_zero()
    };
    let (nu, nv) = (steps[0], steps[1]);
    let mut soup = Soup::default();
    for i in 0..nu {
        for j in 0..nv {
            let uv =
                |di: usize, dj: usize| ((i + di) as f64 / nu as f64, (j + dj) as f64 / nv as f64);
            let quad = [uv(0, 0), uv(1, 0), uv(1, 1), uv(0, 1)];
            for tri in [[0, 1, 2], [0, 2, 3]] {
                let pts = tri.map(|k| at(quad[k].0, quad[k].1));
                let area = (pts[1] - pts[0]).cross(pts[2] - pts[0]).length();
                let scale = (pts[1] - pts[0]).length() + (pts[2] - pts[0]).length();
                // Collapsed rows (NaN-free: the points are finite).
                if area <= 1e-12 * scale * scale {
                    continue;
                }
                let ns = tri.map(|k| normal(quad[k].0, quad[k].1));
                soup.push(pts, Some(ns));
            }
        }
    }
    soup.leaf(c, "bicubic_patch", false, pos)
}

/// The Bernstein weights of degree 3 at t.
fn bernstein(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t]
}

/// Their derivatives.
fn bernstein_d(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [
        -3.0 * s * s,
        3.0 * s * s - 6.0 * t * s,
        6.0 * t * s - 3.0 * t * t,
        3.0 * t * t,
    ]
}

/// The patch at (u, v): u runs along a row of points, v down the rows.
fn point(p: &[DVec3; 16], u: f64, v: f64) -> DVec3 {
    let (bu, bv) = (bernstein(u), bernstein(v));
    (0..16).map(|k| p[k] * (bv[k / 4] * bu[k % 4])).sum()
}

/// ∂P/∂u × ∂P/∂v at (u, v).
fn tangents(p: &[DVec3; 16], u: f64, v: f64) -> DVec3 {
    let (bu, bv, du, dv) = (bernstein(u), bernstein(v), bernstein_d(u), bernstein_d(v));
    let pu: DVec3 = (0..16).map(|k| p[k] * (bv[k / 4] * du[k % 4])).sum();
    let pv: DVec3 = (0..16).map(|k| p[k] * (dv[k / 4] * bu[k % 4])).sum();
    pu.cross(pv)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat patch with evenly spaced points is the plane itself, its
    /// parameters the coordinates.
    #[test]
    fn a_flat_patch_is_its_square() {
        let mut p = [DVec3::ZERO; 16];
        for (k, q) in p.iter_mut().enumerate() {
            *q = DVec3::new((k % 4) as f64, (k / 4) as f64, 0.0);
        }
        let q = point(&p, 0.25, 0.5);
        assert!((q - DVec3::new(0.75, 1.5, 0.0)).length() < 1e-12);
        assert!((tangents(&p, 0.3, 0.7).normalize() - DVec3::Z).length() < 1e-12);
        // Corners are control points.
        assert_eq!(point(&p, 1.0, 0.0), p[3]);
        assert_eq!(point(&p, 0.0, 1.0), p[12]);
    }

    #[test]
    fn derivatives_match_differences() {
        let t = 0.37;
        let h = 1e-6;
        let (a, b) = (bernstein(t + h), bernstein(t - h));
        for (k, d) in bernstein_d(t).iter().enumerate() {
            assert!(((a[k] - b[k]) / (2.0 * h) - d).abs() < 1e-8);
        }
        assert!((bernstein(t).iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }
}

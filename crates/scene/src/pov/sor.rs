//! POV-Ray's `sor { n, p₀, …, p_{n−1} [open] [sturm] }`: a surface of
//! revolution about y whose squared radius is a cubic in y between
//! neighbouring points. On the segment from p_i to p_{i+1} (i = 1 … n−3;
//! the first and last points only steer) r² is the Hermite cubic through
//! r_i² and r_{i+1}² whose slopes are POV-Ray's: `2 r r'`, with r' the
//! secant of r over the point's neighbours (p_{i−1} to p_{i+1}, and p_i to
//! p_{i+2}). Unless `open`, flat caps close it at both ends into a solid.
//!
//! Like the lathe it becomes a mesh leaf, turned about y in the lathe's
//! steps, with the prism's chords a segment, shaded with the surface's own
//! normals.

use super::cursor::{Cursor, Result};
use super::lathe::turn;
use super::lexer::Pos;
use super::mesh::count;
use super::prism::{points_2d, OutlinePoint, CURVE_STEPS};
use blobtree_field::Node;
use glam::DVec2;

/// The body of `sor` after its `{`, up to its modifiers (its `open` read
/// here).
pub(crate) fn sor(c: &mut Cursor, pos: Pos) -> Result<Node> {
    let n = count(c)?;
    if !((4.0..=1e6).contains(&n) && n.fract() == 0.0) {
        return c.err(
            pos,
            format!("a sor needs a whole number of points, at least 4, got {n}"),
        );
    }
    let p = points_2d(c, n as usize)?;
    // POV-Ray's rule: y never falls; between the points the curve runs
    // through (all but the first and last), it rises.
    let falls =
        |i: usize| p[i].y < p[i - 1].y || (i >= 2 && i < p.len() - 1 && p[i].y == p[i - 1].y);
    if let Some(i) = (1..p.len()).find(|&i| falls(i)) {
        return c.err(
            pos,
            format!(
                "a sor's points must rise in y: point {} (y = {}) is not above point {} (y = {})",
                i + 1,
                p[i].y,
                i,
                p[i - 1].y
            ),
        );
    }
    let mut open = false;
    loop {
        if c.eat_ident("open") {
            open = true;
        } else if c.eat_ident("sturm") {
            c.optional_bool()?;
        } else {
            break;
        }
    }
    let side = profile(&p);
    let mut outline = Vec::with_capacity(side.len() + 4);
    let (bottom, top) = (side[0].p, side[side.len() - 1].p);
    if !open {
        let down = DVec2::new(0.0, -1.0);
        outline.push(OutlinePoint {
            p: DVec2::new(0.0, bottom.y),
            n: down,
        });
        outline.push(OutlinePoint { p: bottom, n: down });
    }
    outline.extend(side);
    if !open {
        let up = DVec2::new(0.0, 1.0);
        outline.push(OutlinePoint { p: top, n: up });
        outline.push(OutlinePoint {
            p: DVec2::new(0.0, top.y),
            n: up,
        });
    }
    turn(c, &outline, true, !open, "sor", pos)
}

/// The side's points from p₁ up to p_{n−2}, with outward normals in the
/// (r, y) plane.
fn profile(p: &[DVec2]) -> Vec<OutlinePoint> {
    let sq = |i: usize| p[i].x * p[i].x;
    // d(r²)/dy = 2 r dr/dy, dr/dy by the neighbours' secant.
    let slope = |i: usize| 2.0 * p[i].x * (p[i + 1].x - p[i - 1].x) / (p[i + 1].y - p[i - 1].y);
    let mut out = Vec::new();
    for i in 1..p.len() - 2 {
        let (y0, y1) = (p[i].y, p[i + 1].y);
        let h = y1 - y0;
        let (d0, d1) = (slope(i), slope(i + 1));
        let last = if i == p.len() - 3 {
            CURVE_STEPS
        } else {
            CURVE_STEPS - 1
        };
        for s in 0..=last {
            let t = s as f64 / CURVE_STEPS as f64;
            let (f, df) = hermite(t, sq(i), sq(i + 1), d0 * h, d1 * h);
            let r = f.max(0.0).sqrt();
            // r = √f: dr/dy = f' / (2r); the outward normal is (1, −dr/dy).
            let dr = if r > 0.0 { df / h / (2.0 * r) } else { 0.0 };
            out.push(OutlinePoint {
                p: DVec2::new(r, y0 + t * h),
                n: DVec2::new(1.0, -dr).normalize(),
            });
        }
    }
    out
}

/// The cubic Hermite through `a`, `b` with end slopes `da`, `db` (per unit
/// t), and its derivative, at t.
fn hermite(t: f64, a: f64, b: f64, da: f64, db: f64) -> (f64, f64) {
    let (t2, t3) = (t * t, t * t * t);
    let f = (2.0 * t3 - 3.0 * t2 + 1.0) * a
        + (t3 - 2.0 * t2 + t) * da
        + (-2.0 * t3 + 3.0 * t2) * b
        + (t3 - t2) * db;
    let df = (6.0 * t2 - 6.0 * t) * a
        + (3.0 * t2 - 4.0 * t + 1.0) * da
        + (-6.0 * t2 + 6.0 * t) * b
        + (3.0 * t2 - 2.0 * t) * db;
    (f, df)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points on a cylinder give the cylinder; on a cone's r = y (r² = y²,
    /// a quadratic, whose slope 2y the secants give exactly) the cone.
    #[test]
    fn cylinders_and_cones_come_back() {
        let cyl: Vec<DVec2> = (0..5).map(|i| DVec2::new(2.0, i as f64)).collect();
        for o in profile(&cyl) {
            assert!((o.p.x - 2.0).abs() < 1e-12);
            assert!((o.n - DVec2::X).length() < 1e-12);
        }
        let cone: Vec<DVec2> = (1..6).map(|i| DVec2::new(i as f64, i as f64)).collect();
        let side = profile(&cone);
        assert_eq!(side.first().unwrap().p, DVec2::new(2.0, 2.0));
        assert!((side.last().unwrap().p - DVec2::new(4.0, 4.0)).length() < 1e-12);
        for o in side {
            assert!((o.p.x - o.p.y).abs() < 1e-12, "{:?}", o.p);
            let n = DVec2::new(1.0, -1.0).normalize();
            assert!((o.n - n).length() < 1e-9);
        }
    }
}

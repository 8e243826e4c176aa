//! POV-Ray's `lathe`: a curve in the (r, y) plane (x is the radius)
//! turned about the y axis. Its splines are the prism's (linear, POV-
//! Ray's quadratic, Catmull-Rom cubic, Bézier), here an open curve: a
//! quadratic's first point and a cubic's first and last only steer.
//!
//! The surface becomes a mesh leaf of `TURNS` steps around the axis
//! (and the prism's 24 chords a curved segment), shaded with the
//! surface's own normals: within a chord's sag of POV-Ray's surface. A
//! profile that is closed, or that starts and ends on the axis, makes a
//! closed solid; any other is drawn as a surface, with a warning.

use super::cursor::{Cursor, Result};
use super::lexer::Pos;
use super::mesh::{count, Soup};
use super::prism::{
    bezier, cubic, points_2d, quadratic, sample, spline_keyword, OutlinePoint, Spline,
};
use blobtree_field::Node;
use glam::{DVec2, DVec3};

/// Steps around the axis.
pub(crate) const TURNS: usize = 96;

/// The body of `lathe { [spline] n, points [sturm] }` after its `{`, up
/// to its modifiers.
pub(crate) fn lathe(c: &mut Cursor, pos: Pos) -> Result<Node> {
    let mut spline = Spline::Linear;
    while let Some(s) = spline_keyword(c) {
        spline = s;
    }
    let n = count(c)?;
    let need = match spline {
        Spline::Linear => 2,
        Spline::Quadratic => 3,
        Spline::Cubic | Spline::Bezier => 4,
    };
    if !((need as f64..=1e6).contains(&n) && n.fract() == 0.0)
        || (spline == Spline::Bezier && n as usize % 4 != 0)
    {
        return c.err(
            pos,
            format!("a lathe of this spline needs a whole number of points, at least {need} (a multiple of 4 for bezier_spline), got {n}"),
        );
    }
    let pts = points_2d(c, n as usize)?;
    let profile = curve(&pts, spline);
    let (first, last) = (profile[0].p, profile[profile.len() - 1].p);
    let closed = first == last || (first.x == 0.0 && last.x == 0.0);
    turn(c, &profile, spline != Spline::Linear, closed, "lathe", pos)
}

/// The mesh leaf of a profile in the (r, y) plane turned about y in
/// [`TURNS`] steps: a solid where `closed`, else a surface; shaded with
/// the profile's normals where `smooth`.
pub(crate) fn turn(
    c: &mut Cursor,
    profile: &[OutlinePoint],
    smooth: bool,
    closed: bool,
    kind: &str,
    pos: Pos,
) -> Result<Node> {
    let at = |q: DVec2, k: usize| {
        let a = std::f64::consts::TAU * (k % TURNS) as f64 / TURNS as f64;
        DVec3::new(q.x * a.cos(), q.y, q.x * a.sin())
    };
    let normal = |o: OutlinePoint, k: usize| {
        let a = std::f64::consts::TAU * (k % TURNS) as f64 / TURNS as f64;
        DVec3::new(o.n.x * a.cos(), o.n.y, o.n.x * a.sin())
    };
    let mut soup = Soup::default();
    for w in profile.windows(2) {
        let (a, b) = (w[0], w[1]);
        if a.p == b.p {
            continue;
        }
        for k in 0..TURNS {
            let quad = [(a, k), (b, k), (b, k + 1), (a, k + 1)];
            for tri in [[0, 1, 2], [0, 2, 3]] {
                let p = tri.map(|i| at(quad[i].0.p, quad[i].1));
                let n = smooth.then(|| tri.map(|i| normal(quad[i].0, quad[i].1)));
                soup.push(p, n);
            }
        }
    }
    soup.leaf(c, kind, closed, pos)
}

/// The profile's points along the curve, its end included, with the
/// curve's normals (zero at a linear spline's corners).
fn curve(pts: &[DVec2], spline: Spline) -> Vec<OutlinePoint> {
    let mut out = Vec::new();
    let flat = |p: DVec2| OutlinePoint { p, n: DVec2::ZERO };
    match spline {
        Spline::Linear => out.extend(pts.iter().map(|&p| flat(p))),
        Spline::Quadratic => {
            for k in 0..pts.len() - 2 {
                sample(&mut out, quadratic(pts[k], pts[k + 1], pts[k + 2]));
            }
            let f = quadratic(pts[pts.len() - 3], pts[pts.len() - 2], pts[pts.len() - 1]);
            let (p, d) = f(1.0);
            out.push(OutlinePoint {
                p,
                n: d.perp().normalize_or_zero(),
            });
        }
        Spline::Cubic => {
            for k in 0..pts.len() - 3 {
                sample(&mut out, cubic(pts[k], pts[k + 1], pts[k + 2], pts[k + 3]));
            }
            let m = pts.len();
            let (p, d) = cubic(pts[m - 4], pts[m - 3], pts[m - 2], pts[m - 1])(1.0);
            out.push(OutlinePoint {
                p,
                n: d.perp().normalize_or_zero(),
            });
        }
        Spline::Bezier => {
            for q in pts.chunks_exact(4) {
                sample(&mut out, bezier(q[0], q[1], q[2], q[3]));
            }
            let q = &pts[pts.len() - 4..];
            let (p, d) = bezier(q[0], q[1], q[2], q[3])(1.0);
            out.push(OutlinePoint {
                p,
                n: d.perp().normalize_or_zero(),
            });
        }
    }
    out
}

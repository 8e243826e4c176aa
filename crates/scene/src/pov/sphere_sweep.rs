//! POV-Ray's `sphere_sweep { linear_spline | b_spline | cubic_spline N,
//! centre, radius, ... [tolerance T] }`: the solid a sphere sweeps as its
//! centre and radius follow a spline.
//!
//! A linear piece's sweep is exactly the two end spheres and the cone
//! tangent to both (a sphere moving along a line with a radius changing
//! linearly envelopes that cone), so a linear sweep is a union of analytic
//! spheres and cones, traced exactly. A curved spline (POV-Ray's uniform
//! cubic B-spline, which passes near its points, or its Catmull-Rom cubic
//! spline, which passes through all but the first and the last) is cut
//! into [`PIECES`] linear pieces a segment, whose error is under 1e-3 of a
//! segment's length for the curvature of the samples' splines.

use super::cursor::{Cursor, Result};
use super::lexer::Pos;
use blobtree_field::{Node, Shape, ShapeLeaf};
use glam::DVec3;

/// Linear pieces per segment of a curved spline.
const PIECES: usize = 24;
/// The most spheres a sweep takes.
const MAX_SPHERES: f64 = 100_000.0;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Linear,
    BSpline,
    Cubic,
}

/// The body of `sphere_sweep` after its `{`, up to its modifiers.
pub(crate) fn sphere_sweep(c: &mut Cursor, pos: Pos) -> Result<Node> {
    let kind = match c.ident() {
        Some("linear_spline") => Kind::Linear,
        Some("b_spline") => Kind::BSpline,
        Some("cubic_spline") => Kind::Cubic,
        _ => return c.expected("`linear_spline`, `b_spline` or `cubic_spline`"),
    };
    c.next();
    let n = c.float()?;
    let need = if kind == Kind::Linear { 2.0 } else { 4.0 };
    if !((need..=MAX_SPHERES).contains(&n) && n.fract() == 0.0) {
        return c.err(
            pos,
            format!("a sphere_sweep of this spline needs a whole number of spheres, at least {need} (at most {MAX_SPHERES}), got {n}"),
        );
    }
    let mut pts = Vec::with_capacity(n as usize);
    for i in 0..n as usize {
        c.comma();
        let at = c.pos();
        let v = c.vector()?;
        c.comma();
        let r = c.float()?;
        let p = DVec3::new(v[0], v[1], v[2]);
        if !(p.is_finite() && r.is_finite() && r >= 0.0) {
            return c.err(
                at,
                format!("sphere {} of the sweep needs a finite centre and a radius >= 0, got {p} and {r}", i + 1),
            );
        }
        pts.push((p, r));
    }
    if c.eat_ident("tolerance") {
        // POV-Ray's root-finding tolerance: the pieces are exact.
        c.float()?;
    }
    let spheres = samples(&pts, kind);
    Ok(union_of(&spheres))
}

/// The centres and radii along the sweep, every piece's ends once.
fn samples(pts: &[(DVec3, f64)], kind: Kind) -> Vec<(DVec3, f64)> {
    if kind == Kind::Linear {
        return pts.to_vec();
    }
    let mut out = Vec::new();
    for w in pts.windows(4) {
        let first = out.is_empty();
        for k in 0..=PIECES {
            if k == 0 && !first {
                continue;
            }
            let t = k as f64 / PIECES as f64;
            let b = match kind {
                Kind::BSpline => b_spline(t),
                _ => catmull_rom(t),
            };
            let c = w[0].0 * b[0] + w[1].0 * b[1] + w[2].0 * b[2] + w[3].0 * b[3];
            let r = w[0].1 * b[0] + w[1].1 * b[1] + w[2].1 * b[2] + w[3].1 * b[3];
            out.push((c, r.max(0.0)));
        }
    }
    out
}

/// The uniform cubic B-spline's weights of four points at `t`.
fn b_spline(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        (1.0 - t).powi(3) / 6.0,
        (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
        (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
        t3 / 6.0,
    ]
}

/// The Catmull-Rom spline's weights of four points at `t` (from the
/// second point at 0 to the third at 1).
fn catmull_rom(t: f64) -> [f64; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ]
}

/// The spheres at the samples and, between each two, the cone tangent to
/// both (none where one sphere holds the other).
fn union_of(spheres: &[(DVec3, f64)]) -> Node {
    let leaf = |shape: Shape| {
        Node::Shape(ShapeLeaf {
            shape,
            material: None,
        })
    };
    let mut parts: Vec<Node> = spheres
        .iter()
        .filter(|(_, r)| *r > 0.0)
        .map(|&(center, radius)| leaf(Shape::Sphere { center, radius }))
        .collect();
    for w in spheres.windows(2) {
        let ((c1, r1), (c2, r2)) = (w[0], w[1]);
        let d = c1.distance(c2);
        if d <= (r1 - r2).abs() || d == 0.0 {
            continue;
        }
        // The tangent cone touches each sphere on a circle set back along
        // the axis by r sin(a), of radius r cos(a), where sin(a) is the
        // radii's difference over the distance.
        let u = (c2 - c1) / d;
        let sin = (r1 - r2) / d;
        let cos = (1.0 - sin * sin).max(0.0).sqrt();
        parts.push(leaf(Shape::Cone {
            base: c1 + u * (r1 * sin),
            base_radius: r1 * cos,
            cap: c2 + u * (r2 * sin),
            cap_radius: r2 * cos,
        }));
    }
    if parts.len() == 1 {
        parts.pop().expect("one part")
    } else {
        Node::Union { children: parts }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The weights of both splines add to 1, and Catmull-Rom passes
    /// through its middle points.
    #[test]
    fn weights_partition_unity_and_catmull_rom_interpolates() {
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            assert!((b_spline(t).iter().sum::<f64>() - 1.0).abs() < 1e-15);
            assert!((catmull_rom(t).iter().sum::<f64>() - 1.0).abs() < 1e-15);
        }
        assert_eq!(catmull_rom(0.0), [0.0, 1.0, 0.0, 0.0]);
        assert_eq!(catmull_rom(1.0), [0.0, 0.0, 1.0, 0.0]);
    }

    /// A linear piece's cone is tangent to both spheres: every point of its
    /// side circles lies on a sphere, and its side's slope is the sweep's.
    #[test]
    fn cones_touch_both_spheres() {
        let (c1, r1, c2, r2) = (DVec3::ZERO, 1.0, DVec3::new(3.0, 1.0, 0.5), 0.4);
        let sweep = union_of(&[(c1, r1), (c2, r2)]);
        let Node::Union { children } = &sweep else {
            panic!("two spheres and a cone")
        };
        let Node::Shape(l) = &children[2] else {
            panic!("a cone")
        };
        let Shape::Cone {
            base,
            base_radius,
            cap,
            cap_radius,
        } = l.shape
        else {
            panic!("a cone")
        };
        let u = (cap - base).normalize();
        let side = u.any_orthonormal_vector();
        let (p1, p2) = (base + side * base_radius, cap + side * cap_radius);
        assert!((p1.distance(c1) - r1).abs() < 1e-12);
        assert!((p2.distance(c2) - r2).abs() < 1e-12);
        // The side line is tangent: perpendicular to both radii there.
        let along = (p2 - p1).normalize();
        assert!(along.dot((p1 - c1).normalize()).abs() < 1e-12);
        assert!(along.dot((p2 - c2).normalize()).abs() < 1e-12);
    }
}

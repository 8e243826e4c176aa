//! POV-Ray's `prism`: closed curves in the x-z plane (sub-prisms, holes
//! where an even number overlap) swept along y between two heights, or
//! towards the origin (`conic_sweep`, the curve scaled by the height).
//!
//! A linear spline's prism is flat-faced and becomes its exact triangle
//! mesh. Quadratic, cubic (Catmull-Rom) and Bézier curves are cut into
//! [`CURVE_STEPS`] chords a segment, shaded with the curve's own normals:
//! within a chord's sag of POV-Ray's surface, not on it.

use super::cursor::{Cursor, Result};
use super::lexer::Pos;
use super::mesh::{count, Soup};
use super::polygon::{depths, rings_cross, triangulate};
use blobtree_field::Node;
use glam::{DVec2, DVec3};

/// Chords per curved segment.
pub(crate) const CURVE_STEPS: usize = 24;

#[derive(Clone, Copy, PartialEq)]
pub(crate) enum Spline {
    Linear,
    Quadratic,
    Cubic,
    Bezier,
}

/// A point of a sub-prism's outline and the curve's outward-or-inward
/// normal there (zero at a linear spline's corners: flat faces).
#[derive(Clone, Copy, Debug)]
pub(crate) struct OutlinePoint {
    pub p: DVec2,
    pub n: DVec2,
}

/// The body of `prism { [spline] [sweep] h1, h2, n, points [open]
/// [sturm] }` after its `{`, up to its modifiers.
pub(crate) fn prism(c: &mut Cursor, pos: Pos) -> Result<Node> {
    let (mut spline, mut conic) = (Spline::Linear, false);
    loop {
        if let Some(s) = spline_keyword(c) {
            spline = s;
            continue;
        }
        match c.ident() {
            Some("linear_sweep") => conic = false,
            Some("conic_sweep") => conic = true,
            _ => break,
        }
        c.next();
    }
    let h1 = c.float()?;
    c.comma();
    let h2 = c.float()?;
    c.comma();
    let n = count(c)?;
    if !((2.0..=1e6).contains(&n) && n.fract() == 0.0) {
        return c.err(
            pos,
            format!("a prism needs a whole number of points, got {n}"),
        );
    }
    if h1 == h2 || (conic && (h1 < 0.0) != (h2 < 0.0) && h1 != 0.0 && h2 != 0.0) {
        return c.err(
            pos,
            format!("a prism needs two different heights (of one sign for a conic sweep), got {h1} and {h2}"),
        );
    }
    let pts = points_2d(c, n as usize)?;
    let open = c.eat_ident("open");
    let rings = match outlines(&pts, spline) {
        Ok(r) => r,
        Err(m) => return c.err(pos, m),
    };
    let (lo, hi) = (h1.min(h2), h1.max(h2));
    sweep(
        c,
        &rings,
        lo,
        hi,
        conic,
        open,
        spline != Spline::Linear,
        "prism",
        pos,
    )
}

/// The mesh leaf of outline rings (nested as holes and islands) swept in
/// (x, z) from y = `lo` to `hi`, linearly or (`conic`) from the origin;
/// capped at both ends (a solid) unless `open`; shaded with the outline's
/// normals where `smooth`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sweep(
    c: &mut Cursor,
    rings: &[Vec<OutlinePoint>],
    lo: f64,
    hi: f64,
    conic: bool,
    open: bool,
    smooth: bool,
    kind: &str,
    pos: Pos,
) -> Result<Node> {
    let mut soup = Soup::default();
    let at = |q: DVec2, y: f64| {
        if conic {
            DVec3::new(q.x * y, y, q.y * y)
        } else {
            DVec3::new(q.x, y, q.y)
        }
    };
    // Sides: each ring oriented so that the solid is on its left (outer
    // rings counter-clockwise in (x, z), holes clockwise), outward is then
    // to the right of every edge.
    let flat_of = |rings: &[Vec<OutlinePoint>]| -> Vec<Vec<DVec2>> {
        rings
            .iter()
            .map(|r| r.iter().map(|k| k.p).collect())
            .collect()
    };
    let mut flat = flat_of(rings);
    // Sub-prisms that cross one another: the even-odd region, as rings
    // that do not cross.
    let resolved;
    let rings = if rings_cross(&flat, 20_000) {
        resolved = match super::even_odd::even_odd(rings) {
            Ok(r) => r,
            Err(m) => return c.err(pos, m),
        };
        flat = flat_of(&resolved);
        &resolved[..]
    } else {
        rings
    };
    let depth = depths(&flat);
    for (ring, d) in rings.iter().zip(&depth) {
        let area: f64 = (0..ring.len())
            .map(|i| ring[i].p.perp_dot(ring[(i + 1) % ring.len()].p))
            .sum();
        let mut ring = ring.clone();
        if (area > 0.0) == (d % 2 == 1) {
            ring.reverse();
        }
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            let e = b.p - a.p;
            let out = DVec3::new(e.y, 0.0, -e.x);
            let quad = [at(a.p, lo), at(b.p, lo), at(b.p, hi), at(a.p, hi)];
            // The curve's normals, turned outward (a linear spline's
            // faces shade flat).
            let shade = |k: OutlinePoint, q: DVec3| {
                let n = DVec3::new(k.n.x, 0.0, k.n.y);
                let n = if n.dot(out) < 0.0 { -n } else { n };
                if conic {
                    // The cone's normal leans with the sweep: ⟂ to the
                    // ruling through the origin and to the curve.
                    let along = DVec3::new(-k.n.y, 0.0, k.n.x);
                    let m = q.cross(along);
                    if m.dot(n) < 0.0 {
                        -m
                    } else {
                        m
                    }
                } else {
                    n
                }
            };
            for tri in [[0, 1, 2], [0, 2, 3]] {
                let p = tri.map(|k| quad[k]);
                let face = (p[1] - p[0]).cross(p[2] - p[0]);
                let p = if face.dot(out) < 0.0 {
                    [p[0], p[2], p[1]]
                } else {
                    p
                };
                let n = smooth.then(|| {
                    p.map(|q| {
                        let k = if (q.x - at(a.p, q.y).x).abs() + (q.z - at(a.p, q.y).z).abs()
                            <= (q.x - at(b.p, q.y).x).abs() + (q.z - at(b.p, q.y).z).abs()
                        {
                            a
                        } else {
                            b
                        };
                        shade(k, q)
                    })
                });
                soup.push(p, n);
            }
        }
    }
    if !open {
        for (y, up) in [(lo, -1.0), (hi, 1.0)] {
            if conic && y == 0.0 {
                continue;
            }
            let cap: Vec<Vec<DVec3>> = flat
                .iter()
                .map(|r| r.iter().map(|q| at(*q, y)).collect())
                .collect();
            for t in triangulate(&cap) {
                let face = (t[1] - t[0]).cross(t[2] - t[0]);
                let t = if face.y * up < 0.0 {
                    [t[0], t[2], t[1]]
                } else {
                    t
                };
                soup.push(t, None);
            }
        }
    }
    soup.leaf(c, kind, !open, pos)
}

/// The sub-prisms' outlines, each a closed ring of points (the repeated
/// closing point left out).
fn outlines(pts: &[DVec2], spline: Spline) -> std::result::Result<Vec<Vec<OutlinePoint>>, String> {
    let mut rings = Vec::new();
    let mut start = 0;
    let too_few = |s: &str| format!("too few points in the prism: a {s} sub-prism is not closed");
    while start < pts.len() {
        let ring = match spline {
            Spline::Linear => {
                // Closed by the first point's repeat, or (as POV-Ray
                // does, with a warning) by joining the ends.
                let end = (start + 1..pts.len())
                    .find(|&i| pts[i] == pts[start])
                    .unwrap_or(pts.len());
                let ring: Vec<OutlinePoint> = pts[start..end]
                    .iter()
                    .map(|&p| OutlinePoint { p, n: DVec2::ZERO })
                    .collect();
                start = end + 1;
                ring
            }
            Spline::Quadratic => {
                // The first point steers; the second, repeated, closes.
                let first = *pts.get(start + 1).ok_or_else(|| too_few("quadratic"))?;
                let end = (start + 2..pts.len())
                    .find(|&i| pts[i] == first)
                    .ok_or_else(|| too_few("quadratic"))?;
                let mut ring = Vec::new();
                for k in start..end - 1 {
                    sample(&mut ring, quadratic(pts[k], pts[k + 1], pts[k + 2]));
                }
                start = end + 1;
                ring
            }
            Spline::Cubic => {
                // First and last points steer; the second and the second
                // from last are the same point.
                let first = *pts.get(start + 1).ok_or_else(|| too_few("cubic"))?;
                let end = (start + 3..pts.len())
                    .find(|&i| pts[i - 1] == first)
                    .ok_or_else(|| too_few("cubic"))?;
                let mut ring = Vec::new();
                for k in start..end - 2 {
                    sample(&mut ring, cubic(pts[k], pts[k + 1], pts[k + 2], pts[k + 3]));
                }
                start = end + 1;
                ring
            }
            Spline::Bezier => {
                // Segments of four points; closed where a segment ends on
                // the sub-prism's first point.
                let first = pts[start];
                let mut ring = Vec::new();
                let mut k = start;
                loop {
                    if k + 3 >= pts.len() {
                        return Err(too_few("Bézier"));
                    }
                    let p3 = pts[k + 3];
                    sample(&mut ring, bezier(pts[k], pts[k + 1], pts[k + 2], p3));
                    k += 4;
                    if p3 == first {
                        break;
                    }
                }
                start = k;
                ring
            }
        };
        if ring.len() >= 3 {
            rings.push(ring);
        }
    }
    if rings.is_empty() {
        return Err("a prism whose outline has no area".into());
    }
    Ok(rings)
}

/// A curved segment's points for t in [0, 1) (the end starts the next),
/// with the curve's normals (its tangent turned a quarter).
pub(crate) fn sample(ring: &mut Vec<OutlinePoint>, f: impl Fn(f64) -> (DVec2, DVec2)) {
    for i in 0..CURVE_STEPS {
        let (p, d) = f(i as f64 / CURVE_STEPS as f64);
        ring.push(OutlinePoint {
            p,
            n: d.perp().normalize_or_zero(),
        });
    }
}

/// A spline keyword (linear, quadratic, cubic or bezier_spline), taken
/// if one comes next.
pub(crate) fn spline_keyword(c: &mut Cursor) -> Option<Spline> {
    let s = match c.ident()? {
        "linear_spline" => Spline::Linear,
        "quadratic_spline" => Spline::Quadratic,
        "cubic_spline" => Spline::Cubic,
        "bezier_spline" => Spline::Bezier,
        _ => return None,
    };
    c.next();
    Some(s)
}

/// `n` points `<u, v>`, comma-separated.
pub(crate) fn points_2d(c: &mut Cursor, n: usize) -> Result<Vec<DVec2>> {
    let mut pts = Vec::with_capacity(n);
    for _ in 0..n {
        c.comma();
        let v = c.vector()?;
        pts.push(DVec2::new(v.x, v.y));
    }
    Ok(pts)
}

/// POV-Ray's quadratic segment: through p1 and p2, leaving p1 along
/// (p2 − p0)/2 (point and derivative at t).
pub(crate) fn quadratic(p0: DVec2, p1: DVec2, p2: DVec2) -> impl Fn(f64) -> (DVec2, DVec2) {
    let (a, b) = ((p0 - 2.0 * p1 + p2) * 0.5, (p2 - p0) * 0.5);
    move |t| (a * t * t + b * t + p1, 2.0 * a * t + b)
}

/// The cubic segment: Catmull-Rom through p1 and p2, tangents (p2 − p0)/2
/// and (p3 − p1)/2.
pub(crate) fn cubic(p0: DVec2, p1: DVec2, p2: DVec2, p3: DVec2) -> impl Fn(f64) -> (DVec2, DVec2) {
    let a = (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * 0.5;
    let b = (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * 0.5;
    let c = (p2 - p0) * 0.5;
    move |t| {
        (
            ((a * t + b) * t + c) * t + p1,
            (3.0 * a * t + 2.0 * b) * t + c,
        )
    }
}

/// The Bézier segment of four points.
pub(crate) fn bezier(p0: DVec2, p1: DVec2, p2: DVec2, p3: DVec2) -> impl Fn(f64) -> (DVec2, DVec2) {
    move |t| {
        let u = 1.0 - t;
        (
            p0 * (u * u * u) + p1 * (3.0 * u * u * t) + p2 * (3.0 * u * t * t) + p3 * (t * t * t),
            (p1 - p0) * (3.0 * u * u) + (p2 - p1) * (6.0 * u * t) + (p3 - p2) * (3.0 * t * t),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(p: &[(f64, f64)]) -> Vec<DVec2> {
        p.iter().map(|&(x, y)| DVec2::new(x, y)).collect()
    }

    #[test]
    fn splines_close_where_povray_closes_them() {
        let diamond = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)];
        // Linear: the repeat of the first point closes.
        let mut p = diamond.to_vec();
        p.push(diamond[0]);
        assert_eq!(outlines(&v(&p), Spline::Linear).unwrap()[0].len(), 4);
        // Quadratic: a leading control point, closed by the second.
        let mut q = vec![(0.0, -1.2)];
        q.extend(diamond);
        q.push(diamond[0]);
        let ring = &outlines(&v(&q), Spline::Quadratic).unwrap()[0];
        assert_eq!(ring.len(), 4 * CURVE_STEPS);
        // Through the points, at the start of each segment.
        for (k, d) in diamond.iter().enumerate() {
            assert!((ring[k * CURVE_STEPS].p - DVec2::new(d.0, d.1)).length() < 1e-12);
        }
        // Cubic: leading and trailing control points.
        let mut c = vec![(0.0, -1.0)];
        c.extend(diamond);
        c.extend([diamond[0], diamond[1]]);
        assert_eq!(
            outlines(&v(&c), Spline::Cubic).unwrap()[0].len(),
            4 * CURVE_STEPS
        );
        // An unclosed curve is refused.
        assert!(outlines(&v(&q[..4]), Spline::Quadratic)
            .unwrap_err()
            .contains("not closed"));
        let b = v(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)]);
        assert!(outlines(&b, Spline::Bezier)
            .unwrap_err()
            .contains("not closed"));
    }
}

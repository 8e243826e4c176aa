//! Outlines that cross one another, read as POV-Ray reads a prism's
//! sub-prisms: a point is inside when a ray from it crosses the outlines
//! an odd number of times (the even-odd rule). The crossings are resolved
//! into rings that do not cross, which the sweep then nests as holes and
//! islands as it does any outlines:
//!
//! 1. every edge is split where another edge crosses it or ends on it;
//! 2. every piece bounds regions of different parity (two that coincide
//!    cancel), and is turned so that the inside lies on its left;
//! 3. the pieces are linked into rings: at a vertex where rings meet, the
//!    next piece is the first one clockwise from the way back, which keeps
//!    the same region on the left, so rings that touch at a point (two
//!    overlapping squares give two L-shapes that meet at their corners)
//!    stay apart.

use super::prism::OutlinePoint;
use glam::DVec2;
use std::collections::HashMap;

/// The most edges resolved (the crossing search compares every pair).
const MAX_EDGES: usize = 8_000;

/// Rings that do not cross and bound the even-odd region of `rings`.
pub(crate) fn even_odd(
    rings: &[Vec<OutlinePoint>],
) -> std::result::Result<Vec<Vec<OutlinePoint>>, String> {
    let too_many = || {
        format!("sub-prisms whose outlines cross one another, with more than {MAX_EDGES} edges, are outside the supported subset")
    };
    // Vertices, the same point once (rings that share a corner).
    let mut pts: Vec<OutlinePoint> = Vec::new();
    let mut id_of: HashMap<(u64, u64), usize> = HashMap::new();
    let mut id = |q: OutlinePoint, pts: &mut Vec<OutlinePoint>| {
        *id_of
            .entry((q.p.x.to_bits(), q.p.y.to_bits()))
            .or_insert_with(|| {
                pts.push(q);
                pts.len() - 1
            })
    };
    let mut edges: Vec<(usize, usize)> = Vec::new();
    for r in rings {
        let ids: Vec<usize> = r.iter().map(|q| id(*q, &mut pts)).collect();
        for i in 0..ids.len() {
            let (a, b) = (ids[i], ids[(i + 1) % ids.len()]);
            if a != b {
                edges.push((a, b));
            }
        }
    }
    if edges.len() > MAX_EDGES {
        return Err(too_many());
    }
    let scale = pts
        .iter()
        .fold(0.0f64, |m, q| m.max(q.p.x.abs()).max(q.p.y.abs()))
        .max(1e-300);
    let eps = 1e-9;
    // 1. Splits: per edge, (parameter, vertex).
    let mut splits: Vec<Vec<(f64, usize)>> = vec![Vec::new(); edges.len()];
    for i in 0..edges.len() {
        for j in i + 1..edges.len() {
            let (ea, eb) = (edges[i], edges[j]);
            let (p, q, r, s) = (pts[ea.0].p, pts[ea.1].p, pts[eb.0].p, pts[eb.1].p);
            if p.max(q).cmplt(r.min(s)).any() || r.max(s).cmplt(p.min(q)).any() {
                continue;
            }
            let (d1, d2) = (q - p, s - r);
            let denom = d1.perp_dot(d2);
            if denom.abs() <= 1e-12 * d1.length() * d2.length() {
                // Parallel: a stretch that two outlines share is not read.
                let off = (r - p).perp_dot(d1).abs() / d1.length().max(1e-300);
                if off <= eps * scale {
                    let (t0, t1) = (proj(p, d1, r), proj(p, d1, s));
                    if t0.max(t1) > eps && t0.min(t1) < 1.0 - eps {
                        return Err("sub-prisms whose outlines run along one another are outside the supported subset".into());
                    }
                }
                continue;
            }
            let t = (r - p).perp_dot(d2) / denom;
            let u = (r - p).perp_dot(d1) / denom;
            let inner = |x: f64| x > eps && x < 1.0 - eps;
            let near = |x: f64| x >= -eps && x <= 1.0 + eps;
            if inner(t) && inner(u) {
                let n = pts[ea.0].n.lerp(pts[ea.1].n, t).normalize_or_zero();
                pts.push(OutlinePoint { p: p + d1 * t, n });
                let k = pts.len() - 1;
                splits[i].push((t, k));
                splits[j].push((u, k));
            } else if inner(u) && near(t) {
                // An end of edge i lies on edge j.
                splits[j].push((u, if t < 0.5 { ea.0 } else { ea.1 }));
            } else if inner(t) && near(u) {
                splits[i].push((t, if u < 0.5 { eb.0 } else { eb.1 }));
            }
        }
    }
    // 2. Pieces, the coincident ones cancelled in pairs, each turned with
    // the inside on its left; pieces between regions of one parity go.
    let mut count: HashMap<(usize, usize), usize> = HashMap::new();
    for (k, &(a, b)) in edges.iter().enumerate() {
        let mut s = std::mem::take(&mut splits[k]);
        s.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut chain = vec![a];
        chain.extend(s.iter().map(|x| x.1));
        chain.push(b);
        chain.dedup();
        for w in chain.windows(2) {
            *count.entry((w[0].min(w[1]), w[0].max(w[1]))).or_default() += 1;
        }
    }
    let inside = |q: DVec2| {
        edges.iter().fold(false, |odd, &(a, b)| {
            let (a, b) = (pts[a].p, pts[b].p);
            if (a.y > q.y) != (b.y > q.y) && a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y) > q.x {
                !odd
            } else {
                odd
            }
        })
    };
    let mut keys: Vec<(usize, usize)> = count
        .iter()
        .filter(|(_, n)| *n % 2 == 1)
        .map(|(k, _)| *k)
        .collect();
    keys.sort_unstable();
    let mut pieces: Vec<(usize, usize)> = Vec::new();
    for (a, b) in keys {
        let (pa, pb) = (pts[a].p, pts[b].p);
        let d = pb - pa;
        let left =
            DVec2::new(-d.y, d.x).normalize_or_zero() * (1e-7 * d.length()).max(1e-12 * scale);
        let m = 0.5 * (pa + pb);
        match (inside(m + left), inside(m - left)) {
            (true, false) => pieces.push((a, b)),
            (false, true) => pieces.push((b, a)),
            _ => {}
        }
    }
    // 3. Rings.
    let mut out_of: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, &(a, _)) in pieces.iter().enumerate() {
        out_of.entry(a).or_default().push(k);
    }
    let mut used = vec![false; pieces.len()];
    let mut rings_out = Vec::new();
    for start in 0..pieces.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let first = pieces[start].0;
        let mut ring = vec![pts[first]];
        let (mut from, mut at) = pieces[start];
        while at != first {
            ring.push(pts[at]);
            let back = pts[from].p - pts[at].p;
            let next = out_of
                .get(&at)
                .into_iter()
                .flatten()
                .filter(|&&k| !used[k])
                .min_by(|&&x, &&y| {
                    let cw = |k: usize| clockwise(back, pts[pieces[k].1].p - pts[at].p);
                    cw(x).total_cmp(&cw(y))
                })
                .copied();
            let Some(k) = next else {
                return Err(
                    "the crossing outlines of the sub-prisms do not close into rings".into(),
                );
            };
            used[k] = true;
            (from, at) = pieces[k];
            if ring.len() > pieces.len() {
                return Err(
                    "the crossing outlines of the sub-prisms do not close into rings".into(),
                );
            }
        }
        if ring.len() >= 3 {
            rings_out.push(ring);
        }
    }
    if rings_out.is_empty() {
        return Err("the crossing outlines of the sub-prisms enclose nothing".into());
    }
    Ok(rings_out)
}

/// The parameter of `x` projected on the line `p + t d`.
fn proj(p: DVec2, d: DVec2, x: DVec2) -> f64 {
    (x - p).dot(d) / d.length_squared().max(1e-300)
}

/// The clockwise angle from direction `from` to direction `to`, in
/// (0, 2π]: the same direction counts as a full turn.
fn clockwise(from: DVec2, to: DVec2) -> f64 {
    let a = from.y.atan2(from.x) - to.y.atan2(to.x);
    let a = a.rem_euclid(std::f64::consts::TAU);
    if a <= 0.0 {
        std::f64::consts::TAU
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(p: &[(f64, f64)]) -> Vec<OutlinePoint> {
        p.iter()
            .map(|&(x, y)| OutlinePoint {
                p: DVec2::new(x, y),
                n: DVec2::ZERO,
            })
            .collect()
    }

    fn area(r: &[OutlinePoint]) -> f64 {
        0.5 * (0..r.len())
            .map(|i| r[i].p.perp_dot(r[(i + 1) % r.len()].p))
            .sum::<f64>()
    }

    /// Two squares that overlap in a quarter: two L-shapes of area 3 each,
    /// apart though they touch at two points, the overlap left out.
    #[test]
    fn overlapping_squares_leave_two_l_shapes() {
        let a = ring(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]);
        let b = ring(&[(1.0, 1.0), (3.0, 1.0), (3.0, 3.0), (1.0, 3.0)]);
        let out = even_odd(&[a, b]).unwrap();
        assert_eq!(out.len(), 2, "{out:?}");
        for r in &out {
            assert_eq!(r.len(), 6);
            assert!((area(r) - 3.0).abs() < 1e-12, "{}", area(r));
        }
    }

    /// prism3a's outline: a trapezoid with four squares that cross it and
    /// one another. The rings' areas add up to the even-odd region's, which
    /// dense samples measure.
    #[test]
    fn crossing_squares_keep_the_even_odd_area() {
        let sq =
            |x0: f64, y0: f64, x1: f64, y1: f64| ring(&[(x0, y0), (x1, y0), (x1, y1), (x0, y1)]);
        let rings = vec![
            ring(&[
                (-1.0, -1.0),
                (1.0, -1.0),
                (0.228311, 0.228311),
                (-0.228311, 0.228311),
            ]),
            sq(-0.228311, -0.456621, 0.228311, 0.0),
            sq(-0.479452, -0.730594, -0.022831, -0.273973),
            sq(0.027397, -0.730594, 0.484018, -0.273973),
            sq(-0.228311, -0.958904, 0.228311, -0.502283),
        ];
        let out = even_odd(&rings).unwrap();
        // Nested rings: holes count against the area by their turn.
        let got: f64 = out.iter().map(|r| area(r)).sum();
        let n = 800;
        let mut hits = 0;
        for i in 0..n {
            for j in 0..n {
                let q = DVec2::new(
                    -1.0 + 2.0 * (i as f64 + 0.5) / n as f64,
                    -1.0 + 1.3 * (j as f64 + 0.5) / n as f64,
                );
                let odd = rings.iter().flatten().count() > 0
                    && rings.iter().fold(false, |odd, r| {
                        (0..r.len()).fold(odd, |odd, k| {
                            let (a, b) = (r[k].p, r[(k + 1) % r.len()].p);
                            if (a.y > q.y) != (b.y > q.y)
                                && a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y) > q.x
                            {
                                !odd
                            } else {
                                odd
                            }
                        })
                    });
                hits += usize::from(odd);
            }
        }
        let want = hits as f64 * 2.0 * 1.3 / (n * n) as f64;
        assert!((got - want).abs() < 5e-3, "{got} vs {want}");
        // No two rings cross.
        let flat: Vec<Vec<DVec2>> = out
            .iter()
            .map(|r| r.iter().map(|k| k.p).collect())
            .collect();
        assert!(!super::super::polygon::rings_cross(&flat, 100_000));
    }

    #[test]
    fn outlines_along_one_another_are_refused() {
        let a = ring(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]);
        let b = ring(&[(1.0, 0.0), (3.0, 0.0), (3.0, 1.0), (1.0, 1.0)]);
        assert!(even_odd(&[a, b]).unwrap_err().contains("along one another"));
    }
}

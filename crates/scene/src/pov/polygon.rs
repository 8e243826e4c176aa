//! POV-Ray's `polygon` as triangles: its sub-polygons fill by the
//! even-odd rule, so a ring inside another is a hole, one inside that an
//! island, and so on. Each outer ring is joined to its holes by bridge
//! edges (Eberly, "Triangulation by Ear Clipping", 2002) and the one ring
//! that makes is cut by ear clipping, in the plane of the rings.

use glam::{DVec2, DVec3};

/// Twice the signed area of the triangle a, b, c (> 0 counter-clockwise).
fn cross(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// Twice the signed area of a ring.
fn area(ring: &[usize], p: &[DVec2]) -> f64 {
    (0..ring.len())
        .map(|i| p[ring[i]].perp_dot(p[ring[(i + 1) % ring.len()]]))
        .sum()
}

/// Even-odd point-in-ring test.
fn inside(q: DVec2, ring: &[usize], p: &[DVec2]) -> bool {
    let mut odd = false;
    for i in 0..ring.len() {
        let (a, b) = (p[ring[i]], p[ring[(i + 1) % ring.len()]]);
        if (a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            odd = !odd;
        }
    }
    odd
}

/// Whether segments ab and cd cross at a point inside both.
fn crosses(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let (d1, d2) = (cross(a, b, c), cross(a, b, d));
    let (d3, d4) = (cross(c, d, a), cross(c, d, b));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// Whether an edge of one ring crosses an edge of another (the even-odd
/// fill of such rings is not a nesting of outer rings and holes, which is
/// all [`triangulate`] builds). Rings of more than `limit` edges in all
/// are not looked at.
pub(crate) fn rings_cross(rings: &[Vec<DVec2>], limit: usize) -> bool {
    let edges: Vec<(usize, DVec2, DVec2)> = rings
        .iter()
        .enumerate()
        .flat_map(|(k, r)| (0..r.len()).map(move |i| (k, r[i], r[(i + 1) % r.len()])))
        .collect();
    if edges.len() > limit {
        return false;
    }
    let boxes: Vec<(DVec2, DVec2)> = edges.iter().map(|e| (e.1.min(e.2), e.1.max(e.2))).collect();
    for i in 0..edges.len() {
        for j in i + 1..edges.len() {
            let (a, b) = (boxes[i], boxes[j]);
            if edges[i].0 == edges[j].0
                || a.1.x < b.0.x
                || b.1.x < a.0.x
                || a.1.y < b.0.y
                || b.1.y < a.0.y
            {
                continue;
            }
            if crosses(edges[i].1, edges[i].2, edges[j].1, edges[j].2) {
                return true;
            }
        }
    }
    false
}

/// How many of the other rings hold each ring's first edge's midpoint:
/// even for an outer ring, odd for a hole. Rings may share a corner (the
/// even-odd rings of crossing sub-prisms touch there), where a test of
/// the corner itself could go either way; an edge's midpoint lies on no
/// other ring.
pub(crate) fn depths(rings: &[Vec<DVec2>]) -> Vec<usize> {
    let flat: Vec<DVec2> = rings.iter().flatten().copied().collect();
    let mut k = 0;
    let idx: Vec<Vec<usize>> = rings
        .iter()
        .map(|r| {
            let v: Vec<usize> = (k..k + r.len()).collect();
            k += r.len();
            v
        })
        .collect();
    (0..idx.len())
        .map(|i| {
            (0..idx.len())
                .filter(|&j| {
                    let r = &idx[i];
                    j != i && !r.is_empty() && inside(probe(r, &flat), &idx[j], &flat)
                })
                .count()
        })
        .collect()
}

/// The point that stands for a ring in nesting tests: its first edge's
/// midpoint, which lies on no other ring even where rings share corners.
fn probe(ring: &[usize], p: &[DVec2]) -> DVec2 {
    0.5 * (p[ring[0]] + p[ring[1 % ring.len()]])
}

/// The triangles of the even-odd region of these rings (each at least 3
/// coplanar points; shorter ones are left out).
pub(crate) fn triangulate(rings: &[Vec<DVec3>]) -> Vec<[DVec3; 3]> {
    let rings: Vec<&Vec<DVec3>> = rings.iter().filter(|r| r.len() >= 3).collect();
    let points: Vec<DVec3> = rings.iter().flat_map(|r| r.iter().copied()).collect();
    // Project along the largest axis of Newell's normal.
    let mut normal = DVec3::ZERO;
    for r in &rings {
        for (i, a) in r.iter().enumerate() {
            normal += a.cross(r[(i + 1) % r.len()]);
        }
    }
    let axis = normal.abs().max_position();
    let flat: Vec<DVec2> = points
        .iter()
        .map(|p| match axis {
            0 => DVec2::new(p.y, p.z),
            1 => DVec2::new(p.z, p.x),
            _ => DVec2::new(p.x, p.y),
        })
        .collect();
    let mut k = 0;
    let mut idx: Vec<Vec<usize>> = rings
        .iter()
        .map(|r| {
            let v: Vec<usize> = (k..k + r.len()).collect();
            k += r.len();
            v
        })
        .collect();
    // Depth: how many other rings hold a ring's probe point.
    let depth: Vec<usize> = (0..idx.len())
        .map(|i| {
            (0..idx.len())
                .filter(|&j| j != i && inside(probe(&idx[i], &flat), &idx[j], &flat))
                .count()
        })
        .collect();
    // Outer rings counter-clockwise, holes clockwise.
    for (r, d) in idx.iter_mut().zip(&depth) {
        if (area(r, &flat) > 0.0) == (d % 2 == 1) {
            r.reverse();
        }
    }
    let mut out = Vec::new();
    for o in (0..idx.len()).filter(|&i| depth[i] % 2 == 0) {
        // Its holes: one level deeper, inside it.
        let mut holes: Vec<usize> = (0..idx.len())
            .filter(|&h| depth[h] == depth[o] + 1 && inside(probe(&idx[h], &flat), &idx[o], &flat))
            .collect();
        // Rightmost first, as Eberly bridges them.
        let right = |h: usize| idx[h].iter().map(|&i| flat[i].x).fold(f64::MIN, f64::max);
        holes.sort_by(|a, b| right(*b).total_cmp(&right(*a)));
        let mut ring = idx[o].clone();
        for (n, &h) in holes.iter().enumerate() {
            ring = bridge(
                &ring,
                &idx[h],
                &holes[n + 1..]
                    .iter()
                    .map(|&x| &idx[x][..])
                    .collect::<Vec<_>>(),
                &flat,
            );
        }
        for t in ear_clip(&ring, &flat) {
            out.push(t.map(|i| points[i]));
        }
    }
    out
}

/// The ring with the hole spliced in through a bridge from the hole's
/// rightmost vertex to the nearest ring vertex it sees (crossing no edge of
/// the ring, the hole or the holes still to come).
fn bridge(ring: &[usize], hole: &[usize], rest: &[&[usize]], p: &[DVec2]) -> Vec<usize> {
    let m = (0..hole.len())
        .max_by(|&a, &b| p[hole[a]].x.total_cmp(&p[hole[b]].x))
        .unwrap_or(0);
    let pm = p[hole[m]];
    let edges = |r: &[usize]| -> Vec<(DVec2, DVec2)> {
        (0..r.len())
            .map(|i| (p[r[i]], p[r[(i + 1) % r.len()]]))
            .collect()
    };
    let mut all = edges(ring);
    all.extend(edges(hole));
    for r in rest {
        all.extend(edges(r));
    }
    let mut order: Vec<usize> = (0..ring.len()).collect();
    order.sort_by(|&a, &b| {
        (p[ring[a]] - pm)
            .length_squared()
            .total_cmp(&(p[ring[b]] - pm).length_squared())
    });
    let v = order
        .iter()
        .copied()
        .find(|&v| {
            let pv = p[ring[v]];
            !all.iter().any(|&(a, b)| crosses(pm, pv, a, b))
        })
        .unwrap_or(order[0]);
    let mut out: Vec<usize> = ring[..=v].to_vec();
    out.extend((0..=hole.len()).map(|k| hole[(m + k) % hole.len()]));
    out.extend(&ring[v..]);
    out
}

/// Triangles of a counter-clockwise ring (bridged rings repeat their
/// bridge's ends) as indices; a fan of what is left where no ear is found
/// (a ring that crosses itself).
fn ear_clip(ring: &[usize], p: &[DVec2]) -> Vec<[usize; 3]> {
    let mut left = ring.to_vec();
    let mut out = Vec::new();
    while left.len() > 3 {
        let n = left.len();
        let ear = (0..n).find(|&k| {
            let (a, b, c) = (left[(k + n - 1) % n], left[k], left[(k + 1) % n]);
            let (pa, pb, pc) = (p[a], p[b], p[c]);
            cross(pa, pb, pc) > 0.0
                && left.iter().all(|&j| {
                    let q = p[j];
                    // Corners (and their copies at a bridge) do not block.
                    q == pa
                        || q == pb
                        || q == pc
                        || cross(pa, pb, q) < 0.0
                        || cross(pb, pc, q) < 0.0
                        || cross(pc, pa, q) < 0.0
                })
        });
        let Some(k) = ear else {
            for k in 1..n - 1 {
                out.push([left[0], left[k], left[k + 1]]);
            }
            return out;
        };
        out.push([left[(k + n - 1) % n], left[k], left[(k + 1) % n]]);
        left.remove(k);
    }
    out.push([left[0], left[1], left[2]]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(v: &[(i32, i32)]) -> Vec<DVec3> {
        v.iter()
            .map(|&(x, y)| DVec3::new(x.into(), y.into(), 0.0))
            .collect()
    }

    fn area_of(t: &[[DVec3; 3]]) -> f64 {
        t.iter()
            .map(|[a, b, c]| 0.5 * (*b - *a).cross(*c - *a).length())
            .sum()
    }

    #[test]
    fn a_concave_ring_is_cut_into_its_area() {
        // An L (area 3): a fan from the wrong corner would cover the notch.
        let t = triangulate(&[ring(&[(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)])]);
        assert_eq!(t.len(), 4);
        assert!((area_of(&t) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn rings_fill_by_the_even_odd_rule() {
        // POV-Ray's sample `P`: a 4x6 block less a notch (area 24 − 9 = 15)
        // with a 2x1 hole in its bowl; and an `O` (24 − 8), wound either way.
        let p = triangulate(&[
            ring(&[(0, 0), (0, 6), (4, 6), (4, 3), (1, 3), (1, 0)]),
            ring(&[(1, 4), (1, 5), (3, 5), (3, 4)]),
        ]);
        assert!((area_of(&p) - 13.0).abs() < 1e-9, "{}", area_of(&p));
        let o = triangulate(&[
            ring(&[(0, 0), (0, 6), (4, 6), (4, 0)]),
            ring(&[(1, 1), (3, 1), (3, 5), (1, 5)]),
        ]);
        assert!((area_of(&o) - 16.0).abs() < 1e-9, "{}", area_of(&o));
        // An island in the hole is filled again.
        let i = triangulate(&[
            ring(&[(0, 0), (10, 0), (10, 10), (0, 10)]),
            ring(&[(2, 2), (8, 2), (8, 8), (2, 8)]),
            ring(&[(4, 4), (6, 4), (6, 6), (4, 6)]),
        ]);
        assert!(
            (area_of(&i) - (100.0 - 36.0 + 4.0)).abs() < 1e-9,
            "{}",
            area_of(&i)
        );
        // No triangle covers the hole's centre.
        let c = DVec3::new(2.0, 3.0, 0.0);
        let covers = |t: &[DVec3; 3]| {
            let s = |a: DVec3, b: DVec3| (b - a).cross(c - a).z;
            let (x, y, z) = (s(t[0], t[1]), s(t[1], t[2]), s(t[2], t[0]));
            (x > 0.0 && y > 0.0 && z > 0.0) || (x < 0.0 && y < 0.0 && z < 0.0)
        };
        assert!(!o.iter().any(covers));
    }
}

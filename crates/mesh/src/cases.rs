//! The marching-cubes case table, derived in code by walking the cube's
//! faces. On each face the crossings are joined into segments by a rule
//! that looks only at that face's four corner values: on an ambiguous face
//! (diagonal corners alike) the asymptotic decider (Nielson & Hamann 1991)
//! says whether the bilinear interpolant joins the inside corners through
//! the face centre. The two cells sharing a face always decide alike, so
//! the surface has no cracks. Segments are oriented with the inside on
//! a fixed side, chained into loops around the cube, and each loop is
//! fanned into triangles wound counter-clockwise seen from outside.

use glam::DVec3;
use std::sync::OnceLock;

/// Corner `i` of the unit cell sits at `(i & 1, (i >> 1) & 1, (i >> 2) & 1)`.
pub const CORNERS: [[u8; 3]; 8] = [
    [0, 0, 0],
    [1, 0, 0],
    [0, 1, 0],
    [1, 1, 0],
    [0, 0, 1],
    [1, 0, 1],
    [0, 1, 1],
    [1, 1, 1],
];

/// The 12 cell edges as corner pairs: four along x, four along y, four along z.
pub const EDGES: [[u8; 2]; 12] = [
    [0, 1],
    [2, 3],
    [4, 5],
    [6, 7],
    [0, 2],
    [1, 3],
    [4, 6],
    [5, 7],
    [0, 4],
    [1, 5],
    [2, 6],
    [3, 7],
];

/// The surface inside one cell.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Case {
    /// Triangles; an index below 12 is the vertex on that cell edge, and
    /// `12 + k` is the centre vertex of loop `centres[k]`.
    pub triangles: Vec<[u8; 3]>,
    /// Loops (as edge lists) fanned from an added centre vertex, because
    /// no fan from one of their own vertices avoids a triangle lying flat
    /// on a cube face.
    pub centres: Vec<Vec<u8>>,
    /// Every loop as its edges in order (clockwise seen from outside, as
    /// fanned), with the span of `triangles` it makes: the unit the
    /// sharp-feature pass refans around a feature vertex.
    pub loops: Vec<(Vec<u8>, std::ops::Range<u8>)>,
}

/// The case for a corner mask (bit i set = corner i inside) and the
/// ambiguous faces whose inside corners are joined (bit f of `joined` for
/// face f of [`FACES`]; other bits are ignored).
pub fn case(mask: u8, joined: u8) -> &'static Case {
    // One case per mask and subset of its ambiguous faces (a few hundred
    // in all), built on first use.
    static T: OnceLock<(Vec<u32>, Vec<Case>)> = OnceLock::new();
    let (offset, cases) = T.get_or_init(|| {
        let mut offset = Vec::with_capacity(257);
        let mut cases = Vec::new();
        for m in 0..=255u8 {
            offset.push(cases.len() as u32);
            let amb = ambiguous_faces(m);
            for sub in 0..1u32 << amb.count_ones() {
                cases.push(triangles(m, spread(sub, amb)));
            }
        }
        offset.push(cases.len() as u32);
        (offset, cases)
    });
    let amb = ambiguous_faces(mask);
    &cases[(offset[mask as usize] + gather(joined, amb)) as usize]
}

/// The bits of `bits` at the set positions of `of`, packed low.
fn gather(bits: u8, of: u8) -> u32 {
    let (mut out, mut k, mut of) = (0u32, 0, of);
    while of != 0 {
        let f = of.trailing_zeros();
        out |= u32::from(bits >> f & 1) << k;
        k += 1;
        of &= of - 1;
    }
    out
}

/// The inverse of [`gather`]: packed bits spread to the set positions of `of`.
fn spread(packed: u32, of: u8) -> u8 {
    let (mut out, mut k, mut of) = (0u8, 0, of);
    while of != 0 {
        let f = of.trailing_zeros();
        out |= ((packed >> k & 1) as u8) << f;
        k += 1;
        of &= of - 1;
    }
    out
}

/// The cases for every mask with every ambiguous face separated.
pub fn table() -> [&'static Case; 256] {
    std::array::from_fn(|m| case(m as u8, 0))
}

/// The six faces' corners in cyclic order (x = 0, x = 1, y = 0, y = 1,
/// z = 0, z = 1).
pub const FACES: [[u8; 4]; 6] = [
    [0, 2, 6, 4],
    [1, 3, 7, 5],
    [0, 1, 5, 4],
    [2, 3, 7, 6],
    [0, 1, 3, 2],
    [4, 5, 7, 6],
];

/// Bit f set when face f (of [`FACES`]) of a cell with corner mask `mask`
/// is ambiguous: its diagonal corners alike, its neighbouring corners not.
/// Only those faces need [`joined_faces`]'s values.
pub fn ambiguous_faces(mask: u8) -> u8 {
    const T: [u8; 256] = {
        let mut t = [0u8; 256];
        let mut m = 0;
        while m < 256 {
            let mut f = 0;
            while f < 6 {
                let c = FACES[f];
                let (a, b) = ((m >> c[0]) & 1, (m >> c[1]) & 1);
                let (cc, d) = ((m >> c[2]) & 1, (m >> c[3]) & 1);
                if a == cc && b == d && a != b {
                    t[m] |= 1 << f;
                }
                f += 1;
            }
            m += 1;
        }
        t
    };
    T[mask as usize]
}

/// Bits of the ambiguous faces whose inside corners the bilinear
/// interpolant joins: its saddle value `(a c − b d) / (a + c − b − d)`
/// (corners in cyclic order) lies inside.
pub fn joined_faces(v: &[f64; 8], iso: f64) -> u8 {
    let mut bits = 0;
    for (f, c) in FACES.iter().enumerate() {
        let [a, b, cc, d] = c.map(|i| v[i as usize] - iso);
        let ins = |x: f64| x > 0.0;
        if ins(a) == ins(cc) && ins(b) == ins(d) && ins(a) != ins(b) {
            let den = a + cc - b - d;
            if den != 0.0 {
                let saddle = (a * cc - b * d) / den;
                if saddle > 0.0 {
                    bits |= 1 << f;
                }
            }
        }
    }
    bits
}

fn edge_of(a: u8, b: u8) -> u8 {
    EDGES
        .iter()
        .position(|e| (e[0] == a && e[1] == b) || (e[0] == b && e[1] == a))
        .expect("adjacent corners share an edge") as u8
}

/// Bit set of the faces (of [`FACES`]) that hold edge `e`.
fn edge_faces(e: u8) -> u8 {
    let [a, b] = EDGES[e as usize];
    let mut bits = 0;
    for (f, c) in FACES.iter().enumerate() {
        if c.contains(&a) && c.contains(&b) {
            bits |= 1 << f;
        }
    }
    bits
}

fn pos(c: u8) -> DVec3 {
    DVec3::from(CORNERS[c as usize].map(f64::from))
}

fn mid(e: u8) -> DVec3 {
    let [a, b] = EDGES[e as usize];
    0.5 * (pos(a) + pos(b))
}

/// The six faces with their outward normals.
fn faces() -> [([u8; 4], DVec3); 6] {
    std::array::from_fn(|f| {
        let mut n = DVec3::ZERO;
        n[f / 2] = if f % 2 == 1 { 1.0 } else { -1.0 };
        (FACES[f], n)
    })
}

fn triangles(mask: u8, joined: u8) -> Case {
    let inside = |c: u8| mask & (1 << c) != 0;
    // Directed segments edge -> edge, inside on the left seen from outside.
    let mut next = [u8::MAX; 12];
    for (f, (corners, n)) in faces().into_iter().enumerate() {
        let mut segs: Vec<(u8, u8, u8)> = Vec::new(); // (edge, edge, inside corner)
        let crossing = |j: usize| inside(corners[j]) != inside(corners[(j + 1) % 4]);
        let count = (0..4).filter(|&j| crossing(j)).count();
        if count == 2 {
            let js: Vec<usize> = (0..4).filter(|&j| crossing(j)).collect();
            let e = |j: usize| edge_of(corners[j], corners[(j + 1) % 4]);
            let c = *corners
                .iter()
                .find(|&&c| inside(c))
                .expect("a crossing face has an inside corner");
            segs.push((e(js[0]), e(js[1]), c));
        } else if count == 4 {
            // Ambiguous: cut off each inside corner on its own, or, when
            // the interpolant joins them, each outside corner.
            let join = joined & (1 << f) != 0;
            for j in 0..4 {
                if inside(corners[j]) != join {
                    let before = edge_of(corners[(j + 3) % 4], corners[j]);
                    let after = edge_of(corners[j], corners[(j + 1) % 4]);
                    segs.push((before, after, corners[j]));
                }
            }
        }
        let centre = corners.map(pos).iter().sum::<DVec3>() / 4.0;
        for (a, b, c) in segs {
            let (p, q) = (mid(a), mid(b));
            let m = n.cross(q - p);
            // A point on the inside of the segment: its corner when that is
            // inside, else (an outside corner cut off) the face centre.
            let r = if inside(c) { pos(c) } else { centre };
            let (from, to) = if (r - p).dot(m) > 0.0 { (a, b) } else { (b, a) };
            next[from as usize] = to;
        }
    }
    // Chain into loops and fan them.
    let mut tris = Vec::new();
    let mut centres = Vec::new();
    let mut loops = Vec::new();
    let mut used = [false; 12];
    for start in 0..12u8 {
        if next[start as usize] == u8::MAX || used[start as usize] {
            continue;
        }
        let mut lp = vec![start];
        used[start as usize] = true;
        let mut e = next[start as usize];
        while e != start {
            used[e as usize] = true;
            lp.push(e);
            e = next[e as usize];
        }
        // Fan from an apex that makes no triangle lie flat on one cube face:
        // a loop may run along a face twice in a row, and the neighbour cell
        // would then make the same triangle reversed (a doubled face).
        let n = lp.len();
        let first = tris.len() as u8;
        let flat = |a: u8, b: u8, c: u8| edge_faces(a) & edge_faces(b) & edge_faces(c) != 0;
        let apex = (0..n)
            .find(|&s| (1..n - 1).all(|i| !flat(lp[s], lp[(s + i + 1) % n], lp[(s + i) % n])));
        match apex {
            Some(a) => {
                for i in 1..n - 1 {
                    tris.push([lp[a], lp[(a + i + 1) % n], lp[(a + i) % n]]);
                }
            }
            None => {
                let c = 12 + centres.len() as u8;
                for i in 0..n {
                    tris.push([c, lp[(i + 1) % n], lp[i]]);
                }
                centres.push(lp.clone());
            }
        }
        loops.push((lp, first..tris.len() as u8));
    }
    Case {
        triangles: tris,
        centres,
        loops,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// Outward (away from the inside corner) for the single-corner case.
    /// No triangle lies flat on one cube face (the neighbour would make
    /// the same triangle reversed).
    #[test]
    fn no_triangle_lies_on_a_cube_face() {
        let mut bad = Vec::new();
        for i in 0..256 * 64 {
            let (m, joined) = ((i >> 6) as u8, (i & 63) as u8);
            for t in &case(m, joined).triangles {
                if t.iter().all(|&e| e < 12)
                    && edge_faces(t[0]) & edge_faces(t[1]) & edge_faces(t[2]) != 0
                {
                    bad.push((m, joined, *t));
                }
            }
        }
        assert!(
            bad.is_empty(),
            "{} flat triangles, e.g. {:?}",
            bad.len(),
            &bad[..bad.len().min(5)]
        );
    }

    #[test]
    fn the_compact_table_holds_every_case() {
        // Joined bits of faces that are not ambiguous change nothing, so
        // one entry per subset of the ambiguous faces serves all 64.
        for i in 0..256 * 64 {
            let (m, joined) = ((i >> 6) as u8, (i & 63) as u8);
            assert_eq!(
                *case(m, joined),
                triangles(m, joined),
                "mask {m:#010b} joined {joined:#08b}"
            );
        }
    }

    #[test]
    fn single_corner_faces_away_from_the_inside() {
        let t = &table()[1].triangles;
        assert_eq!(t.len(), 1);
        let [a, b, c] = t[0].map(mid);
        let n = (b - a).cross(c - a);
        assert!(n.dot(DVec3::ONE) > 0.0, "{n:?}");
    }

    /// Over the cell's own faces: every directed cell-surface edge of the
    /// polygon set closes up (each directed edge's reverse appears once),
    /// except along the cube faces, where the boundary is the face
    /// segments that the neighbour mirrors.
    #[test]
    fn every_case_is_a_set_of_closed_oriented_loops() {
        for i in 0..256 * 64 {
            let (m, joined) = ((i >> 6) as u8, (i & 63) as u8);
            let t = &case(m, joined).triangles;
            let mut count: HashMap<(u8, u8), i32> = HashMap::new();
            for tri in t {
                for k in 0..3 {
                    let (a, b) = (tri[k], tri[(k + 1) % 3]);
                    *count.entry((a, b)).or_default() += 1;
                }
            }
            for ((a, b), n) in &count {
                assert_eq!(*n, 1, "mask {m:#010b}: edge {a}->{b} used {n} times");
            }
            // Edges without a reverse are the loop boundary: one out-edge
            // per crossed cell edge.
            let crossed = EDGES
                .iter()
                .filter(|e| (m >> e[0]) & 1 != (m >> e[1]) & 1)
                .count();
            let boundary = count
                .keys()
                .filter(|(a, b)| !count.contains_key(&(*b, *a)))
                .count();
            assert_eq!(boundary, crossed, "mask {m:#010b}");
            assert_eq!(t.is_empty(), m == 0 || m == 255, "mask {m:#010b}");
        }
    }
}

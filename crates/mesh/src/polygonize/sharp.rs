//! Sharp features, after Kobbelt et al.'s extended marching cubes (2001).
//! Where the exact normals at a cell loop's vertices spread wider than
//! [`SHARP_COS`], the loop is fanned around one new vertex at the
//! least-squares meet of their tangent planes (a rank-truncated QEF) in
//! place of the case's triangles. A fan replaces a disc by a disc, so the
//! mesh stays closed and 2-manifold. Then each edge between two such fans
//! is flipped to join their feature vertices ([`flip_creases`]): the
//! crease runs along mesh edges instead of zigzagging across the cells.

use crate::intersect::cross;
use crate::Mesh;
use glam::{DMat3, DVec3};
use rayon::prelude::*;

/// Loop normals spreading wider than this (cosine; about 26°) mark a
/// candidate feature.
const SHARP_COS: f64 = 0.9;
/// Eigenvalues of the normals' covariance below this fraction of the
/// largest are dropped: the point then stays at the vertices' mean along
/// the crease (rank 2) or on the mean plane (rank 1, not a feature).
const RANK_CUT: f64 = 0.03;
/// The feature vertex must lie this close to the surface (in cells, by
/// the field's first-order distance): a wrong meet is refused.
const ON_SURFACE: f64 = 0.1;

/// Where a feature vertex may go: inside its cell, kept off the faces
/// it shares with other cells, and on or inside the faces that lie on the
/// domain's (where caps meet the surface or each other).
#[derive(Clone, Copy, Debug)]
pub(super) struct Room {
    pub lo: DVec3,
    pub hi: DVec3,
    /// The cell's side.
    pub h: f64,
}

impl Room {
    /// The cell `[lo, lo + h]`; `domain_lo[a]`/`domain_hi[a]` say that its
    /// lower/upper side across axis `a` lies on the domain's face.
    pub fn new(lo: DVec3, h: f64, domain_lo: [bool; 3], domain_hi: [bool; 3]) -> Room {
        let e = 1e-3 * h;
        Room {
            lo: lo + DVec3::from(domain_lo.map(|d| if d { 0.0 } else { e })),
            hi: lo + DVec3::from(domain_hi.map(|d| if d { h } else { h - e })),
            h,
        }
    }
}

/// The feature vertex of one loop, or `None` where the loop is smooth or
/// the meet is not trustworthy. `pos` and `normal` are the loop's vertices
/// in loop order (clockwise seen from outside, unit outward normals; a
/// cap's is its domain face's); `room` where it may go; `f` the field's
/// value and gradient near the cell, and `iso`, to test that the vertex
/// lies on the surface, unless the loop is all caps.
pub(super) fn feature_vertex(
    pos: &[DVec3],
    normal: &[DVec3],
    room: Room,
    iso: Option<f64>,
    f: impl Fn(DVec3) -> (f64, DVec3),
) -> Option<DVec3> {
    let h = room.h;
    let n = pos.len();
    if normal.iter().any(|m| m.length_squared() < 0.5) {
        return None;
    }
    if !spreads(n, |i| normal[i]) {
        return None;
    }
    let c = pos.iter().sum::<DVec3>() / n as f64;
    let mut a = DMat3::ZERO;
    let mut b = DVec3::ZERO;
    for (p, m) in pos.iter().zip(normal) {
        a += outer(*m, *m);
        b += *m * m.dot(*p - c);
    }
    let (vals, vecs) = sym_eigen(a);
    // Eigenpairs, largest first.
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| vals[j].total_cmp(&vals[i]));
    let pair = |k: usize| (vals[order[k]], vecs.col(order[k]));
    let rank = (0..3).filter(|&k| pair(k).0 > RANK_CUT * pair(0).0).count();
    if rank < 2 {
        return None;
    }
    // Inside the cell, so that fans of different cells cannot cross. A
    // crease (rank 2) may slide along itself to get there; a corner outside
    // the cell is tried as the crease through it.
    let cell = (room.lo, room.hi);
    let solve = |rank: usize| {
        (0..rank).fold(c, |x, k| {
            let (l, v) = pair(k);
            x + v * (v.dot(b) / l)
        })
    };
    let meet = |rank: usize| {
        let x = solve(rank);
        if rank == 3 {
            inside(x, cell).then_some(x)
        } else {
            slide_into(x, pair(2).1, cell)
        }
    };
    // A meet just outside (a wedge whose tip the samples missed) is
    // clamped to the cell: the on-surface test below still applies.
    let x = meet(rank)
        .or_else(|| if rank == 3 { meet(2) } else { None })
        .unwrap_or_else(|| solve(2).clamp(cell.0, cell.1));
    if let Some(iso) = iso {
        let (v, g) = f(x);
        // Written so that NaN fails too.
        let near = (v - iso).abs() <= ON_SURFACE * h * g.length();
        if !near {
            return None;
        }
    }
    Some(x)
}

/// Whether any two of the `n` normals differ by more than [`SHARP_COS`]:
/// the cheap test that comes first, in every cell.
pub(super) fn spreads(n: usize, normal: impl Fn(usize) -> DVec3) -> bool {
    (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .any(|(i, j)| normal(i).dot(normal(j)) < SHARP_COS)
}

fn inside(x: DVec3, (lo, hi): (DVec3, DVec3)) -> bool {
    x.cmpge(lo).all() && x.cmple(hi).all()
}

/// The point of the line `x + s·dir` in the box nearest `x`, if any.
fn slide_into(x: DVec3, dir: DVec3, (lo, hi): (DVec3, DVec3)) -> Option<DVec3> {
    let (mut s0, mut s1) = (f64::NEG_INFINITY, f64::INFINITY);
    for a in 0..3 {
        if dir[a].abs() < 1e-12 {
            if x[a] < lo[a] || x[a] > hi[a] {
                return None;
            }
            continue;
        }
        let (u, w) = ((lo[a] - x[a]) / dir[a], (hi[a] - x[a]) / dir[a]);
        s0 = s0.max(u.min(w));
        s1 = s1.min(u.max(w));
    }
    // Written out so that NaN or an empty range gives `None`.
    let some = s0 <= s1;
    if !some {
        return None;
    }
    let y = x + dir * 0f64.clamp(s0, s1);
    inside(y, (lo, hi)).then_some(y)
}

fn outer(u: DVec3, v: DVec3) -> DMat3 {
    DMat3::from_cols(u * v.x, u * v.y, u * v.z)
}

/// Eigenvalues and eigenvectors (columns) of a symmetric 3×3 matrix, by
/// cyclic Jacobi rotations.
pub(super) fn sym_eigen(m: DMat3) -> ([f64; 3], DMat3) {
    let mut a = m.to_cols_array_2d();
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..16 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let diag = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2);
        if off <= 1e-30 * diag.max(1e-300) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // a <- Jᵀ a J with J the rotation in the (p, q) plane.
            for row in &mut a {
                let (arp, arq) = (row[p], row[q]);
                row[p] = c * arp - s * arq;
                row[q] = s * arp + c * arq;
            }
            let (rp, rq) = (a[p], a[q]);
            a[p] = std::array::from_fn(|r| c * rp[r] - s * rq[r]);
            a[q] = std::array::from_fn(|r| s * rp[r] + c * rq[r]);
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    // `v` holds the eigenvectors as columns (row r, column k).
    let col = |k: usize| DVec3::new(v[0][k], v[1][k], v[2][k]);
    (
        [a[0][0], a[1][1], a[2][2]],
        DMat3::from_cols(col(0), col(1), col(2)),
    )
}

/// Flips each edge shared by two feature fans so that it joins their
/// feature vertices, where that makes no fold, no doubled edge and no
/// crossing, and sets the feature vertices' normals from their triangles.
/// Edges are taken in order of their vertices: the same mesh for any
/// thread count. Sorted arrays, not hash maps: this runs on one thread.
pub(super) fn flip_creases(mesh: &mut Mesh, features: &[u32]) {
    if features.is_empty() {
        return;
    }
    // Each vertex's feature index, or NONE.
    const NONE: u32 = u32::MAX;
    let mut fix = vec![NONE; mesh.positions.len()];
    for (k, &f) in features.iter().enumerate() {
        fix[f as usize] = k as u32;
    }
    let feat = |v: u32| fix[v as usize] != NONE;
    let near: Vec<u32> = (0..mesh.triangles.len() as u32)
        .into_par_iter()
        .filter(|&t| mesh.triangles[t as usize].iter().any(|&v| feat(v)))
        .collect();
    let key = |a: u32, b: u32| (a.min(b), a.max(b));
    // Edges between two plain vertices with the triangles on each side,
    // and the triangles at each feature vertex (every triangle that can
    // reach into a feature cell is one of them).
    let mut sides: Vec<((u32, u32), u32)> = Vec::with_capacity(2 * near.len());
    let mut incident: Vec<Vec<u32>> = vec![Vec::new(); features.len()];
    for &t in &near {
        let tri = mesh.triangles[t as usize];
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if fix[a as usize] != NONE {
                incident[fix[a as usize] as usize].push(t);
            }
            if !feat(a) && !feat(b) {
                sides.push((key(a, b), t));
            }
        }
    }
    sides.sort_unstable();
    let mut flipped = vec![false; mesh.triangles.len()];
    let p = |v: u32| mesh.positions[v as usize];
    let normal = |a: DVec3, b: DVec3, c: DVec3| (b - a).cross(c - a);
    let mut i = 0;
    while i < sides.len() {
        let mut j = i + 1;
        while j < sides.len() && sides[j].0 == sides[i].0 {
            j += 1;
        }
        let run = i..j;
        i = j;
        if run.len() != 2 {
            continue;
        }
        let ((u, w), t1) = sides[run.start];
        let t2 = sides[run.start + 1].1;
        let (t1, t2) = (t1 as usize, t2 as usize);
        if flipped[t1] || flipped[t2] {
            continue;
        }
        // t1 = (f, a, b) and t2 = (g, b, a), rotated so.
        let Some(r1) = rotate_to_edge(mesh.triangles[t1], u, w) else {
            continue;
        };
        let Some(r2) = rotate_to_edge(mesh.triangles[t2], u, w) else {
            continue;
        };
        let ([f, a, b], [g, b2, a2]) = (r1, r2);
        if b2 != b || a2 != a || !feat(f) || !feat(g) || f == g {
            continue;
        }
        // An edge f–g already there would be doubled.
        let (kf, kg) = (fix[f as usize] as usize, fix[g as usize] as usize);
        if incident[kf]
            .iter()
            .any(|&t| mesh.triangles[t as usize].contains(&g))
        {
            continue;
        }
        let n1 = normal(p(f), p(a), p(g));
        let n2 = normal(p(g), p(b), p(f));
        let na = mesh.normals[a as usize].as_dvec3();
        let nb = mesh.normals[b as usize].as_dvec3();
        if n1.dot(na) <= 0.0 || n2.dot(nb) <= 0.0 {
            continue;
        }
        // The new pair lies in the two cells: it may cross only triangles
        // at f or g.
        let new = [[f, a, g], [g, b, f]];
        let crosses = new.iter().any(|&tn| {
            let pn = tn.map(p);
            incident[kf]
                .iter()
                .chain(&incident[kg])
                .filter(|&&s| s as usize != t1 && s as usize != t2)
                .any(|&s| {
                    let ts = mesh.triangles[s as usize];
                    cross(tn, pn, ts, ts.map(p))
                })
        });
        if crosses {
            continue;
        }
        mesh.triangles[t1] = new[0];
        mesh.triangles[t2] = new[1];
        flipped[t1] = true;
        flipped[t2] = true;
        incident[kg].push(t1 as u32);
        incident[kf].push(t2 as u32);
    }
    // A feature vertex's normal: the area-weighted mean of its triangles'.
    let normals: Vec<glam::Vec3> = incident
        .par_iter()
        .map(|ts| {
            let mut ts = ts.clone();
            ts.sort_unstable();
            ts.dedup();
            ts.iter()
                .map(|&t| {
                    let [a, b, c] = mesh.triangles[t as usize].map(p);
                    normal(a, b, c)
                })
                .sum::<DVec3>()
                .normalize_or_zero()
                .as_vec3()
        })
        .collect();
    for (&f, n) in features.iter().zip(normals) {
        mesh.normals[f as usize] = n;
    }
}

/// The triangle's corners rotated so that the edge {u, w} comes second
/// and third, or `None` when it lacks that edge.
fn rotate_to_edge(t: [u32; 3], u: u32, w: u32) -> Option<[u32; 3]> {
    (0..3)
        .map(|k| [t[k], t[(k + 1) % 3], t[(k + 2) % 3]])
        .find(|r| (r[1] == u && r[2] == w) || (r[1] == w && r[2] == u))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigen_of_a_known_matrix() {
        // Rotate diag(3, 1, 0.5) and recover it.
        let r = DMat3::from_rotation_x(0.3) * DMat3::from_rotation_z(1.1);
        let m = r * DMat3::from_diagonal(DVec3::new(3.0, 1.0, 0.5)) * r.transpose();
        let (vals, vecs) = sym_eigen(m);
        let mut sorted = vals;
        sorted.sort_by(f64::total_cmp);
        for (got, want) in sorted.iter().zip([0.5, 1.0, 3.0]) {
            assert!((got - want).abs() < 1e-12, "{vals:?}");
        }
        for (k, val) in vals.iter().enumerate() {
            let v = vecs.col(k);
            assert!((m * v - v * *val).length() < 1e-12);
        }
    }

    #[test]
    fn a_box_edge_meets_at_the_crease() {
        // The edge x = y = 0.5 of the box x, y < 0.5 seen in a unit cell:
        // two vertices on each face, normals +x and +y.
        let pos = [
            DVec3::new(0.5, 0.0, 0.2),
            DVec3::new(0.5, 0.1, 0.9),
            DVec3::new(0.0, 0.5, 0.7),
            DVec3::new(0.2, 0.5, 0.1),
        ];
        let normal = [DVec3::X, DVec3::X, DVec3::Y, DVec3::Y];
        let f = |x: DVec3| {
            let d = (x.x - 0.5).max(x.y - 0.5);
            let g = if x.x > x.y { -DVec3::X } else { -DVec3::Y };
            (0.5 - d, g)
        };
        let room = Room::new(DVec3::ZERO, 1.0, [false; 3], [false; 3]);
        let x = feature_vertex(&pos, &normal, room, Some(0.5), f).expect("a feature vertex");
        assert!(
            (x.x - 0.5).abs() < 1e-12 && (x.y - 0.5).abs() < 1e-12,
            "{x}"
        );
        // Along the crease, the vertices' mean.
        assert!((x.z - 0.475).abs() < 1e-12, "{x}");
        // A smooth loop has none.
        let flat = [DVec3::Z; 4];
        assert_eq!(feature_vertex(&pos, &flat, room, Some(0.5), f), None);
    }
}

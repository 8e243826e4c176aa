//! Self-intersections: triangles that cross another triangle of the same
//! mesh, as MeshLab's "Select Self Intersecting Faces" counts them. A BVH
//! finds the candidates; two triangles that share an edge are neighbours,
//! not intersections.

use crate::{Mesh, MeshBvh};
use blobtree_field::Aabb;
use glam::DVec3;
use rayon::prelude::*;

impl Mesh {
    /// The number of triangles that cross another triangle of the mesh
    /// (sharing a vertex, a crossing away from it). Zero for an embedded
    /// surface.
    pub fn self_intersections(&self) -> usize {
        let bvh = MeshBvh::new(self);
        (0..self.triangles.len())
            .into_par_iter()
            .filter(|&t| self.crosses_another(&bvh, t))
            .count()
    }

    fn crosses_another(&self, bvh: &MeshBvh<'_>, t: usize) -> bool {
        let tri = self.triangles[t];
        let p = tri.map(|i| self.positions[i as usize]);
        let b = Aabb::from_points(p).expand(1e-9);
        if !b.fits_f32() {
            return false;
        }
        let mut found = false;
        bvh.triangles_in(&b, |s| {
            let s = s as usize;
            if !found && s != t {
                let other = self.triangles[s];
                found = cross(tri, p, other, other.map(|i| self.positions[i as usize]));
            }
        });
        found
    }
}

/// Whether triangle `other` (at `q`) crosses triangle `tri` (at `p`):
/// anywhere when they share no vertex, away from it when they share one;
/// triangles sharing an edge are neighbours.
pub(crate) fn cross(tri: [u32; 3], p: [DVec3; 3], other: [u32; 3], q: [DVec3; 3]) -> bool {
    let shared = tri.iter().filter(|v| other.contains(v)).count();
    if shared >= 2 {
        return false;
    }
    // Boxes apart: no crossing.
    let (plo, phi) = (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]));
    let (qlo, qhi) = (q[0].min(q[1]).min(q[2]), q[0].max(q[1]).max(q[2]));
    if plo.cmpgt(qhi).any() || qlo.cmpgt(phi).any() {
        return false;
    }
    match shared {
        0 => (0..3).any(|k| {
            segment_hits(p[k], p[(k + 1) % 3], q) || segment_hits(q[k], q[(k + 1) % 3], p)
        }),
        // Only the edges away from the shared vertex can cross.
        1 => {
            let away = |t: [u32; 3], x: [DVec3; 3]| {
                let k = (0..3).find(|&k| other.contains(&t[k]) && tri.contains(&t[k]));
                k.map(|k| (x[(k + 1) % 3], x[(k + 2) % 3]))
            };
            let (a, b) = away(tri, p).unwrap_or((p[1], p[2]));
            let (c, d) = away(other, q).unwrap_or((q[1], q[2]));
            segment_hits(a, b, q) || segment_hits(c, d, p)
        }
        _ => false,
    }
}

/// Whether the segment `a`–`b` passes through the triangle's interior
/// (Möller–Trumbore; touching at an end or an edge does not count).
fn segment_hits(a: DVec3, b: DVec3, t: [DVec3; 3]) -> bool {
    const EPS: f64 = 1e-9;
    let d = b - a;
    let e1 = t[1] - t[0];
    let e2 = t[2] - t[0];
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    let scale = e1.length() * e2.length() * d.length();
    if det.abs() <= 1e-12 * scale {
        return false;
    }
    let inv = 1.0 / det;
    let s = a - t[0];
    let u = s.dot(pv) * inv;
    if u <= EPS || u >= 1.0 - EPS {
        return false;
    }
    let qv = s.cross(e1);
    let v = d.dot(qv) * inv;
    if v <= EPS || u + v >= 1.0 - EPS {
        return false;
    }
    let w = e2.dot(qv) * inv;
    w > EPS && w < 1.0 - EPS
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mesh(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Mesh {
        Mesh {
            normals: vec![glam::Vec3::ZERO; positions.len()],
            positions,
            triangles,
            ..Mesh::default()
        }
    }

    #[test]
    fn crossing_triangles_are_counted() {
        let m = mesh(
            vec![
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(2.0, 0.0, 0.0),
                DVec3::new(0.0, 2.0, 0.0),
                // Pierces the first through its interior.
                DVec3::new(0.5, 0.5, -1.0),
                DVec3::new(0.5, 0.5, 1.0),
                DVec3::new(3.0, 3.0, 0.5),
                // Far away.
                DVec3::new(10.0, 0.0, 0.0),
                DVec3::new(11.0, 0.0, 0.0),
                DVec3::new(10.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2], [3, 4, 5], [6, 7, 8]],
        );
        assert_eq!(m.self_intersections(), 2);
    }

    #[test]
    fn neighbours_do_not_count_but_a_fold_through_a_vertex_does() {
        // Two triangles sharing an edge, folded: neighbours.
        let p = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.2, 0.2, 1.0),
            // Shares vertex 0 and crosses the first triangle's interior.
            DVec3::new(0.6, 0.1, -0.5),
            DVec3::new(0.1, 0.6, 0.5),
        ];
        let m = mesh(p.clone(), vec![[0, 1, 2], [1, 0, 3]]);
        assert_eq!(m.self_intersections(), 0);
        let m = mesh(p, vec![[0, 1, 2], [0, 4, 5]]);
        assert_eq!(m.self_intersections(), 2);
    }
}

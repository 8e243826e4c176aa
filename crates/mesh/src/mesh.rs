//! An indexed triangle mesh and its topology report.

use glam::DVec3;

/// An indexed triangle mesh. Triangles wind counter-clockwise seen from
/// outside; normals point outward.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Unit outward normals, one per vertex.
    pub normals: Vec<DVec3>,
    /// Linear RGB colours, one per vertex (may be empty).
    pub colors: Vec<[f32; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

/// Counts and measures of a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Topology {
    /// Vertices.
    pub vertices: usize,
    /// Triangles.
    pub triangles: usize,
    /// Undirected edges.
    pub edges: usize,
    /// Edges used by one triangle only.
    pub boundary_edges: usize,
    /// Edges used by more than two triangles, or twice in the same direction.
    pub non_manifold_edges: usize,
    /// Connected components (by shared vertices).
    pub components: usize,
    /// V − E + F.
    pub euler: i64,
    /// Signed volume (positive for outward winding).
    pub volume: f64,
    /// Surface area.
    pub area: f64,
    /// Triangles of zero area.
    pub degenerate_triangles: usize,
}

impl Topology {
    /// Closed, manifold and consistently oriented.
    pub fn is_closed_manifold(&self) -> bool {
        self.boundary_edges == 0 && self.non_manifold_edges == 0
    }
}

impl Mesh {
    /// The topology report.
    pub fn topology(&self) -> Topology {
        use rayon::prelude::*;
        let mut volume = 0.0;
        let mut area = 0.0;
        let mut degenerate = 0;
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            volume += a.dot(b.cross(c)) / 6.0;
            let ar = 0.5 * (b - a).cross(c - a).length();
            area += ar;
            degenerate += usize::from(ar == 0.0);
        }
        // Undirected edge keys (min << 33 | max << 1 | reversed), sorted
        // once: each edge's directed uses are then one run, so counts need
        // no lookups.
        let mut keyed: Vec<u64> = Vec::with_capacity(3 * self.triangles.len());
        keyed.extend(self.triangles.iter().flat_map(|t| {
            (0..3).map(move |k| {
                let (a, b) = (u64::from(t[k]), u64::from(t[(k + 1) % 3]));
                (a.min(b) << 33) | (a.max(b) << 1) | u64::from(a > b)
            })
        }));
        keyed.par_sort_unstable();
        let mut edges = 0;
        let mut boundary = 0;
        let mut non_manifold = 0;
        let mut k = 0;
        while k < keyed.len() {
            let e = keyed[k] >> 1;
            let (mut fwd, mut rev) = (0usize, 0usize);
            while k < keyed.len() && keyed[k] >> 1 == e {
                if keyed[k] & 1 == 0 {
                    fwd += 1
                } else {
                    rev += 1
                }
                k += 1;
            }
            edges += 1;
            // A directed edge used twice is non-manifold; one used once
            // without its reverse is a boundary.
            non_manifold += usize::from(fwd > 1) + usize::from(rev > 1);
            boundary += usize::from(fwd == 1 && rev == 0) + usize::from(rev == 1 && fwd == 0);
        }
        // Components by union-find over triangle vertices.
        let mut parent: Vec<u32> = (0..self.positions.len() as u32).collect();
        fn find(p: &mut [u32], mut x: u32) -> u32 {
            while p[x as usize] != x {
                p[x as usize] = p[p[x as usize] as usize];
                x = p[x as usize];
            }
            x
        }
        for t in &self.triangles {
            let r0 = find(&mut parent, t[0]);
            for &v in &t[1..] {
                let r = find(&mut parent, v);
                if r != r0 {
                    parent[r as usize] = r0;
                }
            }
        }
        let mut used = vec![false; self.positions.len()];
        for t in &self.triangles {
            for &v in t {
                used[v as usize] = true;
            }
        }
        let mut roots = std::collections::HashSet::new();
        for v in 0..self.positions.len() as u32 {
            if used[v as usize] {
                roots.insert(find(&mut parent, v));
            }
        }
        let vertices = used.iter().filter(|u| **u).count();
        Topology {
            vertices,
            triangles: self.triangles.len(),
            edges,
            boundary_edges: boundary,
            non_manifold_edges: non_manifold,
            components: roots.len(),
            euler: vertices as i64 - edges as i64 + self.triangles.len() as i64,
            volume,
            area,
            degenerate_triangles: degenerate,
        }
    }

    /// Bounds of the vertex positions.
    pub fn bounds(&self) -> blobtree_field::Aabb {
        blobtree_field::Aabb::from_points(self.positions.iter().copied())
    }
}

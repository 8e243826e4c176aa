//! An indexed triangle mesh and its topology report.

use glam::DVec3;

/// An indexed triangle mesh. Triangles wind counter-clockwise seen from
/// outside; normals point outward.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Unit outward normals, one per vertex, in f32: the precision every
    /// export writes, at half the memory.
    pub normals: Vec<glam::Vec3>,
    /// Linear RGB colours, one per vertex (may be empty).
    pub colors: Vec<[f32; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// The grid the polygonizer sampled (none for a mesh read from a file):
    /// the cell size and domain that [`Mesh::check_against`] measures on.
    pub grid: Option<blobtree_field::Grid>,
    /// The materials its triangles use (none: the vertex colours alone).
    pub materials: Vec<MeshMaterial>,
    /// Each triangle's index into `materials`, in runs: triangles of one
    /// material are contiguous, in material order ([`Mesh::assign_materials`]
    /// keeps it so). Empty when there are no materials, or one (which every
    /// triangle then has).
    pub triangle_materials: Vec<u32>,
}

/// A surface material as mesh files carry it: glTF's metallic-roughness
/// model, an OBJ .mtl entry.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshMaterial {
    /// The scene's name for it.
    pub name: String,
    /// Linear RGB base colour.
    pub color: [f32; 3],
    /// 0 (dielectric) to 1 (metal).
    pub metallic: f32,
    /// 0 (mirror) to 1 (matte).
    pub roughness: f32,
}

impl Mesh {
    /// Gives each triangle the material `of(corners)` picks (an index into
    /// `materials`), and reorders the triangles so that each material's are
    /// contiguous (stable: the order within a material is kept). An OBJ
    /// then holds a `usemtl` group per material over its one vertex list;
    /// a glTF keeps one primitive (so that it stays closed in importers
    /// that split vertices per primitive) with the colours in COLOR_0.
    pub fn assign_materials(
        &mut self,
        materials: Vec<MeshMaterial>,
        of: impl Fn([DVec3; 3]) -> u32,
    ) {
        if materials.len() <= 1 {
            // One material (or none): every triangle has it, in the order
            // they are; nothing to look up, sort or store.
            self.triangle_materials = Vec::new();
            self.materials = materials;
            return;
        }
        let n = materials.len() as u32;
        let mut tagged: Vec<(u32, [u32; 3])> = self
            .triangles
            .iter()
            .map(|t| (of(t.map(|i| self.positions[i as usize])).min(n - 1), *t))
            .collect();
        tagged.sort_by_key(|(m, _)| *m);
        self.triangles = tagged.iter().map(|(_, t)| *t).collect();
        self.triangle_materials = tagged.iter().map(|(m, _)| *m).collect();
        self.materials = materials;
    }

    /// The runs of [`Mesh::triangle_materials`]: (material, first triangle,
    /// one past the last); one run of no material when there are none.
    pub fn material_runs(&self) -> Vec<(Option<u32>, usize, usize)> {
        if self.materials.len() == 1 && self.triangle_materials.is_empty() {
            return vec![(Some(0), 0, self.triangles.len())];
        }
        if self.materials.is_empty() || self.triangle_materials.len() != self.triangles.len() {
            return vec![(None, 0, self.triangles.len())];
        }
        let mut runs: Vec<(Option<u32>, usize, usize)> = Vec::new();
        for (i, &m) in self.triangle_materials.iter().enumerate() {
            match runs.last_mut() {
                Some((Some(k), _, end)) if *k == m => *end = i + 1,
                _ => runs.push((Some(m), i, i + 1)),
            }
        }
        runs
    }
}

impl Mesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }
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
        // Three independent passes, side by side.
        let ((volume, area, degenerate), ((edges, boundary, non_manifold), (vertices, roots))) =
            rayon::join(
                || self.measures(),
                || rayon::join(|| self.edge_counts(), || self.vertex_components()),
            );
        Topology {
            vertices,
            triangles: self.triangles.len(),
            edges,
            boundary_edges: boundary,
            non_manifold_edges: non_manifold,
            components: roots,
            euler: vertices as i64 - edges as i64 + self.triangles.len() as i64,
            volume,
            area,
            degenerate_triangles: degenerate,
        }
    }

    /// Signed volume, area and zero-area triangles.
    fn measures(&self) -> (f64, f64, usize) {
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
        (volume, area, degenerate)
    }

    /// Edges, boundary edges and non-manifold edges.
    fn edge_counts(&self) -> (usize, usize, usize) {
        // Directed edge uses bucketed by their lower vertex (a counting
        // sort): each bucket holds `higher << 1 | reversed` and is tiny, so
        // sorting it makes each edge's uses one run without a global sort.
        let nv = self.positions.len();
        let mut start = vec![0usize; nv + 1];
        for t in &self.triangles {
            for k in 0..3 {
                start[t[k].min(t[(k + 1) % 3]) as usize + 1] += 1;
            }
        }
        for v in 0..nv {
            start[v + 1] += start[v];
        }
        // `higher << 1 | reversed` fits in u32 below 2^31 vertices.
        let (edges, boundary, non_manifold) = if nv < 1 << 31 {
            count_edges::<u32>(&self.triangles, &start)
        } else {
            count_edges::<u64>(&self.triangles, &start)
        };
        (edges, boundary, non_manifold)
    }

    /// Used vertices and connected components.
    fn vertex_components(&self) -> (usize, usize) {
        let nv = self.positions.len();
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
        let roots = (0..nv)
            .filter(|&v| used[v] && parent[v] == v as u32)
            .count();
        (used.iter().filter(|u| **u).count(), roots)
    }

    /// Bounds of the vertex positions.
    pub fn bounds(&self) -> blobtree_field::Aabb {
        blobtree_field::Aabb::from_points(self.positions.iter().copied())
    }
}

/// Edges, boundary edges and non-manifold edges, from the directed edge
/// uses bucketed by lower vertex (`start` is the buckets' prefix sum).
fn count_edges<T>(triangles: &[[u32; 3]], start: &[usize]) -> (usize, usize, usize)
where
    T: Copy
        + Ord
        + Default
        + From<u32>
        + std::ops::Shl<u32, Output = T>
        + std::ops::BitOr<Output = T>,
{
    let mut fill = start.to_vec();
    let mut uses = vec![T::default(); 3 * triangles.len()];
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let slot = &mut fill[a.min(b) as usize];
            uses[*slot] = (T::from(a.max(b)) << 1) | T::from(u32::from(a > b));
            *slot += 1;
        }
    }
    drop(fill);
    let (mut edges, mut boundary, mut non_manifold) = (0, 0, 0);
    let one = T::from(1);
    for w in start.windows(2) {
        let bucket = &mut uses[w[0]..w[1]];
        // Buckets hold a handful of uses: an insertion sort, in place.
        for i in 1..bucket.len() {
            let x = bucket[i];
            let mut j = i;
            while j > 0 && bucket[j - 1] > x {
                bucket[j] = bucket[j - 1];
                j -= 1;
            }
            bucket[j] = x;
        }
        // A closed manifold's bucket is pairs `(x, x | 1)`: each edge once
        // each way. Checked first, without branching per use.
        let paired = bucket.len() % 2 == 0
            && bucket
                .chunks_exact(2)
                .fold(true, |ok, p| ok & (p[0] | one == p[1]) & (p[0] != p[1]));
        if paired {
            edges += bucket.len() / 2;
            continue;
        }
        // Uses of one edge are adjacent: `x` and `x | 1` (forward, reversed).
        let mut k = 0;
        while k < bucket.len() {
            let fwd_key = bucket[k] | one;
            let (mut fwd, mut rev) = (0usize, 0usize);
            while k < bucket.len() && (bucket[k] | one) == fwd_key {
                if bucket[k] == fwd_key {
                    rev += 1
                } else {
                    fwd += 1
                }
                k += 1;
            }
            edges += 1;
            // A directed edge used twice is non-manifold; one used once
            // without its reverse is a boundary.
            non_manifold += usize::from(fwd > 1) + usize::from(rev > 1);
            boundary += usize::from(fwd == 1 && rev == 0) + usize::from(rev == 1 && fwd == 0);
        }
    }
    (edges, boundary, non_manifold)
}

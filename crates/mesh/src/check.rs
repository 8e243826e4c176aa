//! The mesh against the traced surface: an obvhs BVH over the triangles,
//! the same rays cast at both, and the deviation measured along the
//! surface normal in units of the cell size. The reference surface is any
//! [`RaySurface`] (the tracer implements it), so this crate does not depend
//! on the tracer.

use crate::{Mesh, MeshError, Topology};
use blobtree_field::{Aabb, Grid, Ray, RaySurface};
use glam::DVec3;
use obvhs::bvh2::{builder::build_bvh2, Bvh2};
use rayon::prelude::*;

/// What the comparison found.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckReport {
    /// Rays cast.
    pub rays: usize,
    /// Rays that hit both the mesh and the surface.
    pub compared: usize,
    /// Rays that hit the surface but not the mesh.
    pub missed: usize,
    /// Rays that hit the mesh but not the surface.
    pub extra: usize,
    /// Rays whose mesh and surface hits are more than [`SHEET_CELLS`]
    /// apart along the normal: at a silhouette the two met different
    /// sheets of the surface. Counted with the silhouette disagreements,
    /// not in the deviations.
    pub other_sheet: usize,
    /// Rays that met the surface at a grazing angle (|d·n| below
    /// [`GRAZING_COS`]), where the offset along the normal is not a
    /// measure of the mesh's error; left out of the deviations.
    pub grazing: usize,
    /// The largest deviation among the grazing rays, in cells.
    pub grazing_max: f64,
    /// Mean |Δt · (d·n)| in cells, over the rays neither grazing nor on
    /// another sheet.
    pub mean: f64,
    /// RMS of the same.
    pub rms: f64,
    /// Largest of the same.
    pub max: f64,
    /// The mesh's topology.
    pub topology: Topology,
    /// Triangles crossing another triangle ([`Mesh::self_intersections`]).
    pub self_intersections: usize,
}

impl CheckReport {
    /// Fraction of rays where mesh and surface disagree on hitting.
    pub fn silhouette_fraction(&self) -> f64 {
        (self.missed + self.extra + self.other_sheet) as f64 / self.rays.max(1) as f64
    }
}

/// Deviations beyond this many cells mean the hits are on different sheets.
pub const SHEET_CELLS: f64 = 1.0;

/// Rays meeting the surface with |d·n| below this are grazing.
pub const GRAZING_COS: f64 = 0.1;

/// A BVH over a mesh's triangles for ray queries.
pub struct MeshBvh<'a> {
    mesh: &'a Mesh,
    pub(crate) bvh: Bvh2,
}

impl<'a> MeshBvh<'a> {
    /// Builds the BVH.
    pub fn new(mesh: &'a Mesh) -> Self {
        // Triangles too far out for f32 boxes (a damaged file) are left
        // out: rays then miss them, and the check says so.
        let (boxes, ids): (Vec<_>, Vec<u32>) = mesh
            .triangles
            .iter()
            .enumerate()
            .filter_map(|(k, t)| {
                let b = Aabb::from_points(t.map(|i| mesh.positions[i as usize])).expand(1e-9);
                b.fits_f32().then(|| (b.to_f32_outward(), k as u32))
            })
            .unzip();
        let mut d = std::time::Duration::ZERO;
        let mut bvh = build_bvh2(&boxes, obvhs::BvhBuildParams::fast_build(), &mut d);
        for p in bvh.primitive_indices.iter_mut() {
            *p = ids[*p as usize];
        }
        MeshBvh { mesh, bvh }
    }

    /// The nearest hit `t > 0` of the ray (f64 Möller–Trumbore per triangle).
    pub fn first_hit(&self, ray: &Ray) -> Option<f64> {
        self.first_hit_triangle(ray).map(|(t, _)| t)
    }

    /// The nearest hit `t > 0` of the ray and the index of the triangle hit.
    pub fn first_hit_triangle(&self, ray: &Ray) -> Option<(f64, u32)> {
        let (origin, dir) = (ray.origin, ray.dir);
        if self.bvh.primitive_indices.is_empty() {
            return None;
        }
        let mut best = (f64::INFINITY, 0);
        let ray = obvhs::ray::Ray::new_inf(origin.as_vec3a(), dir.as_vec3a());
        let mut hit = obvhs::ray::RayHit::none();
        self.bvh.ray_traverse(ray, &mut hit, |_, id| {
            let k = self.bvh.primitive_indices[id];
            let [a, b, c] =
                self.mesh.triangles[k as usize].map(|i| self.mesh.positions[i as usize]);
            match intersect(origin, dir, a, b, c) {
                Some(t) if t < best.0 => {
                    best = (t, k);
                    // Round up so that the traversal never culls a nearer one.
                    (t as f32).next_up()
                }
                _ => f32::INFINITY,
            }
        });
        best.0.is_finite().then_some(best)
    }
}

fn intersect(o: DVec3, d: DVec3, a: DVec3, b: DVec3, c: DVec3) -> Option<f64> {
    let e1 = b - a;
    let e2 = c - a;
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > 0.0).then_some(t)
}

impl Mesh {
    /// Checks the mesh against `surface` along `rays` on the grid it was
    /// made on (recorded by the polygonizer; see [`check`]). The surface
    /// is any ray oracle: the tracer (`blobtree_trace::Tracer`) in the CLI
    /// and tests, or, as here, an exact sphere.
    ///
    /// ```
    /// use blobtree_field::glam::DVec3;
    /// use blobtree_field::{BlobTree, Field, Hit, Node, Primitive, Ray, RaySurface};
    /// use blobtree_mesh::{polygonize_with, random_rays, MeshSettings};
    ///
    /// /// The ball of radius `r` at the origin, intersected exactly.
    /// struct Ball(f64);
    /// impl RaySurface for Ball {
    ///     fn first_inside(&self, ray: &Ray, t0: f64, t1: f64) -> Option<Hit> {
    ///         let (o, d) = (ray.origin, ray.dir);
    ///         let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - self.0 * self.0);
    ///         let disc = b * b - a * c;
    ///         if disc < 0.0 {
    ///             return None;
    ///         }
    ///         let (enter, exit) = ((-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a);
    ///         if exit < t0 || enter > t1 {
    ///             return None;
    ///         }
    ///         let t = enter.max(t0);
    ///         let normal = if enter < t0 { DVec3::ZERO } else { ray.at(t).normalize() };
    ///         Some(Hit { t, normal })
    ///     }
    /// }
    ///
    /// let tree = BlobTree { root: Node::Primitive(Primitive::point(DVec3::ZERO, 2.0)), iso: 0.5 };
    /// let field = Field::compile(&tree)?;
    /// let mesh = polygonize_with(&field, &MeshSettings { resolution: 64, ..Default::default() })?;
    /// let rays = random_rays(&field.support(), 2000, 7);
    /// let report = mesh.check_against(&Ball(2.0 * (1.0 - 0.5f64.sqrt()).sqrt()), &rays)?;
    /// // Deviations are in cells of the grid the mesh was made on.
    /// assert!(report.rms < 0.05 && report.max < 0.5, "{report:?}");
    /// assert!(report.topology.is_closed_manifold());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn check_against(
        &self,
        surface: &(dyn RaySurface + Sync),
        rays: &[Ray],
    ) -> Result<CheckReport, MeshError> {
        let grid = self.grid.ok_or_else(|| {
            MeshError::Settings(
                "the mesh records no grid (it was read from a file): use `check` with the grid it was made on".into(),
            )
        })?;
        Ok(check(self, rays, surface, &grid))
    }
}

/// Casts `rays` at the mesh and at `surface`; deviations are in units of
/// the grid's cell. The mesh is the surface inside its grid, closed where
/// the grid cuts it, so the reference is the surface clipped the same way:
/// a ray that enters the grid's box inside the solid meets its cap there.
pub fn check(
    mesh: &Mesh,
    rays: &[Ray],
    surface: &(dyn RaySurface + Sync),
    grid: &Grid,
) -> CheckReport {
    let cell = grid.step.max_element();
    let domain = Aabb::new(
        grid.origin,
        grid.point(grid.dims.x - 1, grid.dims.y - 1, grid.dims.z - 1),
    );
    let reference = |ray: &Ray| -> Option<(f64, DVec3)> {
        let (t0, t1) = domain.clip_ray(ray, 0.0, f64::INFINITY)?;
        let h = surface.first_inside(ray, t0, t1)?;
        let n = if h.t <= t0 || h.normal == DVec3::ZERO {
            -ray.dir.normalize()
        } else {
            h.normal
        };
        Some((h.t, n))
    };
    let bvh = MeshBvh::new(mesh);
    // (mesh hit, surface hit, direction) per ray.
    type Pair = (Option<f64>, Option<(f64, DVec3)>, DVec3);
    let results: Vec<Pair> = rays
        .par_iter()
        .map(|r| (bvh.first_hit(r), reference(r), r.dir))
        .collect();
    let (mut missed, mut extra, mut other_sheet, mut grazing) = (0, 0, 0, 0);
    let mut grazing_max: f64 = 0.0;
    let mut devs = Vec::new();
    for (m, s, d) in results {
        match (m, s) {
            (Some(tm), Some((ts, n))) => {
                let dev = ((tm - ts) * d.normalize().dot(n)).abs() / cell;
                let cos = d.normalize().dot(n).abs();
                if dev > SHEET_CELLS {
                    other_sheet += 1;
                } else if cos < GRAZING_COS {
                    grazing += 1;
                    grazing_max = grazing_max.max(dev);
                } else {
                    devs.push(dev);
                }
            }
            (None, Some(_)) => missed += 1,
            (Some(_), None) => extra += 1,
            (None, None) => {}
        }
    }
    let n = devs.len().max(1) as f64;
    CheckReport {
        rays: rays.len(),
        compared: devs.len(),
        missed,
        extra,
        other_sheet,
        grazing,
        grazing_max,
        mean: devs.iter().sum::<f64>() / n,
        rms: (devs.iter().map(|x| x * x).sum::<f64>() / n).sqrt(),
        max: devs.iter().copied().fold(0.0, f64::max),
        topology: mesh.topology(),
        self_intersections: mesh.self_intersections(),
    }
}

/// Deterministic rays through a box: from points on a sphere around it to
/// points inside it (SplitMix64 from a fixed seed).
pub fn random_rays(b: &Aabb, n: usize, seed: u64) -> Vec<Ray> {
    let mut s = seed;
    let mut next = move || {
        s = s.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let c = b.center();
    let r = b.half_diagonal() * 1.5;
    (0..n)
        .map(|_| {
            let dir = loop {
                let v = DVec3::new(next(), next(), next()) * 2.0 - 1.0;
                if v.length_squared() > 0.01 && v.length_squared() <= 1.0 {
                    break v.normalize();
                }
            };
            let o = c + dir * r;
            let target = b.min + DVec3::new(next(), next(), next()) * b.size();
            Ray::new(o, (target - o).normalize())
        })
        .collect()
}

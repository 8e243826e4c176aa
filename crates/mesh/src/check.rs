//! The mesh against the traced surface: field's BVH over the triangles,
//! the same rays cast at both, and the deviation measured along the
//! surface normal in units of the cell size. The reference surface is any
//! [`RaySurface`] (the tracer implements it), so this crate does not depend
//! on the tracer.

use crate::{Mesh, MeshError, Topology};
use blobtree_field::{Aabb, Bvh, Grid, Hit, Ray, RaySurface};
use glam::DVec3;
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

/// A BVH over a mesh's triangles for ray queries. It borrows the mesh
/// ([`MeshBvh::new`]) or owns it ([`MeshBvh::owning`], for a caller that
/// keeps it across many queries, such as the live preview).
pub struct MeshBvh<'a> {
    mesh: std::borrow::Cow<'a, Mesh>,
    bvh: Bvh,
    /// The triangle of each BVH item, where some were left out (else the
    /// item is the triangle).
    ids: Option<Vec<u32>>,
}

impl MeshBvh<'static> {
    /// Builds the BVH over a mesh it keeps.
    pub fn owning(mesh: Mesh) -> Self {
        let (bvh, ids) = Self::build(&mesh);
        MeshBvh {
            mesh: std::borrow::Cow::Owned(mesh),
            bvh,
            ids,
        }
    }
}

impl<'a> MeshBvh<'a> {
    /// Builds the BVH.
    pub fn new(mesh: &'a Mesh) -> Self {
        let (bvh, ids) = Self::build(mesh);
        MeshBvh {
            bvh,
            ids,
            mesh: std::borrow::Cow::Borrowed(mesh),
        }
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    fn build(mesh: &Mesh) -> (Bvh, Option<Vec<u32>>) {
        // Triangles too far out for f32 boxes (a damaged file) are left
        // out: rays then miss them, and the check says so.
        let (boxes, ids): (Vec<Aabb>, Vec<u32>) = mesh
            .triangles
            .iter()
            .enumerate()
            .filter_map(|(k, t)| {
                let b = Aabb::from_points(t.map(|i| mesh.positions[i as usize])).expand(1e-9);
                b.fits_f32().then_some((b, k as u32))
            })
            .unzip();
        let all = ids.len() == mesh.triangles.len();
        (Bvh::build(&boxes), (!all).then_some(ids))
    }

    /// The triangle of BVH item `i`.
    #[inline]
    fn triangle(&self, i: u32) -> u32 {
        self.ids.as_ref().map_or(i, |ids| ids[i as usize])
    }

    /// Calls `visit` with every triangle whose box may meet `region`.
    pub(crate) fn triangles_in(&self, region: &Aabb, mut visit: impl FnMut(u32)) {
        self.bvh.query(region, |item| visit(self.triangle(item)));
    }

    /// The nearest hit `t > 0` of the ray (f64 Möller–Trumbore per triangle).
    pub fn first_hit(&self, ray: &Ray) -> Option<f64> {
        self.first_hit_triangle(ray).map(|(t, _)| t)
    }

    /// The nearest hit `t > 0` of the ray and the index of the triangle hit.
    pub fn first_hit_triangle(&self, ray: &Ray) -> Option<(f64, u32)> {
        let (origin, dir) = (ray.origin, ray.dir);
        self.bvh
            .first(ray, 0.0, f64::INFINITY, |item, _| {
                let k = self.triangle(item);
                let [a, b, c] =
                    self.mesh.triangles[k as usize].map(|i| self.mesh.positions[i as usize]);
                intersect(origin, dir, a, b, c)
            })
            .map(|(t, item)| (t, self.triangle(item)))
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

/// What one ray finds at the mesh and at the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RayCheck {
    /// Neither is hit.
    Neither,
    /// The surface is hit and the mesh is not.
    Missed,
    /// The mesh is hit and the surface is not.
    Extra,
    /// Both are hit, more than [`SHEET_CELLS`] apart along the normal.
    OtherSheet(f64),
    /// Both are hit at a grazing angle; the offset in cells.
    Grazing(f64),
    /// Both are hit; the offset along the surface normal in cells.
    Compared(f64),
}

/// Compares a mesh with the surface ray by ray, as [`check`] does: on the
/// grid the mesh was made on, the surface clipped to the grid's box.
pub struct RayChecker<'a> {
    bvh: MeshBvh<'a>,
    domain: Aabb,
    cell: f64,
}

impl<'a> RayChecker<'a> {
    /// A checker for `bvh`'s mesh made on `grid`.
    pub fn new(bvh: MeshBvh<'a>, grid: &Grid) -> Self {
        RayChecker {
            bvh,
            domain: Aabb::new(
                grid.origin,
                grid.point(grid.dims.x - 1, grid.dims.y - 1, grid.dims.z - 1),
            ),
            cell: grid.step.max_element(),
        }
    }

    /// The mesh and its BVH.
    pub fn bvh(&self) -> &MeshBvh<'a> {
        &self.bvh
    }

    /// The mesh against `surface` along `ray`; with the surface's hit.
    pub fn ray(&self, ray: &Ray, surface: &(dyn RaySurface + Sync)) -> (RayCheck, Option<Hit>) {
        let reference = self
            .domain
            .clip_ray(ray, 0.0, f64::INFINITY)
            .and_then(|(t0, t1)| {
                let mut h = surface.first_inside(ray, t0, t1)?;
                // A ray that enters the grid's box inside the solid meets
                // the mesh's cap there.
                if h.t <= t0 || h.normal == DVec3::ZERO {
                    h.normal = -ray.dir.normalize();
                }
                Some(h)
            });
        let c = match (self.bvh.first_hit(ray), reference) {
            (Some(tm), Some(h)) => {
                let cos = ray.dir.normalize().dot(h.normal);
                let dev = ((tm - h.t) * cos).abs() / self.cell;
                if dev > SHEET_CELLS {
                    RayCheck::OtherSheet(dev)
                } else if cos.abs() < GRAZING_COS {
                    RayCheck::Grazing(dev)
                } else {
                    RayCheck::Compared(dev)
                }
            }
            (None, Some(_)) => RayCheck::Missed,
            (Some(_), None) => RayCheck::Extra,
            (None, None) => RayCheck::Neither,
        };
        (c, reference)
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
    let checker = RayChecker::new(MeshBvh::new(mesh), grid);
    let results: Vec<RayCheck> = rays.par_iter().map(|r| checker.ray(r, surface).0).collect();
    let (mut missed, mut extra, mut other_sheet, mut grazing) = (0, 0, 0, 0);
    let mut grazing_max: f64 = 0.0;
    let mut devs = Vec::new();
    for r in results {
        match r {
            RayCheck::OtherSheet(_) => other_sheet += 1,
            RayCheck::Grazing(dev) => {
                grazing += 1;
                grazing_max = grazing_max.max(dev);
            }
            RayCheck::Compared(dev) => devs.push(dev),
            RayCheck::Missed => missed += 1,
            RayCheck::Extra => extra += 1,
            RayCheck::Neither => {}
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

//! Sparse marching cubes: the grid is cut into blocks, a block whose field
//! bound cannot straddle iso is skipped, and the others are sampled through
//! the field crate's block evaluator ([`Field::block`]). Vertices sit on the true surface (refined
//! along each crossed edge), one per grid edge, shared by its triangles.
//! Grid points on the domain's faces count as outside, so shapes cut by
//! the domain are closed there. Blocks run in parallel and merge in order:
//! the mesh is the same for any thread count.
//!
//! `settings` holds what may be asked and the estimate, `block` one block's
//! sampling, crossings, vertices and cells, `refine` vertex placement,
//! `sharp` the feature vertices and crease flips, and `merge` the join.

mod block;
mod merge;
mod refine;
mod settings;
mod sharp;

pub use settings::{
    available_memory, check_memory, estimate, Estimate, MeshError, MeshSettings, MAX_RESOLUTION,
};

use crate::cases::{case, joined_faces, Case, CORNERS, EDGES};
use crate::Mesh;
use blobtree_field::{Aabb, Field, Grid};
use block::{block, Scratch};
use glam::{DVec3, UVec3};
use merge::{merge, BlockOut};
use rayon::prelude::*;
use settings::check_settings;
use std::collections::HashMap;

/// Cells per block side.
const BLOCK: u32 = 16;

/// Per-vertex colour, from the caller (materials live above this crate).
pub type Colorer<'a> = &'a (dyn Fn(DVec3) -> [f32; 3] + Sync);

/// How vertices are made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extraction {
    /// Plain marching cubes: one vertex per crossed edge.
    MarchingCubes,
    /// Marching cubes plus a feature vertex in each cell a crease or a
    /// corner crosses, and crease edges flipped onto the feature
    /// (extended marching cubes): sharp edges stay sharp, and the mesh
    /// stays closed and 2-manifold.
    Sharp,
}

impl Extraction {
    /// Sharp where the field has creases (CSG of several children, analytic
    /// shapes, clip boxes), plain marching cubes elsewhere.
    pub fn auto(field: &Field) -> Extraction {
        if field.has_creases() {
            Extraction::Sharp
        } else {
            Extraction::MarchingCubes
        }
    }
}

/// Meshes `F = iso` inside `bounds` with `resolution` samples along the
/// longest side, coloured by `color` when given, with the extraction
/// [`Extraction::auto`] picks. `progress(done, total)` counts blocks.
/// [`polygonize_with`] is the short form, [`polygonize_as`] names the
/// extraction.
pub fn polygonize(
    field: &Field,
    bounds: &Aabb,
    resolution: u32,
    color: Option<Colorer<'_>>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Mesh, MeshError> {
    polygonize_as(
        field,
        bounds,
        resolution,
        Extraction::auto(field),
        color,
        progress,
    )
}

/// [`polygonize`] with the extraction given.
pub fn polygonize_as(
    field: &Field,
    bounds: &Aabb,
    resolution: u32,
    extraction: Extraction,
    color: Option<Colorer<'_>>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Mesh, MeshError> {
    check_settings(bounds, resolution)?;
    let sharp = extraction == Extraction::Sharp;
    let grid = Grid::covering(bounds, resolution);
    let cells = grid.dims - UVec3::ONE;
    let nb = UVec3::new(
        cells.x.div_ceil(BLOCK),
        cells.y.div_ceil(BLOCK),
        cells.z.div_ceil(BLOCK),
    );
    let total = (nb.x * nb.y * nb.z) as usize;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let blocks: Vec<BlockOut> = (0..total)
        .into_par_iter()
        .map_init(Scratch::default, |scratch, b| {
            let b = b as u32;
            let bi = UVec3::new(b % nb.x, (b / nb.x) % nb.y, b / (nb.x * nb.y));
            let lo = bi * BLOCK;
            let hi = (lo + UVec3::splat(BLOCK)).min(cells);
            let out = block(field, &grid, lo, hi, sharp, scratch);
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(n, total);
            out
        })
        .collect();
    let (mut mesh, features) = merge(blocks);
    sharp::flip_creases(&mut mesh, &features);
    if let Some(c) = color {
        mesh.colors = mesh.positions.par_iter().map(|p| c(*p)).collect();
    }
    Ok(Mesh {
        grid: Some(grid),
        ..mesh
    })
}

/// Meshes `F = iso` with `settings`: inside their bounds (the field's
/// support when they give none), with their extraction (else
/// [`Extraction::auto`]'s), simplified when they say so, uncoloured,
/// without progress reports.
///
/// ```
/// use blobtree_field::glam::DVec3;
/// use blobtree_field::{BlobTree, Field, Node, Primitive};
/// use blobtree_mesh::{polygonize_with, MeshSettings};
///
/// let ball = |x: f64| Node::Primitive(Primitive::point(DVec3::new(x, 0.0, 0.0), 1.5));
/// let tree = BlobTree { root: Node::Blend { children: vec![ball(-0.8), ball(0.8)] }, iso: 0.5 };
/// let field = Field::compile(&tree)?;
/// let mesh = polygonize_with(&field, &MeshSettings { resolution: 48, ..Default::default() })?;
/// // Two blended balls: one closed, 2-manifold sheet of genus 0.
/// let t = mesh.topology();
/// assert!(t.is_closed_manifold());
/// assert_eq!((t.components, t.euler), (1, 2));
/// // Every vertex lies on F = iso (refined on the true field).
/// assert!(mesh.positions.iter().all(|&p| (field.value(p) - 0.5).abs() < 1e-6));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn polygonize_with(field: &Field, settings: &MeshSettings) -> Result<Mesh, MeshError> {
    settings::check_simplify(settings.simplify)?;
    let bounds = settings.bounds.unwrap_or_else(|| field.support());
    let extraction = match settings.sharp {
        Some(true) => Extraction::Sharp,
        Some(false) => Extraction::MarchingCubes,
        None => Extraction::auto(field),
    };
    let mut mesh = polygonize_as(
        field,
        &bounds,
        settings.resolution,
        extraction,
        None,
        &|_, _| {},
    )?;
    if let (Some(cells), Some(grid)) = (settings.simplify, mesh.grid) {
        mesh.simplify(cells * grid.step.max_element());
    }
    Ok(mesh)
}

/// Emits a case's triangles loop by loop: `edge` gives the vertex on a cell
/// edge, `centre` makes the centre vertex of a loop (given its vertices),
/// and `feature` may make a feature vertex for a loop, which is then
/// fanned around it instead.
#[inline]
fn emit(
    cs: &Case,
    out: &mut BlockOut,
    mut edge: impl FnMut(u8, &mut BlockOut) -> u32,
    mut centre: impl FnMut(&mut BlockOut, &[u32]) -> u32,
    mut feature: impl FnMut(&mut BlockOut, &[u32]) -> Option<u32>,
) {
    for (lp, span) in &cs.loops {
        // A loop has at most 12 vertices: kept on the stack.
        let mut buf = [0u32; 12];
        let n = lp.len();
        for (b, &e) in buf.iter_mut().zip(lp) {
            *b = edge(e, out);
        }
        let vs = &buf[..n];
        if let Some(f) = feature(out, vs) {
            for i in 0..n {
                out.triangles.push([f, vs[(i + 1) % n], vs[i]]);
            }
            continue;
        }
        let tris = &cs.triangles[span.start as usize..span.end as usize];
        // Each edge's vertex; a loop fanned from a centre refers to it by
        // an index from 12 on.
        let mut at = [0u32; 13];
        for (&e, &v) in lp.iter().zip(vs) {
            at[e as usize] = v;
        }
        if tris.iter().any(|t| t.iter().any(|&e| e >= 12)) {
            at[12] = centre(out, vs);
        }
        for tri in tris {
            let v = |e: u8| at[usize::from(e.min(12))];
            out.triangles.push([v(tri[0]), v(tri[1]), v(tri[2])]);
        }
    }
}

/// Marching cubes over sampled values (x fastest, `dims` per axis) at unit
/// spacing, with vertices linearly interpolated along the edges. Points on
/// the grid's faces count as outside, as in [`polygonize`]. For sampled
/// volumes and for testing the case table on chosen values.
pub fn march_samples(dims: UVec3, values: &[f64], iso: f64) -> Result<Mesh, MeshError> {
    if dims.min_element() < 2 || values.len() != (dims.x * dims.y * dims.z) as usize {
        return Err(MeshError::Settings(format!(
            "{} values do not fill a {dims} grid",
            values.len()
        )));
    }
    let idx = |p: UVec3| (p.x + dims.x * (p.y + dims.y * p.z)) as usize;
    let last = dims - UVec3::ONE;
    let on_face = |p: UVec3| p.cmpeq(UVec3::ZERO).any() || p.cmpeq(last).any();
    let val = |p: UVec3| {
        if on_face(p) {
            values[idx(p)].min(iso) - 1.0
        } else {
            values[idx(p)]
        }
    };
    let mut out = BlockOut::default();
    let mut seen: HashMap<u64, u32> = HashMap::new();
    for k in 0..last.z {
        for j in 0..last.y {
            for i in 0..last.x {
                let mut mask = 0u8;
                let mut cv = [0.0; 8];
                for (c, o) in CORNERS.iter().enumerate() {
                    let p = UVec3::new(
                        i + u32::from(o[0]),
                        j + u32::from(o[1]),
                        k + u32::from(o[2]),
                    );
                    cv[c] = val(p);
                    if cv[c] > iso {
                        mask |= 1 << c;
                    }
                }
                if mask == 0 || mask == 255 {
                    continue;
                }
                let cs = case(mask, joined_faces(&cv, iso));
                let mut edge = |e: u8, out: &mut BlockOut| -> u32 {
                    let [ca, cb] = EDGES[e as usize];
                    let (va, vb) = (cv[ca as usize], cv[cb as usize]);
                    let oa = CORNERS[ca as usize];
                    let pa = UVec3::new(
                        i + u32::from(oa[0]),
                        j + u32::from(oa[1]),
                        k + u32::from(oa[2]),
                    );
                    let key = idx(pa) as u64 * 3 + u64::from(e / 4);
                    *seen.entry(key).or_insert_with(|| {
                        let ob = CORNERS[cb as usize];
                        let pb = UVec3::new(
                            i + u32::from(ob[0]),
                            j + u32::from(ob[1]),
                            k + u32::from(ob[2]),
                        );
                        let t = ((va - iso) / (va - vb)).clamp(1e-7, 1.0 - 1e-7);
                        let (xa, xb) = (pa.as_dvec3(), pb.as_dvec3());
                        out.pos.push(xa + (xb - xa) * t);
                        out.pos.len() as u32 - 1
                    })
                };
                emit(
                    cs,
                    &mut out,
                    &mut edge,
                    |out, lp| {
                        let c = lp.iter().map(|&v| out.pos[v as usize]).sum::<DVec3>()
                            / lp.len() as f64;
                        out.pos.push(c);
                        out.pos.len() as u32 - 1
                    },
                    |_, _| None,
                );
            }
        }
    }
    let mesh = Mesh {
        normals: vec![glam::Vec3::ZERO; out.pos.len()],
        positions: out.pos,
        colors: Vec::new(),
        triangles: out.triangles,
        grid: None,
        materials: Vec::new(),
        triangle_materials: Vec::new(),
    };
    Ok(mesh)
}

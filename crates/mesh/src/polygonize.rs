//! Sparse marching cubes: the grid is cut into blocks, a block whose field
//! bound cannot straddle iso is skipped, and the others are sampled through
//! the field crate's block evaluator ([`Field::block`]). Vertices sit on the true surface (refined
//! along each crossed edge), one per grid edge, shared by its triangles.
//! Grid points on the domain's faces count as outside, so shapes cut by
//! the domain are closed there. Blocks run in parallel and merge in order:
//! the mesh is the same for any thread count.

use crate::cases::{ambiguous_faces, case, joined_faces, Case, CORNERS, EDGES};
use crate::refine::{cubic_root, project, refine};
use crate::Mesh;
use blobtree_field::{Aabb, Field, Grid};
use glam::{DVec3, UVec3};
use rayon::prelude::*;
use std::collections::HashMap;

/// Polygonizer settings, as scene files give them.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct MeshSettings {
    /// Box to mesh; the field's support when absent.
    pub bounds: Option<Aabb>,
    /// Samples per axis along the longest side.
    pub resolution: u32,
}

impl Default for MeshSettings {
    fn default() -> Self {
        MeshSettings {
            bounds: None,
            resolution: 128,
        }
    }
}

/// Cells per block side.
const BLOCK: u32 = 16;
/// Largest resolution accepted (samples along the longest side).
pub const MAX_RESOLUTION: u32 = 16384;

/// Why a mesh could not be made.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// Impossible settings, refused before any work.
    #[error("invalid mesh settings: {0}")]
    Settings(String),
    /// The mesh would not fit in memory.
    #[error("resolution {resolution} needs about {needed_mib} MiB but {available_mib} MiB are available; the largest resolution that fits is about {max_resolution}")]
    TooLarge {
        /// The resolution asked for.
        resolution: u32,
        /// Estimated memory need.
        needed_mib: u64,
        /// Memory available.
        available_mib: u64,
        /// The largest resolution estimated to fit.
        max_resolution: u32,
    },
}

/// An estimate of a polygonization's size, made before any work.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Expected triangles.
    pub triangles: u64,
    /// Expected peak memory in bytes.
    pub bytes: u64,
}

/// Bytes per output triangle: indices, half a vertex (position, normal,
/// colour), the edge map entry, and the per-block buffers.
const BYTES_PER_TRIANGLE: u64 = 160;
/// Coarse cells per axis for the estimate.
const COARSE: u32 = 16;

fn check_settings(bounds: &Aabb, resolution: u32) -> Result<(), MeshError> {
    if !bounds.is_finite() || bounds.min.cmpge(bounds.max).any() {
        return Err(MeshError::Settings(format!(
            "bounds must be finite with min < max, got {bounds:?}"
        )));
    }
    if !(2..=MAX_RESOLUTION).contains(&resolution) {
        return Err(MeshError::Settings(format!(
            "resolution {resolution} must be between 2 and {MAX_RESOLUTION} samples per axis"
        )));
    }
    Ok(())
}

/// Estimates triangles and memory from the cells of a coarse grid that can
/// hold surface (their field bound straddles iso): the surface's cell count
/// grows with the square of the resolution.
pub fn estimate(field: &Field, bounds: &Aabb, resolution: u32) -> Result<Estimate, MeshError> {
    check_settings(bounds, resolution)?;
    // The octree's first two levels split the work: 64 boxes in parallel,
    // the same cells as one descent.
    let quarter: Vec<Aabb> = bounds.octants().iter().flat_map(|o| o.octants()).collect();
    let cells: u64 = quarter
        .par_iter()
        .map(|b| {
            let mut n = 0u64;
            field.surface_cells(b, COARSE.trailing_zeros() - 2, &mut |_| n += 1);
            n
        })
        .sum();
    let scale = f64::from(resolution) / f64::from(COARSE);
    let triangles = (cells as f64 * 3.5 * scale * scale) as u64;
    Ok(Estimate {
        triangles,
        bytes: triangles * BYTES_PER_TRIANGLE + (64 << 20),
    })
}

/// Refuses a resolution whose estimate exceeds `available` bytes, naming
/// the largest that would fit.
pub fn check_memory(
    field: &Field,
    bounds: &Aabb,
    resolution: u32,
    available: u64,
) -> Result<Estimate, MeshError> {
    let e = estimate(field, bounds, resolution)?;
    if e.bytes > available {
        let fixed = 64u64 << 20;
        let ratio =
            (available.saturating_sub(fixed) as f64 / (e.bytes - fixed).max(1) as f64).sqrt();
        return Err(MeshError::TooLarge {
            resolution,
            needed_mib: e.bytes >> 20,
            available_mib: available >> 20,
            max_resolution: ((f64::from(resolution) * ratio) as u32).max(2),
        });
    }
    Ok(e)
}

/// Per-vertex colour, from the caller (materials live above this crate).
pub type Colorer<'a> = &'a (dyn Fn(DVec3) -> [f32; 3] + Sync);

/// Meshes `F = iso` inside `bounds` with `resolution` samples along the
/// longest side, coloured by `color` when given. `progress(done, total)`
/// counts blocks. [`polygonize_with`] is the short form.
pub fn polygonize(
    field: &Field,
    bounds: &Aabb,
    resolution: u32,
    color: Option<Colorer<'_>>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Mesh, MeshError> {
    check_settings(bounds, resolution)?;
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
            let out = block(field, &grid, lo, hi, scratch);
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(n, total);
            out
        })
        .collect();
    Ok(Mesh {
        grid: Some(grid),
        ..merge(blocks, color)
    })
}

/// Meshes `F = iso` with `settings`: inside their bounds (the field's
/// support when they give none), uncoloured, without progress reports.
pub fn polygonize_with(field: &Field, settings: &MeshSettings) -> Result<Mesh, MeshError> {
    let bounds = settings.bounds.unwrap_or_else(|| field.support());
    polygonize(field, &bounds, settings.resolution, None, &|_, _| {})
}

/// Joins the blocks in block order, so the mesh is the same for any
/// thread count. Each block adds its own vertices (those on edges whose
/// lower end lies in it, below its upper faces) and its loop centres; a
/// vertex on an upper face is the neighbour's, found in the neighbour's
/// lower-face table. No global sort or hash: the cost is linear.
fn merge(blocks: Vec<BlockOut>, color: Option<Colorer<'_>>) -> Mesh {
    let mut base = Vec::with_capacity(blocks.len() + 1);
    base.push(0usize);
    for b in &blocks {
        base.push(base.last().copied().unwrap_or(0) + b.added());
    }
    // Each copied vertex's index in the mesh. A copy its owner lacks
    // cannot happen while neighbours sample alike (`values_on_block` is
    // bit for bit); should it, the copy is added after all blocks, at its
    // unrefined start, rather than leave a hole.
    let mut remote: Vec<Vec<u32>> = blocks
        .par_iter()
        .map(|b| {
            b.foreign
                .iter()
                .map(|&(key, owner)| {
                    let o = &blocks[owner as usize];
                    match o.lower.binary_search_by_key(&key, |&(k, _)| k) {
                        Ok(at) => (base[owner as usize] + o.lower[at].1 as usize) as u32,
                        Err(_) => u32::MAX,
                    }
                })
                .collect()
        })
        .collect();
    let mut orphans: Vec<(DVec3, glam::Vec3)> = Vec::new();
    let mut next = base[blocks.len()];
    for (b, r) in blocks.iter().zip(&mut remote) {
        for (j, ix) in r.iter_mut().enumerate() {
            if *ix == u32::MAX {
                let l = b.own_edges as usize + j;
                orphans.push((b.pos[l], b.normal[l]));
                *ix = next as u32;
                next += 1;
            }
        }
    }
    let vertices = next;
    let triangles: usize = blocks.iter().map(|b| b.triangles.len()).sum();
    let mut mesh = Mesh {
        positions: vec![DVec3::ZERO; vertices],
        normals: vec![glam::Vec3::ZERO; vertices],
        colors: Vec::new(),
        triangles: vec![[0; 3]; triangles],
        grid: None,
    };
    {
        let mut pos_rest = &mut mesh.positions[..];
        let mut nrm_rest = &mut mesh.normals[..];
        let mut tri_rest = &mut mesh.triangles[..];
        let mut parts = Vec::with_capacity(blocks.len());
        for (bi, (b, r)) in blocks.into_iter().zip(remote).enumerate() {
            let (p, pr) = pos_rest.split_at_mut(b.added());
            let (n, nr) = nrm_rest.split_at_mut(b.added());
            let (t, tr) = tri_rest.split_at_mut(b.triangles.len());
            (pos_rest, nrm_rest, tri_rest) = (pr, nr, tr);
            parts.push((b, r, base[bi], p, n, t));
        }
        for ((p, n), (op, on)) in pos_rest.iter_mut().zip(nrm_rest).zip(&orphans) {
            *p = *op;
            *n = *on;
        }
        parts.into_par_iter().for_each(|(b, r, base, p, n, t)| {
            let own = b.own_edges as usize;
            let copies = b.foreign.len();
            let kept = b.pos[..own].iter().chain(&b.pos[own + copies..]);
            let kept_n = b.normal[..own].iter().chain(&b.normal[own + copies..]);
            for ((d, dn), (s, sn)) in p.iter_mut().zip(n.iter_mut()).zip(kept.zip(kept_n)) {
                *d = *s;
                *dn = *sn;
            }
            let map = |i: u32| {
                let i = i as usize;
                if i < own {
                    (base + i) as u32
                } else if i < own + copies {
                    r[i - own]
                } else {
                    (base + i - copies) as u32
                }
            };
            for (d, s) in t.iter_mut().zip(&b.triangles) {
                *d = [map(s[0]), map(s[1]), map(s[2])];
            }
        });
    }
    if let Some(c) = color {
        mesh.colors = mesh.positions.par_iter().map(|p| c(*p)).collect();
    }
    mesh
}

/// One block's share of the mesh.
#[derive(Default)]
struct BlockOut {
    /// Vertices: the block's own edge vertices (by ascending edge key),
    /// then copies of the vertices on its upper faces (its neighbours'),
    /// then its loop centres.
    pos: Vec<DVec3>,
    /// Unit outward normals (f32: the exports' precision, and a smaller
    /// peak while thousands of blocks wait for the merge).
    normal: Vec<glam::Vec3>,
    own_edges: u32,
    /// Per copy: its edge key and the block that owns it.
    foreign: Vec<(u64, u32)>,
    /// Own vertices on the block's lower faces, as (edge key, index), by
    /// key: where the neighbours below find their copies.
    lower: Vec<(u64, u32)>,
    /// Triangles over the indices of `pos`.
    triangles: Vec<[u32; 3]>,
}

impl BlockOut {
    /// Vertices this block adds to the mesh.
    fn added(&self) -> usize {
        self.pos.len() - self.foreign.len()
    }
}

/// Buffers a thread reuses from block to block.
#[derive(Default)]
struct Scratch {
    vals: Vec<f64>,
    rows: Vec<u64>,
    edge_ix: Vec<u32>,
}

/// A crossed edge of a block: its code `3 · sample + axis`, its lower
/// end's block-local coordinates, and its axis.
#[derive(Clone, Copy)]
struct Edge {
    code: u32,
    at: [u8; 3],
    axis: u8,
}

impl Edge {
    fn at(&self) -> UVec3 {
        UVec3::from(self.at.map(u32::from))
    }
}

/// Marching cubes over the cells `[lo, hi)` of the grid.
fn block(field: &Field, g: &Grid, lo: UVec3, hi: UVec3, scratch: &mut Scratch) -> BlockOut {
    let iso = field.iso();
    // The field near this block (pruned, peeled and binned by the field
    // crate): every tree shape gets the same fast paths.
    let local = field.block(g, lo, hi);
    let iv = local.bound();
    let last = g.dims - UVec3::ONE;
    let touches = lo.cmpeq(UVec3::ZERO).any() || hi.cmpeq(last).any();
    if iv.hi <= iso || (iv.lo > iso && !touches) {
        return BlockOut::default();
    }
    // Sample the block's points exactly as the whole grid would.
    let n = hi - lo + UVec3::ONE;
    let len = (n.x * n.y * n.z) as usize;
    let Scratch {
        vals,
        rows,
        edge_ix,
    } = scratch;
    vals.resize(len, 0.0);
    let vals = &mut vals[..len];
    local.sample(vals);
    let stride = [1, n.x as usize, (n.x * n.y) as usize];
    // Points on the domain's faces count as outside.
    let face: [Vec<bool>; 3] = std::array::from_fn(|a| {
        (0..n[a])
            .map(|i| lo[a] + i == 0 || lo[a] + i == last[a])
            .collect()
    });
    let face_x = face[0]
        .iter()
        .enumerate()
        .fold(0u64, |m, (i, &f)| m | u64::from(f) << i);
    // Inside flags as bit rows: bit i of `rows[j + n.y · k]` is sample
    // (i, j, k). Whole rows at once find the crossed edges and cells.
    rows.resize((n.y * n.z) as usize, 0);
    let rows = &mut rows[..(n.y * n.z) as usize];
    for k in 0..n.z as usize {
        for j in 0..n.y as usize {
            if face[1][j] || face[2][k] {
                rows[j + n.y as usize * k] = 0;
                continue;
            }
            let s0 = j * stride[1] + k * stride[2];
            let mut r = 0u64;
            for (i, &v) in vals[s0..s0 + n.x as usize].iter().enumerate() {
                r |= u64::from(v > iso) << i;
            }
            rows[j + n.y as usize * k] = r & !face_x;
        }
    }
    let full = (1u64 << n.x) - 1;
    if rows.iter().all(|&r| r == 0) || rows.iter().all(|&r| r == full) {
        // All inside or all outside: no cell is crossed.
        return BlockOut::default();
    }
    let row = |j: u32, k: u32| rows[(j + n.y * k) as usize];
    // The crossed edges, by code `3 · sample + axis` in ascending order:
    // the block's own, and those on its upper faces (the neighbours').
    let mut own: Vec<Edge> = Vec::new();
    let mut foreign: Vec<Edge> = Vec::new();
    let inner_x = (1u64 << (n.x - 1)) - 1;
    for k in 0..n.z {
        for j in 0..n.y {
            let r = row(j, k);
            let cross = [
                (r ^ (r >> 1)) & inner_x,
                if j + 1 < n.y { r ^ row(j + 1, k) } else { 0 },
                if k + 1 < n.z { r ^ row(j, k + 1) } else { 0 },
            ];
            let mut any = cross[0] | cross[1] | cross[2];
            while any != 0 {
                let i = any.trailing_zeros();
                any &= any - 1;
                let s = i as usize + j as usize * stride[1] + k as usize * stride[2];
                let l = [i, j, k];
                for (a, c) in cross.iter().enumerate() {
                    if c >> i & 1 == 1 {
                        let e = Edge {
                            code: 3 * s as u32 + a as u32,
                            at: l.map(|c| c as u8),
                            axis: a as u8,
                        };
                        if (0..3).any(|q| q != a && l[q] + 1 == n[q]) {
                            foreign.push(e);
                        } else {
                            own.push(e);
                        }
                    }
                }
            }
        }
    }
    // Only crossed edges are ever looked up: stale entries do no harm.
    edge_ix.resize(3 * len, u32::MAX);
    for (v, e) in own.iter().chain(&foreign).enumerate() {
        edge_ix[e.code as usize] = v as u32;
    }
    let key_of = |p: UVec3, a: usize| g.index(p.x, p.y, p.z) as u64 * 3 + a as u64;
    // Every crossed edge's vertex, on the true surface.
    let edges = own.len() + foreign.len();
    // Room for a few loop centres, and for the usual two triangles per
    // vertex: the blocks wait for the merge without reallocating.
    let room = edges + edges / 32 + 2;
    let mut out = BlockOut {
        pos: Vec::with_capacity(room),
        normal: Vec::with_capacity(room),
        triangles: Vec::with_capacity(2 * edges),
        own_edges: own.len() as u32,
        ..BlockOut::default()
    };
    let mut cap = Vec::with_capacity(room);
    // Copies of the neighbours' vertices only seed loop centres here (the
    // mesh takes the owner's): they keep the start, unrefined.
    for (v, e) in own.iter().chain(&foreign).enumerate() {
        let copy = v >= own.len();
        let (sa, a, la) = (e.code as usize / 3, e.axis as usize, e.at());
        let sb = sa + stride[a];
        let mut lb = la;
        lb[a] += 1;
        let a_inside = row(la.y, la.z) >> la.x & 1 == 1;
        let (sout, pin, pout) = if a_inside {
            (sb, lo + la, lo + lb)
        } else {
            (sa, lo + lb, lo + la)
        };
        let (xin, xout) = (
            g.point(pin.x, pin.y, pin.z),
            g.point(pout.x, pout.y, pout.z),
        );
        let gout = vals[sout] - iso;
        // The start: the root of the cubic through the four samples on
        // the edge's line (the linear one at a block's side).
        let (fa, fb) = (vals[sa], vals[sb]);
        let u = if la[a] > 0 && lb[a] + 1 < n[a] {
            cubic_root(
                vals[sa - stride[a]] - iso,
                fa - iso,
                fb - iso,
                vals[sb + stride[a]] - iso,
            )
        } else {
            (fa - iso) / (fa - fb)
        };
        let t0 = if a_inside { u } else { 1.0 - u };
        let (pos, normal, is_cap) = if gout > 0.0 {
            // Outside only because it lies on the domain's face: a cap.
            (xout + (xin - xout) * 1e-7, face_normal(pout, last), true)
        } else if copy {
            (
                xin + (xout - xin) * t0.clamp(1e-7, 1.0 - 1e-7),
                DVec3::ZERO,
                false,
            )
        } else {
            // Only the few primitives near this edge (the block's bins).
            let (pos, grad) = refine(|x| local.value_and_gradient(x, la), xin, xout, t0, iso);
            (pos, (-grad).normalize_or_zero(), false)
        };
        out.pos.push(pos);
        out.normal.push(normal.as_vec3());
        cap.push(is_cap);
    }
    // Lower-face vertices for the neighbours below, and where each copy's
    // owner is.
    for (v, e) in own.iter().enumerate() {
        if (0..3).any(|q| q != e.axis as usize && e.at[q] == 0) {
            out.lower
                .push((key_of(lo + e.at(), e.axis as usize), v as u32));
        }
    }
    let nblocks = (last + UVec3::splat(BLOCK - 1)) / BLOCK;
    out.foreign = foreign
        .iter()
        .map(|e| {
            let p = lo + e.at();
            let o = p / BLOCK;
            let owner = o.x + nblocks.x * (o.y + nblocks.y * o.z);
            (key_of(p, e.axis as usize), owner)
        })
        .collect();
    drop(own);
    drop(foreign);
    // Sample offsets of a cell's corners from its lowest corner, and of
    // its edges' codes from its lowest corner's.
    let corner = CORNERS
        .map(|o| usize::from(o[0]) + stride[1] * usize::from(o[1]) + stride[2] * usize::from(o[2]));
    let edge_code: [usize; 12] = std::array::from_fn(|e| 3 * corner[EDGES[e][0] as usize] + e / 4);
    // The value the face decider sees at a cell's corner.
    let decider = |base: usize, i: usize, j: usize, k: usize, c: usize| {
        let [ox, oy, oz] = CORNERS[c].map(usize::from);
        let s = base + corner[c];
        if face[0][i + ox] || face[1][j + oy] || face[2][k + oz] {
            vals[s].min(iso) - 1.0
        } else {
            vals[s]
        }
    };
    let h = g.step.x;
    for k in 0..n.z - 1 {
        for j in 0..n.y - 1 {
            // The four rows of the cells' corners; a cell is crossed when
            // its eight bits are neither all set nor all clear.
            let rr = [row(j, k), row(j + 1, k), row(j, k + 1), row(j + 1, k + 1)];
            let or = rr[0] | rr[1] | rr[2] | rr[3];
            let and = rr[0] & rr[1] & rr[2] & rr[3];
            let mut crossed = (or | or >> 1) & !(and & and >> 1) & inner_x;
            while crossed != 0 {
                let i = crossed.trailing_zeros();
                crossed &= crossed - 1;
                let mut mask = 0u8;
                for c in 0..8 {
                    mask |= (((rr[c >> 1] >> (i as usize + (c & 1))) & 1) as u8) << c;
                }
                let base = i as usize + stride[1] * j as usize + stride[2] * k as usize;
                let joined = if ambiguous_faces(mask) == 0 {
                    0
                } else {
                    let cv: [f64; 8] = std::array::from_fn(|c| {
                        decider(base, i as usize, j as usize, k as usize, c)
                    });
                    joined_faces(&cv, iso)
                };
                let cs = case(mask, joined);
                let edge_vertex =
                    |e: u8, _: &mut BlockOut| edge_ix[3 * base + edge_code[e as usize]];
                emit(cs, &mut out, edge_vertex, |out, lp| {
                    // A loop's centre, moved onto the surface (cell-local).
                    let c =
                        lp.iter().map(|&v| out.pos[v as usize]).sum::<DVec3>() / lp.len() as f64;
                    let capped = lp
                        .iter()
                        .find(|&&v| cap[v as usize])
                        .map(|&v| out.normal[v as usize].as_dvec3());
                    let (pos, normal) = match capped {
                        Some(n) => (c, n),
                        None => {
                            let cell = UVec3::new(i, j, k);
                            let f = |x| local.value_and_gradient(x, cell);
                            let p = project(f, c, iso, h);
                            (p, (-f(p).1).normalize_or_zero())
                        }
                    };
                    out.pos.push(pos);
                    out.normal.push(normal.as_vec3());
                    cap.push(capped.is_some());
                    out.pos.len() as u32 - 1
                });
            }
        }
    }
    out
}

/// Emits a case's triangles: `edge` gives the vertex on a cell edge,
/// `centre` makes the centre vertex of a loop (given its loop vertices).
#[inline]
fn emit(
    cs: &Case,
    out: &mut BlockOut,
    mut edge: impl FnMut(u8, &mut BlockOut) -> u32,
    mut centre: impl FnMut(&mut BlockOut, &[u32]) -> u32,
) {
    let centres: Vec<u32> = cs
        .centres
        .iter()
        .map(|lp| {
            let vs: Vec<u32> = lp.iter().map(|&e| edge(e, out)).collect();
            centre(out, &vs)
        })
        .collect();
    for tri in &cs.triangles {
        let mut v = |e: u8| {
            if e < 12 {
                edge(e, out)
            } else {
                centres[(e - 12) as usize]
            }
        };
        let t = [v(tri[0]), v(tri[1]), v(tri[2])];
        out.triangles.push(t);
    }
}

fn face_normal(p: UVec3, last: UVec3) -> DVec3 {
    let mut n = DVec3::ZERO;
    for a in 0..3 {
        if p[a] == 0 {
            n[a] -= 1.0;
        } else if p[a] == last[a] {
            n[a] += 1.0;
        }
    }
    n.normalize_or_zero()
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
                emit(cs, &mut out, &mut edge, |out, lp| {
                    let c =
                        lp.iter().map(|&v| out.pos[v as usize]).sum::<DVec3>() / lp.len() as f64;
                    out.pos.push(c);
                    out.pos.len() as u32 - 1
                });
            }
        }
    }
    let mesh = Mesh {
        normals: vec![glam::Vec3::ZERO; out.pos.len()],
        positions: out.pos,
        colors: Vec::new(),
        triangles: out.triangles,
        grid: None,
    };
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64) -> DVec3 {
        DVec3::splat(x)
    }

    #[test]
    fn merge_resolves_copies_and_keeps_an_orphan() {
        // Block 0: own vertices 0 and 1, copies of keys 7 (block 1 owns it)
        // and 9 (block 1 lacks it), one centre.
        let b0 = BlockOut {
            pos: vec![v(0.0), v(1.0), v(7.0), v(9.0), v(5.0)],
            normal: vec![glam::Vec3::X; 5],
            own_edges: 2,
            foreign: vec![(7, 1), (9, 1)],
            lower: vec![],
            triangles: vec![[0, 1, 2], [1, 3, 4]],
        };
        // Block 1: own vertices with keys 3 and 7 on its lower face.
        let b1 = BlockOut {
            pos: vec![v(3.0), v(7.5)],
            normal: vec![glam::Vec3::Y; 2],
            own_edges: 2,
            foreign: vec![],
            lower: vec![(3, 0), (7, 1)],
            triangles: vec![[0, 1, 0]],
        };
        let m = merge(vec![b0, b1], None);
        // Block 0 adds 0, 1 and its centre; block 1 adds 3 and 7.5; the
        // orphan copy of key 9 comes last, where it was.
        assert_eq!(
            m.positions,
            vec![v(0.0), v(1.0), v(5.0), v(3.0), v(7.5), v(9.0)]
        );
        assert_eq!(m.normals[5], glam::Vec3::X);
        assert_eq!(m.triangles, vec![[0, 1, 4], [1, 5, 2], [3, 4, 3]]);
    }
}

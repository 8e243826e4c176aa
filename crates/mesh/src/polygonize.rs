//! Sparse marching cubes: the grid is cut into blocks, a block whose field
//! bound cannot straddle iso is skipped, and the others are sampled through
//! a view pruned to the block. Vertices sit on the true surface (refined
//! along each crossed edge), one per grid edge, shared by its triangles.
//! Grid points on the domain's faces count as outside, so shapes cut by
//! the domain are closed there. Blocks run in parallel and merge in order:
//! the mesh is the same for any thread count.

use crate::cases::{case, joined_faces, Case, CORNERS, EDGES};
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
const COARSE: u32 = 64;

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
    let mut cells = 0u64;
    field.surface_cells(bounds, COARSE.trailing_zeros(), &mut |_| cells += 1);
    let scale = f64::from(resolution) / f64::from(COARSE);
    let triangles = (cells as f64 * 2.5 * scale * scale) as u64;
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
/// longest side. `progress(done, total)` counts blocks.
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
        .map(|b| {
            let b = b as u32;
            let bi = UVec3::new(b % nb.x, (b / nb.x) % nb.y, b / (nb.x * nb.y));
            let lo = bi * BLOCK;
            let hi = (lo + UVec3::splat(BLOCK)).min(cells);
            let out = block(field, &grid, lo, hi);
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(n, total);
            out
        })
        .collect();
    // Merge: sort every block's vertices by edge key (in parallel) and keep
    // one per key; a shared edge's vertex is the same from either block.
    // Cell-local centre vertices (key MAX) stay distinct. Sorting by
    // (key, block, local) is a total order, so the result is the same for
    // any thread count.
    let mut all: Vec<(u64, u32, u32)> = blocks
        .iter()
        .enumerate()
        .flat_map(|(bi, b)| {
            b.vertices
                .iter()
                .enumerate()
                .map(move |(li, v)| (v.key, bi as u32, li as u32))
        })
        .collect();
    all.par_sort_unstable();
    let mut remap: Vec<Vec<u32>> = blocks.iter().map(|b| vec![0; b.vertices.len()]).collect();
    let mut mesh = Mesh::default();
    let mut last_key = None;
    let unique = all
        .iter()
        .filter(|&&(key, _, _)| {
            let new = key == u64::MAX || last_key != Some(key);
            last_key = Some(key);
            new
        })
        .count();
    mesh.positions.reserve_exact(unique);
    mesh.normals.reserve_exact(unique);
    let mut last_key = None;
    for &(key, bi, li) in &all {
        if key == u64::MAX || last_key != Some(key) {
            let v = &blocks[bi as usize].vertices[li as usize];
            mesh.positions.push(v.pos);
            mesh.normals.push(v.normal.as_dvec3());
            last_key = Some(key);
        }
        remap[bi as usize][li as usize] = mesh.positions.len() as u32 - 1;
    }
    drop(all);
    // The blocks' vertices are copied out: free them before the triangles
    // are gathered, to keep the peak low.
    let block_tris: Vec<Vec<[u32; 3]>> = blocks.into_iter().map(|b| b.triangles).collect();
    let count = block_tris.iter().map(Vec::len).sum();
    mesh.triangles.reserve_exact(count);
    for (tris, local) in block_tris.into_iter().zip(remap) {
        mesh.triangles
            .extend(tris.iter().map(|t| t.map(|i| local[i as usize])));
    }
    if let Some(c) = color {
        mesh.colors = mesh.positions.par_iter().map(|p| c(*p)).collect();
    }
    Ok(mesh)
}

struct BlockVertex {
    key: u64,
    pos: DVec3,
    /// Unit outward normal (f32: the exports' precision, and a smaller
    /// peak while thousands of blocks wait for the merge).
    normal: glam::Vec3,
    /// Closes a cut by the domain; `normal` is then the face's.
    cap: bool,
}

#[derive(Default)]
struct BlockOut {
    vertices: Vec<BlockVertex>,
    triangles: Vec<[u32; 3]>,
}

/// Marching cubes over the cells `[lo, hi)` of the grid.
fn block(field: &Field, g: &Grid, lo: UVec3, hi: UVec3) -> BlockOut {
    let iso = field.iso();
    let bx = Aabb::new(g.point(lo.x, lo.y, lo.z), g.point(hi.x, hi.y, hi.z));
    let view = field.prune(&bx);
    let iv = view.bound(&bx);
    let last = g.dims - UVec3::ONE;
    let touches = lo.cmpeq(UVec3::ZERO).any() || hi.cmpeq(last).any();
    if iv.hi <= iso || (iv.lo > iso && !touches) {
        return BlockOut::default();
    }
    // Sample the block's points exactly as the whole grid would.
    let n = hi - lo + UVec3::ONE;
    let mut vals = vec![0.0; (n.x * n.y * n.z) as usize];
    view.values_on_block(g, lo, hi + UVec3::ONE, &mut vals);
    let local =
        |i: u32, j: u32, k: u32| ((i - lo.x) + n.x * ((j - lo.y) + n.y * (k - lo.z))) as usize;
    // Per sample, once: inside or not, and the value the face decider
    // sees. Points on the domain's faces count as outside.
    let mut flag = vec![false; vals.len()];
    let mut dv = vec![0.0; vals.len()];
    for k in lo.z..=hi.z {
        for j in lo.y..=hi.y {
            for i in lo.x..=hi.x {
                let s = local(i, j, k);
                let face = i == 0 || j == 0 || k == 0 || i == last.x || j == last.y || k == last.z;
                flag[s] = vals[s] > iso && !face;
                dv[s] = if face {
                    vals[s].min(iso) - 1.0
                } else {
                    vals[s]
                };
            }
        }
    }
    if flag.iter().all(|&f| f == flag[0]) {
        // All inside or all outside: no cell is crossed.
        return BlockOut::default();
    }
    let inside = |i: u32, j: u32, k: u32| flag[local(i, j, k)];
    // Sample offsets of a cell's corners from its lowest corner.
    let corner = CORNERS.map(|o| {
        usize::from(o[0]) + n.x as usize * (usize::from(o[1]) + n.y as usize * usize::from(o[2]))
    });
    let mut out = BlockOut::default();
    let mut seen: HashMap<u64, u32> = HashMap::new();
    let h = g.step.x;
    let terms = view.blend_terms();
    let mut near: Vec<usize> = Vec::new();
    for k in lo.z..hi.z {
        for j in lo.y..hi.y {
            let row = local(lo.x, j, k);
            for i in lo.x..hi.x {
                let base = row + (i - lo.x) as usize;
                let mut mask = 0u8;
                for (c, o) in corner.iter().enumerate() {
                    mask |= u8::from(flag[base + o]) << c;
                }
                if mask == 0 || mask == 255 {
                    continue;
                }
                let cv = corner.map(|o| dv[base + o]);
                let cs = case(mask, joined_faces(&cv, iso));
                let mut edge_vertex = |e: u8, out: &mut BlockOut| -> u32 {
                    let [ca, cb] = EDGES[e as usize];
                    let (oa, ob) = (CORNERS[ca as usize], CORNERS[cb as usize]);
                    let a = UVec3::new(
                        i + u32::from(oa[0]),
                        j + u32::from(oa[1]),
                        k + u32::from(oa[2]),
                    );
                    let b = UVec3::new(
                        i + u32::from(ob[0]),
                        j + u32::from(ob[1]),
                        k + u32::from(ob[2]),
                    );
                    let key = g.index(a.x, a.y, a.z) as u64 * 3 + u64::from(e / 4);
                    *seen.entry(key).or_insert_with(|| {
                        let (pin, pout) = if inside(a.x, a.y, a.z) {
                            (a, b)
                        } else {
                            (b, a)
                        };
                        let vin = vals[local(pin.x, pin.y, pin.z)];
                        let vout = vals[local(pout.x, pout.y, pout.z)];
                        let (xin, xout) = (
                            g.point(pin.x, pin.y, pin.z),
                            g.point(pout.x, pout.y, pout.z),
                        );
                        let v = if vout > iso {
                            // Outside only because it lies on the domain's face: a cap.
                            let n = face_normal(pout, last);
                            BlockVertex {
                                key,
                                pos: xout + (xin - xout) * 1e-7,
                                normal: n.as_vec3(),
                                cap: true,
                            }
                        } else {
                            let (pos, grad) = match terms {
                                // Only the few primitives that reach this
                                // edge: the same sums, in the same order.
                                Some((prims, boxes)) => {
                                    let edge = Aabb::new(xin, xout);
                                    near.clear();
                                    near.extend(
                                        (0..prims.len()).filter(|&k| boxes[k].intersects(&edge)),
                                    );
                                    let f = |x: DVec3| {
                                        near.iter().fold(0.0, |s, &k| s + prims[k].value(x))
                                    };
                                    let pos = refine(&f, xin, xout, vin - iso, vout - iso, iso);
                                    let g = near
                                        .iter()
                                        .fold(DVec3::ZERO, |g, &k| g + prims[k].gradient(pos));
                                    (pos, g)
                                }
                                None => {
                                    let pos = refine(
                                        &|x| view.value(x),
                                        xin,
                                        xout,
                                        vin - iso,
                                        vout - iso,
                                        iso,
                                    );
                                    (pos, view.gradient(pos))
                                }
                            };
                            let normal = (-grad).normalize_or_zero();
                            BlockVertex {
                                key,
                                pos,
                                normal: normal.as_vec3(),
                                cap: false,
                            }
                        };
                        out.vertices.push(v);
                        out.vertices.len() as u32 - 1
                    })
                };
                emit(cs, &mut out, &mut edge_vertex, |out, lp| {
                    // A loop's centre, moved onto the surface (cell-local: no key).
                    let c = lp
                        .iter()
                        .map(|&v| out.vertices[v as usize].pos)
                        .sum::<DVec3>()
                        / lp.len() as f64;
                    let capped = lp
                        .iter()
                        .map(|&v| &out.vertices[v as usize])
                        .find(|v| v.cap)
                        .map(|v| v.normal.as_dvec3());
                    let cap = capped.is_some();
                    let (pos, normal) = match capped {
                        Some(n) => (c, n),
                        None => {
                            let p = project(&view, c, iso, h);
                            (p, (-view.gradient(p)).normalize_or_zero())
                        }
                    };
                    out.vertices.push(BlockVertex {
                        key: u64::MAX,
                        pos,
                        normal: normal.as_vec3(),
                        cap,
                    });
                    out.vertices.len() as u32 - 1
                });
            }
        }
    }
    // Thousands of blocks are held until the merge: no spare capacity.
    out.vertices.shrink_to_fit();
    out.triangles.shrink_to_fit();
    out
}

/// Emits a case's triangles: `edge` gives the vertex on a cell edge,
/// `centre` makes the centre vertex of a loop (given its loop vertices).
fn emit(
    cs: &Case,
    out: &mut BlockOut,
    edge: &mut dyn FnMut(u8, &mut BlockOut) -> u32,
    centre: impl Fn(&mut BlockOut, &[u32]) -> u32,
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
        let t = tri.map(|e| {
            if e < 12 {
                edge(e, out)
            } else {
                centres[(e - 12) as usize]
            }
        });
        out.triangles.push(t);
    }
}

/// Newton steps along the gradient onto `F = iso`, kept within the cell.
fn project(f: &Field, mut x: DVec3, iso: f64, h: f64) -> DVec3 {
    let start = x;
    for _ in 0..8 {
        let (v, g) = f.value_and_gradient(x);
        let g2 = g.length_squared();
        if g2 == 0.0 || (v - iso).abs() <= 1e-12 * g2.sqrt() * h {
            break;
        }
        let next = x - g * ((v - iso) / g2);
        if (next - start).length() > h {
            break;
        }
        x = next;
    }
    x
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

/// The crossing of `F = iso` between an inside point and an outside one,
/// by the Illinois variant of regula falsi on the true field, to 1e-10 of
/// the edge; kept 1e-7 of the edge away from its ends so that no triangle
/// collapses when a corner value equals iso.
fn refine(
    f: &dyn Fn(DVec3) -> f64,
    xin: DVec3,
    xout: DVec3,
    gin: f64,
    gout: f64,
    iso: f64,
) -> DVec3 {
    let g = |t: f64| f(xin + (xout - xin) * t) - iso;
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let (mut ga, mut gb) = (gin, gout);
    let mut side = 0;
    for _ in 0..100 {
        if b - a <= 1e-7 {
            break;
        }
        let mut t = if ga != gb {
            a + (b - a) * ga / (ga - gb)
        } else {
            0.5 * (a + b)
        };
        if !(t > a && t < b) {
            t = 0.5 * (a + b);
        }
        let gt = g(t);
        if gt > 0.0 {
            a = t;
            ga = gt;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        } else {
            b = t;
            gb = gt;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        }
        if gt == 0.0 {
            break;
        }
    }
    let t = (if ga.abs() < gb.abs() { a } else { b }).clamp(1e-7, 1.0 - 1e-7);
    xin + (xout - xin) * t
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
                        out.vertices.push(BlockVertex {
                            key,
                            pos: xa + (xb - xa) * t,
                            normal: glam::Vec3::ZERO,
                            cap: false,
                        });
                        out.vertices.len() as u32 - 1
                    })
                };
                emit(cs, &mut out, &mut edge, |out, lp| {
                    let c = lp
                        .iter()
                        .map(|&v| out.vertices[v as usize].pos)
                        .sum::<DVec3>()
                        / lp.len() as f64;
                    out.vertices.push(BlockVertex {
                        key: u64::MAX,
                        pos: c,
                        normal: glam::Vec3::ZERO,
                        cap: false,
                    });
                    out.vertices.len() as u32 - 1
                });
            }
        }
    }
    let mesh = Mesh {
        normals: out.vertices.iter().map(|v| v.normal.as_dvec3()).collect(),
        positions: out.vertices.iter().map(|v| v.pos).collect(),
        colors: Vec::new(),
        triangles: out.triangles,
    };
    Ok(mesh)
}

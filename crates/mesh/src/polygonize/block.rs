//! One block of the grid, in four stages: sampled through the field's block
//! evaluator into inside flags as bit rows ([`Sampled::take`]), its crossed
//! edges found row by row ([`Sampled::crossed_edges`]), their vertices placed
//! on the true surface ([`place_vertices`]), and its cells' triangles
//! emitted ([`emit_cells`]).

use super::merge::BlockOut;
use super::refine::{cubic_root, project, refine};
use super::sharp::{feature_vertex, spreads, Room};
use super::{emit, BLOCK};
use crate::cases::{ambiguous_faces, case, joined_faces, CORNERS, EDGES};
use blobtree_field::{BlockField, Cells, Field, Grid};
use glam::{DVec3, UVec3};

/// Buffers a thread reuses from block to block.
#[derive(Default)]
pub(super) struct Scratch {
    vals: Vec<f64>,
    rows: Vec<u64>,
    /// Vertex index per edge code; only crossed edges are ever looked up,
    /// so entries left from earlier blocks do no harm.
    edge_ix: Vec<u32>,
}

/// A block-local edge: `3 · sample + axis`, its lower end's sample index
/// and its axis in one number, the index of per-edge tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct EdgeCode(u32);

impl EdgeCode {
    fn new(sample: usize, axis: usize) -> EdgeCode {
        EdgeCode(3 * sample as u32 + axis as u32)
    }

    /// The sample at the edge's lower end.
    fn sample(self) -> usize {
        self.0 as usize / 3
    }

    fn index(self) -> usize {
        self.0 as usize
    }
}

/// A crossed edge of a block: its code, its lower end's block-local
/// coordinates, and its axis.
#[derive(Clone, Copy)]
struct Edge {
    code: EdgeCode,
    at: [u8; 3],
    axis: u8,
}

impl Edge {
    fn at(&self) -> UVec3 {
        UVec3::from(self.at.map(u32::from))
    }
}

/// A block's samples and inside flags.
struct Sampled<'a> {
    iso: f64,
    lo: UVec3,
    /// Samples per axis.
    n: UVec3,
    /// The grid's last sample index per axis.
    last: UVec3,
    stride: [usize; 3],
    vals: &'a [f64],
    /// Bit i of `rows[j + n.y · k]`: sample (i, j, k) is inside.
    rows: &'a [u64],
    /// Per axis and block-local index: the sample lies on the domain's face.
    face: [Vec<bool>; 3],
}

/// Marching cubes over the cells `[lo, hi)` of the grid.
pub(super) fn block(
    field: &Field,
    g: &Grid,
    lo: UVec3,
    hi: UVec3,
    sharp: bool,
    scratch: &mut Scratch,
) -> BlockOut {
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
    let Scratch {
        vals,
        rows,
        edge_ix,
    } = scratch;
    let Some(s) = Sampled::take(&local, iso, lo, hi, last, vals, rows) else {
        return BlockOut::default();
    };
    let (own, foreign) = s.crossed_edges();
    // Only crossed edges are ever looked up: stale entries do no harm.
    edge_ix.resize(3 * s.vals.len(), u32::MAX);
    for (v, e) in own.iter().chain(&foreign).enumerate() {
        edge_ix[e.code.index()] = v as u32;
    }
    let cells = local.cells();
    let (mut out, cap) = place_vertices(&s, &cells, g, &own, &foreign, sharp);
    emit_cells(&s, &cells, g, edge_ix, &cap, sharp, &mut out);
    out
}

impl<'a> Sampled<'a> {
    /// Samples the block's points exactly as the whole grid would, and
    /// sets the inside flags; `None` when no cell is crossed.
    fn take(
        local: &BlockField,
        iso: f64,
        lo: UVec3,
        hi: UVec3,
        last: UVec3,
        vals: &'a mut Vec<f64>,
        rows: &'a mut Vec<u64>,
    ) -> Option<Sampled<'a>> {
        let n = hi - lo + UVec3::ONE;
        let len = (n.x * n.y * n.z) as usize;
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
        // Whole rows at once find the crossed edges and cells.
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
            return None;
        }
        Some(Sampled {
            iso,
            lo,
            n,
            last,
            stride,
            vals,
            rows,
            face,
        })
    }

    /// The inside bits of row (j, k).
    fn row(&self, j: u32, k: u32) -> u64 {
        self.rows[(j + self.n.y * k) as usize]
    }

    /// The crossed edges, by code in ascending order: the block's own, and
    /// those on its upper faces (the neighbours').
    fn crossed_edges(&self) -> (Vec<Edge>, Vec<Edge>) {
        let (n, stride) = (self.n, self.stride);
        let mut own: Vec<Edge> = Vec::new();
        let mut foreign: Vec<Edge> = Vec::new();
        let inner_x = (1u64 << (n.x - 1)) - 1;
        for k in 0..n.z {
            for j in 0..n.y {
                let r = self.row(j, k);
                let cross = [
                    (r ^ (r >> 1)) & inner_x,
                    if j + 1 < n.y {
                        r ^ self.row(j + 1, k)
                    } else {
                        0
                    },
                    if k + 1 < n.z {
                        r ^ self.row(j, k + 1)
                    } else {
                        0
                    },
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
                                code: EdgeCode::new(s, a),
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
        (own, foreign)
    }
}

/// Every crossed edge's vertex, on the true surface, and which of them are
/// caps (on the domain's faces); the lower-face table for the neighbours
/// below and the owners of the copies. With `sharp`, the copies are refined
/// too: the feature test needs their normals.
fn place_vertices(
    s: &Sampled<'_>,
    cells: &Cells<'_>,
    g: &Grid,
    own: &[Edge],
    foreign: &[Edge],
    sharp: bool,
) -> (BlockOut, Vec<bool>) {
    let (iso, lo, n, last, stride, vals) = (s.iso, s.lo, s.n, s.last, s.stride, s.vals);
    let key_of = |p: UVec3, a: usize| g.index(p.x, p.y, p.z) as u64 * 3 + a as u64;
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
    // mesh takes the owner's): they keep the start, unrefined, unless the
    // feature test needs their normals.
    for (v, e) in own.iter().chain(foreign).enumerate() {
        let copy = v >= own.len() && !sharp;
        let (sa, a, la) = (e.code.sample(), e.axis as usize, e.at());
        let sb = sa + stride[a];
        let mut lb = la;
        lb[a] += 1;
        let a_inside = s.row(la.y, la.z) >> la.x & 1 == 1;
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
            // Its normal is that of the face the edge runs into.
            let mut normal = DVec3::ZERO;
            normal[a] = if pout[a] == 0 { -1.0 } else { 1.0 };
            (xout + (xin - xout) * 1e-7, normal, true)
        } else if copy {
            (
                xin + (xout - xin) * t0.clamp(1e-7, 1.0 - 1e-7),
                DVec3::ZERO,
                false,
            )
        } else {
            // Only the few primitives near this edge (the block's bins).
            let near = cells.at(la);
            let (pos, grad) = refine(|x| near.value_and_gradient(x), xin, xout, t0, iso);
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
    (out, cap)
}

/// The triangles of every crossed cell, with loop centres moved onto the
/// surface (or kept on a cap).
fn emit_cells(
    s: &Sampled<'_>,
    cells: &Cells<'_>,
    g: &Grid,
    edge_ix: &[u32],
    cap: &[bool],
    sharp: bool,
    out: &mut BlockOut,
) {
    let (iso, n, stride, vals, face) = (s.iso, s.n, s.stride, s.vals, &s.face);
    let mut lp_pos: Vec<DVec3> = Vec::with_capacity(12);
    let mut lp_nrm: Vec<DVec3> = Vec::with_capacity(12);
    let inner_x = (1u64 << (n.x - 1)) - 1;
    // Sample offsets of a cell's corners from its lowest corner, and of
    // its edges' codes from its lowest corner's.
    let corner = CORNERS
        .map(|o| usize::from(o[0]) + stride[1] * usize::from(o[1]) + stride[2] * usize::from(o[2]));
    let edge_code: [usize; 12] = std::array::from_fn(|e| 3 * corner[EDGES[e][0] as usize] + e / 4);
    // The value the face decider sees at a cell's corner.
    let decider = |base: usize, i: usize, j: usize, k: usize, c: usize| {
        let [ox, oy, oz] = CORNERS[c].map(usize::from);
        let at = base + corner[c];
        if face[0][i + ox] || face[1][j + oy] || face[2][k + oz] {
            vals[at].min(iso) - 1.0
        } else {
            vals[at]
        }
    };
    let h = g.step.x;
    for k in 0..n.z - 1 {
        for j in 0..n.y - 1 {
            // The four rows of the cells' corners; a cell is crossed when
            // its eight bits are neither all set nor all clear.
            let rr = [
                s.row(j, k),
                s.row(j + 1, k),
                s.row(j, k + 1),
                s.row(j + 1, k + 1),
            ];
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
                let cell = UVec3::new(i, j, k);
                let at = s.lo + cell;
                let corner = g.point(at.x, at.y, at.z);
                let feature = |out: &mut BlockOut, lp: &[u32]| {
                    // One loop only: fans of two loops in a cell might cross.
                    if !sharp
                        || cs.loops.len() > 1
                        || !spreads(lp.len(), |i| out.normal[lp[i] as usize].as_dvec3())
                    {
                        return None;
                    }
                    lp_pos.clear();
                    lp_nrm.clear();
                    lp_pos.extend(lp.iter().map(|&v| out.pos[v as usize]));
                    lp_nrm.extend(lp.iter().map(|&v| out.normal[v as usize].as_dvec3()));
                    let room = Room::new(
                        corner,
                        h,
                        at.cmpeq(UVec3::ZERO).into(),
                        (at + UVec3::ONE).cmpeq(s.last).into(),
                    );
                    let surface = lp.iter().any(|&v| !cap[v as usize]);
                    let near = cells.at(cell);
                    let f = |x| near.value_and_gradient(x);
                    let x = feature_vertex(&lp_pos, &lp_nrm, room, surface.then_some(iso), f)?;
                    let m = lp_nrm.iter().sum::<DVec3>().normalize_or_zero();
                    out.pos.push(x);
                    out.normal.push(m.as_vec3());
                    out.features.push(out.pos.len() as u32 - 1);
                    Some(out.pos.len() as u32 - 1)
                };
                let centre = |out: &mut BlockOut, lp: &[u32]| {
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
                            // Kept in the cell: a centre outside it could
                            // put its fan through the neighbour's triangles.
                            let near = cells.at(cell);
                            let f = |x| near.value_and_gradient(x);
                            let p = project(f, c, iso, h).clamp(corner, corner + DVec3::splat(h));
                            (p, (-f(p).1).normalize_or_zero())
                        }
                    };
                    out.pos.push(pos);
                    out.normal.push(normal.as_vec3());
                    out.pos.len() as u32 - 1
                };
                emit(cs, out, edge_vertex, centre, feature);
            }
        }
    }
}

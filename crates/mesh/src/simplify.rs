//! Fewer triangles where the surface is flat: half-edge collapses, a vertex
//! moved onto a neighbour, so every vertex stays where the polygonizer put
//! it, on the surface. What a collapse may cost is the new triangles'
//! distance from the surface, estimated from the exact normals at their
//! corners: a triangle whose smallest enclosing circle has radius r, on a
//! surface whose normals turn by κ per unit length, lies within r²κ/2 of
//! it. Creases and caps, where the normals jump, keep their triangles.
//!
//! A collapse is refused unless the mesh stays closed and 2-manifold: the
//! two ends may share no neighbour but the two across the edge (the link
//! condition), no triangle may fold over or repeat another. Collapses run
//! in passes: each vertex whose surroundings changed proposes its
//! cheapest neighbour, proposals are taken in vertex order with the
//! current mesh rechecked, and a vertex moves or receives once per pass.
//! The order is fixed, so the result is the same on any thread count.

use crate::Mesh;
use blobtree_field::closest_on_triangle;
use glam::DVec3;
use rayon::prelude::*;

/// What [`Mesh::simplify`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SimplifyReport {
    /// Triangles before.
    pub before: usize,
    /// Triangles after.
    pub after: usize,
    /// Passes over the mesh.
    pub passes: usize,
}

/// A pass that removes fewer than this fraction of the vertices is the last.
const MIN_GAIN: f64 = 0.01;
/// The most passes.
const MAX_PASSES: usize = 32;
/// Neighbours a vertex tries per pass, cheapest first.
const TRIES: usize = 3;
/// The estimate's share of the deviation asked for. The normals at the
/// corners miss curvature that changes inside a triangle: on blobs_N1000
/// at 256 the worst deviation `blobtree check` measured was up to 2.5
/// times the estimate.
const SAFETY: f64 = 0.4;
/// No triangle wider than this many (estimate) tolerances: the normals at
/// three far corners can agree across a bump between them.
const MAX_SPAN: f64 = 16.0;
/// New triangles' normals must stay this close to the surface normals at
/// their corners (cosine): no fold, no sliver standing across the surface.
const FACE_COS: f64 = 0.5;

impl Mesh {
    /// Collapses edges while every triangle stays within `max_deviation`
    /// (in the mesh's units) of the surface, by the estimate from the
    /// vertex normals, held to 0.4 of the bound (a factor measured against
    /// the traced surface). Vertices keep their positions, normals and
    /// colours; unused vertices are dropped; the mesh stays closed and
    /// 2-manifold where it was. A bound that is not a positive number
    /// changes nothing.
    pub fn simplify(&mut self, max_deviation: f64) -> SimplifyReport {
        let before = self.triangles.len();
        let tolerance = SAFETY * max_deviation;
        let mut passes = 0;
        if tolerance > 0.0 && tolerance.is_finite() && !self.triangles.is_empty() {
            let mut alive = vec![true; self.triangles.len()];
            let mut live: Vec<u32> = (0..self.triangles.len() as u32).collect();
            let mut err = vec![0.0; self.positions.len()];
            let mut dirty = vec![true; self.positions.len()];
            while passes < MAX_PASSES {
                passes += 1;
                let removed = self.pass(&live, &mut alive, &mut err, &mut dirty, tolerance);
                live.retain(|&t| alive[t as usize]);
                if (removed as f64) < MIN_GAIN * self.positions.len() as f64 {
                    break;
                }
            }
            self.compact(&alive);
        }
        SimplifyReport {
            before,
            after: self.triangles.len(),
            passes,
        }
    }

    /// One pass over the `live` triangles; returns the vertices removed.
    /// Only `dirty` vertices (whose surroundings changed since their last
    /// try) propose, each its few cheapest neighbours.
    fn pass(
        &mut self,
        live: &[u32],
        alive: &mut [bool],
        err: &mut [f64],
        dirty: &mut [bool],
        tol: f64,
    ) -> usize {
        let n = self.positions.len();
        // Live triangles per vertex (CSR, by a counting sort).
        let mut start = vec![0u32; n + 1];
        for &t in live {
            for &v in &self.triangles[t as usize] {
                start[v as usize + 1] += 1;
            }
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut adj = vec![0u32; start[n] as usize];
        for &t in live {
            for &v in &self.triangles[t as usize] {
                adj[fill[v as usize] as usize] = t;
                fill[v as usize] += 1;
            }
        }
        let around = |v: u32| &adj[start[v as usize] as usize..start[v as usize + 1] as usize];
        // Each vertex's cheapest neighbours by the curvature along the edge.
        let proposals: Vec<(u32, [u32; TRIES])> = (0..n as u32)
            .into_par_iter()
            .filter(|&v| dirty[v as usize] && !around(v).is_empty())
            .map(|v| {
                let nv = self.normals[v as usize].as_dvec3();
                let pv = self.positions[v as usize];
                let mut best = [(f64::INFINITY, u32::MAX); TRIES];
                for &t in around(v) {
                    for &u in &self.triangles[t as usize] {
                        if u == v || best.iter().any(|b| b.1 == u) {
                            continue;
                        }
                        let nu = self.normals[u as usize].as_dvec3();
                        let cost = (self.positions[u as usize] - pv).length() * (nu - nv).length();
                        // Insert, keeping the few cheapest in order.
                        let mut c = (cost, u);
                        for b in best.iter_mut() {
                            if c < *b {
                                std::mem::swap(b, &mut c);
                            }
                        }
                    }
                }
                (v, best.map(|b| b.1))
            })
            .collect();
        // Taken in vertex order, which is block order: neighbours are near
        // in memory. Taking the cheapest first gave the same count and
        // deviation on blobs_N1000 at 256, 4 times slower (cache misses).
        let mut busy = vec![false; n];
        let mut removed = 0;
        for (v, us) in proposals {
            if busy[v as usize] {
                continue;
            }
            let mut waited = false;
            let mut done = false;
            for u in us.into_iter().filter(|&u| u != u32::MAX) {
                if busy[u as usize] {
                    waited = true;
                } else if self.collapse(v, u, around(v), around(u), alive, err, tol) {
                    busy[v as usize] = true;
                    busy[u as usize] = true;
                    removed += 1;
                    for &t in around(v) {
                        for w in self.triangles[t as usize] {
                            dirty[w as usize] = true;
                        }
                    }
                    done = true;
                    break;
                }
            }
            if !done && !waited {
                dirty[v as usize] = false;
            }
        }
        removed
    }

    /// Moves `v` onto `u` if the checks allow it. `tv` and `tu` hold the
    /// triangles at `v` and `u` (some may be dead, some may have changed
    /// corners since they were listed); `err` bounds how far each vertex's
    /// fan may be from the vertices it absorbed.
    #[allow(clippy::too_many_arguments)]
    fn collapse(
        &mut self,
        v: u32,
        u: u32,
        tv: &[u32],
        tu: &[u32],
        alive: &mut [bool],
        err: &mut [f64],
        tol: f64,
    ) -> bool {
        let live = |t: &&u32| alive[**t as usize];
        // The two triangles across the edge.
        let shared = tv
            .iter()
            .filter(live)
            .filter(|&&t| self.triangles[t as usize].contains(&u))
            .count();
        if shared != 2 {
            return false;
        }
        // Link condition: the ends share only the two opposite corners.
        let (mut rv, mut ru) = (Ring::default(), Ring::default());
        if !rv.fill(tv.iter().filter(live), &self.triangles, v)
            || !ru.fill(tu.iter().filter(live), &self.triangles, u)
        {
            return false;
        }
        let common = rv.items().iter().filter(|w| ru.items().contains(w)).count();
        if common != 2 {
            return false;
        }
        // Every moved triangle: not folded, close to the surface, new; and
        // the removed vertex (on the surface) close to them.
        let pv = self.positions[v as usize];
        let mut dv = f64::INFINITY;
        for &t in tv.iter().filter(live) {
            let tri = self.triangles[t as usize];
            if tri.contains(&u) {
                continue;
            }
            let moved = tri.map(|w| if w == v { u } else { w });
            if !self.fits(moved, tri, tol) {
                return false;
            }
            let [a, b, c] = moved.map(|i| self.positions[i as usize]);
            dv = dv.min((closest_on_triangle(pv, a, b, c) - pv).length());
            let mut key = moved;
            key.sort_unstable();
            let twin = tu.iter().filter(live).any(|&s| {
                let mut k = self.triangles[s as usize];
                k.sort_unstable();
                k == key
            });
            if twin {
                return false;
            }
        }
        let e = err[u as usize].max(err[v as usize] + dv);
        let within = e <= tol;
        if !within {
            return false;
        }
        err[u as usize] = e;
        for &t in tv {
            if !alive[t as usize] {
                continue;
            }
            let tri = &mut self.triangles[t as usize];
            if tri.contains(&u) {
                alive[t as usize] = false;
            } else {
                for w in tri.iter_mut() {
                    if *w == v {
                        *w = u;
                    }
                }
            }
        }
        true
    }

    /// Whether triangle `moved` (which was `old`) keeps its facing and lies
    /// within `tol` of the surface by the normals' estimate.
    fn fits(&self, moved: [u32; 3], old: [u32; 3], tol: f64) -> bool {
        let p = moved.map(|i| self.positions[i as usize]);
        let m = moved.map(|i| self.normals[i as usize].as_dvec3());
        let face = (p[1] - p[0]).cross(p[2] - p[0]);
        let area2 = face.length();
        if area2 <= 0.0 {
            return false;
        }
        let f = face / area2;
        let q = old.map(|i| self.positions[i as usize]);
        if f.dot((q[1] - q[0]).cross(q[2] - q[0])) <= 0.0 {
            return false;
        }
        if m.iter().any(|n| f.dot(*n) < FACE_COS) {
            return false;
        }
        // Curvature: the largest turn of the normal per unit length.
        let mut kappa: f64 = 0.0;
        for k in 0..3 {
            let (a, b) = (k, (k + 1) % 3);
            let len = (p[b] - p[a]).length();
            kappa = kappa.max((m[b] - m[a]).length() / len);
        }
        let r = enclosing_radius(p);
        r <= MAX_SPAN * tol && 0.5 * r * r * kappa <= tol
    }

    /// Drops dead triangles and the vertices no triangle uses, keeping the
    /// order of both.
    fn compact(&mut self, alive: &[bool]) {
        let mut used = vec![false; self.positions.len()];
        let mut tris = Vec::with_capacity(self.triangles.len());
        let mut mats = Vec::new();
        for (t, tri) in self.triangles.iter().enumerate() {
            if alive[t] {
                tris.push(*tri);
                if let Some(&m) = self.triangle_materials.get(t) {
                    mats.push(m);
                }
                for &v in tri {
                    used[v as usize] = true;
                }
            }
        }
        let mut index = vec![u32::MAX; self.positions.len()];
        let mut next = 0u32;
        for (v, &u) in used.iter().enumerate() {
            if u {
                index[v] = next;
                next += 1;
            }
        }
        fn kept<T: Copy>(all: &[T], used: &[bool]) -> Vec<T> {
            all.iter()
                .zip(used)
                .filter(|p| *p.1)
                .map(|p| *p.0)
                .collect()
        }
        self.positions = kept(&self.positions, &used);
        self.normals = kept(&self.normals, &used);
        self.colors = kept(&self.colors, &used);
        self.triangles = tris
            .into_iter()
            .map(|t| t.map(|v| index[v as usize]))
            .collect();
        if !self.triangle_materials.is_empty() {
            self.triangle_materials = mats;
        }
    }
}

/// The distinct neighbours of a vertex, on the stack: a vertex with more
/// than [`Ring::MAX`] is not moved.
struct Ring {
    len: usize,
    items: [u32; Ring::MAX],
}

impl Default for Ring {
    fn default() -> Ring {
        Ring {
            len: 0,
            items: [0; Ring::MAX],
        }
    }
}

impl Ring {
    const MAX: usize = 48;

    fn items(&self) -> &[u32] {
        &self.items[..self.len]
    }

    /// The corners of `tris` other than `me`; false when too many.
    fn fill<'a>(&mut self, tris: impl Iterator<Item = &'a u32>, all: &[[u32; 3]], me: u32) -> bool {
        for &t in tris {
            for w in all[t as usize] {
                if w != me && !self.items().contains(&w) {
                    if self.len == Ring::MAX {
                        return false;
                    }
                    self.items[self.len] = w;
                    self.len += 1;
                }
            }
        }
        true
    }
}

/// The radius of the smallest circle holding the triangle: half the
/// longest side when the triangle is right or obtuse, else its
/// circumradius.
fn enclosing_radius(p: [DVec3; 3]) -> f64 {
    let e = [p[1] - p[0], p[2] - p[1], p[0] - p[2]];
    let l2 = e.map(|x| x.length_squared());
    let longest = l2[0].max(l2[1]).max(l2[2]);
    if 2.0 * longest >= l2.iter().sum::<f64>() {
        return 0.5 * longest.sqrt();
    }
    let area2 = e[0].cross(e[1]).length();
    (l2[0] * l2[1] * l2[2]).sqrt() / (2.0 * area2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enclosing_radius_of_known_triangles() {
        // Equilateral with side 1: circumradius 1/√3.
        let eq = [
            DVec3::ZERO,
            DVec3::X,
            DVec3::new(0.5, 3f64.sqrt() / 2.0, 0.0),
        ];
        assert!((enclosing_radius(eq) - 1.0 / 3f64.sqrt()).abs() < 1e-12);
        // Obtuse: half the longest side.
        let ob = [
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(1.0, 0.1, 0.0),
        ];
        assert!((enclosing_radius(ob) - 1.0).abs() < 1e-12);
    }
}

//! A scene's mesh as `blobtree mesh` writes it: the polygonized field with
//! the scene's materials, and vertex colours blended the way the tracer
//! blends them. The command line and the live preview's "Save mesh" share
//! it, so the two write the same bytes.

use crate::Scene;
use blobtree_field::{Aabb, Field};
use blobtree_mesh::{polygonize_as, Extraction, Mesh, MeshError, MeshMaterial, SimplifyReport};
use rayon::prelude::*;

impl Scene {
    /// Polygonizes `field` (this scene's compiled tree) over `bounds` at
    /// `resolution` with `extraction`; simplifies within `simplify` cells
    /// when given; then colours the vertices and assigns each triangle the
    /// material that weighs most at its centre. `progress` gets (blocks
    /// done, blocks).
    pub fn polygonize(
        &self,
        field: &Field,
        bounds: &Aabb,
        resolution: u32,
        extraction: Extraction,
        simplify: Option<f64>,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<(Mesh, Option<SimplifyReport>), MeshError> {
        let tree = self.blob_tree();
        let shading = self.linear_shading();
        // One material for every primitive: a constant colour, no blending.
        let mut names = std::collections::BTreeSet::new();
        tree.for_each_material("tree", &mut |_, m| {
            names.insert(m.map(str::to_string));
        });
        let uniform = (names.len() == 1).then(|| {
            let name = names.iter().next().expect("one name").as_deref();
            rgb(shading.material(name).color)
        });
        let cell = bounds.size().max_element() / f64::from(resolution.max(2) - 1);
        let uniform_colour = |_: glam::DVec3| uniform.unwrap_or_default();
        let mut mesh = polygonize_as(
            field,
            bounds,
            resolution,
            extraction,
            // Blended colours wait for the final vertices (after simplifying).
            uniform.is_some().then_some(&uniform_colour as _),
            progress,
        )?;
        let simplified = match (simplify, mesh.grid) {
            (Some(cells), Some(grid)) => Some(mesh.simplify(cells * grid.step.max_element())),
            _ => None,
        };
        if uniform.is_none() {
            mesh.colors = blended_colours(
                &mesh,
                |p| {
                    // The outward normal, for slope patterns.
                    let n = -field.gradient(p).normalize_or_zero();
                    shading.blended_material(field, p, n).map(|m| rgb(m.color))
                },
                |p| {
                    // The nearest leaf's material, looked for wider as the
                    // triangles' are below.
                    let name = [1.0, 8.0, 64.0]
                        .iter()
                        .find_map(|k| field.material_near(p, k * cell));
                    let n = -field.gradient(p).normalize_or_zero();
                    rgb(shading.material(name).at(p, n).color)
                },
            );
        }
        // The scene's materials, each triangle with the one that weighs most
        // at its centre: an OBJ group per material (a glTF keeps one
        // primitive, its colours in COLOR_0).
        let used: Vec<Option<String>> = names.into_iter().collect();
        let materials = used
            .iter()
            .map(|n| {
                let m = shading.material(n.as_deref());
                let (metallic, roughness) = m.metallic_roughness();
                MeshMaterial {
                    name: n.clone().unwrap_or_else(|| crate::DEFAULT_MATERIAL.into()),
                    color: rgb(m.color),
                    metallic,
                    roughness,
                }
            })
            .collect();
        if used.len() == 1 {
            mesh.assign_materials(materials, |_| 0);
        } else {
            // A triangle's centre is within a cell of the surface.
            let tol = cell;
            let default = used.iter().position(Option::is_none).unwrap_or(0) as u32;
            // Where the mesh box cuts the model, the nearest surface is
            // further: look wider until a leaf is found.
            mesh.assign_materials(materials, |[a, b, c]| {
                let p = (a + b + c) / 3.0;
                let name = [1.0, 8.0, 64.0]
                    .iter()
                    .find_map(|k| field.material_near(p, k * tol));
                used.iter()
                    .position(|n| n.as_deref() == name)
                    .map_or(default, |i| i as u32)
            });
        }
        Ok((mesh, simplified))
    }
}

/// Each vertex's colour as the tracer blends it there (`at`). A vertex off
/// the surface, where no leaf contributes (a crease's feature vertex, a
/// tenth of a cell off at most), takes the mean colour of its neighbours
/// that are on it: the surface around it; one with no such neighbour
/// takes the nearest leaf's (`near`).
fn blended_colours(
    mesh: &Mesh,
    at: impl Fn(glam::DVec3) -> Option<[f32; 3]> + Sync,
    near: impl Fn(glam::DVec3) -> [f32; 3] + Sync,
) -> Vec<[f32; 3]> {
    let found: Vec<Option<[f32; 3]>> = mesh.positions.par_iter().map(|p| at(*p)).collect();
    if found.iter().all(Option::is_some) {
        return found.into_iter().flatten().collect();
    }
    // Sums of the neighbours' colours, in triangle order (deterministic).
    let mut sums = vec![([0.0f32; 3], 0u32); found.len()];
    for t in &mesh.triangles {
        for k in 0..3 {
            let (i, j) = (t[k] as usize, t[(k + 1) % 3] as usize);
            for (a, b) in [(i, j), (j, i)] {
                if let (None, Some(c)) = (found[a], found[b]) {
                    let s = &mut sums[a];
                    for (sq, cq) in s.0.iter_mut().zip(c) {
                        *sq += cq;
                    }
                    s.1 += 1;
                }
            }
        }
    }
    found
        .par_iter()
        .zip(&sums)
        .zip(&mesh.positions)
        .map(|((f, (s, n)), p)| match (f, n) {
            (Some(c), _) => *c,
            (None, 0) => near(*p),
            (None, n) => s.map(|x| x / *n as f32),
        })
        .collect()
}

/// A material colour as a mesh file stores it: each channel in [0, 1]
/// (POV-Ray's colours may be negative or over 1; glTF's may not).
fn rgb(c: glam::DVec3) -> [f32; 3] {
    c.clamp(glam::DVec3::ZERO, glam::DVec3::ONE)
        .as_vec3()
        .to_array()
}

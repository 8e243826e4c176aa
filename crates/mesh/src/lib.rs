//! # blobtree-mesh
//!
//! Watertight marching cubes over a compiled field: a case table derived
//! from the cube's faces ([`cases`]), sparse blocks pruned by the field
//! bound, vertices refined onto the true surface, and the mesh's topology.

pub mod cases;
mod check;
mod intersect;
mod io;
mod mesh;
mod polygonize;
mod read;
mod sequence;
mod simplify;

pub use check::{
    check, random_rays, CheckReport, MeshBvh, RayCheck, RayChecker, GRAZING_COS, SHEET_CELLS,
};
pub use io::{Format, GRID_KEY};
pub use mesh::{Mesh, MeshMaterial, Topology};
pub use polygonize::{
    available_memory, check_memory, estimate, march_samples, polygonize, polygonize_as,
    polygonize_with, Colorer, Estimate, Extraction, MeshError, MeshSettings, MAX_RESOLUTION,
};
pub use sequence::{encode_sequence, write_sequence};
pub use simplify::SimplifyReport;

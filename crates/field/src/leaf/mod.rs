//! Leaves that live in a file of their own, the layout every leaf kind is
//! moving to: a leaf's geometry, its value, bounds and ray hits in one
//! place, and one line in [`crate::Shape`] to register it.

mod julia;
mod mesh;

pub use julia::{Algebra, JuliaFractal, JuliaMap};
pub use mesh::{MeshError, MeshHit, MeshSource, TriangleMesh};

#[cfg(test)]
pub(crate) use mesh::tests;

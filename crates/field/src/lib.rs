//! # blobtree-field
//!
//! The BlobTree model and its evaluation.
//!
//! - [`BlobTree`] / [`Node`] / [`Primitive`] are the authoring form: plain,
//!   serde-able data that scene files map onto.
//! - [`Field::compile`] validates a tree and flattens it into an immutable
//!   tape (`Send + Sync`, cheap to clone) that evaluates values, analytic
//!   gradients, batches and conservative interval bounds.
//! - [`Field::prune`] restricts a field to a box using an obvhs BVH over
//!   the primitives' supports: the evaluation cost per point becomes the
//!   number of primitives that reach the box, not the total.
//! - [`Reference`] walks the tree directly; it is what the compiled form is
//!   tested against.
//!
//! The surface is `F(x) = iso`, inside where `F > iso`.

mod aabb;
mod algebraic;
mod atomic;
mod bins;
mod bvh;
pub use bvh::{outlier_limit, split_outliers, Bvh, Split, BVH_MIN_ITEMS};
mod compile;
mod custom;
mod distance;
mod eval;
mod fractal;
mod function;
mod grid;
mod interval;
mod leaf;
mod line;
mod local;
pub mod noise;
pub mod ops;
mod potential;
mod primitive;
mod prune;
mod ray;
mod reference;
mod shape;
mod shape_leaf;
mod skeleton;
mod slope;
mod superquadric;
mod surface;
mod terms;
mod tree;
mod validate;
mod view;
mod warp;

pub use aabb::Aabb;
pub use algebraic::{
    poly_along, poly_bound, poly_gradient, poly_value, Quadric, Term, MAX_POLY_DEGREE,
};
pub use atomic::{temp_path, write_atomic};
pub use compile::{CompileError, Field};
pub use custom::{CustomLeaf, Leaf};
pub use fractal::MAX_FRACTAL_ITERATIONS;
pub use function::{
    Function, FunctionError, FunctionPart, FunctionTape, BUILTINS, MAX_INSTRUCTIONS, MAX_NESTING,
};
pub use grid::Grid;
pub use interval::Interval;
pub use leaf::{Algebra, JuliaFractal, JuliaMap, MeshError, MeshHit, MeshSource, TriangleMesh};
pub use line::QuadraticPiece;
pub use local::{BlockField, CellField, Cells};
pub use potential::{Potential, ALL_POTENTIALS, GAUSSIAN_CUT, INVERSE_SQUARE_Q_MIN};
pub use ray::{Hit, Ray, RaySurface};
pub use reference::Reference;
pub use shape::{Shape, SHAPE_KINDS};
pub use shape_leaf::ShapeLeaf;
pub use skeleton::{closest_on_triangle, Skeleton};
pub use tree::{BlobTree, Node, Primitive, Transform, TreeStats, MAX_DEPTH};
pub use validate::ModelError;
pub use view::{Child, NodeId, NodeView, Rule};
pub use warp::Warp;

// The facade and downstream crates name glam types in this API.
pub use glam;

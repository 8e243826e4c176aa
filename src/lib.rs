//! # blobtree
//!
//! A BlobTree implicit-modelling kernel: skeletal primitives with
//! potential functions, blended, combined by CSG, transformed and warped;
//! compiled into a fast field evaluator with interval bounds and pruning.
//!
//! This facade re-exports the workspace's crates so that a user needs one
//! dependency:
//!
//! - [`field`]: the model ([`BlobTree`], [`Node`], [`Primitive`], ...) and
//!   its compiled evaluator ([`Field`]);
//! - [`scene`]: scene files (RON / JSON) with located errors.
//!
//! ```
//! use blobtree::{BlobTree, Field, Node, Potential, Primitive, Skeleton};
//! use blobtree::glam::DVec3;
//!
//! let ball = |x: f64| Node::Primitive(Primitive {
//!     skeleton: Skeleton::Point { center: DVec3::new(x, 0.0, 0.0) },
//!     potential: Potential::Wyvill,
//!     radius: 2.0,
//!     strength: 1.0,
//!     material: None,
//! });
//! let tree = BlobTree { root: Node::Blend { children: vec![ball(-0.6), ball(0.6)] }, iso: 0.5 };
//! let field = Field::compile(&tree)?;
//! // Between two blended balls the field exceeds iso: they have merged.
//! assert!(field.value(DVec3::ZERO) > field.iso());
//! # Ok::<(), blobtree::CompileError>(())
//! ```

pub use blobtree_field as field;
pub use blobtree_field::{
    glam, Aabb, BlobTree, CompileError, Field, Interval, ModelError, Node, Potential, Primitive,
    Reference, Skeleton, Transform, Warp,
};
pub use blobtree_mesh as mesh;
pub use blobtree_scene as scene;
pub use blobtree_trace as trace;

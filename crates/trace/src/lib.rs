//! # blobtree-trace
//!
//! Ray tracing of BlobTree surfaces.

pub mod roots;

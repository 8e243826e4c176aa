//! # blobtree-trace
//!
//! Ray tracing of BlobTree surfaces: `F(O + t d) = iso`.
//!
//! - Blends of point and ellipsoid primitives with polynomial potentials
//!   are solved exactly span by span ([`roots`]: closed forms, Laguerre,
//!   Sturm-certified counts).
//! - Every other field is traced robustly: interval bounds over pieces of
//!   the ray, then regula falsi.
//! - Union, intersection and difference combine inside-interval lists;
//!   transforms move the ray, and shared subtrees stay shared.
//! - [`render()`] shades with Blinn-Phong, hard shadows and reflections,
//!   in parallel over tiles and deterministically.

mod bounded;
mod camera;
mod cells;
mod crackle;
mod exact;
mod fog;
mod fractal;
pub mod intervals;
mod material;
mod normal;
mod pattern;
mod pigment;
mod png;
mod render;
mod robust;
pub mod roots;
mod shade;
mod shapes;
mod tracer;
mod warp;

pub use camera::{Camera, CameraBasis};
pub use crackle::Crackle;
pub use fog::{Fog, FogTurbulence, GroundFog};
pub use material::{
    fresnel, Fade, Light, Material, ReflectionRule, TextureMap, VariableReflection,
};
pub use normal::{BumpRule, Normal};
pub use pattern::{Channel, Pattern, PatternContext, Placed, Wave};
pub use pigment::{Pigment, Rgbft};
pub use png::{encode_rgb8, stitch, write_apng, PART_KEY};
pub use render::{
    render, render_cancellable, render_with_progress, Encoding, Image, Part, Region, RenderError,
    RenderSettings, Shading, MAX_SAMPLES, MAX_SIDE,
};
pub use tracer::Tracer;
pub use warp::{PatternWarp, TurbulenceWarp};

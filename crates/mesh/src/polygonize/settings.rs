//! What a polygonization may be asked, refused before any work: the
//! settings, their limits, and the size estimate behind the memory check.

use blobtree_field::{Aabb, Field};
use rayon::prelude::*;

/// Polygonizer settings, as scene files give them.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct MeshSettings {
    /// Box to mesh; the field's support when absent.
    pub bounds: Option<Aabb>,
    /// Samples per axis along the longest side.
    pub resolution: u32,
    /// Sharp creases (true) or plain marching cubes (false); absent, sharp
    /// where the field has creases.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub sharp: Option<bool>,
    /// Simplify where flat, keeping within this many cells of the surface
    /// ([`crate::Mesh::simplify`]); absent, every marching-cubes triangle.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub simplify: Option<f64>,
}

impl Default for MeshSettings {
    fn default() -> Self {
        MeshSettings {
            bounds: None,
            resolution: 128,
            sharp: None,
            simplify: None,
        }
    }
}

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
const COARSE: u32 = 16;

/// Refuses a simplification bound that is not a positive number of cells.
pub(super) fn check_simplify(cells: Option<f64>) -> Result<(), MeshError> {
    match cells {
        Some(d) if !(d.is_finite() && d > 0.0) => Err(MeshError::Settings(format!(
            "simplify takes the largest deviation in cells, a positive number; got {d}"
        ))),
        _ => Ok(()),
    }
}

pub(super) fn check_settings(bounds: &Aabb, resolution: u32) -> Result<(), MeshError> {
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
    // The octree's first two levels split the work: 64 boxes in parallel,
    // the same cells as one descent.
    let quarter: Vec<Aabb> = bounds.octants().iter().flat_map(|o| o.octants()).collect();
    let cells: u64 = quarter
        .par_iter()
        .map(|b| {
            let mut n = 0u64;
            field.surface_cells(b, COARSE.trailing_zeros() - 2, &mut |_| n += 1);
            n
        })
        .sum();
    let scale = f64::from(resolution) / f64::from(COARSE);
    let triangles = (cells as f64 * 3.5 * scale * scale) as u64;
    Ok(Estimate {
        triangles,
        bytes: triangles * BYTES_PER_TRIANGLE + (64 << 20),
    })
}

/// Memory the operating system says is available, in bytes (Linux's
/// `MemAvailable`); `u64::MAX` where it does not say.
pub fn available_memory() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemAvailable:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<u64>().ok())
        })
        .map_or(u64::MAX, |kb| kb * 1024)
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

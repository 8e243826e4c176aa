//! Warps: how a pattern's point moves before the pattern is read
//! (POV-Ray's `warp { }` blocks and the transforms between them).

use blobtree_field::noise::Turbulence;
use glam::{DAffine3, DVec3};

/// A turbulence warp: the point moves by `amount` (per axis) times the
/// turbulence sum of [`blobtree_field::noise::vector`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct TurbulenceWarp {
    /// How far, per axis.
    pub amount: DVec3,
    /// Octaves, omega and lambda.
    pub sum: Turbulence,
}

impl TurbulenceWarp {
    /// `p` moved by the warp.
    pub fn apply(&self, p: DVec3) -> DVec3 {
        if self.amount == DVec3::ZERO {
            return p;
        }
        p + self.sum.vector(p) * self.amount
    }
}

/// A change of the point before the pattern is read, as POV-Ray's
/// `warp { }` blocks and the transforms between them.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum PatternWarp {
    /// An affine map of the point (a transform's inverse).
    Transform(DAffine3),
    /// `warp { turbulence ... }`.
    Turbulence(TurbulenceWarp),
    /// `warp { repeat <w> offset <o> flip <f> }`: space cut into slabs of
    /// width `width` along `axis`, each showing the first one, moved by
    /// `offset` per slab, and every other one mirrored where `flip` is −1.
    Repeat {
        /// The axis (0, 1 or 2).
        axis: usize,
        /// The slab's width (> 0).
        width: f64,
        /// How far each slab moves from the one before.
        offset: DVec3,
        /// −1 on the axes every other slab mirrors, else 1.
        flip: DVec3,
    },
    /// `warp { planar <n>, d }`: the point dropped onto the plane
    /// n · p = d (n unit), so that the pattern stays the same along n.
    Planar {
        /// The plane's unit normal.
        normal: DVec3,
        /// Its distance from the origin.
        distance: f64,
    },
}

impl PatternWarp {
    /// `p` after the warp.
    pub fn apply(&self, p: DVec3) -> DVec3 {
        match self {
            PatternWarp::Transform(m) => m.transform_point3(p),
            PatternWarp::Turbulence(t) => t.apply(p),
            PatternWarp::Repeat {
                axis,
                width,
                offset,
                flip,
            } => {
                let n = (p[*axis] / width).floor();
                let mut q = p;
                q[*axis] -= n * width;
                if (n as i64) & 1 != 0 {
                    q *= *flip;
                    if flip[*axis] < 0.0 {
                        q[*axis] += width;
                    }
                }
                q + n * *offset
            }
            PatternWarp::Planar { normal, distance } => p - (p.dot(*normal) - distance) * *normal,
        }
    }
}

//! Watertightness of the case table on chosen values: every corner-sign
//! configuration alone and among random neighbours, and corners exactly
//! at iso (scikit-image #8116 and #8109 are the known failures there).

use blobtree_mesh::{march_samples, Mesh};
use glam::UVec3;
use proptest::prelude::*;

fn assert_closed(m: &Mesh, what: &str) {
    let t = m.topology();
    assert!(t.is_closed_manifold(), "{what}: {t:?}");
    assert_eq!(t.degenerate_triangles, 0, "{what}");
    // Consistent outward orientation: the enclosed volume is positive.
    if t.triangles > 0 {
        assert!(t.volume > 0.0, "{what}: volume {}", t.volume);
    }
}

/// A 4×4×4 grid whose centre cell has the corner signs of `mask`.
fn grid(mask: u8, neighbours: impl Fn(usize) -> f64) -> Vec<f64> {
    let mut v: Vec<f64> = (0..64).map(neighbours).collect();
    for c in 0..8u32 {
        let (x, y, z) = (1 + (c & 1), 1 + ((c >> 1) & 1), 1 + ((c >> 2) & 1));
        v[(x + 4 * (y + 4 * z)) as usize] = if mask & (1 << c) != 0 { 1.0 } else { -1.0 };
    }
    v
}

#[test]
fn all_256_configurations_alone() {
    for m in 0..=255u8 {
        let mesh = march_samples(UVec3::splat(4), &grid(m, |_| -1.0), 0.0).unwrap();
        assert_closed(&mesh, &format!("mask {m:#010b}"));
        assert_eq!(mesh.triangles.is_empty(), m == 0, "mask {m:#010b}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn all_configurations_with_random_neighbours(m in any::<u8>(), seed in prop::collection::vec(-1.0f64..1.0, 64)) {
        let mesh = march_samples(UVec3::splat(4), &grid(m, |i| seed[i]), 0.0).unwrap();
        assert_closed(&mesh, &format!("mask {m:#010b}"));
    }

    /// Values drawn from {-1, 0, 1} put many corners exactly at iso.
    #[test]
    fn corners_exactly_at_iso(vals in prop::collection::vec(prop_oneof![Just(-1.0f64), Just(0.0), Just(1.0), -1.0f64..1.0], 6 * 6 * 6)) {
        let mesh = march_samples(UVec3::splat(6), &vals, 0.0).unwrap();
        assert_closed(&mesh, "iso corners");
        // No two triangles share all three vertices (no duplicate faces).
        let mut keys: Vec<[u32; 3]> = mesh.triangles.iter().map(|t| { let mut k = *t; k.sort(); k }).collect();
        keys.sort();
        let n = keys.len();
        keys.dedup();
        prop_assert_eq!(keys.len(), n);
    }
}

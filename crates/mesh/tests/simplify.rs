//! Simplification: fewer triangles, every vertex still on the surface,
//! every triangle within the bound, closed, manifold and deterministic.

use blobtree_field::{Aabb, BlobTree, Field, Node, Potential, Primitive, Skeleton};
use blobtree_mesh::{polygonize, Mesh};
use glam::DVec3;

fn point(c: DVec3, r: f64) -> Node {
    Node::Primitive(Primitive {
        skeleton: Skeleton::Point { center: c },
        potential: Potential::Quartic,
        radius: r,
        strength: 1.0,
        material: None,
    })
}

/// Three blobs blended: convex caps, saddles between them.
fn blobs() -> (Field, Aabb) {
    let tree = BlobTree {
        root: Node::Blend {
            children: vec![
                point(DVec3::new(-0.7, 0.0, 0.0), 1.6),
                point(DVec3::new(0.7, 0.1, 0.0), 1.4),
                point(DVec3::new(0.0, 0.9, 0.3), 1.2),
            ],
        },
        iso: 0.25,
    };
    (
        Field::compile(&tree).unwrap(),
        Aabb::cube(DVec3::new(0.0, 0.3, 0.0), 2.0),
    )
}

/// The largest first-order distance |F − iso| / |∇F| from the surface over
/// each triangle's corners, edge midpoints and centroid, in cells.
fn worst_distance(f: &Field, m: &Mesh, h: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.positions[i as usize]);
        for p in [
            a,
            b,
            c,
            (a + b) / 2.0,
            (b + c) / 2.0,
            (c + a) / 2.0,
            (a + b + c) / 3.0,
        ] {
            let (v, g) = f.value_and_gradient(p);
            worst = worst.max((v - f.iso()).abs() / g.length() / h);
        }
    }
    worst
}

#[test]
fn blobs_simplify_within_the_bound() {
    let (f, b) = blobs();
    let full = polygonize(&f, &b, 64, None, &|_, _| {}).unwrap();
    let h = full.grid.unwrap().step.x;
    let t0 = full.topology();
    for (cells, fewer) in [(0.25, 2.0), (0.5, 3.0), (1.0, 5.0)] {
        let mut m = full.clone();
        let r = m.simplify(cells * h);
        let t = m.topology();
        assert_eq!((r.before, r.after), (t0.triangles, t.triangles));
        assert!(t.is_closed_manifold(), "{cells}: {t:?}");
        assert_eq!(
            (t.components, t.euler),
            (t0.components, t0.euler),
            "{cells}"
        );
        assert_eq!(t.degenerate_triangles, 0);
        assert_eq!(m.self_intersections(), 0, "{cells}");
        let ratio = t0.triangles as f64 / t.triangles as f64;
        assert!(ratio >= fewer, "{cells} cells: only {ratio:.2}x fewer");
        // The vertices are the polygonizer's, on the surface.
        for p in &m.positions {
            assert!(full.positions.contains(p));
        }
        let d = worst_distance(&f, &m, h);
        assert!(d <= cells, "{cells} cells: a triangle is {d:.3} cells off");
        // Within the bound everywhere, the volume moves by less than the
        // area times the bound.
        let dv = (t.volume - t0.volume).abs();
        assert!(dv < t0.area * cells * h, "{cells}: volume moved {dv}");
        println!(
            "{cells} cells: {ratio:.2}x fewer, worst {d:.3} cells, volume moved {:.3} % (bound {:.3} %)",
            100.0 * dv / t0.volume,
            100.0 * t0.area * cells * h / t0.volume
        );
    }
}

#[test]
fn the_same_mesh_on_one_and_two_threads() {
    let (f, b) = blobs();
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut m = polygonize(&f, &b, 48, None, &|_, _| {}).unwrap();
            m.simplify(0.5 * m.grid.unwrap().step.x);
            m
        })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn no_bound_no_change() {
    let (f, b) = blobs();
    let full = polygonize(&f, &b, 24, None, &|_, _| {}).unwrap();
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut m = full.clone();
        let r = m.simplify(bad);
        assert_eq!(r.after, r.before);
        assert_eq!(m, full);
    }
}

mod soups {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Any triangle soup, however broken (repeated, degenerate,
        /// non-manifold, NaN), simplifies without a panic and never gains
        /// triangles or vertices.
        #[test]
        fn broken_meshes_do_not_panic(
            pos in prop::collection::vec((-2.0f64..2.0, -2.0f64..2.0, prop_oneof![Just(f64::NAN), -2.0f64..2.0]), 3..40),
            tris in prop::collection::vec((0usize..40, 0usize..40, 0usize..40), 0..80),
            tol in prop_oneof![Just(0.0), 0.001f64..10.0],
        ) {
            let n = pos.len();
            let mut m = Mesh {
                positions: pos.iter().map(|&(x, y, z)| DVec3::new(x, y, z)).collect(),
                normals: pos.iter().map(|&(x, y, z)| DVec3::new(x, y, z).normalize_or_zero().as_vec3()).collect(),
                triangles: tris.iter().map(|&(a, b, c)| [(a % n) as u32, (b % n) as u32, (c % n) as u32]).collect(),
                ..Mesh::default()
            };
            let (t0, v0) = (m.triangles.len(), m.positions.len());
            let r = m.simplify(tol);
            prop_assert_eq!(r.before, t0);
            prop_assert!(m.triangles.len() <= t0 && m.positions.len() <= v0);
            prop_assert!(m.triangles.iter().flatten().all(|&i| (i as usize) < m.positions.len()));
        }
    }
}

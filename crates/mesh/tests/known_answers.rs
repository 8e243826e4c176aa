//! Meshes of shapes with known answers: volumes, distances, topology.

use blobtree_field::{Aabb, BlobTree, Field, Node, Potential, Primitive, Skeleton};
use blobtree_mesh::polygonize;
use glam::DVec3;

fn point(c: DVec3, pot: Potential, r: f64) -> Node {
    Node::Primitive(Primitive {
        skeleton: Skeleton::Point { center: c },
        potential: pot,
        radius: r,
        strength: 1.0,
        material: None,
    })
}

#[test]
fn unit_sphere_at_64() {
    // (1 - q)^2 = 1/4 at q = 1/2: radius R·√½ = 1 for R = √2.
    let tree = BlobTree {
        root: point(DVec3::ZERO, Potential::Quartic, 2f64.sqrt()),
        iso: 0.25,
    };
    let f = Field::compile(&tree).unwrap();
    let m = polygonize(&f, &Aabb::cube(DVec3::ZERO, 1.3), 64, None, &|_, _| {}).unwrap();
    let t = m.topology();
    assert!(t.is_closed_manifold(), "{t:?}");
    assert_eq!((t.components, t.euler), (1, 2));
    assert_eq!(t.degenerate_triangles, 0);
    let want = 4.0 / 3.0 * std::f64::consts::PI;
    assert!(
        (t.volume - want).abs() / want < 0.005,
        "volume {} vs {want}",
        t.volume
    );
    let worst = m
        .positions
        .iter()
        .map(|p| (p.length() - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "vertex off the sphere by {worst}");
    // Outward normals.
    for (p, n) in m.positions.iter().zip(&m.normals) {
        assert!((p.normalize() - n.as_dvec3()).length() < 1e-6);
    }
}

#[test]
fn ring_is_a_torus() {
    let tree = BlobTree {
        root: Node::Primitive(Primitive {
            skeleton: Skeleton::Circle {
                center: DVec3::ZERO,
                normal: DVec3::new(0.2, 1.0, 0.1),
                radius: 1.0,
            },
            potential: Potential::Wyvill,
            radius: 0.8,
            strength: 1.0,
            material: None,
        }),
        iso: 0.5,
    };
    let f = Field::compile(&tree).unwrap();
    let m = polygonize(&f, &Aabb::cube(DVec3::ZERO, 1.6), 64, None, &|_, _| {}).unwrap();
    let t = m.topology();
    assert!(t.is_closed_manifold(), "{t:?}");
    assert_eq!((t.components, t.euler), (1, 0), "{t:?}");
    // Tube radius R/2 = 0.4 around a circle of radius 1: 2π² R r².
    let want = 2.0 * std::f64::consts::PI.powi(2) * 1.0 * 0.4 * 0.4;
    assert!(
        (t.volume - want).abs() / want < 0.03,
        "volume {} vs {want}",
        t.volume
    );
}

#[test]
fn shapes_cut_by_the_domain_are_closed() {
    let tree = BlobTree {
        root: point(DVec3::ZERO, Potential::Quartic, 2.0),
        iso: 0.25,
    };
    let f = Field::compile(&tree).unwrap();
    let m = polygonize(
        &f,
        &Aabb::new(DVec3::splat(-2.0), DVec3::new(0.5, 2.0, 2.0)),
        48,
        None,
        &|_, _| {},
    )
    .unwrap();
    let t = m.topology();
    assert!(t.is_closed_manifold(), "{t:?}");
    assert_eq!(t.components, 1);
    assert!(m.bounds().max.x <= 0.5 + 1e-9);
}

fn scene(name: &str) -> (Field, Aabb) {
    // The peer scenes, as the field crate's data tests load them.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../data/scenes/{name}.ron"));
    let text = std::fs::read_to_string(path).unwrap();
    // A tiny reader for the generated files: Primitive(...) lines.
    let mut children = Vec::new();
    for line in text
        .lines()
        .filter(|l| l.trim_start().starts_with("Primitive("))
    {
        let nums: Vec<f64> = line
            .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
            .filter_map(|s| s.parse().ok())
            .collect();
        let [x, y, z, r, s] = nums[..] else {
            panic!("{line}")
        };
        children.push(Node::Primitive(Primitive {
            skeleton: Skeleton::Point {
                center: DVec3::new(x, y, z),
            },
            potential: Potential::Quartic,
            radius: r,
            strength: s,
            material: None,
        }));
    }
    let bounds_line = text.lines().find(|l| l.contains("mesh: (bounds")).unwrap();
    let nums: Vec<f64> = bounds_line
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
        .filter_map(|s| s.parse().ok())
        .collect();
    let b = Aabb::new(
        DVec3::new(nums[0], nums[1], nums[2]),
        DVec3::new(nums[3], nums[4], nums[5]),
    );
    (
        Field::compile(&BlobTree {
            root: Node::Blend { children },
            iso: 0.5,
        })
        .unwrap(),
        b,
    )
}

#[test]
fn blobs_n100_euler_and_volume() {
    let (f, b) = scene("blobs_N100");
    let m = polygonize(&f, &b, 128, None, &|_, _| {}).unwrap();
    let t = m.topology();
    assert!(t.is_closed_manifold(), "{t:?}");
    assert_eq!(t.euler, -10, "{t:?}");
    let m = polygonize(&f, &b, 256, None, &|_, _| {}).unwrap();
    let t = m.topology();
    assert!(t.is_closed_manifold(), "{t:?}");
    assert!((123.4..=123.6).contains(&t.volume), "volume {}", t.volume);
    assert_eq!(t.degenerate_triangles, 0);
}

/// Γ(x) for x > 0 (Lanczos, g = 7): about 15 digits.
fn gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        return std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma(1.0 - x));
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let s = G[1..]
        .iter()
        .enumerate()
        .fold(G[0], |s, (i, g)| s + g / (x + i as f64 + 1.0));
    (2.0 * std::f64::consts::PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * s
}

fn beta(a: f64, b: f64) -> f64 {
    gamma(a) * gamma(b) / gamma(a + b)
}

#[test]
fn analytic_shapes_mesh_to_their_volumes() {
    use blobtree_field::{Shape, ShapeLeaf};
    use std::f64::consts::PI;
    let (e, n) = (0.6, 1.4);
    let cases = [
        (
            Shape::Sphere {
                center: DVec3::new(0.1, 0.0, -0.1),
                radius: 1.0,
            },
            4.0 / 3.0 * PI,
            2,
            0.005,
        ),
        (
            Shape::Torus {
                major: 1.0,
                minor: 0.35,
            },
            2.0 * PI * PI * 0.35 * 0.35,
            0,
            0.005,
        ),
        // Jaklič et al.: V = 2 e n B(n/2 + 1, n) B(e/2, e/2) for the unit
        // super-ellipsoid in POV-Ray's form.
        (
            Shape::Superellipsoid { e, n },
            2.0 * e * n * beta(n / 2.0 + 1.0, n) * beta(e / 2.0, e / 2.0),
            2,
            0.01,
        ),
    ];
    let cases = cases.into_iter().chain([
        // Unit exponents: the torus and the unit sphere.
        (
            Shape::SuperToroid {
                major: 1.0,
                minor: 0.35,
                e: 1.0,
                n: 1.0,
            },
            2.0 * PI * PI * 0.35 * 0.35,
            0,
            0.005,
        ),
        (
            Shape::RatioEllipsoid { e: 1.0, n: 1.0 },
            4.0 / 3.0 * PI,
            2,
            0.005,
        ),
        // An infinite cylinder cut by a box: π r² h.
        (
            Shape::Quadric {
                quadric: blobtree_field::Quadric::Cylinder { radius: 0.6 },
                clip: Some(Aabb::new(
                    DVec3::new(-1.0, -0.9, -1.0),
                    DVec3::new(1.0, 1.1, 1.0),
                )),
            },
            PI * 0.36 * 2.0,
            2,
            0.01,
        ),
    ]);
    for (shape, want, euler, tol) in cases {
        let kind = shape.kind();
        let tree = BlobTree {
            root: Node::Shape(ShapeLeaf {
                shape,
                material: None,
            }),
            iso: 0.5,
        };
        let f = Field::compile(&tree).unwrap();
        let m = polygonize(&f, &Aabb::cube(DVec3::ZERO, 1.5), 96, None, &|_, _| {}).unwrap();
        let t = m.topology();
        assert!(t.is_closed_manifold(), "{kind}: {t:?}");
        assert_eq!((t.components, t.euler), (1, euler), "{kind}: {t:?}");
        let err = (t.volume - want).abs() / want;
        println!(
            "{kind}: volume {:.6} vs {want:.6} ({:.3} %)",
            t.volume,
            100.0 * err
        );
        assert!(err < tol, "{kind}: volume {} vs {want}", t.volume);
    }
}

/// Blob scenes like the benchmark's: point and segment primitives with
/// mixed potentials and some negative strengths (deterministic).
fn blob_scene(n: usize, segments: bool) -> Field {
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    let mut unit = move || {
        s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let pots = [
        Potential::Quartic,
        Potential::Wyvill,
        Potential::Sextic,
        Potential::Nishimura,
    ];
    let half = 1.4 * (n as f64 / 10.0).cbrt();
    let children = (0..n)
        .map(|i| {
            let mut v = || DVec3::new(unit(), unit(), unit()) * 2.0 * half - half;
            let c = v();
            let skeleton = if segments && i % 3 == 0 {
                Skeleton::Segment {
                    a: c,
                    b: c + (v() - c).normalize() * 0.8,
                }
            } else {
                Skeleton::Point { center: c }
            };
            Node::Primitive(Primitive {
                skeleton,
                potential: pots[i % pots.len()],
                radius: 0.9 + 0.7 * unit(),
                strength: if i % 10 == 7 {
                    -0.7
                } else {
                    0.6 + 0.8 * unit()
                },
                material: None,
            })
        })
        .collect();
    Field::compile(&BlobTree {
        root: Node::Blend { children },
        iso: 0.5,
    })
    .unwrap()
}

#[test]
fn blob_vertices_sit_on_the_surface() {
    // |F(v) − iso| ≤ 1e-6 · |∇F| · cell at every vertex, on the true field.
    for segments in [false, true] {
        let f = blob_scene(60, segments);
        let bounds = f.support();
        let m = polygonize(&f, &bounds, 64, None, &|_, _| {}).unwrap();
        let h = bounds.size().max_element() / 63.0;
        let t = m.topology();
        assert!(t.is_closed_manifold(), "{t:?}");
        let want = if segments {
            (17382, 34788, -12)
        } else {
            (15608, 31232, -8)
        };
        assert_eq!((m.positions.len(), t.triangles, t.euler), want);
        let worst = m
            .positions
            .iter()
            .map(|&p| {
                let (v, g) = f.value_and_gradient(p);
                (v - f.iso()).abs() / (g.length() * h)
            })
            .fold(0.0, f64::max);
        assert!(worst <= 1e-6, "segments {segments}: worst {worst:e}");
        eprintln!("segments {segments}: worst |F - iso| / (|grad F| h) = {worst:e}");
    }
}

#[test]
fn the_estimate_does_not_undercount() {
    // The memory check refuses by the estimate, so it must not fall short
    // of the real count; it may run over by a modest factor.
    for segments in [false, true] {
        let f = blob_scene(60, segments);
        let bounds = f.support();
        for res in [48, 128] {
            let e = blobtree_mesh::estimate(&f, &bounds, res).unwrap();
            let m = polygonize(&f, &bounds, res, None, &|_, _| {}).unwrap();
            let real = m.triangles.len() as u64;
            assert!(
                e.triangles >= real && e.triangles <= 8 * real,
                "segments {segments} at {res}: estimated {} for {real}",
                e.triangles
            );
        }
    }
}

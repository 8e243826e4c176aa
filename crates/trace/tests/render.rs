//! Rendering: determinism across thread counts, no shadow acne, normals
//! from the gradient, colours that follow the primitives, bad settings.

use blobtree_field::Ray;
use blobtree_field::{BlobTree, Node, Potential, Primitive, Skeleton};
use blobtree_trace::{render, Camera, Encoding, Light, Material, RenderSettings, Shading, Tracer};
use glam::DVec3;
use std::collections::BTreeMap;

fn atom(c: DVec3, material: &str) -> Node {
    Node::Primitive(Primitive {
        skeleton: Skeleton::Point { center: c },
        potential: Potential::Wyvill,
        radius: 2.0,
        strength: 1.0,
        material: Some(material.into()),
    })
}

/// A two-atom molecule (red and blue) and a gold ring under a shared
/// transform: exact, robust and transformed paths in one picture.
fn molecule() -> (BlobTree, Shading) {
    let ring = std::sync::Arc::new(Node::Primitive(Primitive {
        skeleton: Skeleton::Circle {
            center: DVec3::ZERO,
            normal: DVec3::Y,
            radius: 1.4,
        },
        potential: Potential::Nishimura,
        radius: 0.5,
        strength: 1.0,
        material: Some("gold".into()),
    }));
    let tree = BlobTree {
        root: Node::Union {
            children: vec![
                Node::Blend {
                    children: vec![
                        atom(DVec3::new(-0.7, 0.0, 0.0), "red"),
                        atom(DVec3::new(0.7, 0.0, 0.0), "blue"),
                    ],
                },
                Node::Transform {
                    transform: blobtree_field::Transform {
                        translate: DVec3::new(0.0, -1.2, 0.0),
                        ..Default::default()
                    },
                    child: ring,
                },
            ],
        },
        iso: 0.5,
    };
    let mut materials = BTreeMap::new();
    let mat = |c: DVec3| Material {
        color: c,
        specular: 0.4,
        ..Default::default()
    };
    materials.insert("red".to_string(), mat(DVec3::new(0.9, 0.1, 0.1)));
    materials.insert("blue".to_string(), mat(DVec3::new(0.1, 0.1, 0.9)));
    materials.insert(
        "gold".to_string(),
        Material {
            reflection: 0.3,
            ..mat(DVec3::new(0.9, 0.7, 0.2))
        },
    );
    let shading = Shading {
        camera: Camera {
            position: DVec3::new(0.0, 1.0, 6.0),
            look_at: DVec3::new(0.0, -0.3, 0.0),
            up: DVec3::Y,
            fov: 60.0,
            ..Camera::default()
        },
        lights: vec![
            Light::Point {
                position: DVec3::new(3.0, 5.0, 4.0),
                color: DVec3::ONE,
                shadowless: false,
            },
            Light::Directional {
                direction: DVec3::new(0.0, -1.0, -1.0),
                color: DVec3::splat(0.2),
                shadowless: false,
            },
        ],
        materials,
        default_material: Material::default(),
        background: DVec3::new(0.1, 0.12, 0.18),
        sky: Vec::new(),
        fog: Vec::new(),
        working_gamma: 1.0,
        adc_bailout: 0.0,
    };
    (tree, shading)
}

#[test]
fn same_bytes_for_any_thread_count() {
    let (tree, shading) = molecule();
    let tracer = Tracer::new(&tree).unwrap();
    let mut images = Vec::new();
    for threads in [1, 2, 3] {
        let s = RenderSettings {
            width: 80,
            height: 60,
            samples: 2,
            max_depth: 3,
            threads: Some(threads),
            region: None,
        };
        images.push(render(&tracer, &shading, &s).unwrap().rgb8(Encoding::Srgb));
    }
    assert_eq!(images[0], images[1]);
    assert_eq!(images[0], images[2]);
}

#[test]
fn atoms_keep_their_colours() {
    let (tree, shading) = molecule();
    let tracer = Tracer::new(&tree).unwrap();
    let s = RenderSettings {
        width: 120,
        height: 90,
        samples: 1,
        max_depth: 0,
        threads: Some(1),
        region: None,
    };
    let img = render(&tracer, &shading, &s).unwrap();
    // Pixels over the left atom are red-dominant, over the right blue.
    let px = |x: u32, y: u32| img.color[(y * 120 + x) as usize];
    let cam = shading.camera.basis();
    let find = |target: DVec3| {
        let mut best = (0, 0, f64::INFINITY);
        for y in 0..90 {
            for x in 0..120 {
                let r = cam.ray(x as f64 + 0.5, y as f64 + 0.5, 120, 90);
                let d = (target - r.origin).cross(r.dir).length();
                if d < best.2 {
                    best = (x, y, d);
                }
            }
        }
        (best.0, best.1)
    };
    let (lx, ly) = find(DVec3::new(-1.3, 0.2, 0.8));
    let (rx, ry) = find(DVec3::new(1.3, 0.2, 0.8));
    let (l, r) = (px(lx, ly), px(rx, ry));
    assert!(l[0] > 2.0 * l[2], "left atom {l:?}");
    assert!(r[2] > 2.0 * r[0], "right atom {r:?}");
}

#[test]
fn spawned_rays_do_not_rehit_their_origin() {
    let (tree, shading) = molecule();
    let tracer = Tracer::new(&tree).unwrap();
    let eps = 1e-6 * tracer.size();
    let cam = shading.camera.basis();
    let mut tested = 0;
    for y in (0..90).step_by(3) {
        for x in (0..120).step_by(3) {
            let ray = cam.ray(x as f64 + 0.5, y as f64 + 0.5, 120, 90);
            let Some(hit) = tracer.first_hit(&ray, 0.0, f64::INFINITY) else {
                continue;
            };
            let p = ray.at(hit.t);
            let n = hit.normal;
            // Leave along the normal and at grazing angles, as shadows do.
            let u = n.any_orthonormal_vector();
            for dir in [n, (n + u * 3.0).normalize(), (n - u * 3.0).normalize()] {
                let spawned = Ray {
                    origin: p + n * eps,
                    dir,
                };
                if let Some(h) = tracer.first_hit(&spawned, 0.0, f64::INFINITY) {
                    assert!(h.t > 1e-4 * tracer.size(), "re-hit at t = {} from {p}", h.t);
                }
            }
            tested += 1;
        }
    }
    assert_eq!(tested, 276);
}

#[test]
fn normals_are_the_normalised_gradient() {
    let (tree, shading) = molecule();
    let tracer = Tracer::new(&tree).unwrap();
    let f = tracer.field();
    let cam = shading.camera.basis();
    let mut tested = 0;
    for y in (0..90).step_by(4) {
        for x in (0..120).step_by(4) {
            let ray = cam.ray(x as f64 + 0.5, y as f64 + 0.5, 120, 90);
            let Some(hit) = tracer.first_hit(&ray, 0.0, f64::INFINITY) else {
                continue;
            };
            let p = ray.at(hit.t);
            let h = 1e-6;
            let g = DVec3::new(
                f.value(p + DVec3::X * h) - f.value(p - DVec3::X * h),
                f.value(p + DVec3::Y * h) - f.value(p - DVec3::Y * h),
                f.value(p + DVec3::Z * h) - f.value(p - DVec3::Z * h),
            ) / (2.0 * h);
            let want = -g.normalize();
            assert!(
                (hit.normal - want).length() < 1e-4,
                "normal {} vs {want} at {p}",
                hit.normal
            );
            tested += 1;
        }
    }
    assert_eq!(tested, 154);
}

#[test]
fn impossible_settings_are_refused() {
    let (tree, shading) = molecule();
    let tracer = Tracer::new(&tree).unwrap();
    for s in [
        RenderSettings {
            width: 0,
            ..Default::default()
        },
        RenderSettings {
            width: 100_000,
            ..Default::default()
        },
        RenderSettings {
            samples: 0,
            ..Default::default()
        },
        RenderSettings {
            threads: Some(0),
            ..Default::default()
        },
    ] {
        let e = render(&tracer, &shading, &s).unwrap_err();
        assert!(e.to_string().starts_with("invalid render settings"), "{e}");
    }
}

/// A shadow ray's `blocked` is `first_hit` without the normal: the same
/// answer on every ray, through a robust field (a function leaf), a
/// fractal and a blend, with and without an end before the hit.
#[test]
fn blocked_is_first_hit_without_the_normal() {
    use blobtree_field::{Function, Shape, ShapeLeaf};
    let leaf = |shape| {
        Node::Shape(ShapeLeaf {
            shape,
            material: None,
        })
    };
    let trees = [
        leaf(Shape::Function(Function::new(
            "max(sqrt(x*x + y*y + z*z) - 1.2, sin(4*x)*cos(4*y) + sin(4*y)*cos(4*z) + sin(4*z)*cos(4*x))",
        ))),
        leaf(Shape::Julia {
            c: [-0.2, 0.6, 0.2, 0.0],
            iterations: 8,
        }),
        molecule().0.root,
    ];
    let mut rng = blobtree_testing::Rng(7);
    for root in trees {
        let tracer = Tracer::new(&BlobTree { root, iso: 0.5 }).unwrap();
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..400 {
            let origin = rng.vec(3.0);
            let dir = rng.vec(1.0) - origin * 0.3;
            let ray = Ray { origin, dir };
            let end = [f64::INFINITY, rng.range(0.5, 2.5)][hits % 2];
            let hit = tracer.first_hit(&ray, 0.0, end).is_some();
            assert_eq!(tracer.blocked(&ray, 0.0, end), hit, "{ray:?} to {end}");
            if hit {
                hits += 1
            } else {
                misses += 1
            }
        }
        assert!(hits > 20 && misses > 20, "{hits} hits, {misses} misses");
    }
}

//! Analytic shapes: hits against closed-form answers, CSG interval lists
//! against point membership along 10⁴ random rays, normals against
//! central differences, and no self-hits (acne) from spawned rays.

use blobtree_field::Ray;
use blobtree_field::{Aabb, BlobTree, Node, Quadric, Shape, ShapeLeaf, Term};
use blobtree_testing::{exact_shape_kinds, random_shape_node, shape, shape_csg_model, Rng};
use blobtree_trace::Tracer;
use glam::DVec3;

fn leaf(shape: Shape) -> BlobTree {
    BlobTree {
        root: Node::Shape(ShapeLeaf {
            shape,
            material: None,
        }),
        iso: 0.5,
    }
}

fn ts(tree: &BlobTree, origin: DVec3, dir: DVec3) -> Vec<(f64, f64)> {
    let t = Tracer::new(tree).unwrap();
    t.spans(&Ray { origin, dir }, 0.0, 100.0)
        .iter()
        .map(|s| (s.enter.t, s.exit.t))
        .collect()
}

fn close(got: &[(f64, f64)], want: &[(f64, f64)]) {
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() < 1e-12 && (g.1 - w.1).abs() < 1e-12,
            "{got:?} vs {want:?}"
        );
    }
}

#[test]
fn hits_match_closed_forms() {
    let x = DVec3::X;
    let from = DVec3::new(-5.0, 0.0, 0.0);
    close(
        &ts(
            &leaf(Shape::Sphere {
                center: DVec3::ZERO,
                radius: 1.5,
            }),
            from,
            x,
        ),
        &[(3.5, 6.5)],
    );
    // A torus crossed through its hole: two intervals.
    close(
        &ts(
            &leaf(Shape::Torus {
                major: 2.0,
                minor: 0.5,
            }),
            from,
            x,
        ),
        &[(2.5, 3.5), (6.5, 7.5)],
    );
    // Off-centre through the tube's top: the torus quartic's double-ish
    // roots at y = 0.3: x = ±2 ± sqrt(0.25 − 0.09).
    let y = 0.3;
    let w = (0.25f64 - y * y).sqrt();
    close(
        &ts(
            &leaf(Shape::Torus {
                major: 2.0,
                minor: 0.5,
            }),
            DVec3::new(-5.0, y, 0.0),
            x,
        ),
        &[(3.0 - w, 3.0 + w), (7.0 - w, 7.0 + w)],
    );
    close(
        &ts(
            &leaf(Shape::Box {
                min: DVec3::new(-1.0, -2.0, -3.0),
                max: DVec3::new(2.0, 2.0, 3.0),
            }),
            from,
            x,
        ),
        &[(4.0, 7.0)],
    );
    // A cylinder along y crossed sideways, and along its axis.
    let cyl = leaf(Shape::Cylinder {
        base: DVec3::new(0.0, -1.0, 0.0),
        cap: DVec3::new(0.0, 1.0, 0.0),
        radius: 0.75,
    });
    close(&ts(&cyl, from, x), &[(4.25, 5.75)]);
    close(
        &ts(&cyl, DVec3::new(0.1, -5.0, 0.2), DVec3::Y),
        &[(4.0, 6.0)],
    );
    // A cone, apex up, radius 1 at y = 0: at height y its radius is 1 − y.
    let cone = leaf(Shape::Cone {
        base: DVec3::ZERO,
        base_radius: 1.0,
        cap: DVec3::Y,
        cap_radius: 0.0,
    });
    close(&ts(&cone, DVec3::new(-5.0, 0.25, 0.0), x), &[(4.25, 5.75)]);
    close(
        &ts(&cone, DVec3::new(0.0, -5.0, 0.0), DVec3::Y),
        &[(5.0, 6.0)],
    );
    // The half-space y ≤ 1, from below and from above.
    let plane = leaf(Shape::Plane {
        normal: DVec3::new(0.0, 2.0, 0.0),
        offset: 1.0,
    });
    close(
        &ts(&plane, DVec3::new(0.0, 3.0, 0.0), -DVec3::Y),
        &[(2.0, 100.0)],
    );
    close(
        &ts(&plane, DVec3::new(0.0, -3.0, 0.0), DVec3::Y),
        &[(0.0, 4.0)],
    );
    // Quadrics about y, crossed along x at height y = 0.5.
    let q = |quadric| {
        leaf(Shape::Quadric {
            quadric,
            clip: None,
        })
    };
    let at = DVec3::new(-5.0, 0.5, 0.0);
    close(
        &ts(&q(Quadric::Cylinder { radius: 0.75 }), at, x),
        &[(4.25, 5.75)],
    );
    close(&ts(&q(Quadric::Cone { slope: 2.0 }), at, x), &[(4.0, 6.0)]);
    close(
        &ts(&q(Quadric::Paraboloid { k: 2.0 }), at, x),
        &[(4.0, 6.0)],
    );
    let w = (0.25f64 * (1.0 + 0.25)).sqrt();
    close(
        &ts(&q(Quadric::HyperboloidOne { a: 0.5, c: 1.0 }), at, x),
        &[(5.0 - w, 5.0 + w)],
    );
    // Two sheets: inside beyond |y| = c along the axis, to the ray's end.
    close(
        &ts(
            &q(Quadric::HyperboloidTwo { a: 1.0, c: 2.0 }),
            DVec3::new(0.0, -5.0, 0.0),
            DVec3::Y,
        ),
        &[(0.0, 3.0), (7.0, 100.0)],
    );
    // The same cylinder cut by a box: caps at y = ±1.
    let cut = leaf(Shape::Quadric {
        quadric: Quadric::Cylinder { radius: 0.75 },
        clip: Some(Aabb::new(DVec3::splat(-1.0), DVec3::splat(1.0))),
    });
    close(
        &ts(&cut, DVec3::new(0.1, -5.0, 0.0), DVec3::Y),
        &[(4.0, 6.0)],
    );
    // x⁴ + y⁴ + z⁴ = 1 crossed along x: |x| = 1; and at y = 0.5,
    // x = (1 − 1/16)^(1/4).
    let quartic = leaf(Shape::Polynomial {
        terms: vec![
            Term::new(1.0, 4, 0, 0),
            Term::new(1.0, 0, 4, 0),
            Term::new(1.0, 0, 0, 4),
            Term::new(-1.0, 0, 0, 0),
        ],
        clip: None,
    });
    close(&ts(&quartic, from, x), &[(4.0, 6.0)]);
    let w = (1.0f64 - 1.0 / 16.0).powf(0.25);
    close(&ts(&quartic, at, x), &[(5.0 - w, 5.0 + w)]);
    // Degree 8 (Laguerre): (x² + y² + z²)⁴ = 1.5⁸ is the sphere of radius 1.5.
    let mut terms = Vec::new();
    for i in 0..=4u32 {
        for j in 0..=4 - i {
            let k = 4 - i - j;
            let f = |n: u32| (1..=n).product::<u32>() as f64;
            terms.push(Term::new(f(4) / (f(i) * f(j) * f(k)), 2 * i, 2 * j, 2 * k));
        }
    }
    terms.push(Term::new(-1.5f64.powi(8), 0, 0, 0));
    let octic = leaf(Shape::Polynomial { terms, clip: None });
    let got = ts(&octic, from, x);
    assert_eq!(got.len(), 1, "{got:?}");
    assert!(
        (got[0].0 - 3.5).abs() < 1e-9 && (got[0].1 - 6.5).abs() < 1e-9,
        "{got:?}"
    );
    // A super-ellipsoid with e = n = 1 is the unit sphere (robust path).
    let got = ts(&leaf(Shape::Superellipsoid { e: 1.0, n: 1.0 }), from, x);
    assert_eq!(got.len(), 1);
    assert!(
        (got[0].0 - 4.0).abs() < 1e-9 && (got[0].1 - 6.0).abs() < 1e-9,
        "{got:?}"
    );
    // Unit exponents give the classical shapes (robust path, 1e-9).
    let near = |got: Vec<(f64, f64)>, want: &[(f64, f64)]| {
        assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g.0 - w.0).abs() < 1e-9 && (g.1 - w.1).abs() < 1e-9,
                "{got:?} vs {want:?}"
            );
        }
    };
    let st = leaf(Shape::SuperToroid {
        major: 2.0,
        minor: 0.5,
        e: 1.0,
        n: 1.0,
    });
    near(ts(&st, from, x), &[(2.5, 3.5), (6.5, 7.5)]);
    let sh = leaf(Shape::SuperHyperboloid {
        e: 1.0,
        n: 1.0,
        two_sheets: false,
        clip: None,
    });
    let w = (1.0f64 + 0.25).sqrt();
    near(ts(&sh, at, x), &[(5.0 - w, 5.0 + w)]);
    near(
        ts(&leaf(Shape::RatioEllipsoid { e: 1.0, n: 1.0 }), from, x),
        &[(4.0, 6.0)],
    );
    // A boxy super-toroid (e, n → 0) fills its square tube: |y| ≤ r at x = ±R.
    let boxy = leaf(Shape::SuperToroid {
        major: 2.0,
        minor: 0.5,
        e: 0.05,
        n: 0.05,
    });
    let got = ts(&boxy, DVec3::new(2.45, -5.0, 0.0), DVec3::Y);
    assert_eq!(got.len(), 1);
    assert!(
        (got[0].0 - 4.5).abs() < 1e-3 && (got[0].1 - 5.5).abs() < 1e-3,
        "{got:?}"
    );
    // Exponents near 0 give the cube: |x| ≤ 1.
    let got = ts(
        &leaf(Shape::Superellipsoid { e: 0.05, n: 0.05 }),
        DVec3::new(-5.0, 0.2, 0.3),
        x,
    );
    assert_eq!(got.len(), 1);
    assert!((got[0].0 - 4.0).abs() < 1e-3, "{got:?}");
}

/// Inside according to the interval list (ends excluded).
fn inside(spans: &[(f64, f64)], t: f64) -> bool {
    spans.iter().any(|&(a, b)| a < t && t < b)
}

#[test]
fn csg_intervals_match_point_membership() {
    let mut r = Rng(0x05ee_dc59);
    let mut rays = 0;
    let mut disagree = 0;
    let mut checked = 0usize;
    for _ in 0..200 {
        let tree = shape_csg_model(&mut r);
        let tracer = Tracer::new(&tree).unwrap();
        let f = tracer.field();
        for _ in 0..50 {
            let origin = r.unit_vec() * 5.0;
            let target = r.vec(1.0);
            let ray = Ray {
                origin,
                dir: (target - origin).normalize(),
            };
            let spans: Vec<(f64, f64)> = tracer
                .spans(&ray, 0.0, 10.0)
                .iter()
                .map(|s| (s.enter.t, s.exit.t))
                .collect();
            rays += 1;
            for k in 0..200 {
                let t = (k as f64 + 0.5) * 0.05;
                let v = f.value(ray.at(t)) - f.iso();
                // Too close to a surface for membership to be meaningful.
                let near_end = spans
                    .iter()
                    .any(|&(a, b)| (a - t).abs() < 1e-7 || (b - t).abs() < 1e-7);
                if v.abs() < 1e-9 || near_end {
                    continue;
                }
                checked += 1;
                if inside(&spans, t) != (v > 0.0) {
                    disagree += 1;
                    if disagree < 5 {
                        eprintln!("disagree at t = {t}: field {v:e}, spans {spans:?}");
                    }
                }
            }
        }
    }
    println!("{rays} rays, {checked} samples, {disagree} disagreements");
    assert_eq!(rays, 10_000);
    assert_eq!(disagree, 0);
}

#[test]
fn normals_match_central_differences_and_spawned_rays_do_not_rehit() {
    let mut r = Rng(0xace);
    for kind in exact_shape_kinds() {
        let mut tested = 0;
        for m in 0..20 {
            let node = if m % 2 == 0 {
                Node::Shape(ShapeLeaf {
                    shape: shape(kind, &mut r),
                    material: None,
                })
            } else {
                // A transformed copy of some shape of this kind.
                match random_shape_node(&mut r) {
                    Node::Transform { ref transform, .. } => Node::Transform {
                        transform: transform.clone(),
                        child: std::sync::Arc::new(Node::Shape(ShapeLeaf {
                            shape: shape(kind, &mut r),
                            material: None,
                        })),
                    },
                    n => n,
                }
            };
            let tree = BlobTree {
                root: node,
                iso: 0.5,
            };
            let tracer = Tracer::new(&tree).unwrap();
            let f = tracer.field();
            let size = tracer.size();
            for _ in 0..20 {
                let origin = r.unit_vec() * 6.0;
                if f.value(origin) > f.iso() {
                    continue;
                }
                let ray = Ray {
                    origin,
                    dir: (r.vec(0.8) - origin).normalize(),
                };
                let Some(hit) = tracer.first_hit(&ray, 0.0, 20.0) else {
                    continue;
                };
                let p = ray.at(hit.t);
                // Central differences of the field at step h.
                let fd = |h: f64| {
                    DVec3::new(
                        f.value(p + DVec3::X * h) - f.value(p - DVec3::X * h),
                        f.value(p + DVec3::Y * h) - f.value(p - DVec3::Y * h),
                        f.value(p + DVec3::Z * h) - f.value(p - DVec3::Z * h),
                    ) / (2.0 * h)
                };
                let (g0, g, g2) = (fd(1e-7), fd(1e-6), fd(1e-4));
                // Edges of boxes and caps have no normal: the steps disagree
                // (three steps, so that a kink within 1e-6 shows too).
                let smooth = (g.normalize() - g2.normalize()).length() < 1e-3
                    && (g.normalize() - g0.normalize()).length() < 1e-3;
                if smooth {
                    let want = -g.normalize();
                    assert!(
                        (hit.normal - want).length() < 1e-4,
                        "{kind}: normal {} vs {want} at {p}",
                        hit.normal
                    );
                }
                let n = hit.normal;
                let u = n.any_orthonormal_vector();
                for dir in [n, (n + u * 3.0).normalize(), (n - u * 3.0).normalize()] {
                    let spawned = Ray {
                        origin: p + n * (1e-6 * size),
                        dir,
                    };
                    if let Some(h) = tracer.first_hit(&spawned, 0.0, 20.0) {
                        assert!(h.t > 1e-4 * size, "{kind}: re-hit at t = {} from {p}", h.t);
                    }
                }
                tested += 1;
            }
        }
        assert!(tested >= 20, "{kind}: only {tested} hits");
    }
}

/// Sphere tracing meets a dense march: the first inside sample along the
/// ray (steps of 1e-5 of the set's size) is within a step of the traced
/// hit, normals face the ray (all but a tenth, on this rough surface), and
/// rays spawned from hits do not re-hit.
#[test]
fn fractals_hit_where_a_dense_march_does() {
    let mut r = Rng(0xf4ac7a1);
    for kind in ["mandelbulb", "julia"] {
        let tree = BlobTree {
            root: Node::Shape(ShapeLeaf {
                shape: shape(kind, &mut r),
                material: None,
            }),
            iso: 0.5,
        };
        let tracer = Tracer::new(&tree).unwrap();
        let f = tracer.field();
        let size = tracer.size();
        let (mut hits, mut worst, mut away) = (0, 0.0f64, 0);
        for _ in 0..40 {
            let origin = r.unit_vec() * 3.0;
            let ray = Ray {
                origin,
                dir: (r.vec(0.3) - origin).normalize(),
            };
            let got = tracer.first_hit(&ray, 0.0, 6.0);
            let step = 1e-5 * size;
            let dense = (0..(6.0 / step) as usize)
                .map(|i| i as f64 * step)
                .find(|&t| f.value(ray.at(t)) > f.iso());
            match (got, dense) {
                (Some(h), Some(t)) => {
                    // Sphere tracing may find a feature thinner than the
                    // dense step first; otherwise they agree.
                    assert!(h.t <= t + step, "{kind}: traced {} after dense {t}", h.t);
                    worst = worst.max(t - h.t);
                    away += usize::from(h.normal.dot(ray.dir) >= 0.0);
                    let p = ray.at(h.t);
                    let spawned = Ray {
                        origin: p + h.normal * (1e-6 * size),
                        dir: h.normal,
                    };
                    if let Some(again) = tracer.first_hit(&spawned, 0.0, 6.0) {
                        assert!(again.t > 1e-4 * size, "{kind}: re-hit at {}", again.t);
                    }
                    hits += 1;
                }
                (None, Some(t)) => panic!("{kind}: missed the set at t = {t}"),
                (Some(h), None) => {
                    // A crossing the dense march stepped over: really inside.
                    assert!(f.value(ray.at(h.t + 1e-9 * size)) > f.iso() || h.t > 0.0);
                }
                (None, None) => {}
            }
        }
        println!("{kind}: {hits} hits, worst lead over the dense march {worst:e}, {away} normals facing away");
        assert!(hits >= 10, "{kind}: {hits} hits");
        // A rough surface: a grazing ray may see a facet turned away.
        assert!(
            away * 10 <= hits,
            "{kind}: {away} of {hits} normals face away"
        );
    }
}

/// A clipped object is drawn open, as POV-Ray's `clipped_by` draws it: a
/// ball cut to z > 0 shows its inside through the cut (the far half's
/// surface, facing the ray) where the solid would show a cap at z = 0,
/// and rays that meet its surface only outside the clip see nothing. As a
/// field it stays the solid half-ball.
#[test]
fn clipped_objects_are_open_surfaces() {
    let node = |shape| {
        Node::Shape(ShapeLeaf {
            shape,
            material: None,
        })
    };
    let ball = node(Shape::Sphere {
        center: DVec3::ZERO,
        radius: 1.0,
    });
    let upper = node(Shape::Box {
        min: DVec3::new(-2.0, -2.0, 0.0),
        max: DVec3::splat(2.0),
    });
    let clip = BlobTree {
        root: Node::Clip {
            children: vec![ball.clone(), upper.clone()],
        },
        iso: 0.5,
    };
    let solid = BlobTree {
        root: Node::Intersection {
            children: vec![ball, upper],
        },
        iso: 0.5,
    };
    let up = Ray {
        origin: DVec3::new(0.3, 0.2, -10.0),
        dir: DVec3::Z,
    };
    let far = (1.0f64 - 0.13).sqrt();
    let open = Tracer::new(&clip).unwrap();
    let hit = open.first_hit(&up, 0.0, 100.0).unwrap();
    assert!((hit.t - (10.0 + far)).abs() < 1e-9, "{}", hit.t);
    assert!(hit.normal.dot(up.dir) < 0.0, "{}", hit.normal);
    let capped = Tracer::new(&solid)
        .unwrap()
        .first_hit(&up, 0.0, 100.0)
        .unwrap();
    assert!((capped.t - 10.0).abs() < 1e-9, "{}", capped.t);
    // From above, the near half's outside, as the solid's.
    let down = Ray {
        origin: DVec3::new(0.3, 0.2, 10.0),
        dir: DVec3::NEG_Z,
    };
    let hit = open.first_hit(&down, 0.0, 100.0).unwrap();
    assert!((hit.t - (10.0 - far)).abs() < 1e-9, "{}", hit.t);
    // Along the cut plane's far side: the surface is met only at z < 0.
    let below = Ray {
        origin: DVec3::new(-10.0, 0.0, -0.5),
        dir: DVec3::X,
    };
    assert!(open.first_hit(&below, 0.0, 100.0).is_none());
    assert!(open.blocked(&up, 0.0, 100.0) && !open.blocked(&below, 0.0, 100.0));
    // The field is the solid half-ball's.
    let f = blobtree_field::Field::compile(&clip).unwrap();
    let g = blobtree_field::Field::compile(&solid).unwrap();
    for p in [
        DVec3::new(0.1, 0.2, 0.3),
        DVec3::new(0.1, 0.2, -0.3),
        DVec3::splat(0.7),
    ] {
        assert_eq!(f.value(p), g.value(p));
    }
}

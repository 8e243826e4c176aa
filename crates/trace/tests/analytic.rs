//! Ray hits against analytic answers.

use blobtree_field::Ray;
use blobtree_field::{BlobTree, Node, Potential, Primitive, Skeleton};
use blobtree_trace::Tracer;
use glam::DVec3;

fn ball(c: DVec3, pot: Potential, r: f64) -> Node {
    Node::Primitive(Primitive {
        skeleton: Skeleton::Point { center: c },
        potential: pot,
        radius: r,
        strength: 1.0,
        material: None,
    })
}

/// Surface radius of a lone point primitive: p(r/R) = iso.
fn surface_radius(pot: Potential, big_r: f64, iso: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut r = big_r;
    if let Some(r) = pot.support() {
        hi = r.min(10.0);
    }
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if pot.value(m) > iso {
            lo = m
        } else {
            hi = m
        }
        r = m * big_r;
    }
    r
}

#[test]
fn lone_spheres_every_potential() {
    for pot in blobtree_field::ALL_POTENTIALS {
        let tree = BlobTree {
            root: ball(DVec3::new(0.5, -0.25, 0.0), pot, 2.0),
            iso: 0.5,
        };
        let tracer = Tracer::new(&tree).unwrap();
        let rs = surface_radius(pot, 2.0, 0.5);
        let ray = Ray {
            origin: DVec3::new(0.5, -0.25, 10.0),
            dir: DVec3::NEG_Z,
        };
        let hit = tracer
            .first_hit(&ray, 0.0, f64::INFINITY)
            .unwrap_or_else(|| panic!("{pot:?} missed"));
        assert!(
            (hit.t - (10.0 - rs)).abs() < 1e-9,
            "{pot:?}: t {} vs {}",
            hit.t,
            10.0 - rs
        );
        assert!(
            (hit.normal - DVec3::Z).length() < 1e-6,
            "{pot:?}: normal {}",
            hit.normal
        );
    }
}

/// The ray-quadrature volume of a lone ball and of a capsule against
/// their closed forms.
#[test]
fn volumes_by_ray_quadrature() {
    let r = surface_radius(Potential::Quartic, 2.0, 0.5);
    let ball = Tracer::new(&BlobTree {
        root: Node::Primitive(Primitive::point(DVec3::ZERO, 2.0)),
        iso: 0.5,
    })
    .unwrap();
    let b = blobtree_field::Aabb::cube(DVec3::ZERO, 2.0);
    let want = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let got = ball.volume(&b, 600);
    assert!(((got - want) / want).abs() < 2e-4, "{got} vs {want}");
    // A capsule of length 3: the ball plus a cylinder.
    let capsule = Tracer::new(&BlobTree {
        root: Node::Primitive(Primitive::segment(
            DVec3::ZERO,
            DVec3::new(3.0, 0.0, 0.0),
            2.0,
        )),
        iso: 0.5,
    })
    .unwrap();
    let b = blobtree_field::Aabb::new(DVec3::splat(-2.0), DVec3::new(5.0, 2.0, 2.0));
    let want = want + std::f64::consts::PI * r * r * 3.0;
    let got = capsule.volume(&b, 600);
    assert!(((got - want) / want).abs() < 2e-4, "{got} vs {want}");
}

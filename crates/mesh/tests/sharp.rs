//! Sharp extraction: creases stay on the crease, and the mesh stays closed,
//! 2-manifold, outward and free of self-intersections, on chosen shapes
//! and on random CSG trees of shapes.

use blobtree_field::{
    closest_on_triangle, Aabb, BlobTree, Field, Node, Shape, ShapeLeaf, Transform,
};
use blobtree_mesh::{polygonize_as, Extraction, Mesh};
use glam::DVec3;
use proptest::prelude::*;
use std::sync::Arc;

fn shape(s: Shape) -> Node {
    Node::Shape(ShapeLeaf {
        shape: s,
        material: None,
    })
}

fn placed(n: Node, rotate: DVec3, translate: DVec3) -> Node {
    Node::Transform {
        transform: Transform {
            translate,
            rotate,
            ..Transform::default()
        },
        child: Arc::new(n),
    }
}

fn field(root: Node) -> Field {
    Field::compile(&BlobTree { root, iso: 0.5 }).unwrap()
}

fn mesh(f: &Field, b: &Aabb, res: u32, ex: Extraction) -> Mesh {
    polygonize_as(f, b, res, ex, None, &|_, _| {}).unwrap()
}

fn assert_sound(m: &Mesh, what: &str) {
    let t = m.topology();
    assert!(t.is_closed_manifold(), "{what}: {t:?}");
    assert_eq!(t.degenerate_triangles, 0, "{what}");
    assert!(
        t.triangles == 0 || t.volume > 0.0,
        "{what}: volume {}",
        t.volume
    );
    assert_eq!(m.self_intersections(), 0, "{what}");
}

/// The fraction of points along the box's twelve edges within 0.1 cell of
/// the mesh: marching cubes cuts every edge off, the feature vertices and
/// flipped crease edges lie on it.
fn on_edges(m: &Mesh, lo: DVec3, hi: DVec3, to_world: impl Fn(DVec3) -> DVec3, h: f64) -> f64 {
    let (mut near, mut all) = (0, 0);
    for axis in 0..3 {
        for corner in 0..4 {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            for s in 1..20 {
                let mut p = DVec3::ZERO;
                p[axis] = lo[axis] + (hi[axis] - lo[axis]) * f64::from(s) / 20.0;
                p[u] = if corner & 1 == 0 { lo[u] } else { hi[u] };
                p[v] = if corner & 2 == 0 { lo[v] } else { hi[v] };
                let w = to_world(p);
                let d = m
                    .triangles
                    .iter()
                    .map(|t| t.map(|i| m.positions[i as usize]))
                    .filter(|t| t.iter().all(|q| (*q - w).length() < 3.0 * h))
                    .map(|[a, b, c]| (closest_on_triangle(w, a, b, c) - w).length())
                    .fold(f64::INFINITY, f64::min);
                near += usize::from(d <= 0.1 * h);
                all += 1;
            }
        }
    }
    near as f64 / all as f64
}

/// A 2 × 1.4 × 1.6 box turned 20° about x and 30° about y, in a cube of
/// side 4 meshed at 40: its field, corners, rotation and cell.
struct TurnedBox {
    field: Field,
    lo: DVec3,
    hi: DVec3,
    turn: glam::DQuat,
    h: f64,
}

fn turned_box() -> TurnedBox {
    let (lo, hi) = (DVec3::new(-1.0, -0.7, -0.8), DVec3::new(1.0, 0.7, 0.8));
    let rotate = DVec3::new(20.0, 30.0, 0.0);
    let field = field(placed(
        shape(Shape::Box { min: lo, max: hi }),
        rotate,
        DVec3::ZERO,
    ));
    let r = rotate * (std::f64::consts::PI / 180.0);
    let turn = glam::DQuat::from_euler(glam::EulerRot::ZYX, r.z, r.y, r.x);
    TurnedBox {
        field,
        lo,
        hi,
        turn,
        h: 4.0 / 39.0,
    }
}

impl TurnedBox {
    fn mesh(&self, ex: Extraction) -> Mesh {
        mesh(&self.field, &Aabb::cube(DVec3::ZERO, 2.0), 40, ex)
    }

    fn on_edges(&self, m: &Mesh) -> f64 {
        on_edges(m, self.lo, self.hi, |p| self.turn * p, self.h)
    }
}

#[test]
fn a_rotated_box_keeps_its_edges_and_volume() {
    let bx = turned_box();
    let exact = 8.0 * bx.hi.x * bx.hi.y * bx.hi.z;
    let plain = bx.mesh(Extraction::MarchingCubes);
    let sharp = bx.mesh(Extraction::Sharp);
    assert_sound(&plain, "plain box");
    assert_sound(&sharp, "sharp box");
    let (vp, vs) = (plain.topology().volume, sharp.topology().volume);
    let (ep, es) = (bx.on_edges(&plain), bx.on_edges(&sharp));
    // Measured: volume error plain 0.57 %, sharp 0.026 %; edge points
    // within 0.1 cell of the mesh: plain 7 %, sharp 96 %.
    println!(
        "volume: exact {exact}, plain {vp}, sharp {vs}; on the edges: plain {ep:.3}, sharp {es:.3}"
    );
    assert!((vp - exact).abs() / exact > 3e-3, "plain volume {vp}");
    assert!((vs - exact).abs() / exact < 1e-3, "sharp volume {vs}");
    assert!(
        ep < 0.2 && es > 0.9,
        "on the edges: plain {ep:.3}, sharp {es:.3}"
    );
}

#[test]
fn simplifying_a_sharp_box_keeps_its_edges() {
    let bx = turned_box();
    let full = bx.mesh(Extraction::Sharp);
    let mut m = full.clone();
    m.simplify(0.5 * bx.h);
    assert_sound(&m, "simplified box");
    let fewer = full.triangles.len() as f64 / m.triangles.len() as f64;
    // Measured: 2.5x fewer (the faces are flat, but a feature vertex's
    // normal is its two faces' mean, so the estimate keeps the triangles
    // at a crease small), 96 % of the edge points still within 0.1 cell,
    // the volume within 0.03 % of 4.48.
    let on = bx.on_edges(&m);
    let v = m.topology().volume;
    println!("{fewer:.1}x fewer, {on:.3} on the edges, volume {v}");
    assert!(fewer > 2.0, "{fewer:.2}x");
    assert!(on > 0.85, "{on:.3} of the edge points near the mesh");
    assert!((v - 4.48).abs() / 4.48 < 1e-3, "volume {v}");
}

#[test]
fn a_drilled_cube_has_its_rims() {
    // A box minus a rotated cylinder: concave and convex creases, corners.
    let f = field(Node::Difference {
        children: vec![
            placed(
                shape(Shape::Box {
                    min: DVec3::splat(-0.8),
                    max: DVec3::splat(0.8),
                }),
                DVec3::new(10.0, 25.0, 5.0),
                DVec3::new(0.013, -0.021, 0.007),
            ),
            shape(Shape::Cylinder {
                base: DVec3::new(-2.0, -0.3, 0.1),
                cap: DVec3::new(2.0, 0.4, -0.2),
                radius: 0.35,
            }),
        ],
    });
    let b = Aabb::cube(DVec3::ZERO, 1.5);
    for res in [24, 48] {
        both_sound(&f, &b, res);
    }
}

/// Plain and sharp meshes of `f` are both sound, with the same topology.
fn both_sound(f: &Field, b: &Aabb, res: u32) {
    let plain = mesh(f, b, res, Extraction::MarchingCubes);
    let sharp = mesh(f, b, res, Extraction::Sharp);
    assert_sound(&plain, "plain");
    assert_sound(&sharp, "sharp");
    let (tp, ts) = (plain.topology(), sharp.topology());
    assert_eq!((tp.components, tp.euler), (ts.components, ts.euler));
}

fn arb_shape() -> impl Strategy<Value = Node> {
    let v = |r: f64| (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| DVec3::new(x, y, z));
    let solid = prop_oneof![
        (v(0.4), 0.3..0.9f64).prop_map(|(c, r)| Shape::Sphere {
            center: c,
            radius: r
        }),
        (v(0.3), v(0.3), 0.3..0.8f64).prop_map(|(a, b, s)| Shape::Box {
            min: a.min(b) - s,
            max: a.max(b) + s,
        }),
        (v(1.0), v(1.0), 0.15..0.5f64).prop_filter_map("a long axis", |(a, b, r)| {
            ((a - b).length() > 0.5).then_some(Shape::Cylinder {
                base: a,
                cap: b,
                radius: r,
            })
        }),
        (v(1.0), v(1.0), 0.0..0.6f64, 0.2..0.7f64).prop_filter_map(
            "a long axis",
            |(a, b, r0, r1)| {
                ((a - b).length() > 0.5).then_some(Shape::Cone {
                    base: a,
                    base_radius: r0,
                    cap: b,
                    cap_radius: r1,
                })
            }
        ),
        (0.3..0.7f64, 0.1..0.3f64).prop_map(|(a, b)| Shape::Torus { major: a, minor: b }),
    ];
    (solid, v(180.0), v(0.3)).prop_map(|(s, r, t)| placed(shape(s), r, t))
}

fn arb_tree() -> impl Strategy<Value = Node> {
    arb_shape().prop_recursive(2, 6, 3, |inner| {
        (0..3u8, prop::collection::vec(inner, 2..4)).prop_map(|(k, children)| match k {
            0 => Node::Union { children },
            1 => Node::Intersection { children },
            _ => Node::Difference { children },
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Random CSG trees of shapes, meshed plain and sharp on grids that
    /// fall across the shapes every way: closed, 2-manifold, outward, no
    /// self-intersections, and the same topology both ways. (Before loop
    /// centres were kept in their cells, a torus-cylinder sliver at 21
    /// samples crossed itself in 7 triangles, plain and sharp.)
    #[test]
    fn random_csg_trees_mesh_sound(tree in arb_tree(), res in 12u32..40, shift in 0.0..0.1f64) {
        both_sound(&field(tree), &Aabb::cube(DVec3::splat(shift), 1.6), res);
    }
}

//! Random models for the workspace's tests: every skeleton × potential
//! pair and every node type, from a fixed seed; and [`tools`], the rule
//! for tests that need a program from outside cargo. A dev-dependency
//! only (`publish = false`).
#![allow(missing_docs)]

pub mod browser;
pub mod conformance;
pub mod povray_values;
pub mod tools;

use blobtree_field::{
    Aabb, Algebra, BlobTree, CustomLeaf, Function, Interval, JuliaFractal, JuliaMap, Leaf, Node,
    Potential, Primitive, Quadric, Shape, ShapeLeaf, Skeleton, Term, Transform, TriangleMesh, Warp,
    ALL_POTENTIALS, SHAPE_KINDS,
};
use glam::DVec3;
use std::sync::Arc;

/// SplitMix64: tiny, deterministic, good enough for test inputs.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    pub fn vec(&mut self, h: f64) -> DVec3 {
        DVec3::new(self.range(-h, h), self.range(-h, h), self.range(-h, h))
    }
    pub fn unit_vec(&mut self) -> DVec3 {
        loop {
            let v = self.vec(1.0);
            if v.length_squared() > 0.01 && v.length_squared() <= 1.0 {
                return v.normalize();
            }
        }
    }
}

pub const SKELETON_KINDS: [&str; 9] = [
    "point",
    "segment",
    "triangle",
    "polygon",
    "disc",
    "circle",
    "ellipsoid",
    "plane",
    "box",
];

pub fn skeleton(kind: &str, r: &mut Rng) -> Skeleton {
    let c = r.vec(1.0);
    match kind {
        "point" => Skeleton::Point { center: c },
        "segment" => Skeleton::Segment {
            a: c,
            b: c + r.vec(1.0),
        },
        "triangle" => Skeleton::Triangle {
            a: c,
            b: c + r.vec(1.0),
            c: c + r.vec(1.0),
        },
        "polygon" => {
            // A regular-ish convex polygon in a random plane.
            let n = r.unit_vec();
            let u = n.any_orthonormal_vector();
            let v = n.cross(u);
            let k = 3 + (r.next_u64() % 4) as usize;
            let rad = r.range(0.3, 0.9);
            let vertices = (0..k)
                .map(|i| {
                    let a = i as f64 / k as f64 * std::f64::consts::TAU;
                    c + (u * a.cos() + v * a.sin()) * rad
                })
                .collect();
            Skeleton::Polygon { vertices }
        }
        "disc" => Skeleton::Disc {
            center: c,
            normal: r.unit_vec() * r.range(0.5, 2.0),
            radius: r.range(0.2, 0.8),
        },
        "circle" => Skeleton::Circle {
            center: c,
            normal: r.unit_vec(),
            radius: r.range(0.2, 0.8),
        },
        "ellipsoid" => Skeleton::Ellipsoid {
            center: c,
            axes: DVec3::new(r.range(0.5, 2.0), r.range(0.5, 2.0), r.range(0.5, 2.0)),
        },
        "plane" => Skeleton::Plane {
            point: c * 0.3,
            normal: r.unit_vec(),
        },
        "box" => Skeleton::Box {
            min: c,
            max: c + DVec3::new(r.range(0.0, 1.0), r.range(0.0, 1.0), r.range(0.0, 1.0)),
        },
        _ => unreachable!("unknown skeleton kind {kind}"),
    }
}

pub fn primitive(kind: &str, pot: Potential, r: &mut Rng) -> Primitive {
    let strength = if r.unit() < 0.25 {
        -r.range(0.2, 0.8)
    } else {
        r.range(0.5, 1.5)
    };
    Primitive {
        skeleton: skeleton(kind, r),
        potential: pot,
        radius: r.range(0.6, 1.6),
        strength,
        material: None,
    }
}

pub fn random_primitive(r: &mut Rng) -> Primitive {
    let kind = SKELETON_KINDS[(r.next_u64() % 9) as usize];
    let pot = ALL_POTENTIALS[(r.next_u64() % 7) as usize];
    primitive(kind, pot, r)
}

/// A blend of three primitives of one skeleton × potential pair.
pub fn pair_model(kind: &str, pot: Potential, r: &mut Rng) -> BlobTree {
    BlobTree {
        root: Node::Blend {
            children: (0..3)
                .map(|_| Node::Primitive(primitive(kind, pot, r)))
                .collect(),
        },
        iso: 0.3,
    }
}

fn blend(r: &mut Rng, n: usize) -> Node {
    Node::Blend {
        children: (0..n)
            .map(|_| Node::Primitive(random_primitive(r)))
            .collect(),
    }
}

/// A random shape of one kind, within about [-1.5, 1.5]³.
pub fn shape(kind: &str, r: &mut Rng) -> Shape {
    match kind {
        "sphere" => Shape::Sphere {
            center: r.vec(0.5),
            radius: r.range(0.4, 1.2),
        },
        "box" => {
            let c = r.vec(0.4);
            let h = DVec3::new(r.range(0.2, 1.0), r.range(0.2, 1.0), r.range(0.2, 1.0));
            Shape::Box {
                min: c - h,
                max: c + h,
            }
        }
        "cylinder" => Shape::Cylinder {
            base: r.vec(1.0),
            cap: r.vec(1.0),
            radius: r.range(0.2, 0.7),
        },
        "cone" => Shape::Cone {
            base: r.vec(1.0),
            base_radius: r.range(0.3, 0.9),
            cap: r.vec(1.0),
            cap_radius: if r.unit() < 0.3 {
                0.0
            } else {
                r.range(0.0, 0.6)
            },
        },
        "torus" => Shape::Torus {
            major: r.range(0.5, 1.1),
            minor: r.range(0.1, 0.4),
        },
        "plane" => Shape::Plane {
            normal: r.unit_vec(),
            offset: r.range(-0.5, 0.5),
        },
        "superellipsoid" => Shape::Superellipsoid {
            e: r.range(0.2, 2.0),
            n: r.range(0.2, 2.0),
        },
        "supertoroid" => Shape::SuperToroid {
            major: r.range(0.5, 1.0),
            minor: r.range(0.15, 0.4),
            e: r.range(0.3, 2.0),
            n: r.range(0.3, 2.0),
        },
        "superhyperboloid" => Shape::SuperHyperboloid {
            e: r.range(0.4, 2.0),
            n: r.range(0.4, 2.0),
            two_sheets: r.unit() < 0.5,
            clip: (r.unit() < 0.7).then(|| Aabb::new(-r.vec(0.3) - 1.0, r.vec(0.3) + 1.0)),
        },
        "ratioellipsoid" => Shape::RatioEllipsoid {
            e: r.range(0.1, 3.0),
            n: r.range(0.1, 3.0),
        },
        "mandelbulb" => Shape::Mandelbulb {
            power: r.range(4.0, 9.0).round(),
            iterations: 6 + (r.next_u64() % 4) as u32,
        },
        "julia" => Shape::Julia {
            c: [
                r.range(-0.4, 0.0),
                r.range(0.3, 0.7),
                r.range(-0.2, 0.2),
                0.0,
            ],
            iterations: 8 + (r.next_u64() % 4) as u32,
        },
        "quadric" => {
            let quadric = match r.next_u64() % 6 {
                0 => Quadric::Cylinder {
                    radius: r.range(0.3, 0.8),
                },
                1 => Quadric::Cone {
                    slope: r.range(0.3, 1.2),
                },
                2 => Quadric::Paraboloid {
                    k: r.range(0.3, 2.0),
                },
                3 => Quadric::HyperboloidOne {
                    a: r.range(0.3, 0.8),
                    c: r.range(0.5, 1.5),
                },
                4 => Quadric::HyperboloidTwo {
                    a: r.range(0.3, 0.8),
                    c: r.range(0.2, 0.8),
                },
                _ => {
                    // An ellipsoid, turned and moved: x^T (R D R^T) x ...
                    let m = glam::DMat3::from_euler(
                        glam::EulerRot::XYZ,
                        r.range(0.0, 3.0),
                        r.range(0.0, 3.0),
                        r.range(0.0, 3.0),
                    );
                    let d = glam::DMat3::from_diagonal(DVec3::new(
                        r.range(0.8, 4.0),
                        r.range(0.8, 4.0),
                        r.range(0.8, 4.0),
                    ));
                    let a = m * d * m.transpose();
                    let c = r.vec(0.3);
                    let b = -(a * c);
                    let k = c.dot(a * c) - 1.0;
                    let mut q = [0.0; 16];
                    for i in 0..3 {
                        for j in 0..3 {
                            q[4 * i + j] = a.col(j)[i];
                        }
                        q[4 * i + 3] = b[i];
                        q[12 + i] = b[i];
                    }
                    q[15] = k;
                    Quadric::Matrix { q }
                }
            };
            let clip = (r.unit() < 0.6).then(|| Aabb::new(-r.vec(0.3) - 1.0, r.vec(0.3) + 1.0));
            Shape::Quadric { quadric, clip }
        }
        "polynomial" => {
            // A rounded cube x⁴ + y⁴ + z⁴ − s⁴ with small mixed terms.
            let s = r.range(0.6, 1.1);
            let mut terms = vec![
                Term::new(1.0, 4, 0, 0),
                Term::new(1.0, 0, 4, 0),
                Term::new(1.0, 0, 0, 4),
                Term::new(-s.powi(4), 0, 0, 0),
            ];
            terms.push(Term {
                c: r.range(-0.3, 0.3),
                x: 1,
                y: 1,
                z: 0,
            });
            terms.push(Term {
                c: r.range(-0.2, 0.2),
                x: 2,
                y: 2,
                z: 2,
            });
            terms.push(Term {
                c: r.range(-0.1, 0.1),
                x: 3,
                y: 0,
                z: 1,
            });
            let clip = (r.unit() < 0.3).then(|| Aabb::new(-r.vec(0.2) - 0.8, r.vec(0.2) + 0.8));
            Shape::Polynomial { terms, clip }
        }
        "function" => {
            // One of a few users' functions, with the language's corners:
            // sub-functions, parameters, min/max, abs, branches, trig.
            let k = r.range(2.0, 4.0);
            let (expr, functions) = match r.next_u64() % 5 {
                0 => ("sqrt(x^2 + y^2 + z^2) - a", vec![]),
                1 => ("max(abs(x) - a, abs(y) - b, abs(z) - a * b)", vec![]),
                2 => (
                    "max(hypot(x, z) - a, abs(y) - b) + 0.05 * sin(k * x) * cos(k * z)",
                    vec![],
                ),
                3 => (
                    "max(ball(x, y, z) - 1, abs(gyroid(k * x, k * y, k * z)) - b)",
                    vec![
                        "gyroid(p, q, r) = sin(p) * cos(q) + sin(q) * cos(r) + sin(r) * cos(p)"
                            .into(),
                        "ball(p, q, r) = sqrt(p * p + q * q + r * r)".into(),
                    ],
                ),
                _ => (
                    "if(y > 0, x^2 + y^2 + z^2 - a * a, x * x + z * z - a^2 + 0.5 * y * y)",
                    vec![],
                ),
            };
            let f = functions
                .into_iter()
                .fold(Function::new(expr), |f, d: String| f.with_function(d))
                .with_param("a", r.range(0.5, 1.0))
                .with_param("b", r.range(0.3, 0.8))
                .with_param("k", k)
                .with_clip(
                    (r.unit() < 0.5).then(|| Aabb::new(-r.vec(0.2) - 1.1, r.vec(0.2) + 1.1)),
                );
            Shape::Function(f)
        }
        "mesh" => Shape::Mesh(TriangleMesh::ellipsoid(
            DVec3::new(r.range(0.4, 1.0), r.range(0.4, 1.0), r.range(0.4, 1.0)),
            4 + (r.next_u64() % 10) as u32,
        )),
        "julia_fractal" => {
            let mut j = JuliaFractal::new(
                [
                    r.range(-0.3, 0.1),
                    r.range(-0.6, 0.6),
                    r.range(-0.8, 0.0),
                    r.range(-0.2, 0.2),
                ],
                6 + (r.next_u64() % 4) as u32,
            );
            if r.unit() < 0.3 {
                j.map = JuliaMap::Cube;
            } else if r.unit() < 0.4 {
                j.algebra = Algebra::Hypercomplex;
            }
            Shape::JuliaFractal(j)
        }
        "custom" => Shape::Custom(CustomLeaf::new(RoundedBox {
            half: DVec3::new(r.range(0.3, 0.9), r.range(0.3, 0.9), r.range(0.3, 0.9)),
            radius: r.range(0.05, 0.3),
        })),
        _ => unreachable!("unknown shape kind {kind}"),
    }
}

/// A library user's leaf, as the conformance suites see one: a box with
/// rounded edges about the origin, an exact distance (1-Lipschitz, which
/// gives both its bound and its slope bound).
#[derive(Debug)]
pub struct RoundedBox {
    /// Half-size of the box before rounding.
    pub half: DVec3,
    /// Radius of the rounding.
    pub radius: f64,
}

impl Leaf for RoundedBox {
    fn value(&self, p: DVec3) -> f64 {
        let q = p.abs() - self.half;
        q.max(DVec3::ZERO).length() + q.max_element().min(0.0) - self.radius
    }
    fn bound(&self, b: &Aabb) -> Interval {
        let (v, h) = (self.value(b.center()), b.half_diagonal());
        let e = 1e-12 * (1.0 + v.abs() + h);
        Interval::new(v - h - e, v + h + e)
    }
    fn bounds(&self) -> Aabb {
        let e = self.half + self.radius;
        Aabb::new(-e, e)
    }
    fn bound_slope(&self, b: &Aabb, dir: &[Interval; 3]) -> Option<(Interval, Interval)> {
        let l = DVec3::from_array(dir.map(|d| d.abs().hi)).length();
        Some((self.bound(b), Interval::new(-l, l)))
    }
    fn name(&self) -> &str {
        "rounded box"
    }
}

/// The shape kinds with exact interval lists (not the fractals, whose
/// insides are stepped through).
pub fn exact_shape_kinds() -> Vec<&'static str> {
    SHAPE_KINDS
        .iter()
        .copied()
        .filter(|k| !matches!(*k, "mandelbulb" | "julia"))
        .collect()
}

/// A random shape of any exact kind, as a leaf, rotated and moved half
/// the time.
pub fn random_shape_node(r: &mut Rng) -> Node {
    let kinds = exact_shape_kinds();
    let kind = kinds[(r.next_u64() % kinds.len() as u64) as usize];
    let leaf = Node::Shape(ShapeLeaf {
        shape: shape(kind, r),
        material: None,
    });
    if r.unit() < 0.5 {
        return leaf;
    }
    Node::Transform {
        transform: Transform {
            translate: r.vec(0.5),
            rotate: r.vec(180.0),
            scale: DVec3::new(r.range(0.6, 1.4), r.range(0.6, 1.4), r.range(0.6, 1.4)),
            matrix: None,
        },
        child: Arc::new(leaf),
    }
}

/// A CSG tree of random shapes (and a blob half the time) under union,
/// intersection and difference.
pub fn shape_csg_model(r: &mut Rng) -> BlobTree {
    let leaf = |r: &mut Rng| {
        let n = if r.unit() < 0.2 {
            blend(r, 2)
        } else {
            random_shape_node(r)
        };
        // Now and then the complement (POV-Ray's inverse), moved.
        if r.unit() < 0.12 {
            Node::Transform {
                transform: Transform::translate(r.vec(0.3)),
                child: Arc::new(Node::Complement { child: Box::new(n) }),
            }
        } else {
            n
        }
    };
    let pick = r.next_u64() % 3;
    let children: Vec<Node> = (0..2 + r.next_u64() % 3).map(|_| leaf(r)).collect();
    let inner = match pick {
        0 => Node::Union { children },
        1 => Node::Intersection { children },
        _ => Node::Difference { children },
    };
    let root = if r.unit() < 0.5 {
        Node::Difference {
            children: vec![inner, leaf(r)],
        }
    } else {
        Node::Union {
            children: vec![inner, leaf(r)],
        }
    };
    BlobTree { root, iso: 0.3 }
}

pub const NODE_KINDS: [&str; 12] = [
    "blend",
    "blend-many",
    "union",
    "union-many",
    "intersection",
    "difference",
    "smooth-union",
    "transform-instanced",
    "warp-twist",
    "warp-taper-bend",
    "shapes",
    "complement",
];

/// A model exercising one node type.
pub fn node_model(kind: &str, r: &mut Rng) -> BlobTree {
    let root = match kind {
        "blend" => blend(r, 4),
        "blend-many" => {
            // Enough compact primitives that the BVH path is taken.
            let children = (0..60)
                .map(|_| {
                    let mut p = random_primitive(r);
                    if p.potential.support().is_none() {
                        p.potential = Potential::Quartic;
                    }
                    if matches!(p.skeleton, Skeleton::Plane { .. }) {
                        p.skeleton = Skeleton::Point { center: r.vec(1.0) };
                    }
                    p.radius *= 0.4;
                    Node::Primitive(p)
                })
                .collect();
            Node::Blend { children }
        }
        "union" => Node::Union {
            children: vec![
                blend(r, 2),
                blend(r, 2),
                Node::Primitive(random_primitive(r)),
            ],
        },
        "union-many" => Node::Union {
            children: (0..24)
                .map(|i| {
                    let mut p = random_primitive(r);
                    p.potential = Potential::Wyvill;
                    p.skeleton = Skeleton::Point { center: r.vec(1.5) };
                    p.radius = 0.5;
                    if i == 5 {
                        // A child whose value outside its support is not 0.
                        Node::Difference {
                            children: vec![
                                Node::Primitive(p.clone()),
                                Node::Primitive(random_primitive(r)),
                            ],
                        }
                    } else {
                        Node::Primitive(p)
                    }
                })
                .collect(),
        },
        "intersection" => Node::Intersection {
            children: vec![blend(r, 2), blend(r, 3)],
        },
        "difference" => Node::Difference {
            children: vec![
                blend(r, 3),
                blend(r, 1),
                Node::Primitive(random_primitive(r)),
            ],
        },
        "smooth-union" => Node::SmoothUnion {
            n: r.range(1.0, 8.0),
            children: vec![blend(r, 2), blend(r, 2)],
        },
        "transform-instanced" => {
            let shared = Arc::new(blend(r, 3));
            Node::Blend {
                children: (0..4)
                    .map(|_| Node::Transform {
                        transform: Transform {
                            translate: r.vec(1.0),
                            rotate: r.vec(180.0),
                            scale: DVec3::new(
                                r.range(0.5, 1.5),
                                r.range(0.5, 1.5),
                                r.range(0.5, 1.5),
                            ),
                            matrix: None,
                        },
                        child: shared.clone(),
                    })
                    .collect(),
            }
        }
        "warp-twist" => Node::Warp {
            warp: Warp::Twist {
                rate: r.range(-1.5, 1.5),
            },
            child: Arc::new(blend(r, 3)),
        },
        "warp-taper-bend" => Node::Warp {
            warp: Warp::Bend {
                rate: r.range(0.1, 0.6),
            },
            child: Arc::new(Node::Warp {
                warp: Warp::Taper {
                    y0: -1.0,
                    y1: 1.0,
                    s0: r.range(0.5, 1.5),
                    s1: r.range(0.5, 1.5),
                },
                child: Arc::new(blend(r, 3)),
            }),
        },
        // A blob with a smaller one's complement kept: hollowed out.
        "complement" => Node::Intersection {
            children: vec![
                blend(r, 3),
                Node::Complement {
                    child: Box::new(blend(r, 1)),
                },
            ],
        },
        "shapes" => Node::Union {
            children: vec![
                Node::Intersection {
                    children: SHAPE_KINDS[..4]
                        .iter()
                        .map(|k| {
                            Node::Shape(ShapeLeaf {
                                shape: shape(k, r),
                                material: None,
                            })
                        })
                        .collect(),
                },
                Node::Difference {
                    children: vec![
                        Node::Shape(ShapeLeaf {
                            shape: shape("torus", r),
                            material: None,
                        }),
                        Node::Shape(ShapeLeaf {
                            shape: shape("plane", r),
                            material: None,
                        }),
                    ],
                },
                Node::Blend {
                    children: vec![
                        Node::Shape(ShapeLeaf {
                            shape: shape("superellipsoid", r),
                            material: None,
                        }),
                        Node::Primitive(random_primitive(r)),
                    ],
                },
            ],
        },
        _ => unreachable!("unknown node kind {kind}"),
    };
    BlobTree { root, iso: 0.3 }
}

//! The instanced forest: 60 distinct blob plants (a beaded trunk, curving
//! branches, leaf and blossom clusters, about 170 point primitives each),
//! placed 4000 times by transforms that share them, on a ground plane.
//! The flat variant bakes every instance's transform into its primitives:
//! the same surface with nothing shared, to measure what instancing saves.

use crate::Scene;
use blobtree_field::{Aabb, Node, Potential, Primitive, Shape, ShapeLeaf, Skeleton, Transform};
use blobtree_mesh::MeshSettings;
use blobtree_trace::{Camera, Light, Material};
use glam::{DAffine3, DQuat, DVec3};
use std::collections::BTreeMap;
use std::sync::Arc;

/// Distinct plant models.
pub const PLANTS: usize = 60;
/// Instances in the full forest.
pub const INSTANCES: usize = 4000;

struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        // SplitMix64.
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

fn bead(center: DVec3, radius: f64, material: &str) -> Primitive {
    Primitive {
        skeleton: Skeleton::Point { center },
        potential: Potential::Quartic,
        radius,
        strength: 1.0,
        material: Some(material.to_string()),
    }
}

/// One plant's primitives, in its own space (standing on y = 0).
fn plant(seed: u64) -> Vec<Primitive> {
    let mut r = Rng(seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ 0x5eed);
    let mut out = Vec::new();
    let height = r.range(1.6, 3.0);
    let lean = DVec3::new(r.range(-0.3, 0.3), 0.0, r.range(-0.3, 0.3));
    let trunk_beads = 14;
    let bloom = if r.unit() < 0.5 { "blossom" } else { "berry" };
    let mut trunk = Vec::new();
    for i in 0..trunk_beads {
        let s = i as f64 / (trunk_beads - 1) as f64;
        let p = DVec3::new(0.0, s * height, 0.0) + lean * (s * s);
        trunk.push(p);
        out.push(bead(p, 0.42 - 0.2 * s, "bark"));
    }
    let branches = 5 + (r.unit() * 4.0) as usize;
    for b in 0..branches {
        let start = trunk[trunk_beads / 3 + (r.unit() * (2 * trunk_beads / 3) as f64) as usize];
        let angle = (b as f64 + r.range(0.0, 0.6)) * std::f64::consts::TAU / branches as f64;
        let dir = DVec3::new(angle.cos(), r.range(0.4, 1.0), angle.sin()).normalize();
        let len = r.range(0.6, 1.2);
        let mut tip = start;
        for k in 1..=7 {
            let s = k as f64 / 7.0;
            // Branches curve up as they grow.
            tip = start + dir * (len * s) + DVec3::Y * (0.3 * s * s);
            out.push(bead(tip, 0.24 - 0.1 * s, "bark"));
        }
        let leaves = 10 + (r.unit() * 6.0) as usize;
        for _ in 0..leaves {
            let off = DVec3::new(r.range(-1.0, 1.0), r.range(-0.6, 1.0), r.range(-1.0, 1.0)) * 0.35;
            out.push(bead(tip + off, r.range(0.22, 0.32), "leaf"));
        }
        out.push(bead(tip + DVec3::Y * 0.25, 0.2, bloom));
    }
    out
}

/// Where each instance stands: a jittered grid, turned about y, scaled.
fn placements(count: usize) -> Vec<(usize, DAffine3)> {
    let mut r = Rng(0xf0_2e57);
    let cols = (count as f64 * 1.6).sqrt().ceil() as usize;
    (0..count)
        .map(|i| {
            let (cx, cz) = ((i % cols) as f64, (i / cols) as f64);
            let p = DVec3::new(
                (cx - cols as f64 / 2.0) * 2.6 + r.range(-0.8, 0.8),
                0.0,
                -cz * 2.6 + r.range(-0.8, 0.8),
            );
            let m = DAffine3::from_scale_rotation_translation(
                DVec3::splat(r.range(0.7, 1.3)),
                DQuat::from_rotation_y(r.range(0.0, std::f64::consts::TAU)),
                p,
            );
            ((r.unit() * PLANTS as f64) as usize % PLANTS, m)
        })
        .collect()
}

/// A primitive moved by a similarity (turn, uniform scale, move).
fn baked(p: &Primitive, m: &DAffine3) -> Primitive {
    let Skeleton::Point { center } = p.skeleton else {
        unreachable!("plants are made of points")
    };
    Primitive {
        skeleton: Skeleton::Point {
            center: m.transform_point3(center),
        },
        radius: p.radius * m.matrix3.x_axis.length(),
        ..p.clone()
    }
}

/// The forest of `count` instances; `flat` bakes the transforms in.
pub fn forest(count: usize, flat: bool) -> Scene {
    let plants: Vec<Vec<Primitive>> = (0..PLANTS as u64).map(plant).collect();
    let shared: Vec<Arc<Node>> = plants
        .iter()
        .map(|ps| {
            Arc::new(Node::Blend {
                children: ps.iter().cloned().map(Node::Primitive).collect(),
            })
        })
        .collect();
    let place = placements(count);
    let mut children: Vec<Node> = place
        .iter()
        .map(|(k, m)| {
            if flat {
                Node::Blend {
                    children: plants[*k]
                        .iter()
                        .map(|p| Node::Primitive(baked(p, m)))
                        .collect(),
                }
            } else {
                Node::Transform {
                    transform: Transform::from_affine(m),
                    child: shared[*k].clone(),
                }
            }
        })
        .collect();
    children.push(Node::Shape(ShapeLeaf {
        shape: Shape::Plane {
            normal: DVec3::Y,
            offset: 0.0,
        },
        material: Some("ground".into()),
    }));
    let extent = place
        .iter()
        .fold(Aabb::EMPTY, |b, (_, m)| b.grow(m.translation));
    let mut materials = BTreeMap::new();
    let mat = |c: (f64, f64, f64), specular: f64| Material {
        color: DVec3::new(c.0, c.1, c.2),
        specular,
        ..Material::default()
    };
    materials.insert("bark".to_string(), mat((0.45, 0.3, 0.2), 0.0));
    materials.insert("leaf".to_string(), mat((0.25, 0.6, 0.25), 0.2));
    materials.insert("blossom".to_string(), mat((0.95, 0.6, 0.75), 0.3));
    materials.insert("berry".to_string(), mat((0.85, 0.2, 0.2), 0.5));
    materials.insert("ground".to_string(), mat((0.45, 0.42, 0.35), 0.0));
    let c = extent.center();
    Scene {
        camera: Camera {
            position: DVec3::new(c.x * 0.3, 9.0, extent.max.z + 10.0),
            look_at: DVec3::new(c.x * 0.1, 1.0, extent.max.z - 12.0),
            up: DVec3::Y,
            fov: 70.0,
            ..Camera::default()
        },
        lights: vec![
            Light::Directional {
                direction: DVec3::new(-0.4, -1.0, -0.5),
                color: DVec3::splat(0.9),
                shadowless: false,
            },
            Light::Directional {
                direction: DVec3::new(0.6, -0.5, 0.3),
                color: DVec3::splat(0.25),
                shadowless: false,
            },
        ],
        materials,
        background: DVec3::new(0.55, 0.7, 0.9),
        iso: 0.5,
        tree: Node::Union { children },
        mesh: MeshSettings {
            bounds: Some(Aabb::new(
                extent.min - DVec3::new(3.0, 0.5, 3.0),
                extent.max + DVec3::new(3.0, 5.0, 3.0),
            )),
            resolution: 512,
            sharp: None,
            simplify: None,
        },
        animation: None,
        sky: Vec::new(),
        fog: Vec::new(),
        working_gamma: 1.0,
        max_trace_level: None,
        adc_bailout: 0.0,
    }
}

//! A leaf of your own, in Rust: implement `Leaf` (a value, a conservative
//! bound over a box, a bounding box; optionally a slope bound), wrap it in
//! `Shape::Custom`, and the tracer, the mesher and the checker use it as
//! they use the built-in shapes. Here a capped helix spring, blended with a
//! blob by union, is rendered, meshed and checked.
//!
//! Run with `cargo run --example custom_leaf [OUT.png] [OUT.glb]`.

use blobtree::glam::DVec3;
use blobtree::mesh::random_rays;
use blobtree::{
    Aabb, BlobTree, CustomLeaf, Interval, Leaf, MeshSettings, Node, Primitive, RenderSettings,
    Shading, Shape, ShapeLeaf, Tracer,
};

/// A coil of wire about +y: `turns` turns of radius `major`, wire radius
/// `minor`, over the height `height`. Its value is the distance to the
/// wire's centre line, less the wire's radius, estimated with a step of the
/// helix parameter: not exact, so the bound says how far it may be off.
#[derive(Debug)]
struct Spring {
    major: f64,
    minor: f64,
    height: f64,
    turns: f64,
}

impl Spring {
    /// The centre line at parameter `s` in [0, 1].
    fn at(&self, s: f64) -> DVec3 {
        let a = std::f64::consts::TAU * self.turns * s;
        DVec3::new(
            self.major * a.cos(),
            self.height * (s - 0.5),
            self.major * a.sin(),
        )
    }
}

/// Samples of the centre line; the chord between samples is at most
/// `SAG` away from the curve.
const SAMPLES: usize = 400;

impl Leaf for Spring {
    fn value(&self, p: DVec3) -> f64 {
        // Distance to the polyline through the samples: within SAG of the
        // distance to the curve.
        let mut best = f64::INFINITY;
        let mut prev = self.at(0.0);
        for i in 1..=SAMPLES {
            let next = self.at(i as f64 / SAMPLES as f64);
            let ab = next - prev;
            let t = ((p - prev).dot(ab) / ab.dot(ab)).clamp(0.0, 1.0);
            best = best.min((p - prev - ab * t).length());
            prev = next;
        }
        best - self.minor
    }

    fn bound(&self, b: &Aabb) -> Interval {
        // A distance to a polyline is 1-Lipschitz: the centre's value ± the
        // half-diagonal holds it over the box.
        let (v, h) = (self.value(b.center()), b.half_diagonal());
        let e = 1e-12 * (1.0 + v.abs() + h);
        Interval::new(v - h - e, v + h + e)
    }

    fn bounds(&self) -> Aabb {
        let r = self.major + self.minor;
        let h = 0.5 * self.height + self.minor;
        Aabb::new(DVec3::new(-r, -h, -r), DVec3::new(r, h, r))
    }

    fn bound_slope(&self, b: &Aabb, dir: &[Interval; 3]) -> Option<(Interval, Interval)> {
        // 1-Lipschitz: the slope along d is within ±|d|.
        let l = DVec3::from_array(dir.map(|d| d.abs().hi)).length();
        Some((self.bound(b), Interval::new(-l, l)))
    }

    fn name(&self) -> &str {
        "spring"
    }
}

fn tree() -> BlobTree {
    let spring = Spring {
        major: 1.0,
        minor: 0.18,
        height: 2.4,
        turns: 4.0,
    };
    BlobTree {
        root: Node::Union {
            children: vec![
                Node::Shape(ShapeLeaf {
                    shape: Shape::Custom(CustomLeaf::new(spring)),
                    material: None,
                }),
                Node::Primitive(Primitive::point(DVec3::new(0.0, 1.4, 0.0), 2.0)),
            ],
        },
        iso: 0.5,
    }
}

fn main() -> Result<(), blobtree::Error> {
    let mut args = std::env::args().skip(1);
    let png = args.next().unwrap_or_else(|| "custom_leaf.png".into());
    let glb = args.next().unwrap_or_else(|| "custom_leaf.glb".into());
    let tracer = Tracer::new(&tree())?;
    let settings = RenderSettings {
        width: 320,
        height: 240,
        ..Default::default()
    };
    let image = blobtree::render(&tracer, &Shading::default(), &settings)?;
    image.write_png(png.as_ref(), blobtree::Encoding::Srgb)?;
    let mesh = blobtree::polygonize_with(
        tracer.field(),
        &MeshSettings {
            resolution: 96,
            ..Default::default()
        },
    )?;
    mesh.write(glb.as_ref())?;
    let report = mesh.check_against(&tracer, &random_rays(&tracer.field().support(), 2000, 3))?;
    println!(
        "{png}, {glb}: {} triangles, closed and manifold: {}, RMS {:.4} cells",
        mesh.triangle_count(),
        report.topology.is_closed_manifold(),
        report.rms
    );
    Ok(())
}

#[test]
fn the_spring_traces_and_meshes_as_one_closed_solid() {
    let tracer = Tracer::new(&tree()).unwrap();
    let mesh = blobtree::polygonize_with(
        tracer.field(),
        &MeshSettings {
            resolution: 64,
            ..Default::default()
        },
    )
    .unwrap();
    let report = mesh
        .check_against(&tracer, &random_rays(&tracer.field().support(), 2000, 3))
        .unwrap();
    assert!(
        report.topology.is_closed_manifold(),
        "{:?}",
        report.topology
    );
    // The ball takes in the coil's top turn: one piece.
    assert_eq!(report.topology.components, 1, "{:?}", report.topology);
    assert!(report.rms < 0.05, "{report:?}");
    // A ray down the axis passes inside the coil until it meets the ball.
    let hit = blobtree::RaySurface::first_inside(
        &tracer,
        &blobtree::Ray::new(DVec3::new(0.0, -5.0, 0.0), DVec3::Y),
        0.0,
        100.0,
    )
    .expect("the ray meets the ball");
    assert!(hit.t > 5.0, "{}", hit.t);
}

//! Every scene in data/scenes loads, validates and compiles, and together
//! they use every skeleton, potential and node type.

use blobtree::field::Reference;
use blobtree::glam::DVec3;
use blobtree::Field;
use std::collections::BTreeSet;
use std::path::Path;

fn scenes() -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron" || e == "json"))
        .collect();
    v.sort();
    v
}

#[test]
fn data_scenes_load_compile_and_cover_every_kind() {
    let mut skeletons = BTreeSet::new();
    let mut potentials = BTreeSet::new();
    let mut nodes = BTreeSet::new();
    let mut warps = BTreeSet::new();
    let mut shapes = BTreeSet::new();
    let files = scenes();
    assert!(files.len() >= 3, "{files:?}");
    for path in &files {
        let scene = blobtree::scene::load(path).unwrap_or_else(|e| panic!("{e}"));
        let tree = scene.blob_tree();
        let field = Field::compile(&tree).unwrap();
        let stats = tree.stats();
        skeletons.extend(stats.skeletons.keys().copied());
        potentials.extend(stats.potentials.keys().copied());
        nodes.extend(stats.nodes.keys().copied());
        shapes.extend(stats.shapes.keys().copied());
        collect_warps(&tree.root, &mut warps);
        // The compiled field agrees with the reference walk on the scene.
        let reference = Reference::new(&tree);
        let b = scene.mesh.bounds.unwrap_or(field.support());
        for i in 0..200 {
            let t = DVec3::new(
                (i % 7) as f64 / 6.0,
                (i % 11) as f64 / 10.0,
                (i % 13) as f64 / 12.0,
            );
            let p = b.min + t * b.size();
            assert_eq!(
                field.value(p),
                reference.value(p),
                "{} at {p}",
                path.display()
            );
        }
    }
    let want = |xs: &[&str]| xs.iter().map(|s| s.to_string()).collect::<BTreeSet<_>>();
    let got = |s: &BTreeSet<&str>| s.iter().map(|s| s.to_string()).collect::<BTreeSet<_>>();
    assert_eq!(
        got(&skeletons),
        want(&[
            "box",
            "circle",
            "disc",
            "ellipsoid",
            "plane",
            "point",
            "polygon",
            "segment",
            "triangle"
        ])
    );
    assert_eq!(
        got(&potentials),
        want(&[
            "gaussian",
            "inverse-square",
            "nishimura",
            "quartic",
            "rational",
            "sextic",
            "wyvill"
        ])
    );
    assert_eq!(
        got(&nodes),
        want(&[
            "blend",
            "difference",
            "intersection",
            "smooth-union",
            "transform",
            "union",
            "warp"
        ])
    );
    assert_eq!(got(&warps), want(&["bend", "taper", "twist"]));
    // Every kind a file can hold: a user's `custom` leaf is code.
    let kinds: Vec<&str> = blobtree::field::SHAPE_KINDS
        .into_iter()
        .filter(|k| *k != "custom")
        .collect();
    assert_eq!(got(&shapes), want(&kinds));
}

/// The gallery scenes render (mostly covered) and mesh closed.
#[test]
fn shape_galleries_render_and_mesh() {
    // Pixels on the model at 96x54; triangles (plain marching cubes, then
    // sharp), components and Euler characteristic at 64: deterministic,
    // so pinned. The feature fans add triangles, never change topology.
    gallery("shapes", 5184, (19126, 22790, 8, -4));
    gallery("superquadrics", 1398, (9604, 11786, 15, 26));
    gallery("fractals", 3291, (880, 1132, 5, 10));
    gallery("villarceau", 2182, (2472, 3852, 135, 268));
}

fn gallery(name: &str, want_hits: usize, want_mesh: (usize, usize, usize, i64)) {
    use blobtree::mesh::{polygonize_as, Extraction};
    use blobtree::trace::{render, RenderSettings, Tracer};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("data/scenes/{name}.ron"));
    let scene = blobtree::scene::load(&path).unwrap();
    let tracer = Tracer::new(&scene.blob_tree()).unwrap();
    let settings = RenderSettings {
        width: 96,
        height: 54,
        samples: 1,
        max_depth: 2,
        threads: None,
        region: None,
    };
    let img = render(&tracer, &scene.shading(), &settings).unwrap();
    let hits = img.depth.iter().filter(|d| d.is_finite()).count();
    assert_eq!(hits, want_hits, "{name}");
    let field = tracer.field();
    let bounds = scene.mesh.bounds.unwrap_or(field.support());
    let (mc, sharp, components, euler) = want_mesh;
    for (ex, want) in [(Extraction::MarchingCubes, mc), (Extraction::Sharp, sharp)] {
        let mesh = polygonize_as(field, &bounds, 64, ex, None, &|_, _| {}).unwrap();
        let t = mesh.topology();
        assert!(t.is_closed_manifold(), "{name} {ex:?}: {t:?}");
        assert_eq!(mesh.self_intersections(), 0, "{name} {ex:?}");
        assert_eq!(
            (t.triangles, t.components, t.euler),
            (want, components, euler),
            "{name} {ex:?}"
        );
    }
}

fn collect_warps(n: &blobtree::Node, out: &mut BTreeSet<&'static str>) {
    if let blobtree::Node::Warp { warp, .. } = n {
        out.insert(warp.kind());
    }
    for c in n.children() {
        collect_warps(c, out);
    }
}

#[test]
fn the_benchmark_scene_matches_its_peer_definition() {
    // blobs_N1000: 1000 points, quartic potential, iso 0.5, every 10th
    // component (i % 10 == 7) negative, as the peer harness generates it.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/blobs_N1000.ron");
    let scene = blobtree::scene::load(&path).unwrap();
    assert_eq!(scene.iso, 0.5);
    let blobtree::Node::Blend { children } = &scene.tree else {
        panic!("a blend")
    };
    assert_eq!(children.len(), 1000);
    for (i, c) in children.iter().enumerate() {
        let blobtree::Node::Primitive(p) = c else {
            panic!("a primitive")
        };
        assert_eq!(p.potential, blobtree::Potential::Quartic);
        assert_eq!(p.strength < 0.0, i % 10 == 7, "component {i}");
        assert!((0.9..=1.6).contains(&p.radius));
    }
}

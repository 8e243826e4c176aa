//! Instancing at scale: the forest's instances share their plants and are
//! found through a two-level BVH (a CwBvh over the instances' boxes, each
//! plant's own CwBvh below). The instanced forest renders the same bytes
//! as the one with every transform baked into its primitives, its top
//! level finds the same hits as plain unions, and it meshes closed.

use blobtree::scene::forest;
use blobtree::trace::{render, Encoding, RenderSettings, Tracer};
use blobtree::{BlobTree, Node};

fn settings() -> RenderSettings {
    RenderSettings {
        width: 160,
        height: 90,
        samples: 1,
        max_depth: 2,
        threads: None,
        region: None,
    }
}

#[test]
fn instanced_and_flattened_forests_render_the_same_bytes() {
    let (inst, flat) = (forest(300, false), forest(300, true));
    let a = render(
        &Tracer::new(&inst.blob_tree()).unwrap(),
        &inst.shading(),
        &settings(),
    )
    .unwrap();
    let b = render(
        &Tracer::new(&flat.blob_tree()).unwrap(),
        &flat.shading(),
        &settings(),
    )
    .unwrap();
    let hits = a.depth.iter().filter(|d| d.is_finite()).count();
    assert_eq!(hits, 13920);
    assert_eq!(a.rgb8(Encoding::Linear), b.rgb8(Encoding::Linear));
    // Shared plants: 300 instances of at most 60 distinct subtrees.
    let stats = inst.blob_tree().stats();
    const { assert!(blobtree::scene::PLANTS >= 57) };
    assert_eq!(stats.shared_subtrees, 57);
}

#[test]
fn the_top_level_bvh_finds_what_plain_unions_find() {
    let scene = forest(300, false);
    let Node::Union { children } = &scene.tree else {
        panic!("a union")
    };
    // Chunks of 15 under a root of 20: no union reaches the BVH threshold
    // of 16 children... except the root, so split it once more.
    let chunks: Vec<Node> = children
        .chunks(15)
        .map(|c| Node::Union {
            children: c.to_vec(),
        })
        .collect();
    let plain = Node::Union {
        children: chunks
            .chunks(10)
            .map(|c| Node::Union {
                children: c.to_vec(),
            })
            .collect(),
    };
    let with_tlas = Tracer::new(&scene.blob_tree()).unwrap();
    let without = Tracer::new(&BlobTree {
        root: plain,
        iso: scene.iso,
    })
    .unwrap();
    let cam = scene.camera.basis();
    let mut hits = 0;
    for y in (0..90).step_by(3) {
        for x in (0..160).step_by(3) {
            let ray = cam.ray(x as f64 + 0.5, y as f64 + 0.5, 160, 90);
            let a = with_tlas.first_hit(&ray, 0.0, f64::INFINITY);
            let b = without.first_hit(&ray, 0.0, f64::INFINITY);
            assert_eq!(a, b, "pixel {x}, {y}");
            hits += usize::from(a.is_some());
            // Whole interval lists too (no early stop).
            assert_eq!(
                with_tlas.spans(&ray, 0.0, 200.0),
                without.spans(&ray, 0.0, 200.0)
            );
        }
    }
    assert_eq!(hits, 1566);
}

#[test]
fn the_instanced_forest_meshes_closed() {
    let scene = forest(60, false);
    let field = blobtree::Field::compile(&scene.blob_tree()).unwrap();
    let bounds = scene.mesh.bounds.unwrap();
    // The mesh is deterministic: its counts are pinned. Sharp extraction
    // (the default here: the trees are unions) adds feature fans and
    // keeps the topology.
    use blobtree::mesh::{polygonize_as, Extraction};
    for (ex, triangles, vertices) in [
        (Extraction::MarchingCubes, 90312, 45246),
        (Extraction::Sharp, 108166, 54173),
    ] {
        let mesh = polygonize_as(&field, &bounds, 128, ex, None, &|_, _| {}).unwrap();
        let t = mesh.topology();
        assert!(t.is_closed_manifold(), "{t:?}");
        assert_eq!(
            (t.components, t.euler, t.triangles, t.vertices),
            (159, 90, triangles, vertices),
            "{ex:?}: {t:?}"
        );
    }
}

//! Every tree fast: the tree variants of blobs_N1000 (data/scenes/variants)
//! beside the plain blend, traced at 160x120 and meshed at 128, so that a
//! fast path that only one tree shape reaches shows up as a gap here.
//! Whole-process ratios against the peers: benches/peers/variants.sh.
//! `cargo bench --bench variants`.

use blobtree::mesh::polygonize;
use blobtree::trace::{render, RenderSettings, Tracer};
use std::path::{Path, PathBuf};

fn main() {
    divan::main();
}

const TREES: [&str; 11] = [
    "plain",
    "transform",
    "union",
    "difference",
    "segment",
    "wyvill",
    "nishimura",
    "inverse_square",
    "gaussian",
    "smooth_union",
    "twist",
];

fn path(name: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    match name {
        "plain" => root.join("data/scenes/blobs_N1000.ron"),
        v => root.join(format!("data/scenes/variants/{v}.ron")),
    }
}

#[divan::bench(args = TREES, sample_count = 3, sample_size = 1)]
fn trace_160x120(bencher: divan::Bencher, name: &str) {
    let scene = blobtree::scene::load(&path(name)).expect("benchmark scene");
    let tracer = Tracer::new(&scene.blob_tree()).expect("valid scene");
    let shading = scene.shading();
    let settings = RenderSettings {
        width: 160,
        height: 120,
        samples: 1,
        max_depth: 4,
        threads: None,
        region: None,
    };
    bencher.bench_local(|| render(&tracer, &shading, &settings).expect("renders"));
}

#[divan::bench(args = TREES, sample_count = 3, sample_size = 1)]
fn mesh_128(bencher: divan::Bencher, name: &str) {
    let scene = blobtree::scene::load(&path(name)).expect("benchmark scene");
    let field = blobtree::Field::compile(&scene.blob_tree()).expect("valid scene");
    let bounds = scene.mesh.bounds.expect("a mesh box");
    bencher.bench_local(|| polygonize(&field, &bounds, 128, None, &|_, _| {}).expect("meshes"));
}

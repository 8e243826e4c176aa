//! Sparse polygonization cost on blobs_N1000 at 128, 256 and 512 samples
//! per axis: the time should grow with the surface (×4 per doubling), not
//! the volume (×8). Then the variants at 256: plain marching cubes, sharp
//! creases, and simplification (0.5 cell) after either, on blobs_N1000 and
//! on shapes.ron (CSG, clip boxes). `cargo bench --bench mesh`.

use blobtree::mesh::{polygonize, polygonize_as, Extraction};
use blobtree::{Aabb, Field};
use std::path::Path;

fn main() {
    divan::main();
}

fn scene(name: &str) -> (Field, Aabb) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("data/scenes/{name}.ron"));
    let scene = blobtree::scene::load(&path).expect("benchmark scene");
    let field = Field::compile(&scene.blob_tree()).expect("valid scene");
    let bounds = scene.mesh.bounds.expect("a mesh box");
    (field, bounds)
}

#[divan::bench(args = [128, 256, 512], sample_count = 3, sample_size = 1)]
fn blobs_n1000(bencher: divan::Bencher, res: u32) {
    let (field, bounds) = scene("blobs_N1000");
    bencher.bench_local(|| polygonize(&field, &bounds, res, None, &|_, _| {}).expect("meshes"));
}

const VARIANTS: [&str; 4] = ["plain", "sharp", "plain+simplify", "sharp+simplify"];

fn variant(bencher: divan::Bencher, name: &str, v: &str) {
    let (field, bounds) = scene(name);
    let ex = if v.starts_with("sharp") {
        Extraction::Sharp
    } else {
        Extraction::MarchingCubes
    };
    bencher.bench_local(|| {
        let mut m = polygonize_as(&field, &bounds, 256, ex, None, &|_, _| {}).expect("meshes");
        if v.ends_with("simplify") {
            let h = m.grid.expect("a grid").step.x;
            m.simplify(0.5 * h);
        }
        m
    });
}

#[divan::bench(args = VARIANTS, sample_count = 3, sample_size = 1)]
fn blobs_n1000_256(bencher: divan::Bencher, v: &str) {
    variant(bencher, "blobs_N1000", v);
}

#[divan::bench(args = VARIANTS, sample_count = 3, sample_size = 1)]
fn shapes_256(bencher: divan::Bencher, v: &str) {
    variant(bencher, "shapes", v);
}

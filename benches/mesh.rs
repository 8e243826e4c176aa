//! Sparse polygonization cost on blobs_N1000 at 128, 256 and 512 samples
//! per axis: the time should grow with the surface (×4 per doubling), not
//! the volume (×8). `cargo bench --bench mesh`.

use blobtree::mesh::polygonize;
use blobtree::Field;
use std::path::Path;

fn main() {
    divan::main();
}

#[divan::bench(args = [128, 256, 512], sample_count = 3, sample_size = 1)]
fn blobs_n1000(bencher: divan::Bencher, res: u32) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/blobs_N1000.ron");
    let scene = blobtree::scene::load(&path).expect("benchmark scene");
    let field = Field::compile(&scene.blob_tree()).expect("valid scene");
    let bounds = scene.mesh.bounds.expect("a mesh box");
    bencher.bench_local(|| polygonize(&field, &bounds, res, None, &|_, _| {}).expect("meshes"));
}

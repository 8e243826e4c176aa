//! A mesh sequence as `blobtree mesh --frames -o anim.glb` writes it: the
//! 120 frames of data/scenes/animated/merge.ron at resolution 128, each
//! frame's scene from its keys, meshed on the worker threads, then encoded
//! as one glTF (the target is at least 20 frames per second on 2 cores).
//! `cargo bench --bench sequence`.

use blobtree::mesh::{encode_sequence, polygonize, Format};
use blobtree::Field;
use rayon::prelude::*;
use std::path::Path;

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn merge_120_frames_at_128(bencher: divan::Bencher) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/animated/merge.ron");
    let scene = blobtree::scene::load(&path).expect("benchmark scene");
    let frames = scene.frame_count();
    assert_eq!(frames, 120);
    bencher.bench_local(|| {
        let meshes: Vec<_> = (0..frames)
            .into_par_iter()
            .map(|f| {
                let s = scene.at(scene.time_of(f)).expect("a valid frame");
                let field = Field::compile(&s.blob_tree()).expect("valid");
                let bounds = s.mesh.bounds.expect("a mesh box");
                polygonize(&field, &bounds, 128, None, &|_, _| {}).expect("meshes")
            })
            .collect();
        encode_sequence(&meshes, 30.0, Format::Glb).expect("encodes")
    });
}

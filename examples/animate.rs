//! Animate from code: the keyed scene data/scenes/animated/merge.ron at a
//! few times, each still scene meshed coarsely; its pieces merge into one
//! and split again.
//!
//! Run with `cargo run --example animate`.

use blobtree::{polygonize, Field, Scene};
use std::path::Path;

/// The number of separate pieces of the surface at time `t`.
fn pieces(scene: &Scene, t: f64) -> Result<usize, blobtree::Error> {
    let still = scene.at(t)?;
    let field = Field::compile(&still.blob_tree())?;
    let bounds = still.mesh.bounds.unwrap_or(field.support());
    let mesh = polygonize(&field, &bounds, 48, None, &|_, _| {})?;
    Ok(mesh.topology().components)
}

fn main() -> Result<(), blobtree::Error> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/animated/merge.ron");
    let scene = blobtree::scene::load(&path)?;
    let n = scene.frame_count();
    println!("{}: {n} frames", path.display());
    for frame in [0, n / 4, n / 2, 3 * n / 4, n - 1] {
        let t = scene.time_of(frame);
        println!(
            "frame {frame:3} (t = {t:.2} s): {} piece(s)",
            pieces(&scene, t)?
        );
    }
    Ok(())
}

#[test]
fn the_blobs_merge_and_split() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/animated/merge.ron");
    let scene = blobtree::scene::load(&path).unwrap();
    assert_eq!(pieces(&scene, 0.0).unwrap(), 2);
    assert_eq!(pieces(&scene, 2.0).unwrap(), 1);
    assert_eq!(pieces(&scene, 3.99).unwrap(), 2);
}

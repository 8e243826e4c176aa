//! Field evaluation on the benchmark scene blobs_N1000 (1000 points, the
//! (1-r²)² potential, iso 0.5) at the 128³ grid points of its mesh box:
//! pruned grid evaluation against brute force over all primitives.
//!
//! `cargo bench --bench field_eval`. The numpy peer is timed beside it by
//! `benches/peers/field_sampling.sh`.

use blobtree::field::Grid;
use blobtree::Field;
use std::path::Path;

fn main() {
    divan::main();
}

fn setup(res: u32) -> (Field, Grid) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scenes/blobs_N1000.ron");
    let scene = blobtree::scene::load(&path).expect("benchmark scene");
    let field = Field::compile(&scene.blob_tree()).expect("valid scene");
    let bounds = scene.mesh.bounds.expect("the scene has a mesh box");
    (field, Grid::covering(&bounds, res))
}

/// Every grid point against every primitive, in batches of one z-slice.
fn brute(field: &Field, grid: &Grid, out: &mut [f64]) {
    let slice = (grid.dims.x * grid.dims.y) as usize;
    let mut pts = Vec::with_capacity(slice);
    for k in 0..grid.dims.z {
        pts.clear();
        for j in 0..grid.dims.y {
            for i in 0..grid.dims.x {
                pts.push(grid.point(i, j, k));
            }
        }
        let start = grid.index(0, 0, k);
        field.values(&pts, &mut out[start..start + slice]);
    }
}

#[divan::bench(args = [128])]
fn pruned_grid(bencher: divan::Bencher, res: u32) {
    let (field, grid) = setup(res);
    let mut out = vec![0.0; grid.len()];
    bencher.bench_local(|| field.values_on_grid(&grid, divan::black_box(&mut out)));
}

#[divan::bench(args = [128], sample_count = 3, sample_size = 1)]
fn brute_force(bencher: divan::Bencher, res: u32) {
    let (field, grid) = setup(res);
    let mut out = vec![0.0; grid.len()];
    bencher.bench_local(|| brute(&field, &grid, divan::black_box(&mut out)));
}

/// The two give the same values (checked once, outside the timing).
#[divan::bench(args = [32], sample_count = 1, sample_size = 1)]
fn agreement_check(res: u32) {
    let (field, grid) = setup(res);
    let mut a = vec![0.0; grid.len()];
    let mut b = vec![0.0; grid.len()];
    field.values_on_grid(&grid, &mut a);
    brute(&field, &grid, &mut b);
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
}

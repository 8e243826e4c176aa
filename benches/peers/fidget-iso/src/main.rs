//! fidget-iso: mesh iso.pov's function with fidget and report the time.
//!
//! usage: fidget-iso DEPTH THREADS REPS [OUT.obj]
//!   f = max(|p| - 1.8, |gyroid(3p)| - 0.35) over the box [-2, 2]³
//!   (fidget's octree spans [-1, 1]³: p = 2q). THREADS 1 is single-threaded,
//!   otherwise rayon's global pool (set RAYON_NUM_THREADS).
use fidget::context::Tree;
use fidget::mesh::{Octree, Settings};
use fidget::render::ThreadPool;
use fidget::shape::BoundShape;
use std::io::Write;
use std::time::Instant;

fn iso() -> Tree {
    let (x, y, z) = (Tree::x() * 2.0, Tree::y() * 2.0, Tree::z() * 2.0);
    let ball = (x.clone().square() + y.clone().square() + z.clone().square()).sqrt() - 1.8;
    let (a, b, c) = (x * 3.0, y * 3.0, z * 3.0);
    let g = a.clone().sin() * b.clone().cos()
        + b.sin() * c.clone().cos()
        + c.sin() * a.cos();
    ball.max(g.abs() - 0.35)
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let depth: u8 = a[1].parse().unwrap();
    let threads: usize = a[2].parse().unwrap();
    let reps: usize = a[3].parse().unwrap();
    let shape = fidget::jit::JitShape::from(iso());
    let bound: BoundShape<_, f32> = shape.try_into().expect("no extra vars");
    let pool = ThreadPool::Global;
    let settings = Settings {
        depth,
        threads: if threads == 1 { None } else { Some(&pool) },
        ..Default::default()
    };
    let mut times = vec![];
    let mut mesh = None;
    for _ in 0..reps {
        let t0 = Instant::now();
        let o = Octree::build(&bound, &settings).unwrap();
        mesh = Some(o.walk_dual());
        times.push(t0.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let mesh = mesh.unwrap();
    println!(
        "fidget depth {depth} ({} cells/axis), {threads} thread(s): {:.3} s median of {reps}, {} triangles",
        1u32 << depth,
        times[reps / 2],
        mesh.triangles.len()
    );
    if let Some(out) = a.get(4) {
        let mut f = std::io::BufWriter::new(std::fs::File::create(out).unwrap());
        for v in &mesh.vertices {
            writeln!(f, "v {} {} {}", v.x * 2.0, v.y * 2.0, v.z * 2.0).unwrap();
        }
        for t in &mesh.triangles {
            writeln!(f, "f {} {} {}", t.x + 1, t.y + 1, t.z + 1).unwrap();
        }
    }
}

//! `cargo run -p blobtree-fuzz --release -- [--seconds N | --cases N] [--seed S]`:
//! fuzzes every reader; crashing inputs go to fuzz/crashes/.

use std::path::Path;
use std::time::{Duration, Instant};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
            .and_then(|v| v.parse::<u64>().ok())
    };
    let seconds = value("--seconds");
    let cases = value("--cases").unwrap_or(if seconds.is_some() { u64::MAX } else { 10_000 });
    let seed = value("--seed").unwrap_or(1);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let seeds = blobtree_fuzz::seeds(&root.join("../data"), usize::MAX);
    let scratch = std::env::temp_dir().join(format!("blobtree-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("a scratch folder");
    let start = Instant::now();
    let limit = seconds.map(Duration::from_secs);
    let mut last = Instant::now();
    let report = blobtree_fuzz::fuzz(&seeds, seed, &scratch, |n| {
        if last.elapsed() > Duration::from_secs(60) {
            eprintln!("{n} cases, {:.0} s", start.elapsed().as_secs_f64());
            last = Instant::now();
        }
        n < cases && limit.is_none_or(|l| start.elapsed() < l)
    });
    std::fs::remove_dir_all(&scratch).ok();
    println!(
        "{} cases from {} seeds in {:.1} s (seed {seed}): {} crashes",
        report.cases,
        seeds.len(),
        start.elapsed().as_secs_f64(),
        report.crashes.len()
    );
    let dir = root.join("crashes");
    for (i, (name, msg, input)) in report.crashes.iter().enumerate() {
        std::fs::create_dir_all(&dir).expect("a crashes folder");
        let p = dir.join(format!("crash-{seed}-{i}"));
        std::fs::write(&p, input).expect("the input is kept");
        println!("crash {i}: from {name}: {msg} (input: {})", p.display());
    }
    if !report.crashes.is_empty() {
        std::process::exit(1);
    }
}

//! `cargo run -p blobtree-fuzz --release -- [--seconds N | --cases N] [--seed S] [--hang-seconds H]`:
//! fuzzes every reader; crashing inputs go to fuzz/crashes/. A case that
//! runs longer than H seconds (default 30) is a hang: a watchdog keeps its
//! input there and ends the run.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The case now running: where it came from, its extension, its bytes, and
/// when it started.
type Current = Arc<Mutex<Option<(String, &'static str, Vec<u8>, Instant)>>>;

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
    let hang = Duration::from_secs(value("--hang-seconds").unwrap_or(30));
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("crashes");
    let seeds = blobtree_fuzz::seeds(&root.join("../data"), usize::MAX);
    let scratch = std::env::temp_dir().join(format!("blobtree-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("a scratch folder");
    let current: Current = Arc::default();
    watchdog(current.clone(), hang, dir.clone(), seed);
    let start = Instant::now();
    let limit = seconds.map(Duration::from_secs);
    let mut last = Instant::now();
    // The slowest case so far: seconds, the seed's name, extension, input.
    let mut slowest: Option<(f64, String, &'static str, Vec<u8>)> = None;
    let report = blobtree_fuzz::fuzz(
        &seeds,
        seed,
        &scratch,
        |n| {
            if last.elapsed() > Duration::from_secs(60) {
                eprintln!("{n} cases, {:.0} s", start.elapsed().as_secs_f64());
                last = Instant::now();
            }
            n < cases && limit.is_none_or(|l| start.elapsed() < l)
        },
        |s, input| {
            let mut c = current.lock().expect("the watchdog never panics");
            if let Some((name, ext, input, t)) = c.take() {
                let secs = t.elapsed().as_secs_f64();
                if slowest.as_ref().is_none_or(|w| secs > w.0) {
                    slowest = Some((secs, name, ext, input));
                }
            }
            *c = Some((
                s.name.clone(),
                s.target.extension(),
                input.to_vec(),
                Instant::now(),
            ));
        },
    );
    *current.lock().expect("the watchdog never panics") = None;
    std::fs::remove_dir_all(&scratch).ok();
    if let Some((secs, name, ext, input)) = &slowest {
        // A case over a second is a finding: kept to look at.
        let kept = if *secs > 1.0 {
            let p = keep(&dir, &format!("slow-{seed}.{ext}"), input);
            format!(", kept as {}", p.display())
        } else {
            String::new()
        };
        println!("slowest case: {secs:.3} s, from {name}{kept}");
    }
    println!(
        "{} cases from {} seeds in {:.1} s (seed {seed}): {} crashes",
        report.cases,
        seeds.len(),
        start.elapsed().as_secs_f64(),
        report.crashes.len()
    );
    for (i, (name, msg, input, ext)) in report.crashes.iter().enumerate() {
        let p = keep(&dir, &format!("crash-{seed}-{i}.{ext}"), input);
        println!("crash {i}: from {name}: {msg} (input: {})", p.display());
    }
    if !report.crashes.is_empty() {
        std::process::exit(1);
    }
}

fn keep(dir: &Path, name: &str, input: &[u8]) -> PathBuf {
    std::fs::create_dir_all(dir).expect("a crashes folder");
    let p = dir.join(name);
    std::fs::write(&p, input).expect("the input is kept");
    p
}

/// Checks once a second that no case has run past `hang`; one that has is
/// kept and the process ends with status 2.
fn watchdog(current: Current, hang: Duration, dir: PathBuf, seed: u64) {
    std::thread::spawn(move || loop {
        std::thread::sleep(Duration::from_secs(1));
        let c = current.lock().expect("the fuzzer holds the lock briefly");
        if let Some((name, ext, input, t)) = c.as_ref() {
            if t.elapsed() > hang {
                let p = keep(&dir, &format!("hang-{seed}.{ext}"), input);
                println!(
                    "hang: a case from {name} ran {:.0} s (input: {})",
                    t.elapsed().as_secs_f64(),
                    p.display()
                );
                std::process::exit(2);
            }
        }
    });
}

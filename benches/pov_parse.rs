//! Reading POV-Ray scenes: a scene that includes the 16 standard include
//! files of issue 12 (from POV-Ray's install folder; the bench says so and
//! stops when they are absent), data/pov/language.pov (macros, loops,
//! arrays), and data/pov/blobs_N10000.pov (10,000 blob components).
//! The target for the first is under 50 ms. `cargo bench --bench pov_parse`.

use blobtree::scene::{parse_pov_with, PovOptions, STANDARD_INCLUDES, SYSTEM_INCLUDE_DIRS};
use std::path::Path;

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 20)]
fn standard_include_files(bencher: divan::Bencher) {
    if !Path::new(SYSTEM_INCLUDE_DIRS[0])
        .join("colors.inc")
        .is_file()
    {
        eprintln!("skipped: POV-Ray's include files are not installed (povray-includes)");
        return;
    }
    let mut text = String::from("#version 3.7;\n");
    for f in STANDARD_INCLUDES {
        text.push_str(&format!("#include \"{f}.inc\"\n"));
    }
    text.push_str(
        "camera { location <0, 0, -5> look_at 0 }\nsphere { 0, 1 texture { T_Wood1 } }\n",
    );
    bencher
        .bench(|| parse_pov_with(&text, "includes.pov", &PovOptions::default()).expect("parses"));
}

fn bench_file(bencher: divan::Bencher, name: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/pov")
        .join(name);
    let text = std::fs::read_to_string(&path).expect("a data scene");
    let options = PovOptions {
        path: Some(path.clone()),
        ..PovOptions::default()
    };
    bencher.bench(|| parse_pov_with(&text, name, &options).expect("parses"));
}

#[divan::bench(sample_count = 20)]
fn language(bencher: divan::Bencher) {
    bench_file(bencher, "language.pov");
}

#[divan::bench(sample_count = 10)]
fn blobs_n10000(bencher: divan::Bencher) {
    bench_file(bencher, "blobs_N10000.pov");
}

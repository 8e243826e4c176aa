//! The CI share of the fuzzing: a fixed few thousand mutations of the
//! small files in data/ and generated token streams, through every reader.

use std::path::Path;

#[test]
fn a_few_thousand_cases_do_not_crash() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // The large scenes are left to the long runs: each case parses all of it.
    let seeds = blobtree_fuzz::seeds(&root.join("../data"), 48 * 1024);
    assert!(seeds.len() >= 15, "{}", seeds.len());
    let scratch = std::env::temp_dir().join(format!("blobtree-fuzz-test-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let report = blobtree_fuzz::fuzz(&seeds, 7, &scratch, |n| n < 3000, |_, _| {});
    std::fs::remove_dir_all(&scratch).ok();
    assert_eq!(report.cases, 3000);
    let crashes: Vec<_> = report
        .crashes
        .iter()
        .map(|(s, m, _, _)| format!("{s}: {m}"))
        .collect();
    assert!(crashes.is_empty(), "{crashes:#?}");
}

/// Every crash and hang the fuzzer found, kept in fuzz/regressions/: none
/// crashes or hangs now.
#[test]
fn the_crashes_found_stay_fixed() {
    use blobtree::scene::Format;
    use blobtree_fuzz::Target;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scratch = std::env::temp_dir().join(format!("blobtree-fuzz-reg-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let mut n = 0;
    for e in std::fs::read_dir(root.join("regressions")).unwrap() {
        let p = e.unwrap().path();
        let target = match p.extension().and_then(|x| x.to_str()).unwrap() {
            "ron" => Target::Scene(Format::Ron),
            "json" => Target::Scene(Format::Json),
            "pov" => Target::Scene(Format::Pov),
            "glb" => Target::Mesh("glb"),
            "gltf" => Target::Mesh("gltf"),
            "obj" => Target::Mesh("obj"),
            "ply" => Target::Mesh("ply"),
            "stl" => Target::Mesh("stl"),
            x => panic!("{}: unknown extension {x}", p.display()),
        };
        let input = std::fs::read(&p).unwrap();
        // A hang found by the watchdog fails here instead of stalling CI.
        let (tx, rx) = std::sync::mpsc::channel();
        let dir = scratch.clone();
        std::thread::spawn(move || tx.send(blobtree_fuzz::run_case(&input, target, &dir)));
        let r = rx
            .recv_timeout(std::time::Duration::from_secs(120))
            .unwrap_or_else(|_| panic!("{}: still running after 120 s", p.display()));
        assert!(r.is_ok(), "{}: {r:?}", p.display());
        n += 1;
    }
    std::fs::remove_dir_all(&scratch).ok();
    assert_eq!(n, 17);
}

//! Scenes that would run away (loops without end, or a caller that stops
//! waiting) end at once with a located error.

use blobtree_scene::{parse_pov_with, PovCancel, PovImport, PovOptions, SceneError};

/// The same two lines as pov_language.rs puts first: errors in the body
/// are on its line + 2.
const HEAD: &str = "#version 3.7;\ncamera { location <0, 0, -5> look_at <0, 0, 0> right -x*4/3 }\n";

fn import(body: &str, options: &PovOptions) -> Result<PovImport, SceneError> {
    parse_pov_with(&format!("{HEAD}{body}"), "t.pov", options)
}

fn err(body: &str) -> String {
    import(body, &PovOptions::default())
        .err()
        .unwrap_or_else(|| panic!("expected an error for {body}"))
        .to_string()
}

/// A loop whose bound is infinite or NaN is refused where it compares, at
/// once (a fuzzed `#declare Ring_Count = 1e999;` ran to the iteration
/// limit for 16 s): `#while` against an infinite bound on either side, and
/// NaN; a `#for` to infinity; a finite bound still loops.
#[test]
fn loops_to_an_infinite_bound_are_refused_at_once() {
    let e =
        err("#declare N = 1e999;\n#declare I = 0;\n#while (I < N)\n  #declare I = I + 1;\n#end");
    assert!(
        e.ends_with("t.pov:5:11: `#while` compares with a bound that cannot be reached: this bound is infinite (a number past ±1.8e308, such as 1e999, reads as infinite)"),
        "{e}"
    );
    let e = err("#declare I = 0;\n#while (-1e999 < I)\n  #declare I = I - 1;\n#end");
    assert!(
        e.contains("t.pov:4:16: `#while` compares") && e.contains("minus infinite"),
        "{e}"
    );
    let e = err("#declare N = 1e999 - 1e999;\n#declare I = 0;\n#while (I < N | I < 3)\n  #declare I = I + 1;\n#end");
    assert!(
        e.contains("t.pov:5:11:") && e.contains("not a number (NaN)"),
        "{e}"
    );
    // `#for` takes finite numbers only, as before.
    let e = err("#for (I, 0, 1e999)\n  sphere { 0, 1 }\n#end");
    assert!(
        e.ends_with("t.pov:3:13: expected a finite number, got inf"),
        "{e}"
    );
    // Finite bounds, and infinities outside loop conditions, are fine.
    let s = import(
        "#declare I = 0;\n#while (I < 1e300)\n  #declare I = I + 1e299;\n#end\n#if (1e999 > 1)\nsphere { 0, 1 }\n#end",
        &PovOptions::default(),
    );
    assert!(s.is_ok(), "{s:?}");
}

/// A caller can stop a parse early (the preview does on the next save):
/// a flag set before the parse stops it at the first loop pass; set from
/// another thread, it stops a long loop in the middle.
#[test]
fn a_parse_can_be_cancelled() {
    let cancel = PovCancel::new();
    let options = PovOptions {
        cancel: Some(cancel.clone()),
        ..PovOptions::default()
    };
    cancel.cancel();
    let e = import(
        "#declare I = 0;\n#while (I < 3)\n  #declare I = I + 1;\n#end\nsphere { 0, 1 }",
        &options,
    )
    .unwrap_err()
    .to_string();
    assert!(e.ends_with("t.pov:6:1: the parse was cancelled"), "{e}");
    // The same text parses without the flag set.
    assert!(import(
        "#declare I = 0;\n#while (I < 3)\n  #declare I = I + 1;\n#end\nsphere { 0, 1 }",
        &PovOptions::default()
    )
    .is_ok());
    // A macro call checks it too.
    let e = import("#macro M() sphere { 0, 1 } #end\nM()", &options)
        .unwrap_err()
        .to_string();
    assert!(e.contains("the parse was cancelled"), "{e}");
    // From another thread, in the middle of 900,000 passes (seconds of
    // work in this build): stopped, not finished.
    let cancel = PovCancel::new();
    let options = PovOptions {
        cancel: Some(cancel.clone()),
        ..PovOptions::default()
    };
    let stopper = {
        let cancel = cancel.clone();
        std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_millis(50));
            cancel.cancel();
        })
    };
    let e = import(
        "#declare I = 0;\n#while (I < 900000)\n  #declare I = I + 1;\n#end\nsphere { 0, 1 }",
        &options,
    )
    .unwrap_err()
    .to_string();
    stopper.join().unwrap();
    assert!(e.ends_with("the parse was cancelled"), "{e}");
}

/// A loop that never ends is refused at a million iterations, where it
/// is (a fuzzed `#declare I = I + 1e-320;` built spheres for minutes).
#[test]
fn runaway_loops_are_refused() {
    let e =
        err("#declare I = 0;\n#while (I < 1)\n  #declare I = I + 1e-320;\n#end\nsphere { 0, 1 }");
    assert!(
        e.ends_with(
            "t.pov:6:1: loops ran more than 1000000 times in this scene: refused as runaway"
        ),
        "{e}"
    );
}

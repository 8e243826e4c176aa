//! What a scene asks while it is read: `trace(object, ...)`, pattern and
//! pigment functions, and height fields made from functions. Each
//! expected value is what POV-Ray 3.7 printed for the same lines (with
//! `#debug`, on this project's machine).

mod common;
use common::{err, ok, spheres};
use glam::DVec3;

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).abs().max_element() < 1e-6
}

/// `trace` gives the first crossing, entering or leaving (from inside a
/// sphere it meets the far side), and sets the normal; a miss gives
/// ⟨0, 0, 0⟩ and a zero normal.
#[test]
fn trace_meets_the_surface_as_povray() {
    let s = ok("#declare S = sphere { 0, 1 }\n#declare N = <9, 9, 9>;\n\
        sphere { trace(S, <-5, 0.5, 0>, <2, 0, 0>, N), 0.1 }\nsphere { N, 0.2 }\n\
        sphere { trace(S, <0, 0, 0>, x, N), 0.3 }\nsphere { N, 0.4 }\n\
        sphere { trace(S, <5, 5, 0>, x, N), 0.5 }\nsphere { N, 0.6 }\n\
        sphere { trace(S, <0, 5, 0>, -y), 0.7 }");
    let got: Vec<DVec3> = spheres(&s).iter().map(|s| s.0).collect();
    let h = 0.75f64.sqrt();
    let want = [
        DVec3::new(-h, 0.5, 0.0),
        DVec3::new(-h, 0.5, 0.0),
        DVec3::X,
        DVec3::X,
        DVec3::ZERO,
        DVec3::ZERO,
        DVec3::Y,
    ];
    assert_eq!(got.len(), want.len(), "{got:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(close(*g, w), "{got:?}");
    }
    assert!(
        err("#declare S = sphere { 0, 1 }\nsphere { trace(S, 0, x, M), 1 }")
            .contains("`M` is not declared")
    );
    assert!(err("#declare S = sphere { 0, 1 }\nsphere { trace(S, 0, 0), 1 }").contains("not zero"));
    assert!(err("#declare S = 3;\nsphere { trace(S, 0, x), 1 }").contains("expected an object"));
}

/// `function { pattern { } }` gives the pattern's value;
/// `function { pigment { } }` a colour, whose `.gray` is POV-Ray's.
#[test]
fn pattern_and_pigment_functions_read_at_points() {
    let s = ok("#declare G = function { pattern { gradient x } }\n\
        #declare F = function { pigment { rgb <0.2, 0.5, 0.9> } }\n\
        #declare Q = function { pigment { gradient x color_map { [0 rgb 0] [1 rgb <1, 0, 0>] } } }\n\
        sphere { <G(0.25, 0, 0), G(1.25, 0, 0), F(0, 0, 0).gray>, 1 }\n\
        sphere { <F(0, 0, 0).green, Q(0.25, 0, 0).red, 0>, 1 }");
    let got: Vec<DVec3> = spheres(&s).iter().map(|s| s.0).collect();
    assert!(close(got[0], DVec3::new(0.25, 0.25, 0.4565)), "{got:?}");
    assert!(close(got[1], DVec3::new(0.5, 0.25, 0.0)), "{got:?}");
    assert!(
        err("#declare G = function { pattern { rgb 1 } }\nsphere { G(0, 0, 0), 1 }")
            .contains("needs a pattern")
    );
    assert!(err("#declare G = function { pattern { bozo } }\n\
        isosurface { function { G(x, y, z) - 0.5 } contained_by { box { -1, 1 } } }")
    .contains("pattern or pigment function"));
}

/// A function height field's heights as POV-Ray's `trace` found them on
/// 5x5 images: the function at (i / 4, j / 4, 0), row j at z = 1 − j / 4,
/// stored in 16 bits (wrapping) and read over 65536.
#[test]
fn function_height_fields_are_povrays() {
    let height = |body: &str, x: f64, z: f64| {
        let s = ok(&format!(
            "#declare H = height_field {{ function 5, 5 {{ {body} }} }}\n\
             sphere {{ trace(H, <{x}, 5, {z}>, -y), 1 }}"
        ));
        spheres(&s)[0].0.y
    };
    let cases = [
        ("x", 0.25, 0.5, 0.2499847),
        ("x", 0.75, 0.5, 0.7499847),
        ("y * 0.9", 0.5, 0.25, 0.6749878),
        ("y * 0.9", 0.5, 0.75, 0.2249908),
        ("0.3", 0.5, 0.5, 0.2999878),
        ("1.7", 0.5, 0.5, 0.6999664),
        ("-0.2", 0.5, 0.5, 0.8000031),
        ("pigment { rgb 0.3 }", 0.5, 0.5, 0.2999878),
        (
            "pigment { gradient y color_map { [0 rgb 0] [1 rgb 1] } }",
            0.5,
            0.25,
            0.7499847,
        ),
    ];
    for (body, x, z, want) in cases {
        let got = height(body, x, z);
        assert!(
            (got - want).abs() < 2e-7,
            "{body} at ({x}, {z}): {got} vs {want}"
        );
    }
    assert!(err("height_field { function 1, 5 { x } }").contains("at least 2"));
    assert!(err("height_field { function 5.5, 5 { x } }").contains("whole numbers"));
}

/// The repeat and planar warps, pigment_pattern, and a function pattern
/// reading a pigment function's channel, against the values POV-Ray 3.7
/// printed for the same functions.
#[test]
fn warps_and_pigment_patterns_are_povrays() {
    let s = ok("#declare F1 = function { pattern { gradient x warp { repeat x*0.5 } } }\n\
        #declare F2 = function { pattern { gradient x warp { repeat x*0.5 flip x } } }\n\
        #declare F3 = function { pattern { gradient y warp { repeat x*0.5 offset y*0.25 } } }\n\
        #declare F4 = function { pattern { gradient y warp { repeat x*0.5 flip y } } }\n\
        #declare F5 = function { pattern { gradient z warp { planar } } }\n\
        #declare F6 = function { pattern { gradient y warp { planar } } }\n\
        #declare F7 = function { pattern { gradient x warp { planar z, 0.4 } } }\n\
        #declare F8 = function { pattern { gradient z warp { planar z, 0.4 } } }\n\
        #declare G = function { pigment { gradient x color_map { [0 rgb <1,0,0>] [1 rgb <0,0,1>] } } }\n\
        #declare F9 = function { pattern { function { G(x, y, z).gray } } }\n\
        #declare F10 = function { pattern { pigment_pattern { gradient x color_map { [0 rgb <1,0,0>] [1 rgb <0,0,1>] } } } }\n\
        sphere { <F1(0.7, 0, 0), F1(-0.2, 0, 0), F2(0.7, 0, 0)>, 1 }\n\
        sphere { <F2(-0.2, 0, 0), F3(0.7, 0.1, 0), F3(1.2, 0.1, 0)>, 1 }\n\
        sphere { <F4(0.7, 0.3, 0), F5(0.2, 0.3, 0.7), F6(0.2, 0.3, 0.7)>, 1 }\n\
        sphere { <F7(0.2, 0.3, 0.7), F8(0.2, 0.3, 0.7), F9(0.25, 0, 0)>, 1 }\n\
        sphere { <F10(0.25, 0, 0), 0, 0>, 1 }");
    let got: Vec<DVec3> = spheres(&s).iter().map(|s| s.0).collect();
    let want = [
        DVec3::new(0.2, 0.3, 0.3),
        DVec3::new(0.2, 0.35, 0.6),
        DVec3::new(0.7, 0.0, 0.3),
        DVec3::new(0.2, 0.4, 0.25125),
        DVec3::new(0.25125, 0.0, 0.0),
    ];
    for (g, w) in got.iter().zip(want) {
        assert!(close(*g, w), "{got:?}");
    }
    assert!(
        err("sphere { 0, 1 pigment { gradient x warp { repeat <1, 1, 0> } } }")
            .contains("one component")
    );
}

//! The SDL language of POV-Ray 3.7 as the importer reads it: directives,
//! macros, includes, arrays, strings, functions, operators and colours,
//! each against the value POV-Ray gives, and the errors of each.

use blobtree_field::{Node, Shape, ShapeLeaf, Term};
mod common;
use blobtree_scene::{parse_pov_with, PovImport, PovOptions, SceneError};
use common::{err, import, ok, spheres, HEAD};
use std::path::{Path, PathBuf};

/// The value of float expression `e`, through a sphere's radius.
fn float(decls: &str, e: &str) -> f64 {
    spheres(&ok(&format!("{decls}\nsphere {{ 0, {e} }}")))[0].1
}

/// The radii of the spheres `body` makes.
fn radii(body: &str) -> Vec<f64> {
    spheres(&ok(body)).iter().map(|s| s.1).collect()
}

#[test]
fn conditionals_take_one_branch() {
    let pick = |v: f64| {
        radii(&format!(
            "#declare V = {v};\n#if (V < 0) sphere {{ 0, 1 }}\n#elseif (V = 0) sphere {{ 0, 2 }}\n#else\n  #if (V > 5) sphere {{ 0, 4 }} #else sphere {{ 0, 3 }} #end\n#end"
        ))
    };
    assert_eq!(pick(-1.0), vec![1.0]);
    assert_eq!(pick(0.0), vec![2.0]);
    assert_eq!(pick(2.0), vec![3.0]);
    assert_eq!(pick(9.0), vec![4.0]);
    assert_eq!(
        radii("#declare A = 1;\n#ifdef (A) sphere { 0, 1 } #end\n#ifndef (B) sphere { 0, 2 } #end\n#ifdef (B) sphere { 0, 3 } #end\n#undef A\n#ifndef (A) sphere { 0, 5 } #end"),
        vec![1.0, 2.0, 5.0]
    );
    // A skipped branch is not read: its errors and directives do not count.
    assert_eq!(
        radii("#if (0) #error \"never\" sphere { <, } #declare Q = 1; #end #ifndef (Q) sphere { 0, 1 } #end"),
        vec![1.0]
    );
}

#[test]
fn loops_repeat_their_bodies() {
    assert_eq!(
        radii("#declare I = 1;\n#while (I <= 4)\n  sphere { 0, I }\n  #declare I = I + 1;\n#end"),
        vec![1.0, 2.0, 3.0, 4.0]
    );
    assert_eq!(
        radii("#for (R, 1, 2, 0.5) sphere { 0, R } #end"),
        vec![1.0, 1.5, 2.0]
    );
    assert_eq!(
        radii("#for (R, 3, 1, -1) sphere { 0, R } #end"),
        vec![3.0, 2.0, 1.0]
    );
    // Nested loops, and an empty loop.
    assert_eq!(
        radii("#for (A, 1, 2) #for (B, 1, 2) sphere { 0, A * 10 + B } #end #end #for (C, 2, 1) sphere { 0, 99 } #end"),
        vec![11.0, 12.0, 21.0, 22.0]
    );
    assert_eq!(
        radii("#declare I = 0; #while (1) #declare I = I + 1; #if (I = 3) #break #end sphere { 0, I } #end"),
        vec![1.0, 2.0]
    );
}

#[test]
fn switch_falls_through_until_break() {
    let pick = |v: f64| {
        radii(&format!(
            "#switch ({v})\n #case (1) sphere {{ 0, 1 }}\n #case (2) sphere {{ 0, 2 }} #break\n #range (3, 5) sphere {{ 0, 3 }} #break\n #else sphere {{ 0, 9 }}\n#end"
        ))
    };
    assert_eq!(pick(1.0), vec![1.0, 2.0]);
    assert_eq!(pick(2.0), vec![2.0]);
    assert_eq!(pick(4.5), vec![3.0]);
    assert_eq!(pick(7.0), vec![9.0]);
}

#[test]
fn macros_take_arguments_and_keep_locals() {
    let s = ok("#macro Ball(R, X) sphere { <X, 0, 0>, R } #end\nBall(1, 2)\nBall(3, -4)");
    let b = spheres(&s);
    assert_eq!(b.len(), 2);
    assert_eq!((b[0].0.x, b[0].1), (2.0, 1.0));
    assert_eq!((b[1].0.x, b[1].1), (-4.0, 3.0));
    // Commas between arguments are optional, as POV-Ray's are: an object
    // argument followed straight by a vector (incdemo/shapes.pov).
    let s = ok("#macro At(O, V) sphere { V, 1 } #end\nAt(sphere { 0, 1 } -2*x)");
    assert_eq!(spheres(&s)[0].0.x, -2.0);
    // A macro as a value, with locals that do not leak, and a #declare
    // inside it that reaches the global name.
    assert_eq!(
        float(
            "#declare Count = 0;\n#macro Twice(V) #local T = V * 2; #declare Count = Count + 1; T #end\n#declare A = Twice(3) + Twice(1);\n#ifdef (T) #error \"leaked\" #end",
            "A + Count"
        ),
        10.0
    );
    // Recursion, to a depth.
    assert_eq!(
        radii("#macro Rings(N) #if (N > 0) sphere { 0, N } Rings(N - 1) #end #end Rings(3)"),
        vec![3.0, 2.0, 1.0]
    );
    let e = err("#macro M(A) sphere { 0, A } #end M(1, 2)");
    assert!(
        e.contains("the macro `M` takes 1 argument(s), got 2"),
        "{e}"
    );
    let e = err("#macro Forever() Forever() #end Forever()");
    assert!(e.contains("nested more than 1000 deep"), "{e}");
    let e = err("#macro Bad() sphere { 0, Undefined } #end\nBad()");
    assert!(
        e.contains("t.pov:3:26: `Undefined` is not declared")
            && e.contains("(in the macro `Bad` called at t.pov:4:1)"),
        "{e}"
    );
}

#[test]
fn declarations_without_semicolons_run_in_order() {
    assert_eq!(
        float("#declare A = 1 #declare B = A + 1 #local C = B * 3", "C"),
        6.0
    );
    assert_eq!(
        float("#declare V = <1, 2, 3> #declare W = V.y + V.z", "W"),
        5.0
    );
}

#[test]
fn operators_follow_povray_precedence() {
    let cases: &[(&str, f64)] = &[
        ("1 + 2 * 3", 7.0),
        ("(1 + 2) * 3", 9.0),
        ("-2 * -2", 4.0),
        ("2 < 3", 1.0),
        ("2 >= 3", 0.0),
        ("1 = 1 & 2 != 3", 1.0),
        ("0 | 0", 0.0),
        ("!0", 1.0),
        ("1 > 2 ? 5 : 6", 6.0),
        ("1 + (2 > 1) * 3", 4.0),
        ("vlength(<3, 4, 0>)", 5.0),
        ("<1, (2 > 1), 3>.y + 1", 2.0),
        ("mod(-7, 3)", -1.0),
        ("select(-1, 2, 3)", 2.0),
        ("max(1, 5, 2) + min(4, 3)", 8.0),
        ("pow(2, 10) / 1024", 1.0),
        ("vdot(x, vcross(y, z))", 1.0),
        ("(rgb <0.5, 0.25, 1>).green * 4", 1.0),
        ("int(2.7) + floor(-0.5) + ceil(0.2)", 2.0),
    ];
    for (e, want) in cases {
        let got = float("", &format!("abs({e}) + 1"));
        assert!(
            (got - want.abs() - 1.0).abs() < 1e-12,
            "{e}: {got} != {want} + 1"
        );
    }
}

#[test]
fn arrays_hold_values_and_objects() {
    assert_eq!(
        float(
            "#declare A = array[3] { 1, 2, 3 }\n#declare A[1] = 20;\n#declare M = array[2][2] { {1, 2}, {3, 4} }",
            "A[0] + A[1] * 10 + M[1][0] + dimension_size(M, 2) + dimensions(M)"
        ),
        1.0 + 200.0 + 3.0 + 2.0 + 2.0
    );
    assert_eq!(
        radii("#declare O = array[2]\n#declare O[0] = sphere { 0, 1 }\n#declare O[1] = sphere { 0, 2 }\n#for (I, 0, 1) object { O[I] } #end #if (defined(O[1])) sphere { 0, 3 } #end"),
        vec![1.0, 2.0, 3.0]
    );
    let e = err("#declare A = array[2] { 1, 2 }\nsphere { 0, A[2] }");
    assert!(
        e.contains("index 2 is outside `A`, which has 2 elements here"),
        "{e}"
    );
    let e = err("#declare A = array[2]\nsphere { 0, A[0] }");
    assert!(e.contains("has not been given a value"), "{e}");
}

#[test]
fn strings_and_messages() {
    let got = import(
        "#declare S = concat(\"r=\", str(2.5, 0, 2), \" \", chr(65), substr(\"hello\", 2, 3), strupr(\"x\"));\n#debug concat(S, \"\\n\")\n#warning \"careful\"\n#debug str(strlen(S), 0, 0)\nsphere { 0, val(\"2.5abc\") + asc(\"A\") - 65 }",
        &PovOptions::default(),
    )
    .unwrap();
    let text: Vec<(&str, bool)> = got
        .messages
        .iter()
        .map(|m| (m.message.as_str(), m.warning))
        .collect();
    assert_eq!(
        text,
        vec![("r=2.50 AellX", false), ("careful", true), ("12", false)]
    );
    assert_eq!((got.messages[1].line, got.messages[1].column), (5, 1));
    assert_eq!(spheres(&got.scene)[0].1, 2.5);
    let e = err("#error concat(\"stop \", \"here\")\nsphere { 0, 1 }");
    assert!(e.ends_with("t.pov:3:1: #error: stop here"), "{e}");
}

#[test]
fn colours_in_every_form() {
    let colour = |c: &str| {
        let s = ok(&format!(
            "sphere {{ 0, 1 pigment {{ {c} }} finish {{ ambient 0.5 }} }}"
        ));
        let m = s.materials.values().find(|m| m.ambient == 0.5).unwrap();
        m.color.to_array()
    };
    assert_eq!(colour("color red 1 green 0.5"), [1.0, 0.5, 0.0]);
    assert_eq!(colour("rgb <0.1, 0.2, 0.3>"), [0.1, 0.2, 0.3]);
    assert_eq!(colour("rgbf <0.1, 0.2, 0.3, 0.4>"), [0.1, 0.2, 0.3]);
    assert_eq!(colour("color rgb 1 blue 0"), [1.0, 1.0, 0.0]);
    assert_eq!(colour("color <0.5, 0.5, 0.5> * 2"), [1.0, 1.0, 1.0]);
    let s = colour("srgb <1, 0.5, 0>");
    assert!((s[1] - 0.214_041).abs() < 1e-5 && s[0] == 1.0, "{s:?}");
    // Filter and transmit are kept.
    let got = import(
        "sphere { 0, 1 pigment { color rgb 1 filter 0.5 transmit 0.25 } }",
        &PovOptions::default(),
    )
    .unwrap();
    assert!(got.messages.is_empty());
    let m = got
        .scene
        .materials
        .values()
        .find(|m| m.filter > 0.0)
        .unwrap();
    assert_eq!((m.filter, m.transmit), (0.5, 0.25));
}

#[test]
fn declared_functions_evaluate() {
    assert_eq!(
        float(
            "#declare F = function(a, b) { a * b + 1 }\n#declare G = function { x + 2 * y + 3 * z }",
            "F(2, 3) + G(1, 1, 1)"
        ),
        13.0
    );
    // The result of a call is one operand: F(1, 1) * 10 is (1*1+1)*10.
    assert_eq!(
        float("#declare F = function(a, b) { a * b + 1 }", "F(1, 1) * 10"),
        20.0
    );
    let e = err("#declare F = function(a) { a + }\nsphere { 0, F(1) }");
    assert!(e.contains("expected a number"), "{e}");
}

#[test]
fn polynomials_use_povray_term_order() {
    // (x² + y² + z²)² − 1: a unit sphere as a quartic.
    let mut c = [0.0; 35];
    for (i, v) in [
        (0, 1.0),
        (4, 2.0),
        (7, 2.0),
        (20, 1.0),
        (23, 2.0),
        (30, 1.0),
        (34, -1.0),
    ] {
        c[i] = v;
    }
    let list: Vec<String> = c.iter().map(|v| v.to_string()).collect();
    let s = ok(&format!("quartic {{ <{}> }}", list.join(", ")));
    let Node::Shape(ShapeLeaf {
        shape: Shape::Polynomial { terms, .. },
        ..
    }) = &s.tree
    else {
        panic!("{:?}", s.tree)
    };
    let t = |c: f64, x: u32, y: u32, z: u32| Term { c, x, y, z };
    let mut want = vec![
        t(1.0, 4, 0, 0),
        t(2.0, 2, 2, 0),
        t(2.0, 2, 0, 2),
        t(1.0, 0, 4, 0),
        t(2.0, 0, 2, 2),
        t(1.0, 0, 0, 4),
        t(-1.0, 0, 0, 0),
    ];
    let key = |t: &Term| (t.x, t.y, t.z);
    let mut got = terms.clone();
    got.sort_by_key(key);
    want.sort_by_key(key);
    assert_eq!(got, want);
    // poly with its order; a quadric; the count is checked.
    let s = ok("poly { 2, <1, 0, 0, 0, 1, 0, 0, 1, 0, -4> }");
    assert!(
        matches!(&s.tree, Node::Shape(ShapeLeaf { shape: Shape::Polynomial { terms, .. }, .. }) if terms.len() == 4)
    );
    let s = ok("quadric { <1, 1, 1>, <0, 0, 0>, <0, 0, 0>, -1 }");
    assert!(
        matches!(&s.tree, Node::Shape(ShapeLeaf { shape: Shape::Polynomial { terms, .. }, .. }) if terms.len() == 4)
    );
    let e = err("cubic { <1, 2, 3> }");
    assert!(
        e.contains("a polynomial of order 3 has 20 coefficients, got 3"),
        "{e}"
    );
}

#[test]
fn unsupported_declarations_fail_only_when_used() {
    let body = "#declare T = texture { pigment { image_map { png \"x.png\" } } }\n#declare N = normal { bumps 0.5 }\nsphere { 0, 1 }";
    assert_eq!(radii(body).len(), 1);
    let e = err(
        "#declare T = texture { pigment { image_map { png \"x.png\" } } }\nsphere { 0, 1 texture { T } }",
    );
    assert!(
        e.contains("t.pov:4:25: `T` cannot be used: its texture (declared at t.pov:3:14) is outside the supported subset: the pigment `image_map` is not in the supported POV-Ray subset"),
        "{e}"
    );
}

#[test]
fn modifiers_that_only_change_looks_warn() {
    let got = import(
        "sphere { 0, 1 no_image photons { target } }\nrainbow { distance 10 }",
        &PovOptions::default(),
    )
    .unwrap();
    let w: Vec<(usize, usize)> = got
        .messages
        .iter()
        .filter(|m| m.warning)
        .map(|m| (m.line, m.column))
        .collect();
    assert_eq!(w, vec![(3, 15), (3, 24), (4, 1)]);
    // Geometry outside the subset is an error, not a warning.
    let e = err("ovus { 1, 0.5 }");
    assert!(
        e.contains("t.pov:3:1: the object `ovus` is not in the supported POV-Ray subset"),
        "{e}"
    );
}

#[test]
fn clipped_and_bounded_objects_are_cut() {
    let s = ok("sphere { 0, 2 clipped_by { box { -1, 1 } } bounded_by { sphere { 0, 3 } } }");
    // The clip is open; the finite sphere's bound is left out.
    let Node::Clip { children } = &s.tree else {
        panic!("{:?}", s.tree)
    };
    assert_eq!(children.len(), 2);
    assert!(matches!(&children[0], Node::Shape(_)));
    // An infinite object's bound is open, as a clip.
    let s = ok("plane { y, 0 bounded_by { sphere { 0, 3 } } }");
    assert!(
        matches!(&s.tree, Node::Clip { children } if children.len() == 2),
        "{:?}",
        s.tree
    );
}

#[test]
fn image_size_and_camera_transforms() {
    let options = PovOptions {
        image_size: (400, 100),
        ..PovOptions::default()
    };
    let got = import("sphere { 0, image_width / image_height }", &options).unwrap();
    assert_eq!(spheres(&got.scene)[0].1, 4.0);
    let s = parse_pov_with(
        "camera { location <0, 0, -5> look_at 0 right -x rotate y * 90 }\nsphere { 0, 1 }",
        "t.pov",
        &PovOptions::default(),
    )
    .unwrap()
    .scene;
    // Rotated about y by 90 degrees: -z goes to -x.
    assert!(
        (s.camera.position - glam::DVec3::new(-5.0, 0.0, 0.0)).length() < 1e-9,
        "{:?}",
        s.camera.position
    );
}

/// A temporary folder with files, removed when dropped.
struct Dir(PathBuf);

impl Dir {
    fn new(name: &str, files: &[(&str, &str)]) -> Dir {
        let d = std::env::temp_dir().join(format!("blobtree-pov-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        for (f, text) in files {
            let p = d.join(f);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, text).unwrap();
        }
        Dir(d)
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn import_file(path: &Path, include_paths: Vec<PathBuf>) -> Result<PovImport, SceneError> {
    let text = std::fs::read_to_string(path).unwrap();
    let options = PovOptions {
        include_paths,
        path: Some(path.to_path_buf()),
        ..PovOptions::default()
    };
    parse_pov_with(&text, &path.display().to_string(), &options)
}

#[test]
fn includes_search_the_scene_folder_then_the_include_paths() {
    let d = Dir::new(
        "search",
        &[
            (
                "scene/main.pov",
                &format!("{HEAD}#include \"a.inc\"\n#include \"b.inc\"\nsphere {{ 0, A + B }}"),
            ),
            ("scene/a.inc", "#ifndef (A) #declare A = 1; #end"),
            ("lib1/a.inc", "#declare A = 100;"),
            ("lib1/b.inc", "#declare B = 10;"),
            ("lib2/b.inc", "#declare B = 1000;"),
        ],
    );
    let got = import_file(
        &d.0.join("scene/main.pov"),
        vec![d.0.join("lib1"), d.0.join("lib2")],
    )
    .unwrap();
    assert_eq!(spheres(&got.scene)[0].1, 11.0);
    // Missing: the error names the file, the place and the folders.
    let e = import_file(&d.0.join("scene/main.pov"), vec![])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("main.pov:4:1: cannot find the include file \"b.inc\": searched ")
            && !e.contains("lib1")
            && e.contains("scene")
            && e.contains("/usr/share/povray-3.7/include"),
        "{e}"
    );
}

#[test]
fn include_cycles_and_errors_inside_includes_are_located() {
    let d = Dir::new(
        "cycle",
        &[
            (
                "main.pov",
                &format!("{HEAD}#include \"x.inc\"\nsphere {{ 0, 1 }}"),
            ),
            ("x.inc", "#declare X = 1;\n#include \"y.inc\""),
            ("y.inc", "#include \"x.inc\""),
            (
                "bad.pov",
                &format!("{HEAD}#include \"bad.inc\"\nsphere {{ 0, 1 }}"),
            ),
            ("bad.inc", "#declare Q = 1;\n  #declare R = <1, 2;"),
        ],
    );
    let e = import_file(&d.0.join("main.pov"), vec![])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("y.inc:1:1: include cycle: ")
            && e.contains("x.inc includes ")
            && e.ends_with("x.inc"),
        "{e}"
    );
    let e = import_file(&d.0.join("bad.pov"), vec![])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad.inc:2:21: expected `,` or `>` in a vector"),
        "{e}"
    );
}

#[test]
fn unclosed_and_stray_directives_are_located() {
    assert!(err("#if (1) sphere { 0, 1 }")
        .ends_with("t.pov:3:1: `#if` has no `#end` before the end of the file"));
    assert!(err("sphere { 0, 1 } #end").ends_with(
        "t.pov:3:17: `#end` without an open `#if`, `#while`, `#for`, `#switch` or `#macro`"
    ));
    assert!(
        err("#while (1) sphere { 0, 1 }")
            .contains("t.pov:3:1: this directive has no matching `#end`")
            || err("#while (1) sphere { 0, 1 }").contains("has no `#end`")
    );
    assert!(err("#else").ends_with("t.pov:3:1: `#else` without an open `#if`"));
    assert!(err("#break").ends_with("t.pov:3:1: `#break` outside a `#switch`, `#while` or `#for`"));
}

/// POV-Ray 3.7's standard include files, where Debian's povray-includes
/// puts them: every one parses, together, in one scene.
#[test]
fn the_standard_include_files_parse() {
    let dir = Path::new(blobtree_scene::SYSTEM_INCLUDE_DIRS[0]);
    if !blobtree_testing::tools::file(
        &dir.join("colors.inc"),
        "POV-Ray's colors.inc",
        "povray-includes",
    ) {
        return;
    }
    assert_eq!(blobtree_scene::STANDARD_INCLUDES.len(), 16);
    let includes: String = blobtree_scene::STANDARD_INCLUDES
        .iter()
        .map(|f| format!("#include \"{f}.inc\"\n"))
        .collect();
    let s = ok(&format!(
        "{includes}sphere {{ 0, 1 texture {{ pigment {{ color MediumAquamarine }} finish {{ F_MetalA }} }} }}\nobject {{ Disk_Y }}"
    ));
    // colors.inc: MediumAquamarine = color red 0.196078 green 0.8 blue 0.6.
    let want = glam::DVec3::new(0.196078, 0.8, 0.6);
    assert!(s
        .materials
        .values()
        .any(|m| (m.color - want).length() < 1e-9));
    // shapes.inc's Disk_Y is a capped cylinder.
    assert_eq!(spheres(&s).len(), 1);
    // A macro of shapes.inc and a function of math.inc.
    let s = ok("#include \"math.inc\"\n#include \"shapes.inc\"\nsphere { 0, even(4) + odd(4) + 1 }\nobject { Round_Box(<-1, -1, -1>, <1, 1, 1>, 0.1, no) }");
    assert_eq!(spheres(&s)[0].1, 2.0);
}

#[test]
fn pattern_pigments_move_with_their_objects() {
    use glam::DVec3;
    let s = ok("sphere { 0, 1 pigment { checker color rgb 1 color rgb 0 scale 2 } translate <3, 0, 0> }\nsphere { <0, 5, 0>, 1 translate <1, 0, 0> pigment { gradient y color_map { [0 rgb 0] [1 rgb <1, 0, 0>] } } }");
    let patterned: Vec<&blobtree_trace::Material> = s
        .materials
        .values()
        .filter(|m| m.pigment.is_some())
        .collect();
    assert_eq!(patterned.len(), 2);
    let find = |checker: bool| {
        patterned
            .iter()
            .find(|m| {
                let p = m.pigment.as_ref().unwrap();
                (p.place.pattern == blobtree_trace::Pattern::Checker) == checker
            })
            .unwrap()
    };
    let (checker_material, gradient, checker) = (
        find(true),
        find(false).pigment.as_ref().unwrap(),
        find(true).pigment.as_ref().unwrap(),
    );
    // The checker, scaled by 2 then moved by 3 along x: cells 2 wide from
    // x = 3.
    assert_eq!(checker.colour_at(DVec3::new(3.5, 0.5, 0.5)), DVec3::ONE);
    assert_eq!(checker.colour_at(DVec3::new(5.5, 0.5, 0.5)), DVec3::ZERO);
    assert_eq!(checker.colour_at(DVec3::new(2.5, 0.5, 0.5)), DVec3::ZERO);
    // The gradient came after the translate: it does not move.
    let g = gradient.colour_at(DVec3::new(1.0, 5.25, 0.0));
    assert!((g - DVec3::new(0.25, 0.0, 0.0)).length() < 1e-3, "{g}");
    // The mean stands for the colour of consumers without positions.
    assert_eq!(checker_material.color, DVec3::splat(0.5));
    let got = import(
        "sphere { 0, 1 pigment { cubic color_map { [0 rgb 0] [1 rgb 1] } } }",
        &PovOptions::default(),
    )
    .unwrap();
    assert!(got.messages[0]
        .message
        .contains("the pattern `cubic` is left out"));
}

/// POV-Ray shows an object's surface from inside it: a plane whose
/// half-space holds the camera becomes its open surface, so that it does
/// not swallow the scene (objects not holding the camera stay as they are).
#[test]
fn objects_holding_the_camera_are_seen_from_inside() {
    let s = ok("plane { z, 10 }\nsphere { 0, 1 }\nbox { <-20, -20, -20>, <20, 20, 20> }");
    let Node::Union { children } = &s.tree else {
        panic!("{:?}", s.tree)
    };
    let open = |n: &Node| matches!(n, Node::Clip { children } if children.len() == 1);
    assert!(open(&children[0]));
    assert!(matches!(&children[1], Node::Shape(_)));
    assert!(open(&children[2]));
    // From the camera the sphere is the first thing straight ahead.
    let tracer = blobtree_trace::Tracer::new(&s.blob_tree()).unwrap();
    let ray = blobtree_field::Ray {
        origin: s.camera.position,
        dir: glam::DVec3::Z,
    };
    let hit = tracer.first_hit(&ray, 0.0, f64::INFINITY).unwrap();
    assert!((hit.t - 4.0).abs() < 1e-6, "{}", hit.t);
}

#[test]
fn the_view_comes_from_right_and_up() {
    let cam = |c: &str| {
        parse_pov_with(
            &format!("camera {{ {c} }}\nsphere {{ 0, 1 }}"),
            "t.pov",
            &PovOptions::default(),
        )
        .unwrap()
        .scene
        .camera
    };
    let c = cam("location <0, 0, -5> look_at 0 right x * 2 up y");
    assert_eq!(c.aspect, Some(2.0));
    assert_eq!(c.orthographic, None);
    let c = cam("orthographic location <0, 0, -5> look_at 0 right x * 4 up y * 3");
    assert_eq!(c.orthographic, Some(4.0));
    assert!((c.aspect.unwrap() - 4.0 / 3.0).abs() < 1e-12);
    // With an angle, the width frames the look-at point.
    let c = cam("orthographic location <0, 0, -5> look_at 0 angle 90");
    assert!((c.orthographic.unwrap() - 10.0).abs() < 1e-9);
}

/// A declaration's warnings count where it is used: include files declare
/// far more than a scene uses.
#[test]
fn warnings_of_declarations_come_with_their_use() {
    let warnings = |body: &str| -> Vec<(usize, String)> {
        import(body, &PovOptions::default())
            .unwrap()
            .messages
            .into_iter()
            .filter(|m| m.warning)
            .map(|m| (m.line, m.message))
            .collect()
    };
    let decl = "#declare T = texture { pigment { cubic } }\n";
    assert!(warnings(&format!("{decl}sphere {{ 0, 1 }}")).is_empty());
    let w = warnings(&format!("{decl}sphere {{ 0, 1 texture {{ T }} }}"));
    assert_eq!(w.len(), 1);
    assert!(
        w[0].1.contains("the pattern `cubic` is left out") && w[0].0 == 3,
        "{w:?}"
    );
}

/// `seed` and `rand` give POV-Ray 3.7's numbers: `povray` printed
/// 0.723583 0.329979 0.046073 0.755762 for this sequence.
#[test]
fn random_streams_match_povray() {
    let got = import(
        "#declare S = seed(42);\n#declare T = seed(-7);\n#debug concat(str(rand(S),0,6), \" \", str(rand(S),0,6), \" \", str(rand(T),0,6), \" \", str(rand(S),0,6))\nsphere { 0, 1 }",
        &PovOptions::default(),
    )
    .unwrap();
    assert_eq!(
        got.messages[0].message,
        "0.723583 0.329979 0.046073 0.755762"
    );
    let e = err("sphere { 0, rand(3) }");
    assert!(e.contains("`rand(3)`: no such random stream"), "{e}");
}

#[test]
fn spotlights_keep_their_cone() {
    let s = ok("light_source { <0, 10, 0> color rgb 1 spotlight point_at <0, 0, 0> radius 10 falloff 20 tightness 5 translate <1, 0, 0> }\nsphere { 0, 1 }");
    let blobtree_trace::Light::Spot {
        position,
        point_at,
        radius,
        falloff,
        tightness,
        ..
    } = &s.lights[0]
    else {
        panic!("{:?}", s.lights[0])
    };
    assert_eq!(
        (*position, *point_at),
        (glam::DVec3::new(1.0, 10.0, 0.0), glam::DVec3::X)
    );
    assert_eq!((*radius, *falloff, *tightness), (10.0, 20.0, 5.0));
}

/// POV-Ray reads vectors without commas between them, and `metallic`
/// with a declared amount.
#[test]
fn vectors_without_commas_and_optional_amounts() {
    let s =
        ok("#declare M = 0.5;\nbox { <-1, -1, -1> <1 2 3> finish { metallic M specular 0.6 } }");
    let Node::Shape(ShapeLeaf {
        shape: Shape::Box { min, max },
        ..
    }) = &s.tree
    else {
        panic!("{:?}", s.tree)
    };
    assert_eq!(
        (*min, *max),
        (glam::DVec3::splat(-1.0), glam::DVec3::new(1.0, 2.0, 3.0))
    );
    assert!(s.materials.values().any(|m| m.specular == 0.6));
}

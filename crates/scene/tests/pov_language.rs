//! The SDL language of POV-Ray 3.7 as the importer reads it: directives,
//! macros, includes, arrays, strings, functions, operators and colours,
//! each against the value POV-Ray gives, and the errors of each.

use blobtree_field::{Node, Shape, ShapeLeaf, Term};
use blobtree_scene::{parse_pov_with, PovImport, PovOptions, Scene, SceneError};
use std::path::{Path, PathBuf};

/// A right-handed camera: the tree is not mirrored.
const HEAD: &str = "#version 3.7;\ncamera { location <0, 0, -5> look_at <0, 0, 0> right -x*4/3 }\n";

fn import(body: &str, options: &PovOptions) -> Result<PovImport, SceneError> {
    parse_pov_with(&format!("{HEAD}{body}"), "t.pov", options)
}

fn ok(body: &str) -> Scene {
    import(body, &PovOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
        .scene
}

fn err(body: &str) -> String {
    match import(body, &PovOptions::default()) {
        Ok(_) => panic!("expected an error for {body}"),
        Err(e) => e.to_string(),
    }
}

/// The sphere leaves of the tree, in order: (centre, radius).
fn spheres(s: &Scene) -> Vec<(glam::DVec3, f64)> {
    fn walk(n: &Node, out: &mut Vec<(glam::DVec3, f64)>) {
        match n {
            Node::Shape(ShapeLeaf {
                shape: Shape::Sphere { center, radius },
                ..
            }) => out.push((*center, *radius)),
            Node::Union { children }
            | Node::Intersection { children }
            | Node::Difference { children }
            | Node::Blend { children } => children.iter().for_each(|c| walk(c, out)),
            Node::Transform { child, .. } => walk(child, out),
            Node::Complement { child } => walk(child, out),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(&s.tree, &mut out);
    out
}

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
        "sphere { 0, 1 no_shadow photons { target } }\nfog { distance 10 rgb 1 }",
        &PovOptions::default(),
    )
    .unwrap();
    let w: Vec<(usize, usize)> = got
        .messages
        .iter()
        .filter(|m| m.warning)
        .map(|m| (m.line, m.column))
        .collect();
    assert_eq!(w, vec![(3, 15), (3, 25), (4, 1)]);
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
    let Node::Intersection { children } = &s.tree else {
        panic!("{:?}", s.tree)
    };
    assert_eq!(children.len(), 3);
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
        "sphere { 0, 1 pigment { crackle color_map { [0 rgb 0] [1 rgb 1] } } }",
        &PovOptions::default(),
    )
    .unwrap();
    assert!(got.messages[0]
        .message
        .contains("the pattern `crackle` is left out"));
}

/// POV-Ray shows an object's surface from inside it: a plane whose
/// half-space holds the camera becomes its complement, so that it does
/// not swallow the scene (objects not holding the camera stay as they are).
#[test]
fn objects_holding_the_camera_are_seen_from_inside() {
    let s = ok("plane { z, 10 }\nsphere { 0, 1 }\nbox { <-20, -20, -20>, <20, 20, 20> }");
    let Node::Union { children } = &s.tree else {
        panic!("{:?}", s.tree)
    };
    assert!(matches!(&children[0], Node::Complement { .. }));
    assert!(matches!(&children[1], Node::Shape(_)));
    assert!(matches!(&children[2], Node::Complement { .. }));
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
    let decl = "#declare T = texture { pigment { crackle } }\n";
    assert!(warnings(&format!("{decl}sphere {{ 0, 1 }}")).is_empty());
    let w = warnings(&format!("{decl}sphere {{ 0, 1 texture {{ T }} }}"));
    assert_eq!(w.len(), 1);
    assert!(
        w[0].1.contains("the pattern `crackle` is left out") && w[0].0 == 3,
        "{w:?}"
    );
}

/// `assumed_gamma 2.2`: POV-Ray shades in that gamma, with the colours as
/// written, and a pixel's value v is the linear v^2.2. Its picture of a
/// ball `rgb 0.5` with `diffuse 0.5` lit head-on is 12/255 at the centre,
/// (0.5 · 0.5)^2.2 (decoding the colour alone would give 28/255).
#[test]
fn assumed_gamma_is_the_working_gamma() {
    let s = ok("global_settings { assumed_gamma 2.2 }\nlight_source { <0, 0, -100> rgb 1 }\nsphere { 0, 1 pigment { rgb 0.5 } finish { ambient 0 diffuse 0.5 } }");
    assert_eq!(s.working_gamma, 2.2);
    let m = s.materials.values().find(|m| m.diffuse == 0.5).unwrap();
    assert_eq!(m.color, glam::DVec3::splat(0.5));
    let tracer = blobtree_trace::Tracer::new(&s.blob_tree()).unwrap();
    let settings = blobtree_trace::RenderSettings {
        width: 9,
        height: 9,
        ..Default::default()
    };
    let img = blobtree_trace::render(&tracer, &s.shading(), &settings).unwrap();
    let px = img.rgb8(blobtree_trace::Encoding::Linear);
    assert_eq!(px[(4 * 9 + 4) * 3], 12);
    // Meshes' colours are linear: the colour decoded.
    let lin = s.linear_shading();
    let m = lin.materials.values().find(|m| m.diffuse == 0.5).unwrap();
    assert!((m.color.x - 0.5f64.powf(2.2)).abs() < 1e-12);
    let e = err("global_settings { assumed_gamma -1 }\nsphere { 0, 1 }");
    assert!(
        e.contains("expected an assumed_gamma in (0, 10], got -1"),
        "{e}"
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

/// `bozo`, `spotted` and `bumps` are POV-Ray's noise itself, by the
/// pigment's generator, else the scene's (2 unless global_settings names
/// another).
#[test]
fn bozo_and_spotted_are_the_noise() {
    use blobtree_field::noise::Generator;
    for (scene, g) in [
        ("sphere { 0, 1 pigment { bozo } }", Generator::RangeCorrected),
        ("sphere { 0, 1 pigment { spotted scale 2 } }", Generator::RangeCorrected),
        ("sphere { 0, 1 pigment { bumps noise_generator 1 } }", Generator::Original),
        (
            "global_settings { noise_generator 3 } sphere { 0, 1 pigment { bozo } }",
            Generator::Perlin,
        ),
        (
            "global_settings { noise_generator 3 } sphere { 0, 1 pigment { bozo noise_generator 2 } }",
            Generator::RangeCorrected,
        ),
    ] {
        let s = ok(scene);
        let p = s
            .materials
            .values()
            .find_map(|m| m.pigment.as_ref())
            .expect("a pattern pigment");
        assert_eq!(p.place.pattern, blobtree_trace::Pattern::Noise, "{scene}");
        assert_eq!(p.place.generator, g, "{scene}");
    }
    assert!(err("global_settings { noise_generator 4 }").contains("1, 2 or 3"));
    // Warps other than turbulence warn, and what follows them is read.
    let got = import(
        "sphere { 0, 1 pigment { bozo warp { black_hole <0, 0, 0>, 1 } scale 2 } }",
        &PovOptions::default(),
    )
    .unwrap();
    assert!(got.messages[0].message.contains("this `warp` is left out"));
    let p = got
        .scene
        .materials
        .values()
        .find_map(|m| m.pigment.as_ref())
        .unwrap();
    let q = p.place.to_pattern.transform_point3(glam::DVec3::splat(2.0));
    assert!((q - glam::DVec3::ONE).length() < 1e-12, "{q}");
}

/// Every pattern variant of data/reference/pattern_values.pov, read as a
/// pigment, gives POV-Ray's printed values at its 12 points (the value
/// after turbulence, frequency, phase and wave, or a discrete pattern's
/// index).
#[test]
fn patterns_are_povrays() {
    const POINTS: [[f64; 3]; 12] = [
        [0.3, 0.7, 0.2],
        [-1.25, 0.5, 2.75],
        [3.1, -2.2, 0.45],
        [-0.6, -0.35, -1.8],
        [10.2, 4.4, -7.7],
        [0.05, 1.95, 0.5],
        [-3.3, 2.2, 1.1],
        [1.5, 1.5, -1.5],
        [0.77, -0.123, 5.5],
        [-7.1, -0.9, 0.3],
        [2.25, 0.0, -0.75],
        [0.001, 0.002, 0.003],
    ];
    let pov = include_str!("../../../data/reference/pattern_values.pov");
    let values = include_str!("../../../data/reference/pattern_values.txt");
    let mut failures = Vec::new();
    let mut checked = 0;
    for line in pov.lines().filter(|l| l.starts_with("Show(\"")) {
        let name = line.split('"').nth(1).unwrap();
        let body = line
            .split_once("pattern { ")
            .and_then(|(_, r)| r.rsplit_once(" } })"))
            .unwrap()
            .0;
        if ["cells", "crackle"].contains(&name) {
            continue;
        }
        let s = ok(&format!("sphere {{ 0, 1 pigment {{ {body} }} }}"));
        let p = s
            .materials
            .values()
            .find_map(|m| m.pigment.as_ref())
            .unwrap_or_else(|| panic!("{name}: no pattern pigment"));
        let want: Vec<f64> = values
            .lines()
            .filter_map(|l| {
                let mut w = l.split_whitespace();
                (w.next() == Some(name)).then(|| w.nth(1).unwrap().parse().unwrap())
            })
            .collect();
        assert_eq!(want.len(), 12, "{name}");
        for (q, w) in POINTS.iter().zip(want) {
            let got = p.place.value_at(glam::DVec3::from_array(*q));
            checked += 1;
            // Generator 3's values carry POV-Ray's rounding (see the noise
            // test in blobtree-field).
            let tol = if body.contains("noise_generator 3") {
                1e-8
            } else {
                1e-9
            };
            if (got - w).abs() > tol {
                failures.push(format!("{name} at {q:?}: {got} vs POV-Ray {w}"));
            }
        }
    }
    assert!(checked >= 500, "{checked}");
    assert!(
        failures.is_empty(),
        "{} of {checked}:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// `sky_sphere`: its pigments in order (declared ones too), plain colours
/// as constant pigments, pigment maps, transforms moving every layer, and
/// colour maps' filter and transmit kept (a surface's too).
#[test]
fn sky_spheres_are_read_in_layers() {
    let s = ok("#declare S = sky_sphere { pigment { rgb <0.2, 0.3, 0.9> } }\nsky_sphere { S pigment { gradient y pigment_map { [0 rgb 1] [1 bozo color_map { [0 rgbt 1] [1 rgbf <1, 0, 0, 0.5>] }] } } translate y }\nsphere { 0, 1 }");
    assert_eq!(s.sky.len(), 2);
    assert_eq!(
        s.sky[0].colour_at(glam::DVec3::Y),
        glam::DVec3::new(0.2, 0.3, 0.9)
    );
    let top = &s.sky[1];
    assert_eq!(top.pigment_map.len(), 2);
    assert_eq!(
        top.pigment_map[1].1.transparency,
        vec![[0.0, 1.0], [0.5, 0.0]]
    );
    // The translate moved both layers: y = 1 is the gradient's 0.
    let p = top.place.to_pattern.transform_point3(glam::DVec3::Y);
    assert!(p.length() < 1e-12, "{p}");
    let got = import(
        "sky_sphere { pigment { bozo color_map { [0 rgbt 1] [1 rgb 0] } } }\nsphere { 0, 1 pigment { bozo color_map { [0 rgbt 1] [1 rgb 0] } } }",
        &PovOptions::default(),
    )
    .unwrap();
    assert!(got.messages.is_empty(), "{:?}", got.messages);
    let p = got
        .scene
        .materials
        .values()
        .find_map(|m| m.pigment.as_ref())
        .unwrap();
    assert_eq!(p.transparency, vec![[0.0, 1.0], [0.0, 0.0]]);
    assert!(err("sky_sphere { finish { ambient 1 } }\nsphere { 0, 1 }").contains("in a sky sphere"));
}

/// Plain colours keep their filter and transmit, and `interior { ior }`
/// its index (in objects and materials); the rest of an interior warns.
#[test]
fn transparent_colours_and_interiors_are_read() {
    let s = ok("sphere { 0, 1 pigment { rgbft <1, 0.5, 0, 0.3, 0.4> } interior { ior 1.5 } }\nsphere { 2*x, 1 material { texture { pigment { rgbt <0, 0, 1, 0.8> } } interior { ior 1.33 } } }");
    let mut got: Vec<(f64, f64, f64)> = s
        .materials
        .values()
        .filter(|m| m.ior != 1.0)
        .map(|m| (m.filter, m.transmit, m.ior))
        .collect();
    got.sort_by(|a, b| a.2.total_cmp(&b.2));
    assert_eq!(got, vec![(0.0, 0.8, 1.33), (0.3, 0.4, 1.5)]);
    let w = import(
        "sphere { 0, 1 interior { ior 1.5 fade_distance 2 } }",
        &PovOptions::default(),
    )
    .unwrap();
    assert!(w.messages[0]
        .message
        .contains("the interior item `fade_distance` is left out"));
    assert!(err("sphere { 0, 1 interior { ior 0 } }").contains("an ior must be > 0"));
    // A layered texture is its top layer, opaque (the layers below are
    // left out, so nothing would show through to them).
    let got = import(
        "sphere { 0, 1 texture { pigment { rgb 1 } } texture { pigment { rgbf <1, 0, 0, 0.5> } } }",
        &PovOptions::default(),
    )
    .unwrap();
    assert!(got.messages[0]
        .message
        .contains("drawn as its top layer alone"));
    let m = got
        .scene
        .materials
        .values()
        .find(|m| m.color.y == 0.0)
        .unwrap();
    assert_eq!((m.filter, m.transmit), (0.0, 0.0));
}

/// `normal { }` blocks: the pattern and its amount, POV-Ray's own rules
/// for the six patterns that have them and slopes for the rest,
/// bump_size, accuracy and slope_map, declared normals, and normals moved
/// with their objects; a pattern left out warns and shades smooth.
#[test]
fn normals_are_read_with_their_patterns() {
    use blobtree_trace::{BumpRule, Normal, Pattern};
    let normal = |body: &str| -> Option<Normal> {
        let s = ok(body);
        s.materials
            .values()
            .find_map(|m| m.normal.as_deref().cloned())
    };
    let n = normal("sphere { 0, 1 normal { bumps 0.4 scale 0.2 } }").unwrap();
    assert_eq!(
        (n.place.pattern.clone(), n.rule, n.amount),
        (Pattern::Noise, BumpRule::Own, 0.4)
    );
    let p = n.place.to_pattern.transform_point3(glam::DVec3::ONE);
    assert!((p - glam::DVec3::splat(5.0)).length() < 1e-12, "{p}");
    // bozo in a normal is the same noise, tilting by its slope.
    let n = normal("sphere { 0, 1 normal { bozo, 0.7 } }").unwrap();
    assert_eq!((n.rule, n.amount), (BumpRule::Slope, 0.7));
    let n = normal(
        "#declare N = normal { granite bump_size 0.3 accuracy 0.05 slope_map { [0 <0, 1>] [1, <1, 0>] } }\nsphere { 0, 1 texture { normal { N } } translate 2*x }",
    )
    .unwrap();
    assert_eq!(
        (n.place.pattern.clone(), n.amount, n.slope_map.len()),
        (Pattern::Granite, 0.3, 2)
    );
    assert!((n.accuracy - 0.05).abs() < 1e-8);
    // The object's translate moves the pattern.
    let p = n
        .place
        .to_pattern
        .transform_point3(glam::DVec3::new(2.0, 0.0, 0.0));
    assert!(p.length() < 1e-12, "{p}");
    let n = normal("sphere { 0, 1 normal { ripples 0.5 frequency 3 } }").unwrap();
    assert_eq!((n.rule, n.place.frequency), (BumpRule::Own, 3.0));
    let got = import(
        "sphere { 0, 1 normal { crackle 0.5 } }",
        &PovOptions::default(),
    )
    .unwrap();
    assert!(got.messages[0]
        .message
        .contains("the normal pattern `crackle` is left out"));
    assert!(got.scene.materials.values().all(|m| m.normal.is_none()));
    assert!(err("sphere { 0, 1 normal { bumps accuracy 0 } }").contains("accuracy must be > 0"));
}

//! Every class of bad scene input gives an error that names the file, the
//! line and column, and what was expected.

use blobtree_scene::{load, parse, Format, SceneError};

const BASE: &str = r#"(
    camera: (position: (0.0, 0.0, 5.0), look_at: (0.0, 0.0, 0.0), fov: 40.0),
    materials: { "red": (color: (1.0, 0.0, 0.0)) },
    iso: 0.5,
    tree: Blend(children: [
        Primitive(skeleton: Point(center: (0.0, 0.0, 0.0)), potential: Quartic, radius: 1.0),
        Primitive(skeleton: Point(center: (1.0, 0.0, 0.0)), potential: Quartic, radius: 1.0, material: "red"),
    ]),
)"#;

/// 1-based line and column of the first occurrence of `needle`.
fn pos(text: &str, needle: &str) -> (usize, usize) {
    let i = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} not in text"));
    let before = &text[..i];
    let line = before.matches('\n').count() + 1;
    let col = i - before.rfind('\n').map_or(0, |n| n + 1) + 1;
    (line, col)
}

/// `BASE` with the `nth` occurrence of `from` replaced by `to`.
fn edit(from: &str, to: &str, nth: usize) -> String {
    let at = BASE.match_indices(from).nth(nth).expect("edit target").0;
    format!("{}{}{}", &BASE[..at], to, &BASE[at + from.len()..])
}

fn parse_err(text: &str) -> (usize, usize, String) {
    match parse(text, Format::Ron, "bad.ron").unwrap_err() {
        e @ SceneError::Parse { .. } => {
            let shown = e.to_string();
            let SceneError::Parse {
                file,
                line,
                column,
                message,
            } = e
            else {
                unreachable!()
            };
            assert_eq!(file, "bad.ron");
            assert!(
                shown.starts_with(&format!("bad.ron:{line}:{column}: ")),
                "{shown}"
            );
            (line, column, message)
        }
        e => panic!("expected a parse error, got {e}"),
    }
}

fn invalid(text: &str) -> (usize, usize, String, String) {
    match parse(text, Format::Ron, "bad.ron").unwrap_err() {
        SceneError::Invalid {
            file,
            line,
            column,
            path,
            message,
        } => {
            assert_eq!(file, "bad.ron");
            (line, column, path, message)
        }
        e => panic!("expected a semantic error, got {e}"),
    }
}

#[test]
fn base_scene_is_valid() {
    parse(BASE, Format::Ron, "base.ron").unwrap();
}

#[test]
fn syntax_error_is_located() {
    let t = edit("iso: 0.5,", "iso: 0.5", 0);
    let (line, col, msg) = parse_err(&t);
    assert_eq!((line, col), pos(&t, "tree:"));
    assert!(msg.contains("comma"), "{msg}");
}

#[test]
fn unknown_field_is_an_error() {
    let t = edit("fov: 40.0", "fov: 40.0, zoom: 2.0", 0);
    let (line, col, msg) = parse_err(&t);
    assert_eq!(line, pos(&t, "zoom").0);
    assert!(col >= pos(&t, "zoom").1, "{col}");
    assert!(
        msg.contains("zoom") && msg.contains("expected one of"),
        "{msg}"
    );
}

#[test]
fn unknown_field_in_a_skeleton_is_an_error() {
    let t = edit(
        "center: (1.0, 0.0, 0.0)",
        "center: (1.0, 0.0, 0.0), size: 2.0",
        0,
    );
    let (line, col, msg) = parse_err(&t);
    assert_eq!(line, pos(&t, "size").0);
    assert!(col >= pos(&t, "size").1, "{col}");
    assert!(msg.contains("size") && msg.contains("center"), "{msg}");
}

#[test]
fn wrong_type_is_located() {
    let t = edit("radius: 1.0", "radius: \"big\"", 1);
    let (line, col, msg) = parse_err(&t);
    assert_eq!((line, col), pos(&t, "\"big\""));
    assert!(msg.contains("expected a number"), "{msg}");
}

/// ron's wording ("Unexpected missing field named ...") is rephrased into
/// what to write.
#[test]
fn parser_messages_say_what_to_write() {
    let t = edit("potential: Quartic, ", "", 0);
    let (_, _, msg) = parse_err(&t);
    assert!(
        msg.starts_with("missing field `potential`") && msg.contains("add `potential: ...`"),
        "{msg}"
    );
    let t = edit("radius: 1.0", "radius: 1.0, radius: 2.0", 1);
    let (_, _, msg) = parse_err(&t);
    assert!(
        msg.contains("`radius` is given twice") && msg.contains("keep one"),
        "{msg}"
    );
    let t = edit(", potential", " potential", 0);
    let (_, _, msg) = parse_err(&t);
    assert!(msg.contains("a comma is missing"), "{msg}");
    let t = BASE.trim_end().trim_end_matches(')').to_string();
    let (_, _, msg) = parse_err(&t);
    assert!(msg.contains("ends too early"), "{msg}");
    let e = parse("{\"tree\": [1,]}", Format::Json, "bad.json").unwrap_err();
    assert!(e.to_string().contains("bad.json:1:"), "{e}");
    assert!(!e.to_string().contains("trailing comma at"), "{e}");
}

#[test]
fn unknown_variant_lists_the_expected_ones() {
    let t = edit("Quartic", "Quadric", 0);
    let (line, _, msg) = parse_err(&t);
    assert_eq!(line, pos(&t, "Quadric").0);
    assert!(msg.contains("Quadric") && msg.contains("Wyvill"), "{msg}");
}

#[test]
fn missing_field_is_named() {
    let t = edit("look_at: (0.0, 0.0, 0.0), ", "", 0);
    let (line, _, msg) = parse_err(&t);
    assert_eq!(line, 2);
    assert!(msg.contains("look_at"), "{msg}");
}

#[test]
fn json_errors_are_located_too() {
    let t = "{\n  \"camera\": {\"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"fov\": 40, \"bogus\": 1}\n}";
    match parse(t, Format::Json, "bad.json").unwrap_err() {
        SceneError::Parse {
            file,
            line,
            column,
            message,
        } => {
            assert_eq!(file, "bad.json");
            assert_eq!(line, 2);
            assert!(column >= pos(t, "\"bogus\"").1, "{column}");
            assert!(
                message.contains("bogus") && message.contains("expected one of"),
                "{message}"
            );
        }
        e => panic!("{e}"),
    }
}

#[test]
fn json_scene_parses_through_the_same_types() {
    let t = r#"{"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40}, "iso": 0.5,
      "tree": {"Blend": {"children": [{"Primitive": {"skeleton": {"Point": {"center": [0, 0, 0]}},
      "potential": "Quartic", "radius": -1.0}}]}}}"#;
    match parse(t, Format::Json, "neg.json").unwrap_err() {
        SceneError::Invalid {
            line, column, path, ..
        } => {
            assert_eq!(path, "tree.children[0].radius");
            assert_eq!((line, column), pos(t, "-1.0"));
        }
        e => panic!("{e}"),
    }
}

#[test]
fn nan_and_infinity_are_refused() {
    let t = edit(
        "(1.0, 0.0, 0.0)), potential",
        "(1.0, NaN, 0.0)), potential",
        0,
    );
    let (line, col, path, msg) = invalid(&t);
    assert_eq!(path, "tree.children[1].skeleton.center");
    assert_eq!((line, col), pos(&t, "(1.0, NaN"));
    assert!(msg.contains("finite"), "{msg}");
    let t = edit("iso: 0.5", "iso: inf", 0);
    let (line, col, path, _) = invalid(&t);
    assert_eq!(path, "iso");
    assert_eq!((line, col), pos(&t, "inf"));
}

#[test]
fn non_positive_radius_is_refused() {
    let t = edit("radius: 1.0", "radius: -2.0", 1);
    let (line, col, path, msg) = invalid(&t);
    assert_eq!(path, "tree.children[1].radius");
    assert_eq!((line, col), pos(&t, "-2.0"));
    assert_eq!(msg, "expected a value > 0, got -2");
    let t = edit("radius: 1.0", "radius: 0.0", 0);
    assert_eq!(invalid(&t).2, "tree.children[0].radius");
}

#[test]
fn empty_blend_is_refused() {
    let t = BASE.replace(
        "Primitive(skeleton: Point(center: (0.0, 0.0, 0.0)), potential: Quartic, radius: 1.0),",
        "Union(children: []),",
    );
    let (line, col, path, msg) = invalid(&t);
    assert_eq!(path, "tree.children[0].children");
    assert_eq!((line, col), pos(&t, "[]"));
    assert!(msg.contains("empty union"), "{msg}");
}

#[test]
fn singular_transform_is_refused() {
    let t = BASE.replace(
        "Primitive(skeleton: Point(center: (0.0, 0.0, 0.0)), potential: Quartic, radius: 1.0),",
        "Transform(transform: (scale: (1.0, 0.0, 1.0)), child: Primitive(skeleton: Point(center: (0.0, 0.0, 0.0)), potential: Quartic, radius: 1.0)),",
    );
    let (line, col, path, msg) = invalid(&t);
    assert_eq!(path, "tree.children[0].transform");
    assert_eq!((line, col), pos(&t, "(scale:"));
    assert!(msg.contains("singular"), "{msg}");
}

#[test]
fn unknown_material_is_refused() {
    let t = edit("material: \"red\"", "material: \"blue\"", 0);
    let (line, col, path, msg) = invalid(&t);
    assert_eq!(path, "tree.children[1].material");
    assert_eq!((line, col), pos(&t, "\"blue\""));
    assert!(
        msg.contains("unknown material `blue`") && msg.contains("red"),
        "{msg}"
    );
}

#[test]
fn nesting_deeper_than_the_limit_is_refused() {
    let depth = blobtree_field::MAX_DEPTH + 1;
    let mut tree = String::from(
        "Primitive(skeleton: Point(center: (0.0, 0.0, 0.0)), potential: Quartic, radius: 1.0)",
    );
    for _ in 1..depth {
        tree = format!("Union(children: [{tree}])");
    }
    let t = format!(
        "(camera: (position: (0.0, 0.0, 5.0), look_at: (0.0, 0.0, 0.0), fov: 40.0), iso: 0.5,\n tree: {tree})"
    );
    let (line, _, path, msg) = invalid(&t);
    assert!(path.starts_with("tree.children[0].children[0]"), "{path}");
    assert_eq!(path.matches("children[0]").count(), depth - 1);
    assert_eq!(line, 2);
    assert!(msg.contains("deeper than the limit of 64"), "{msg}");
}

#[test]
fn bad_camera_and_mesh_settings_are_refused() {
    let t = edit("fov: 40.0", "fov: 200.0", 0);
    assert_eq!(invalid(&t).2, "camera.fov");
    let t = edit("iso: 0.5,", "iso: 0.5, mesh: (resolution: 100000),", 0);
    let (_, _, path, msg) = invalid(&t);
    assert_eq!(path, "mesh.resolution");
    // The mesher's own limit, the one limit of the workspace.
    let max = blobtree_mesh::MAX_RESOLUTION;
    assert!(msg.contains(&format!("2 to {max} samples")), "{msg}");
}

#[test]
fn missing_file_names_the_file() {
    let e = load(std::path::Path::new("/nonexistent/scene.ron")).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("/nonexistent/scene.ron: cannot read"),
        "{e}"
    );
}

#[test]
fn builtin_default_scene_is_valid_and_varied() {
    let s = blobtree_scene::default_scene();
    let stats = s.blob_tree().stats();
    assert!(stats.skeletons.len() >= 5, "{:?}", stats.skeletons);
    assert!(s.materials.len() >= 4);
    let mut negative = 0;
    s.blob_tree().for_each_primitive("tree", &mut |_, p| {
        negative += usize::from(p.strength < 0.0)
    });
    assert!(negative >= 1);
    blobtree_field::Field::compile(&s.blob_tree()).unwrap();
}

/// `BASE` with its second primitive replaced by a shape leaf.
fn with_shape(shape: &str) -> String {
    edit(
        "Primitive(skeleton: Point(center: (1.0, 0.0, 0.0)), potential: Quartic, radius: 1.0, material: \"red\")",
        &format!("Shape(shape: {shape})"),
        0,
    )
}

#[test]
fn shapes_parse_and_impossible_shapes_are_refused_where_they_are() {
    for ok in [
        "Sphere(center: (0.0, 0.0, 0.0), radius: 1.0)",
        "Torus(major: 1.0, minor: 0.25)",
        "Superellipsoid(e: 0.5, n: 2.0)",
        "Quadric(quadric: HyperboloidOne(a: 0.5, c: 1.0), clip: (min: (-1.0, -1.0, -1.0), max: (1.0, 1.0, 1.0)))",
        "Polynomial(terms: [(c: 1.0, x: 4), (c: 1.0, y: 4), (c: 1.0, z: 4), (c: -1.0)])",
        "Mandelbulb(power: 8.0, iterations: 8)",
        "Julia(c: (-0.2, 0.6, 0.2, 0.0), iterations: 10)",
    ] {
        parse(&with_shape(ok), Format::Ron, "ok.ron").unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
    let cases = [
        (
            "Superellipsoid(e: 0.0, n: 2.0)",
            "Superellipsoid(e: ",
            "tree.children[1].shape.e",
            "expected a value > 0, got 0",
        ),
        (
            "Torus(major: 1.0, minor: -0.5)",
            "minor: ",
            "tree.children[1].shape.minor",
            "expected a value > 0, got -0.5",
        ),
        (
            "Polynomial(terms: [])",
            "terms: ",
            "tree.children[1].shape.terms",
            "expected at least one term",
        ),
        (
            "Polynomial(terms: [(c: 1.0, x: 9), (c: -1.0)])",
            "terms: ",
            "tree.children[1].shape.terms",
            "degree 9 is above the limit of 8",
        ),
        (
            "Quadric(quadric: Matrix(q: (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)))",
            "quadric: ",
            "tree.children[1].shape.quadric",
            "q: degenerate quadric: the quadratic part is zero (a plane; use Plane)",
        ),
        (
            "Quadric(quadric: Cone(slope: -1.0))",
            "quadric: ",
            "tree.children[1].shape.quadric",
            "slope: expected a value > 0, got -1",
        ),
        (
            "Mandelbulb(power: 8.0, iterations: 0)",
            "iterations: ",
            "tree.children[1].shape.iterations",
            "expected an iteration depth from 1 to 64, got 0",
        ),
        (
            "Julia(c: (-0.2, 0.6, 0.2, 0.0), iterations: 65)",
            "iterations: ",
            "tree.children[1].shape.iterations",
            "expected an iteration depth from 1 to 64, got 65",
        ),
        (
            "Mandelbulb(power: 1.0, iterations: 8)",
            "power: ",
            "tree.children[1].shape.power",
            "expected a power in [2, 16], got 1",
        ),
        (
            "Box(min: (0.0, 0.0, 0.0), max: (1.0, -1.0, 1.0))",
            ", max: ",
            "tree.children[1].shape.max",
            "expected max > min on every axis",
        ),
    ];
    for (shape, at, want_path, want) in cases {
        let t = with_shape(shape);
        let (line, col, path, msg) = invalid(&t);
        assert_eq!(path, want_path, "{shape}");
        assert!(msg.starts_with(want), "{shape}: {msg}");
        // The value right after `at`.
        let (l, c) = pos(&t, at);
        assert_eq!((line, col), (l, c + at.len()), "{shape}: {msg}");
    }
}

/// RON and JSON nested far past any tree: a located error that says what
/// the limit is, not the parser's advice about its own API.
#[test]
fn deep_files_say_how_deep_a_tree_may_be() {
    let n = 20_000;
    let ron = format!(
        "(camera: (position: (0.0, 0.0, 5.0), look_at: (0.0, 0.0, 0.0), fov: 40.0), iso: 0.5,\n tree: {}Primitive(skeleton: Point(center: (0.0, 0.0, 0.0)), potential: Quartic, radius: 1.0){})",
        "Union(children: [".repeat(n),
        "])".repeat(n)
    );
    let (line, _, msg) = parse_err(&ron);
    assert_eq!(line, 2);
    assert!(msg.contains("at most 64 levels deep"), "{msg}");
    assert!(!msg.contains("ron::"), "{msg}");
    let json = format!(
        "{{\"camera\": {{\"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"fov\": 40}}, \"iso\": 0.5, \"tree\": {}{{\"Primitive\": {{\"skeleton\": {{\"Point\": {{\"center\": [0, 0, 0]}}}}, \"potential\": \"Quartic\", \"radius\": 1}}}}{}}}",
        "{\"Union\": {\"children\": [".repeat(n),
        "]}}".repeat(n)
    );
    let e = parse(&json, Format::Json, "bad.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("bad.json:1:") && e.contains("at most 64 levels deep"),
        "{e}"
    );
}

/// Binary or non-UTF-8 input names where the text stops: line, column and
/// byte offset.
#[test]
fn binary_input_names_the_byte_offset() {
    let dir = std::env::temp_dir().join(format!("blobtree-binary-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("bin.ron");
    std::fs::write(&p, b"(camera: (\n  posi\xff\xfetion").unwrap();
    let e = load(&p).unwrap_err().to_string();
    assert!(
        e.contains("bin.ron:2:7: not UTF-8 text at byte offset 17 (byte 0xff)"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A mistake inside a function leaf's expression, or inside one of its
/// sub-functions, is shown where it is in the file, not where the string
/// starts.
#[test]
fn function_errors_point_into_the_string() {
    let leaf = r#"Shape(shape: Function(
            expr: "max(sqrt(x*x + y*y + z*z) - r, gyro(x, y, z) + q)",
            params: {"r": 1.0},
            functions: ["gyro(a, b, c) = sin(a) * cos(b) +\n sin(b) * kos(c)"],
        ))"#;
    let text = edit(
        "Primitive(skeleton: Point(center: (0.0, 0.0, 0.0)), potential: Quartic, radius: 1.0)",
        leaf,
        0,
    );
    // Lowering runs left to right: the call of `gyro` meets `kos` first.
    // Its string holds an escaped newline, and the column counts from the
    // start of the file's line, after the two-character escape.
    let (line, col, path, message) = invalid(&text);
    assert_eq!(path, "tree.children[0].shape.functions[0]");
    assert!(message.contains("unknown function `kos`"), "{message}");
    assert_eq!((line, col), pos(&text, "kos"), "{message}");

    let fixed = text.replace("kos(c)", "cos(c)");
    let (line, col, path, message) = invalid(&fixed);
    assert_eq!(path, "tree.children[0].shape.expr");
    assert_eq!((line, col), pos(&fixed, "q)"), "{message}");
    assert!(message.contains("unknown name `q`"), "{message}");

    // A parameter that is not a name is refused at the parameter.
    let bad = text
        .replace(r#""r": 1.0"#, r#""r": 1.0, "2k": 3.0"#)
        .replace(" + q)", ")");
    let (_, _, path, message) = invalid(&bad);
    assert_eq!(path, "tree.children[0].shape.params.2k");
    assert!(message.contains("not a name"), "{message}");
}

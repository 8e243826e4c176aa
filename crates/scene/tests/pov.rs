//! The POV-Ray importer: what it builds from the subset, and every class of
//! bad input: syntax, constructs outside the subset, undeclared names and
//! impossible values, each with its message and location.

use blobtree_field::{Node, Shape, Skeleton};
use blobtree_scene::{parse, Format, Scene, SceneError};

const HEAD: &str =
    "#version 3.7;\ncamera { location <0, 0, -5> look_at <0, 0, 0> right -x*4/3 angle 50 }\n";

fn ok(body: &str) -> Scene {
    parse(&format!("{HEAD}{body}"), Format::Pov, "t.pov").unwrap_or_else(|e| panic!("{e}"))
}

/// The error's line, column and message for `HEAD` + `body`.
fn err(body: &str) -> (usize, usize, String) {
    let text = format!("{HEAD}{body}");
    match parse(&text, Format::Pov, "t.pov").unwrap_err() {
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
            assert_eq!(file, "t.pov");
            assert_eq!(shown, format!("t.pov:{line}:{column}: {message}"));
            (line, column, message)
        }
        e => panic!("expected a located parse error, got {e:?}"),
    }
}

#[test]
fn blob_components_and_threshold() {
    let s = ok("blob { threshold 0.25 sphere { <1, 2, 3>, 1.5, 2 } cylinder { <0,0,0>, <0,1,0>, 0.5, strength -1 } }");
    // The first blob's threshold is the scene's iso.
    assert_eq!(s.iso, 0.25);
    let Node::Blend { children } = &s.tree else {
        panic!("{:?}", s.tree)
    };
    let Node::Primitive(p) = &children[0] else {
        panic!()
    };
    assert_eq!(
        p.skeleton,
        Skeleton::Point {
            center: glam::DVec3::new(1.0, 2.0, 3.0)
        }
    );
    assert_eq!((p.radius, p.strength), (1.5, 2.0));
    let Node::Primitive(q) = &children[1] else {
        panic!()
    };
    assert!(matches!(q.skeleton, Skeleton::Segment { .. }));
    assert_eq!(q.strength, -1.0);
}

/// The SDL's float and vector functions, and the animation values of a
/// still render.
#[test]
fn functions_and_builtin_values() {
    let s = ok("#declare V = vcross(x, y) + vrotate(x, <0, 0, 90>);\nblob { threshold 0.5 sphere { <sin(pi/2) + mod(7, 3), pow(2, 3) + max(1, 5, 3) + min(4, -2), int(-2.7) + abs(-1) + vdot(V, z) - 1> , vlength(<3, 4, 0>) + clock + frame_number, select(-1, 2, 3) + select(0, 10, 20, 30) } }");
    let Node::Blend { children } = &s.tree else {
        panic!("{:?}", s.tree)
    };
    let Node::Primitive(p) = &children[0] else {
        panic!()
    };
    let Skeleton::Point { center } = p.skeleton else {
        panic!()
    };
    // sin(π/2) + 1, 8 + 5 − 2, −2 + 1 + (z + y)·z − 1 (right-handed: no mirror).
    assert!(
        (center - glam::DVec3::new(2.0, 11.0, -1.0)).length() < 1e-12,
        "{center}"
    );
    assert_eq!((p.radius, p.strength), (5.0, 22.0));
}

#[test]
fn second_blob_is_rescaled_to_the_first_threshold() {
    let s = ok(
        "blob { threshold 0.5 sphere { 0, 1, 1 } } blob { threshold 0.25 sphere { x*3, 1, 1 } }",
    );
    let Node::Union { children } = &s.tree else {
        panic!()
    };
    let Node::Blend { children: second } = &children[1] else {
        panic!()
    };
    let Node::Primitive(p) = &second[0] else {
        panic!()
    };
    // S / 0.25 = S' / 0.5.
    assert_eq!(p.strength, 2.0);
}

#[test]
fn left_handed_cameras_mirror_the_world() {
    let s = parse(
        "camera { location <0, 1, -5> look_at <0, 0, 0> }\nsphere { <1, 0, 2>, 1 }\nlight_source { <3, 4, -5> color rgb 1 }",
        Format::Pov,
        "t.pov",
    )
    .unwrap();
    assert_eq!(s.camera.position, glam::DVec3::new(0.0, 1.0, 5.0));
    let blobtree_trace::Light::Point { position, .. } = &s.lights[0] else {
        panic!()
    };
    assert_eq!(*position, glam::DVec3::new(3.0, 4.0, 5.0));
    assert!(matches!(s.tree, Node::Transform { .. }));
    // Default right <1.33, 0, 0> and direction <0, 0, 1>: fov 2·atan(2/3).
    assert!((s.camera.fov - 2.0 * (2.0f64 / 3.0).atan().to_degrees()).abs() < 1e-12);
}

#[test]
fn declared_objects_are_shared_and_textures_named() {
    let s = ok("#declare T = texture { pigment { color rgb <1, 0, 0> } finish { ambient 0.2 diffuse 0.7 phong 0.5 } }\n#declare O = torus { 1, 0.25 texture { T } }\nobject { O translate x }\nobject { O rotate y*90 }\n");
    let Node::Union { children } = &s.tree else {
        panic!()
    };
    let (Node::Transform { child: a, .. }, Node::Transform { child: b, .. }) =
        (&children[0], &children[1])
    else {
        panic!()
    };
    assert!(std::sync::Arc::ptr_eq(a, b), "instances share one child");
    let Node::Shape(l) = a.as_ref() else { panic!() };
    assert_eq!(
        l.shape,
        Shape::Torus {
            major: 1.0,
            minor: 0.25
        }
    );
    assert_eq!(l.material.as_deref(), Some("T"));
    let m = &s.materials["T"];
    assert_eq!((m.ambient, m.diffuse, m.phong), (0.2, 0.7, 0.5));
    assert_eq!((m.specular, m.phong_size), (0.0, 40.0));
}

#[test]
fn inverse_is_a_complement_and_textures_inherit() {
    let s = ok("intersection { sphere { 0, 2 } sphere { 0, 1 inverse pigment { rgb <0, 1, 0> } } pigment { rgb <1, 0, 0> } }");
    let Node::Intersection { children } = &s.tree else {
        panic!()
    };
    let Node::Shape(outer) = &children[0] else {
        panic!()
    };
    let Node::Complement { child } = &children[1] else {
        panic!()
    };
    let Node::Shape(inner) = child.as_ref() else {
        panic!()
    };
    assert_ne!(outer.material, inner.material);
    assert_eq!(
        s.materials[outer.material.as_deref().unwrap()].color,
        glam::DVec3::X
    );
    assert_eq!(
        s.materials[inner.material.as_deref().unwrap()].color,
        glam::DVec3::Y
    );
}

#[test]
fn syntax_errors_are_located() {
    // Lines 1-2 are HEAD; the body starts on line 3.
    assert_eq!(
        err("sphere { <0, 0 ; 0>, 1 }"),
        (3, 16, "expected `,` or `>` in a vector, found `;`".into())
    );
    assert_eq!(
        err("sphere <0, 0, 0>, 1 }"),
        (3, 8, "expected `{`, found `<`".into())
    );
    assert_eq!(
        err("sphere { <0, 0, 0>, 1\n"),
        (
            4,
            1,
            "expected a modifier of `sphere` or `}`, found the end of the file".into()
        )
    );
    assert_eq!(
        err("/* never closed\nsphere { 0, 1 }"),
        (3, 1, "unterminated `/*` comment: expected `*/`".into())
    );
    assert_eq!(
        err("sphere { 0, 1 } @"),
        (3, 17, "unexpected character `@`".into())
    );
}

#[test]
fn an_unclosed_linear_prism_is_closed_as_povray_closes_it() {
    // A triangle without its closing point: POV-Ray joins the ends.
    let pre = "camera { location <0, 0, -5> look_at 0 }\nlight_source { <0, 5, -5> color rgb 1 }\n";
    let s = blobtree_scene::parse_pov(
        &format!("{pre}prism {{ 0, 1, 3, <0, 0>, <1, 0>, <0, 1> }}"),
        "t.pov",
    )
    .unwrap();
    let f = blobtree_field::Field::compile(&s.blob_tree()).unwrap();
    // POV-Ray's z is our −z (the importer turns its left hand right).
    let inside = glam::DVec3::new(0.25, 0.5, -0.25);
    assert!(f.value(inside) > f.iso(), "inside the prism");
    let past = glam::DVec3::new(0.75, 0.5, -0.75);
    assert!(f.value(past) < f.iso(), "past its hypotenuse");
}

#[test]
fn a_lathe_turns_its_profile_about_y() {
    let pre = "camera { location <0, 0, -5> look_at 0 }\nlight_source { <0, 5, -5> color rgb 1 }\n";
    let field = |body: &str| {
        let s = blobtree_scene::parse_pov(&format!("{pre}{body}"), "t.pov").unwrap();
        blobtree_field::Field::compile(&s.blob_tree()).unwrap()
    };
    // A closed square profile, r in [1, 2], y in [0, 1]: a square-section
    // ring, a solid.
    let f = field("lathe { linear_spline 5, <1, 0>, <2, 0>, <2, 1>, <1, 1>, <1, 0> }");
    let inside = |p: glam::DVec3| f.value(p) > f.iso();
    assert!(inside(glam::DVec3::new(1.5, 0.5, 0.0)) && inside(glam::DVec3::new(0.0, 0.5, -1.5)));
    assert!(!inside(glam::DVec3::new(0.5, 0.5, 0.0)) && !inside(glam::DVec3::new(2.5, 0.5, 0.0)));
    assert!(!inside(glam::DVec3::new(1.5, 1.2, 0.0)));
    // A Catmull-Rom profile from the axis to the axis: a closed solid too,
    // through its points (a ball-like shape of radius about 1 at y = 0).
    let g = field("lathe { cubic_spline 6, <0, -2>, <0, -1>, <1, 0>, <0, 1>, <0, 2>, <0, 3> }");
    assert!(g.value(glam::DVec3::new(0.9, 0.0, 0.0)) > g.iso());
    assert!(g.value(glam::DVec3::new(1.1, 0.0, 0.0)) < g.iso());
}

/// The julia fractal keeps POV-Ray's parameters; sor and bicubic_patch
/// become mesh leaves: a capped sor is a solid, an open one and a patch
/// are surfaces.
#[test]
fn julia_fractals_sors_and_patches() {
    let s = ok("julia_fractal { <-0.083, 0.0, -0.83, -0.025> quaternion cube max_iteration 7 precision 50 slice <0, 0, 0.5, 1>, 0.2 }");
    let Node::Shape(l) = first_leaf(&s.tree) else {
        panic!()
    };
    let Shape::JuliaFractal(j) = &l.shape else {
        panic!("{:?}", l.shape)
    };
    assert_eq!(j.iterations, 7);
    assert_eq!(j.map, blobtree_field::JuliaMap::Cube);
    assert_eq!((j.slice, j.distance), ([0.0, 0.0, 0.5, 1.0], 0.2));
    let solid = |body: &str| {
        let s = ok(body);
        let Node::Shape(l) = first_leaf(&s.tree) else {
            panic!()
        };
        let Shape::Mesh(m) = &l.shape else {
            panic!("{:?}", l.shape)
        };
        m.shell()
    };
    assert_eq!(solid("sor { 4, <0, 0>, <1, 0>, <1, 1>, <0, 2> }"), None);
    assert!(solid("sor { 4, <0, 0>, <1, 0>, <1, 1>, <0, 2> open }").is_some());
    let patch = "bicubic_patch { type 1 u_steps 3 v_steps 3 <0,0,0> <1,0,1> <2,0,1> <3,0,0> <0,1,0> <1,1,1> <2,1,1> <3,1,0> <0,2,0> <1,2,1> <2,2,1> <3,2,0> <0,3,0> <1,3,1> <2,3,1> <3,3,0> }";
    assert!(solid(patch).is_some());
}

/// The first leaf under the importer's root transforms.
fn first_leaf(n: &Node) -> &Node {
    match n {
        Node::Transform { child, .. } => first_leaf(child),
        Node::Union { children } | Node::Blend { children } if children.len() == 1 => {
            first_leaf(&children[0])
        }
        n => n,
    }
}

#[test]
fn unsupported_constructs_are_named() {
    assert_eq!(
        err("ovus { 1, 0.5 }"),
        (
            3,
            1,
            "the object `ovus` is not in the supported POV-Ray subset".into()
        )
    );
    // POV-Ray's hypercomplex functions beyond sqr, where they are written.
    assert_eq!(
        err("julia_fractal { <0.1, 0.2, 0.3, 0.4> hypercomplex exp max_iteration 5 }"),
        (
            3,
            51,
            "the julia_fractal map `exp` is not in the supported subset: expected sqr or cube"
                .into()
        )
    );
    assert_eq!(
        err("julia_fractal { <0.1, 0.2, 0.3, 0.4> hypercomplex cube }"),
        (
            3,
            51,
            "julia_fractal map: the cube map is for quaternions only".into()
        )
    );
    assert_eq!(
        err("julia_fractal { <0.1, 0.2, 0.3, 0.4> slice <1, 0, 0, 0>, 0 }").2,
        "julia_fractal slice: the slice's normal [1.0, 0.0, 0.0, 0.0] has no k component: the slice is solved for k"
    );
    // A sor's points rise in y (the first two may share one).
    assert_eq!(
        err("sor { 5, <0, 0>, <1, 0>, <1, 1>, <1, 0.5>, <0, 2> }").2,
        "a sor's points must rise in y: point 4 (y = 0.5) is not above point 3 (y = 1)"
    );
    // Sub-prisms whose outlines cross are read by the even-odd rule; ones
    // that run along one another share a stretch that rule cannot split.
    let crossing = ok(
        "prism { 0, 1, 10, <0, 0>, <2, 0>, <2, 2>, <0, 2>, <0, 0>, <1, 1>, <3, 1>, <3, 3>, <1, 3>, <1, 1> }",
    );
    assert!(blobtree_field::Field::compile(&crossing.blob_tree()).is_ok());
    assert_eq!(
        err("prism { 0, 1, 10, <0, 0>, <2, 0>, <2, 2>, <0, 2>, <0, 0>, <1, 0>, <3, 0>, <3, 1>, <1, 1>, <1, 0> }"),
        (
            3,
            1,
            "sub-prisms whose outlines run along one another are outside the supported subset".into()
        )
    );
    assert_eq!(
        err("sphere { 0, 1 pigment { image_map { png \"a.png\" } } }"),
        (
            3,
            25,
            "the pigment `image_map` is not in the supported POV-Ray subset (a colour or one of the patterns agate, boxed, bozo, brick, bumps, cells, checker, crackle, cylindrical, dents, function, gradient, granite, hexagon, leopard, marble, onion, planar, quilted, radial, ripples, spherical, spiral1, spiral2, spotted, waves, wood, wrinkles)".into()
        )
    );
    assert_eq!(
        err("sphere { 0, 1 finish { irradiance 2 } }"),
        (3, 24, "the finish item `irradiance` is not in the supported POV-Ray subset (ambient, diffuse, brilliance, specular, roughness, phong, phong_size, reflection, metallic)".into())
    );
    assert_eq!(
        err("global_settings { max_shadow_rays 5 } sphere { 0, 1 }"),
        (
            3,
            19,
            "the global setting `max_shadow_rays` is not in the supported POV-Ray subset".into()
        )
    );
    assert_eq!(
        err("light_source { 0 color rgb 1 cylinder } sphere { 0, 1 }"),
        (
            3,
            30,
            "the light item `cylinder` is not in the supported POV-Ray subset (point lights and spotlights)"
                .into()
        )
    );
    assert_eq!(
        err("sphere { <vturbulence(2, 0.5, 6, x), 0, 0>, 1 }"),
        (
            3,
            11,
            "the function `vturbulence` is not in the supported POV-Ray subset".into()
        )
    );
    assert_eq!(
        err("sphere { <pow(2), 0, 0>, 1 }"),
        (3, 11, "`pow` takes 2 argument(s), got 1".into())
    );
    assert_eq!(
        err("#fopen F \"out.txt\" write"),
        (
            3,
            1,
            "the file directive `#fopen` is not supported: scenes cannot read or write files"
                .into()
        )
    );
    assert_eq!(
        err("#frobnicate"),
        (3, 1, "unknown directive `#frobnicate`".into())
    );
}

#[test]
fn undeclared_names_are_located() {
    assert_eq!(
        err("sphere { Centre, 1 }"),
        (
            3,
            10,
            "`Centre` is not declared: expected a number, vector or string".into()
        )
    );
    assert_eq!(
        err("object { Tree }"),
        (
            3,
            10,
            "`Tree` is not declared: expected a declared object".into()
        )
    );
    assert_eq!(
        err("#declare R = 2;\nobject { R }"),
        (4, 10, "`R` is a declared number, expected an object".into())
    );
    assert_eq!(
        err("#declare O = sphere { 0, 1 }\nsphere { O, 1 }"),
        (
            4,
            10,
            "`O` is a declared object, expected a number or vector".into()
        )
    );
    assert_eq!(
        err("#declare O = sphere { 0, 1 }\nO"),
        (
            4,
            1,
            "the declared name `O` cannot stand alone: use `object { O }`".into()
        )
    );
}

#[test]
fn impossible_values_are_refused_where_they_are() {
    assert_eq!(
        err("sphere { 0, -1 }"),
        (
            3,
            1,
            "sphere.shape.radius: expected a value > 0, got -1".into()
        )
    );
    assert_eq!(
        err("torus { 1, 0 }"),
        (
            3,
            1,
            "torus.shape.minor: expected a value > 0, got 0".into()
        )
    );
    assert_eq!(
        err("superellipsoid { <0, 1> }"),
        (
            3,
            1,
            "superellipsoid.shape.e: expected a value > 0, got 0".into()
        )
    );
    assert_eq!(
        err("blob { threshold 0 sphere { 0, 1, 1 } }"),
        (3, 8, "expected a threshold > 0, got 0".into())
    );
    assert_eq!(
        err("blob { sphere { 0, 0, 1 } }"),
        (3, 8, "component.radius: expected a value > 0, got 0".into())
    );
    assert_eq!(
        err("sphere { 0, 1 scale <1, 0, 1> }"),
        (3, 15, "a scale by zero is singular: got [1, 0, 1]".into())
    );
    assert_eq!(
        err("union { }"),
        (
            3,
            1,
            "an empty `union`: expected at least one object".into()
        )
    );
    let text = "camera { location 0 look_at 0 }\nsphere { 0, 1 }";
    let e = parse(text, Format::Pov, "t.pov").unwrap_err().to_string();
    assert!(e.starts_with("t.pov:1:1: camera"), "{e}");
}

/// Nesting of any depth is a located error, not a stack overflow: 20000
/// unions deep, and 20000 parentheses or signs deep.
#[test]
fn deep_nesting_is_a_located_error() {
    let n = 20_000;
    let body = format!(
        "{}sphere {{ 0, 1 }}{}",
        "union {\n".repeat(n),
        " }".repeat(n)
    );
    let (line, column, message) = err(&body);
    // The 65th union opens on line 3 + 64 of the file.
    assert_eq!((line, column), (3 + 64, 1));
    assert!(message.contains("deeper than the limit of 64"), "{message}");
    for (open, close) in [("(", ")"), ("-", ""), ("<", ", 0, 0>")] {
        let e = format!("{}1{}", open.repeat(n), close.repeat(n));
        let (_, _, message) = err(&format!("#declare X = {e};\n"));
        assert!(
            message.contains("nested deeper than 256"),
            "{open}: {message}"
        );
    }
}

/// A `right` so short that the view's width underflows is refused at the
/// camera (a fuzzer's find: the rays' directions came out NaN).
#[test]
fn a_degenerate_view_is_refused_at_the_camera() {
    let text = "#version 3.7;\ncamera { location <0, 0, -5> look_at <0, 0, 0> right -x*1.3e-320 }\nsphere { 0, 1 }\n";
    let e = parse(text, Format::Pov, "t.pov").unwrap_err().to_string();
    assert!(
        e.starts_with("t.pov:2:1: camera.aspect: expected a width : height ratio"),
        "{e}"
    );
}

/// A box flat on an axis is POV-Ray's sheet: a thin solid, not an error.
#[test]
fn a_flat_box_is_a_sheet() {
    let s = ok("box { <-5, -1, 0>, <5, -1, 0.9> }");
    let Node::Shape(l) = first_leaf(&s.tree) else {
        panic!()
    };
    let Shape::Box { min, max } = l.shape else {
        panic!("{:?}", l.shape)
    };
    assert!(min.y < -1.0 && max.y > -1.0 && max.y - min.y < 0.01);
    assert_eq!((min.x, max.x, min.z, max.z), (-5.0, 5.0, 0.0, 0.9));
}

/// A `clipped_by` is where it is written: the transforms before it move
/// the object and not the clip (POV-Ray's order); the ones after move
/// both. A sphere scaled by 3 and then clipped by the unit box fits that
/// box; clipped first and scaled after, it fits the box scaled by 3.
#[test]
fn a_clip_stays_where_it_is_written() {
    let inside = |s: &Scene, x: f64| {
        let tree = s.blob_tree();
        let f = blobtree_field::Field::compile(&tree).unwrap();
        f.value(glam::DVec3::new(x, 0.0, 0.0)) > tree.iso
    };
    let after = ok("sphere { 0, 1 scale 3 clipped_by { box { -1, 1 } } pigment { rgb 1 } }");
    assert!(inside(&after, 0.9) && !inside(&after, 1.1) && !inside(&after, 2.5));
    let before = ok("sphere { 0, 1 clipped_by { box { -0.5, 0.5 } } scale 3 pigment { rgb 1 } }");
    assert!(inside(&before, 1.4) && !inside(&before, 1.6));
}

/// A height field is a solid over the unit square: inside below its
/// terrain, outside above it and beside it; its image is read from the
/// file named, and a missing or unreadable one is a located error.
#[test]
fn height_fields_are_solids_from_their_images() {
    let dir = std::env::temp_dir().join(format!("blobtree-hf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pgm = dir.join("ramp.pgm");
    // Heights rising with x: 0, 0.5, 1 in each row.
    std::fs::write(&pgm, "P2 3 3 2\n0 1 2\n0 1 2\n0 1 2\n").unwrap();
    let s = ok(&format!(
        "height_field {{ pgm \"{}\" pigment {{ rgb 1 }} }}",
        pgm.display()
    ));
    let tree = s.blob_tree();
    let f = blobtree_field::Field::compile(&tree).unwrap();
    // The camera's `right -x` keeps POV-Ray's axes (no mirror).
    let at = |x: f64, y: f64| f.value(glam::DVec3::new(x, y, 0.5)) > tree.iso;
    assert!(
        at(0.75, 0.7) && !at(0.75, 0.8),
        "the terrain at x = 0.75 is 0.75 high"
    );
    assert!(at(0.25, 0.2) && !at(0.25, 0.3));
    assert!(!at(1.2, 0.1) && !at(-0.2, 0.1), "nothing beside it");
    let (line, _, message) = err("height_field { png \"no_such_terrain.png\" }");
    assert_eq!(line, 3);
    assert!(
        message.contains("`no_such_terrain.png` is not found"),
        "{message}"
    );
    let (_, _, message) = err(&format!("height_field {{ tga \"{}\" }}", pgm.display()));
    assert!(
        message.contains("type `tga` are not read: png, pgm and jpeg are"),
        "{message}"
    );
    std::fs::write(&pgm, "P2 3 3 2\n0 1\n").unwrap();
    let (_, _, message) = err(&format!("height_field {{ pgm \"{}\" }}", pgm.display()));
    assert!(
        message.contains("the PGM header ends early") || message.contains("not a PGM sample"),
        "{message}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `poly { 4 <...> }` with no comma after the order (objects/primitiv.pov)
/// reads the order and then the vector, as POV-Ray does, not `4 < 1`.
#[test]
fn a_poly_order_needs_no_comma() {
    let coefficients = "<1, 0, 0, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0>";
    let a = ok(&format!(
        "poly {{ 4 {coefficients} sturm pigment {{ rgb 1 }} }}"
    ));
    let b = ok(&format!(
        "poly {{ 4, {coefficients} sturm pigment {{ rgb 1 }} }}"
    ));
    assert_eq!(format!("{:?}", a.tree), format!("{:?}", b.tree));
}

/// A text's box holds a glyph with no outline (a space) as the point where
/// it stands, as POV-Ray 3.7 boxes it: a lone space has a box, leading and
/// trailing spaces widen it (the figures POV-Ray prints with #debug for
/// these texts in Times Roman). circletext.pov's Text_Width measures such
/// texts.
#[test]
fn text_boxes_hold_their_spaces() {
    let font = std::path::Path::new("/usr/share/povray-3.7/include/timrom.ttf");
    if !blobtree_testing::tools::file(font, "POV-Ray's fonts", "povray-includes") {
        return;
    }
    // text, thickness, offset, POV-Ray's min_extent, max_extent
    let cases = [
        ("\" \"", "1", "0", [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ("\"  -\"", "0.5", "0", [0.0, 0.0, 0.0], [0.778, 0.275, 0.5]),
        ("\"- \"", "0.5", "0", [0.0, 0.0, 0.0], [0.270, 0.275, 0.5]),
        (
            "\"   \"",
            "0.5",
            "0.1*x",
            [0.0, 0.0, 0.0],
            [0.708, 0.0, 0.5],
        ),
        ("\" A\"", "1", "0", [0.0, 0.0, 0.0], [0.996, 0.696, 1.0]),
        ("\"-\"", "1", "0", [0.0, 0.215, 0.0], [0.250, 0.275, 1.0]),
    ];
    for (string, thickness, offset, lo, hi) in cases {
        let s = ok(&format!(
            "#declare T = text {{ ttf \"{}\" {string} {thickness}, {offset} }}\n\
             sphere {{ min_extent(T), 0.01 }} sphere {{ max_extent(T), 0.01 }}",
            font.display()
        ));
        let Node::Union { children } = &s.tree else {
            panic!("two spheres: {:?}", s.tree)
        };
        let centre = |n: &Node| match n {
            Node::Shape(l) => match l.shape {
                Shape::Sphere { center, .. } => center,
                _ => panic!("{l:?}"),
            },
            _ => panic!("{n:?}"),
        };
        for (got, want) in [(centre(&children[0]), lo), (centre(&children[1]), hi)] {
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() < 2e-3,
                    "{string}: {got} vs {want:?}"
                );
            }
        }
    }
}

/// `inside(object, point)` answers from the object's compiled field: 1
/// inside, 0 outside, through transforms and CSG, and in a loop (each
/// object compiled once). A name that is not an object is refused where
/// it stands.
#[test]
fn inside_asks_the_object() {
    let s = ok(
        "#declare O = difference { sphere { 0, 1 } box { <0, -2, -2>, <2, 2, 2> } translate x }\n\
         #declare N = 0;\n\
         #declare I = 0;\n\
         #while (I < 200)\n\
           #declare N = N + inside(O, <-0.2 + I / 100, 0.1, 0>);\n\
           #declare I = I + 1;\n\
         #end\n\
         sphere { <N, inside(O, <0.5, 0, 0>), inside(O, <1.5, 0, 0>)>, 0.1 }",
    );
    let Node::Shape(l) = &s.tree else {
        panic!("{:?}", s.tree)
    };
    let Shape::Sphere { center, .. } = l.shape else {
        panic!("{l:?}")
    };
    // x in (0, 1) is inside: the samples at -0.2 + i/100 for i in 21..=119.
    assert_eq!(center.to_array(), [99.0, 1.0, 0.0]);
    let e = err("#declare V = 3; #declare K = inside(V, <0, 0, 0>); sphere { 0, 1 }");
    assert_eq!(e.2, "`V` is a declared number, expected an object");
}

/// A sphere_sweep is its spheres and the cones tangent to each two: a
/// linear one exactly (two spheres of radius 1 and 0.5, 3 apart, and the
/// cone between), a curved one through its pieces. Bad counts and radii
/// are refused where they stand.
#[test]
fn sphere_sweeps_are_spheres_and_tangent_cones() {
    let s = ok("sphere_sweep { linear_spline 2, <0, 0, 0>, 1, <3, 0, 0>, 0.5 }");
    let Node::Union { children } = &s.tree else {
        panic!("{:?}", s.tree)
    };
    assert_eq!(children.len(), 3);
    let f = blobtree_field::Field::compile(&s.blob_tree()).unwrap();
    let inside = |p: [f64; 3]| f.value(blobtree_field::glam::DVec3::from_array(p)) > f.iso();
    // On the axis, the envelope reaches each sphere's far side; off it,
    // the tangent cone's side at x = 1.5 lies at radius (1 + 0.5)/2 / cos a
    // with sin a = 0.5/3.
    let r = 0.75 / (1.0f64 - (0.5f64 / 3.0).powi(2)).sqrt();
    assert!(inside([-0.99, 0.0, 0.0]) && inside([3.49, 0.0, 0.0]) && !inside([3.51, 0.0, 0.0]));
    assert!(inside([1.5, r - 1e-3, 0.0]) && !inside([1.5, r + 1e-3, 0.0]));
    let curved = ok("sphere_sweep { b_spline 5, <0,0,0>, 0.2, <1,0,0>, 0.3, <1,1,0>, 0.2, <0,1,0>, 0.3, <0,2,0>, 0.2 tolerance 0.01 }");
    let Node::Union { children } = &curved.tree else {
        panic!("{:?}", curved.tree)
    };
    // Two segments of 24 pieces: 49 spheres and 48 cones.
    assert_eq!(children.len(), 97);
    assert_eq!(
        err("sphere_sweep { cubic_spline 3, <0, 0, 0>, 1, <1, 0, 0>, 1, <2, 0, 0>, 1 }").2,
        "a sphere_sweep of this spline needs a whole number of spheres, at least 4 (at most 100000), got 3"
    );
    assert_eq!(
        err("sphere_sweep { linear_spline 2, <0, 0, 0>, -1, <1, 0, 0>, 1 }").2,
        "sphere 1 of the sweep needs a finite centre and a radius >= 0, got [0, 0, 0] and -1"
    );
}

/// A parametric is the (u, v) rectangle mapped by its three functions (u
/// and v read as x and y), a thin shell cut to its container: the plane
/// sheet y = 0.5 u, over u, v in [-1, 1], holds its own points and not
/// points off it. Bad rectangles and bodies are refused where they stand.
#[test]
fn parametrics_map_their_rectangle() {
    let s = ok(
        "parametric { function { u }, function { 0.5*u }, function { v } <-1, -1>, <1, 1> \
         contained_by { box { <-2, -2, -2>, <2, 2, 2> } } precompute 10 x, y, z accuracy 0.001 }",
    );
    let f = blobtree_field::Field::compile(&s.blob_tree()).unwrap();
    let inside = |p: [f64; 3]| f.value(blobtree_field::glam::DVec3::from_array(p)) > f.iso();
    assert!(inside([0.3, 0.15, -0.2]) && inside([-0.9, -0.45, 0.9]));
    assert!(!inside([0.3, 0.25, -0.2]) && !inside([1.2, 0.6, 0.0]));
    assert_eq!(
        err("parametric { function { u }, function { v }, function { 0 } <0, 0>, <0, 1> }").2,
        "a parametric needs a finite (u, v) rectangle of some size, got <0, 0> to <0, 1>"
    );
    let e = err("parametric { function { u + q }, function { v }, function { 0 } <0, 0>, <1, 1> }");
    assert_eq!((e.0, e.1), (3, 29));
    assert!(e.2.contains("`q` is not declared"), "{}", e.2);
}

/// A `function` pigment: the body (a declared function here) gives the
/// pattern's value, which wraps into [0, 1) as POV-Ray wraps it (POV-Ray
/// 3.7 draws `function { x }` over x in [-2, 2] with these greys at the
/// pixel centres). An undeclared name in the body is refused where it is.
#[test]
fn function_pigments_wrap_their_values() {
    let s = ok("#declare F = function { x }\n\
         plane { z, 0 pigment { function { F(x, y, z) } color_map { [0 rgb 0] [1 rgb 1] } } }");
    let m = s
        .materials
        .values()
        .find_map(|m| m.pigment.as_ref())
        .expect("a pigment");
    for (x, grey) in [
        (-1.875, 0.125),
        (-1.625, 0.375),
        (0.375, 0.375),
        (1.875, 0.875),
    ] {
        let c = m.colour_at(blobtree_field::glam::DVec3::new(x, 0.1, 0.0));
        assert!((c.x - grey).abs() < 1e-12, "at {x}: {c}");
    }
    let e = err("sphere { 0, 1 pigment { function { x + q } } }");
    assert_eq!((e.0, e.1), (3, 40));
    assert!(e.2.contains("`q` is not declared"), "{}", e.2);
}

/// prism3a's crossing sub-prisms make rings that touch at corners inside
/// a hole; they nest by a point on no other ring, so the prism is a closed
/// solid (it was a surface, which a mesh of it lost): inside where an odd
/// number of outlines hold the point, outside where an even number do.
#[test]
fn crossing_sub_prisms_are_a_solid() {
    let s = ok("prism { linear_spline 0, 1, 25,\n\
         <-1, -1>, <1, -1>, <0.228311, 0.228311>, <-0.228311, 0.228311>, <-1, -1>\n\
         <-0.228311, -0.456621>, <0.228311, -0.456621>, <0.228311, 0>, <-0.228311, 0>, <-0.228311, -0.456621>\n\
         <-0.479452, -0.730594>, <-0.022831, -0.730594>, <-0.022831, -0.273973>, <-0.479452, -0.273973>, <-0.479452, -0.730594>\n\
         <0.027397, -0.730594>, <0.484018, -0.730594>, <0.484018, -0.273973>, <0.027397, -0.273973>, <0.027397, -0.730594>\n\
         <-0.228311, -0.958904>, <0.228311, -0.958904>, <0.228311, -0.502283>, <-0.228311, -0.502283>, <-0.228311, -0.958904> }");
    let f = blobtree_field::Field::compile(&s.blob_tree()).unwrap();
    let inside = |x: f64, z: f64| f.value(blobtree_field::glam::DVec3::new(x, 0.5, z)) > f.iso();
    // Held by the trapezoid alone, by three outlines, by two.
    assert!(inside(0.7, -0.9));
    assert!(inside(-0.1, -0.35));
    assert!(!inside(0.0, -0.85));
    assert!(!inside(0.0, 0.5));
}

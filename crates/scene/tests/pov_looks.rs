//! How the POV-Ray importer reads looks: noise patterns and their
//! values against POV-Ray's printed ones, normals, sky spheres,
//! transparency and the working gamma.

mod common;
use blobtree_scene::PovOptions;
use common::{err, first_message, import, ok, pattern_pigment};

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
        let p = pattern_pigment(&s);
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
    let p = pattern_pigment(&got.scene);
    let q = p.place.to_pattern.transform_point3(glam::DVec3::splat(2.0));
    assert!((q - glam::DVec3::ONE).length() < 1e-12, "{q}");
}

/// Every pattern variant of data/reference/pattern_values.pov, read as a
/// pigment, gives POV-Ray's printed values at its 12 points (the value
/// after turbulence, frequency, phase and wave, or a discrete pattern's
/// index).
#[test]
fn patterns_are_povrays() {
    use blobtree_testing::povray_values::{patterns, points, values};
    let mut failures = Vec::new();
    let mut checked = 0;
    for (name, body) in patterns() {
        let s = ok(&format!("sphere {{ 0, 1 pigment {{ {body} }} }}"));
        let p = pattern_pigment(&s);
        for (q, w) in points().iter().zip(values(name)) {
            let got = p.place.value_at(*q);
            checked += 1;
            // Generator 3's values carry POV-Ray's rounding (see the noise
            // test in blobtree-field).
            let tol = if body.contains("noise_generator 3") {
                1e-8
            } else {
                1e-9
            };
            if (got - w).abs() > tol {
                failures.push(format!("{name} at {q}: {got} vs POV-Ray {w}"));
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
    let p = pattern_pigment(&got.scene);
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
    assert!(
        first_message("sphere { 0, 1 interior { ior 1.5 dispersion 1.1 } }")
            .contains("the interior item `dispersion` is left out")
    );
    assert!(err("sphere { 0, 1 interior { ior 0 } }").contains("an ior must be > 0"));
    // A layered texture keeps its top layer's transparency and the layer
    // below it, with no warning.
    let layered =
        "sphere { 0, 1 texture { pigment { rgb 1 } } texture { pigment { rgbf <1, 0, 0, 0.5> } } }";
    assert_eq!(first_message(layered), "");
    let s = ok(layered);
    let m = s
        .materials
        .values()
        .find(|m| m.color == glam::DVec3::X)
        .unwrap();
    assert_eq!((m.filter, m.transmit), (0.5, 0.0));
    assert_eq!(m.layers.len(), 1);
    assert_eq!(m.layers[0].color, glam::DVec3::ONE);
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
        "sphere { 0, 1 normal { cubic 0.5 } }",
        &PovOptions::default(),
    )
    .unwrap();
    assert!(got.messages[0]
        .message
        .contains("the normal pattern `cubic` is left out"));
    assert!(got.scene.materials.values().all(|m| m.normal.is_none()));
    assert!(err("sphere { 0, 1 normal { bumps accuracy 0 } }").contains("accuracy must be > 0"));
}

/// Renders `body` after `head` at `w` × `w` (linear values).
fn render_linear(head: &str, body: &str, w: u32) -> Vec<u8> {
    render_image(&format!("{head}{body}"), w).rgb8(blobtree_trace::Encoding::Linear)
}

/// The slope pattern on a ball seen head-on (orthographic, 111 pixels
/// across 2.2 units), down its middle column, against POV-Ray 3.7's
/// picture of the same scene (File_Gamma 1): 0.5 + asin(n · d) / π,
/// stretched by its range, mixed with the altitude by the vectors'
/// lengths, wrapping into [0, 1).
#[test]
fn slope_is_povrays() {
    let head = "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n\
        camera { orthographic location <0, 0, -10> look_at 0 right 2.2*x up 2.2*y }\n";
    let rows = [5, 20, 35, 55, 75, 90, 105];
    for (slope, want) in [
        ("y", [0.957, 0.745, 0.631, 0.502, 0.369, 0.255, 0.043]),
        (
            "<0, 0.6, 0>, 0.25, 0.75",
            [0.416, 0.988, 0.761, 0.498, 0.239, 0.012, 0.584],
        ),
        (
            "y altitude y",
            [0.973, 0.718, 0.514, 0.251, 0.988, 0.780, 0.525],
        ),
        (
            "-y*0.8 altitude y*0.2",
            [0.231, 0.345, 0.376, 0.400, 0.424, 0.455, 0.569],
        ),
        (
            "y*0.5 altitude y, -1, 1",
            [0.984, 0.812, 0.675, 0.502, 0.325, 0.188, 0.016],
        ),
    ] {
        let body = format!("sphere {{ 0, 1 pigment {{ slope {{ {slope} }} color_map {{ [0 rgb 0] [1 rgb 1] }} }} finish {{ ambient 1 diffuse 0 }} }}");
        let px = render_linear(head, &body, 111);
        for (r, w) in rows.iter().zip(want) {
            let got = f64::from(px[(r * 111 + 55) * 3]) / 255.0;
            assert!(
                (got - w).abs() <= 2.5 / 255.0,
                "slope {{ {slope} }} row {r}: {got} vs {w}"
            );
        }
    }
}

/// A texture map picks whole textures by its pattern: with `slope { y }`
/// the top of a ball takes the upper entry, its underside the lower.
#[test]
fn texture_maps_pick_whole_textures() {
    let head = "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n\
        camera { orthographic location <0, 0, -10> look_at 0 right 2.2*x up 2.2*y }\n";
    let body = "sphere { 0, 1 texture { slope { y } texture_map {\n\
        [0.5 pigment { rgb <0, 0, 1> } finish { ambient 1 diffuse 0 }]\n\
        [0.5 pigment { rgb <1, 0, 0> } finish { ambient 0.5 diffuse 0 }] } } }";
    let px = render_linear(head, body, 111);
    let at = |r: usize| &px[(r * 111 + 55) * 3..(r * 111 + 55) * 3 + 3];
    assert_eq!(at(20), [128, 0, 0]);
    assert_eq!(at(90), [0, 0, 255]);
    assert!(err("sphere { 0, 1 texture { slope { y } } }").contains("needs a `texture_map`"));
}

/// `no_shadow`: a box between the light and the floor casts no shadow.
#[test]
fn no_shadow_objects_cast_none() {
    let head = "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n\
        camera { location <0, 5, -5> look_at 0 }\nlight_source { <0, 100, 0> rgb 1 }\n\
        plane { y, 0 pigment { rgb 1 } finish { ambient 0 diffuse 1 } }\n";
    let floor = |flag: &str| {
        let body = format!("box {{ <-50, 20, -50>, <50, 21, 50> pigment {{ rgb 1 }} {flag} }}");
        render_linear(head, &body, 33)[(16 * 33 + 16) * 3]
    };
    assert_eq!(floor(""), 0);
    assert_eq!(floor("no_shadow"), 255);
    // A texture given around a no_shadow object still colours it (woods'
    // sample scenes declare such a union, then texture it).
    let s = ok(
        "#declare B = union { sphere { 0, 1 } box { 2, 3 } no_shadow }
        object { B pigment { rgb <1, 0, 0> } }",
    );
    let used: Vec<&blobtree_trace::Material> =
        s.materials.values().filter(|m| m.no_shadow).collect();
    assert!(used.iter().any(|m| m.color == glam::DVec3::X), "{used:?}");
}

/// A declared pattern pigment given a new pigment map takes it (as
/// wallstucco.pov recolours its wall).
#[test]
fn a_new_pigment_map_replaces_the_declared_one() {
    let s = ok(
        "#declare W = pigment { gradient x pigment_map { [0 rgb 0] [1 rgb 1] } }\n\
        sphere { 0, 1 pigment { W pigment_map { [0 rgb <1, 0, 0>] [1 rgb <0, 0, 1>] } } }",
    );
    let c = pattern_pigment(&s).colour_at(glam::DVec3::new(0.25, 0.0, 0.0));
    assert!(
        (c - glam::DVec3::new(0.75, 0.0, 0.25)).length() < 1e-12,
        "{c}"
    );
}

/// Layered textures: each layer shows through what the layers above it
/// let through (filter tinted by the colour, transmit as it is), lit by
/// its own finish, and shadows pass what all the layers pass. The pixels
/// are POV-Ray 3.7's of the same scenes (File_Gamma 1, 40x40).
#[test]
fn layered_textures_show_through_as_povrays() {
    let head = "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n\
        light_source { <0, 100, 0> rgb 1 }\n";
    let boxes = "camera { orthographic location <0, 10, 0> look_at 0 right x*4 up z*4 }
        #declare Base = texture { pigment { rgb <1, 0, 0> } finish { ambient 0 diffuse 1 } }
        box { <-2, -1, -1.5>, <-0.67, 0, 1.5> texture { Base }
          texture { pigment { rgbt <0, 0, 1, 0.5> } finish { ambient 0 diffuse 1 } } }
        box { <-0.67, -1, -1.5>, <0.67, 0, 1.5> texture { Base }
          texture { pigment { rgbf <1, 1, 0, 0.6> } finish { ambient 0.2 diffuse 0.5 } } }
        #declare Three = texture { Base }
          texture { pigment { rgbt <0, 1, 0, 0.5> } finish { ambient 0 diffuse 1 } }
          texture { pigment { rgbft <0, 0, 1, 0.3, 0.4> } finish { ambient 0 diffuse 1 } }
        box { <0.67, -1, -1.5>, <2, 0, 1.5> texture { Three } }";
    let px = |img: &[u8], x: usize| img[(20 * 40 + x) * 3..][..3].to_vec();
    let img = render_linear(head, boxes, 40);
    // The declared three layers, the filtering layer, the transmitting one.
    assert_eq!(px(&img, 5), [51, 51, 76]);
    assert_eq!(px(&img, 20), [224, 71, 0]);
    assert_eq!(px(&img, 35), [127, 0, 127]);
    // Under a sheet of two layers, crossed twice: ((1, 0.5, 1) · 0.5)².
    let sheet = "camera { orthographic location <0, 0.5, 0> look_at 0 right x*2 up z*2 }
        plane { y, 0 pigment { rgb 1 } finish { ambient 0 diffuse 1 } }
        box { <-50, 1, -50>, <50, 1.1, 50>
          texture { pigment { rgbf <1, 0.5, 1, 1> } }
          texture { pigment { rgbt <0, 1, 0, 0.5> } } }";
    assert_eq!(px(&render_linear(head, sheet, 40), 20), [64, 16, 64]);
}

/// Declared materials (and arrays of them) carry their texture, layers
/// and interior; `checker texture { } texture { }` and `checker pigment
/// { } pigment { }` list the pattern's entries in order; a negative
/// colour is POV-Ray's too (a negative light takes light away).
#[test]
fn materials_entry_lists_and_negative_colours_are_read() {
    let s = ok(
        "#declare M = material { texture { pigment { rgbf <0, 1, 0, 0.5> } } interior { ior 1.5 } }
        #declare A = array[2] { material { M }, material { texture { pigment { rgb x } } } }
        sphere { 0, 1 material { A[0] } }
        sphere { 3*x, 1 material { A[1] } }",
    );
    let m = s.materials.values().find(|m| m.ior == 1.5).unwrap();
    assert_eq!((m.color, m.filter), (glam::DVec3::Y, 0.5));
    assert!(s.materials.values().any(|m| m.color == glam::DVec3::X));
    assert!(
        err("#declare P = pigment { rgb 1 }\nsphere { 0, 1 material { P } }")
            .contains("`P` is not a material")
    );
    let s = ok("plane { y, 0 texture { checker texture { pigment { rgb x } } texture { pigment { rgb z } } } }");
    let t = s
        .materials
        .values()
        .find_map(|m| m.texture_map.as_deref())
        .unwrap();
    let at = |x: f64| t.at(glam::DVec3::new(x, 0.0, 0.5), glam::DVec3::Y).color;
    assert_eq!((at(0.5), at(1.5)), (glam::DVec3::X, glam::DVec3::Z));
    let s = ok("plane { y, 0 pigment { checker pigment { rgb x } pigment { rgb z } } }");
    let p = pattern_pigment(&s);
    let at = |x: f64| p.colour_at(glam::DVec3::new(x, 0.0, 0.5));
    assert_eq!((at(0.5), at(1.5)), (glam::DVec3::X, glam::DVec3::Z));
    // A listed colour keeps its filter and transmit: a cut-out checker.
    let s = ok("plane { y, 0 pigment { checker rgb x rgbft <1, 1, 1, 1, 0.25> } }");
    let p = pattern_pigment(&s);
    let at = |x: f64| p.rgbft_at(glam::DVec3::new(x, 0.0, 0.5));
    assert_eq!(
        (at(0.5).filter, at(1.5).filter, at(1.5).transmit),
        (0.0, 1.0, 0.25)
    );
    let s = ok("light_source { <0, 9, 0> rgb -0.5 }\nsphere { 0, 1 pigment { rgb <-1, 0.5, 2> } }");
    assert!(s.lights.iter().any(|l| matches!(l, blobtree_trace::Light::Point { color, .. } if *color == glam::DVec3::splat(-0.5))));
    assert!(s
        .materials
        .values()
        .any(|m| m.color == glam::DVec3::new(-1.0, 0.5, 2.0)));
    // A negative ambient darkens (balcony.pov's water); other finish
    // items stay >= 0.
    let s = ok("sphere { 0, 1 finish { ambient -0.2 } }");
    assert!(s.materials.values().any(|m| m.ambient == -0.2));
    assert!(err("sphere { 0, 1 finish { diffuse -1 } }").contains("`diffuse` must be >= 0"));
    // uv_mapping is left out with a located warning, the pattern kept.
    let uv = "sphere { 0, 1 pigment { uv_mapping checker rgb 0 rgb 1 } }";
    assert!(
        first_message(uv).contains("`uv_mapping` is left out"),
        "{}",
        first_message(uv)
    );
    assert!(ok(uv).materials.values().any(|m| m.pigment.is_some()));
}

/// `fog { }` is read (constant and ground, colour with filter and
/// transmit, turbulence), a fog of no distance is dropped, and impossible
/// ones are refused where they are written; `rgb 1 rgb 0.2` is two
/// colours, as POV-Ray reads a checker's.
#[test]
fn fogs_and_colour_lists_are_read() {
    let s = ok("sphere { 0, 1 }\nfog { fog_type 2 distance 3 color rgbt <0.9, 0.9, 1, 0.1> fog_offset 0.3 fog_alt 0.4 turbulence 0.5 }\nfog { distance 0 rgb 1 }");
    assert_eq!(s.fog.len(), 1);
    let f = &s.fog[0];
    assert_eq!((f.distance, f.transmit), (3.0, 0.1));
    let g = f.ground.unwrap();
    assert_eq!((g.offset, g.alt, g.up), (0.3, 0.4, glam::DVec3::Y));
    assert_eq!(f.turbulence.unwrap().scale, glam::DVec3::splat(0.5));
    assert!(err("sphere { 0, 1 }\nfog { fog_type 3 distance 1 }").contains("fog_type 1 or 2"));
    assert!(err("sphere { 0, 1 }\nfog { distance -1 }").contains("distance must be >= 0"));
    assert!(
        err("sphere { 0, 1 }\nfog { fog_type 2 distance 1 fog_alt 0 }").contains("fog_alt > 0")
    );
    let s = ok("plane { y, 0 pigment { checker rgb 1 rgb 0.2 } }");
    let p = pattern_pigment(&s);
    let at = |x: f64| p.colour_at(glam::DVec3::new(x, 0.0, 0.5));
    assert_eq!(
        (at(0.5), at(1.5)),
        (glam::DVec3::ONE, glam::DVec3::splat(0.2))
    );
}

/// Variable reflection, value for value against POV-Ray 3.7's pixels
/// (40x30, File_Gamma 1): `reflection { min, max fresnel }` by Fresnel's
/// law at the interior's index, `falloff`, `metallic` with `exponent` (the
/// reflected colour raised to 1 / exponent), over a plain background; and
/// `conserve_energy` taking what a clear sheet mirrors from what it lets
/// through.
#[test]
fn variable_reflection_and_conserve_energy_are_povrays() {
    let head = "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n";
    let strips = "camera { location <0, 3, -6> look_at <0, 0, 2> right x*4/3 }
        background { rgb <1, 0.9, 0.8> }
        #declare F = finish { ambient 0 diffuse 0 }
        box { <-3, -1, -5>, <-1, 0, 20> pigment { rgb 0 }
          finish { F reflection { 0.1, 0.9 fresnel on } } interior { ior 1.5 } }
        box { <-1, -1, -5>, <1, 0, 20> pigment { rgb 0 } finish { F reflection { 0.1, 0.9 falloff 2 } } }
        box { <1, -1, -5>, <3, 0, 20> pigment { rgb <1, 0.5, 0.2> }
          finish { F reflection { 0.2, 0.8 metallic 1 exponent 2 } } }";
    let s =
        blobtree_scene::parse_pov_with(&format!("{head}{strips}"), "t.pov", &PovOptions::default())
            .unwrap()
            .scene;
    let tracer = blobtree_trace::Tracer::new(&s.blob_tree()).unwrap();
    let settings = blobtree_trace::RenderSettings {
        width: 40,
        height: 30,
        ..Default::default()
    };
    let img = blobtree_trace::render(&tracer, &s.shading(), &settings)
        .unwrap()
        .rgb8(blobtree_trace::Encoding::Linear);
    let px = |x: usize, y: usize| img[(y * 40 + x) * 3..][..3].to_vec();
    for (y, want) in [
        (18, [[51, 46, 40], [86, 77, 68], [255, 230, 204]]),
        (24, [[40, 36, 32], [55, 50, 44], [118, 59, 25]]),
        (29, [[37, 33, 29], [41, 37, 33], [102, 50, 21]]),
    ] {
        for (x, w) in [6, 20, 34].into_iter().zip(want) {
            assert_eq!(px(x, y), w, "pixel ({x}, {y})");
        }
    }
    let sheet = "camera { orthographic location <0, 10, 0> look_at 0 right x*2 up z*2 }
        background { rgb 0 }
        plane { y, 0 pigment { rgb 1 } finish { ambient 1 diffuse 0 } }
        box { <-5, 1, -5>, <5, 2, 5> pigment { rgbf <1, 1, 1, 1> }
          finish { ambient 0 diffuse 0 reflection 0.5 conserve_energy } }";
    assert_eq!(render_linear(head, sheet, 10)[(5 * 10 + 5) * 3], 80);
    assert!(
        err("sphere { 0, 1 finish { reflection { 0.1, 1 exponent 0 } } }")
            .contains("exponent must be > 0")
    );
}

/// Interiors: declared ones, their fading read into the material, and
/// impossible fades refused where they are written.
#[test]
fn interiors_are_read_with_their_fading() {
    let s = ok(
        "#declare I = interior { ior 1.3 fade_distance 0.8 fade_power 2 fade_colour <0.2, 0.6, 1> }
        sphere { 0, 1 pigment { rgbf <1, 1, 1, 0.9> } interior { I } }",
    );
    let m = s.materials.values().find(|m| m.ior == 1.3).unwrap();
    let f = m.fade.unwrap();
    assert_eq!(
        (f.distance, f.power, f.colour),
        (0.8, 2.0, glam::DVec3::new(0.2, 0.6, 1.0))
    );
    // At the fade distance, power 2: half of what the colour does not keep.
    assert!((f.kept(0.8) - glam::DVec3::new(0.6, 0.8, 1.0)).length() < 1e-12);
    assert!(err("sphere { 0, 1 interior { fade_power -1 } }").contains("fade_power must be >= 0"));
}

/// A `shadowless` light lights the floor under a ball that shadows the
/// same light without it.
#[test]
fn shadowless_lights_cast_no_shadows() {
    let head = "camera { location <0, 0.5, -6> look_at 0 }\n\
        plane { y, 0 pigment { rgb 1 } finish { ambient 0 diffuse 1 } }\n\
        sphere { <0, 2, 0>, 1 pigment { rgb 1 } }\n";
    let centre = |light: &str| render_linear(head, light, 9)[(4 * 9 + 4) * 3];
    let shadowed = centre("light_source { <0, 10, 0> rgb 1 }");
    let lit = centre("light_source { <0, 10, 0> rgb 1 shadowless }");
    assert_eq!(shadowed, 0);
    assert!(lit > 200, "{lit}");
}

/// POV-Ray draws a height field's top only: seen from the side, below
/// its terrain (a ramp, 0.5 high at the middle), the wall that closes
/// the solid is not there and the background shows; seen from above,
/// the terrain is.
#[test]
fn height_fields_show_their_top_only() {
    let head = "background { rgb <0, 0, 1> }\n\
        light_source { <0, 10, -10> rgb 1 }\n\
        height_field { function 9, 9 { x } pigment { rgb 1 } finish { ambient 1 diffuse 0 } \
        translate <-0.5, 0, -0.5> scale <4, 1, 4> }\n";
    let centre = |camera: &str| {
        let px = render_linear(head, camera, 9);
        let k = (4 * 9 + 4) * 3;
        [px[k], px[k + 1], px[k + 2]]
    };
    // A flat camera's ray at height 0.25: under the top, into the side.
    let side =
        centre("camera { orthographic location <0, 0.25, -5> look_at <0, 0.25, 0> right x up y }");
    let above = centre("camera { location <0, 5, -0.1> look_at 0 }");
    assert_eq!(side, [0, 0, 255], "no wall: {side:?}");
    assert_eq!(above, [255, 255, 255], "the top: {above:?}");
}

/// Renders `src` at `w` × `w`: the image.
fn render_image(src: &str, w: u32) -> blobtree_trace::Image {
    let s = blobtree_scene::parse_pov_with(src, "t.pov", &PovOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
        .scene;
    let tracer = blobtree_trace::Tracer::new(&s.blob_tree()).unwrap();
    let settings = blobtree_trace::RenderSettings {
        width: w,
        height: w,
        ..Default::default()
    };
    blobtree_trace::render(&tracer, &s.shading(), &settings).unwrap()
}

/// Coverage is POV-Ray's +UA alpha: a mirror hides the background it
/// shows, a clear ball hides nothing, half a transmit hides half, a miss
/// nothing, and a thick fog all.
#[test]
fn alpha_is_what_hides_the_background() {
    let centre = |body: &str| {
        let src = format!(
            "camera {{ location <0, 0, -5> look_at 0 angle 40 }}\n\
             light_source {{ <0, 5, -5> rgb 1 }}\n{body}"
        );
        let img = render_image(&src, 9);
        (img.alpha[4 * 9 + 4], img.alpha[0])
    };
    let mirror = centre("sphere { 0, 1 pigment { rgb 1 } finish { reflection 1 } }");
    assert_eq!(mirror, (1.0, 0.0), "a mirror, then a miss in the corner");
    let clear = centre("sphere { 0, 1 pigment { rgbt 1 } }");
    assert_eq!(clear.0, 0.0, "a clear ball");
    let half = centre("sphere { 0, 1 pigment { rgbt <1, 1, 1, 0.5> } }");
    assert!(
        (half.0 - 0.75).abs() < 1e-6,
        "in and out at half: {}",
        half.0
    );
    let fogged = centre("fog { distance 1 rgb 1 }\nsphere { 0, 1 pigment { rgbt 1 } }");
    assert_eq!(fogged, (1.0, 1.0), "a thick fog hides the background");
    let lens = centre("sphere { 0, 1 pigment { rgbt <0.5, 0.5, 0.5, 100> } }");
    assert_eq!(
        lens.0, 0.0,
        "a transmit past 1 shows all the background, no more"
    );
}

/// A small ball around the camera is seen from inside as a surface, and
/// hides nothing beyond it (POV-Ray's lens trick); a union's clip cuts
/// each part's own surface, so parts inside others show (a merge's does
/// not).
#[test]
fn open_surfaces_hide_nothing_beyond_them() {
    let red = "finish { ambient 1 diffuse 0 } pigment { rgb <1, 0, 0> }";
    let centre = |body: &str| {
        let src = format!(
            "camera {{ location <0, 0, -5> look_at 0 angle 20 }}\n\
             light_source {{ <0, 5, -5> rgb 1 }}\n{body}"
        );
        render_image(&src, 9).color[4 * 9 + 4]
    };
    let lens = centre(&format!(
        "sphere {{ 0, 1 {red} }}\n\
         sphere {{ <0, 0, -5>, 0.01 hollow pigment {{ rgbt <0, 0, 0, 1> }} finish {{ ambient 0 diffuse 0 }} }}"
    ));
    assert_eq!(lens, [1.0, 0.0, 0.0], "the red ball through the lens");
    // A green shell around a red ball, cut open at the front: the union
    // shows the inside of the red ball; the merge, of the shell.
    let shell = |kind: &str| {
        centre(&format!(
            "{kind} {{ sphere {{ 0, 2 pigment {{ rgb <0, 1, 0> }} finish {{ ambient 1 diffuse 0 }} }} \
             sphere {{ 0, 1 {red} }} clipped_by {{ plane {{ -z, 0 }} }} }}"
        ))
    };
    assert_eq!(shell("union"), [1.0, 0.0, 0.0], "the ball inside the union");
    assert_eq!(
        shell("merge"),
        [0.0, 1.0, 0.0],
        "the inside of the merged shell"
    );
}

/// As in POV-Ray, a scene without a camera is seen from the origin along
/// +z, and a scene without objects (one that only prints messages) is
/// its background.
#[test]
fn no_camera_is_povrays_default_and_no_objects_is_the_background() {
    let s = blobtree_scene::parse(
        "sphere { <0, 0, 5>, 1 }",
        blobtree_scene::Format::Pov,
        "t.pov",
    )
    .unwrap();
    assert_eq!(s.camera.position, glam::DVec3::ZERO);
    let d = (s.camera.look_at - s.camera.position).normalize();
    // POV-Ray's +z, which the left-handed scene's mirror turns to −z.
    assert!((d - glam::DVec3::NEG_Z).length() < 1e-12, "{d}");
    let s = blobtree_scene::parse(
        "background { rgb <0.2, 0.3, 0.4> }",
        blobtree_scene::Format::Pov,
        "t.pov",
    )
    .unwrap();
    let tracer = blobtree_trace::Tracer::new(&s.blob_tree()).unwrap();
    let settings = blobtree_trace::RenderSettings {
        width: 8,
        height: 6,
        samples: 1,
        max_depth: 4,
        threads: Some(1),
        region: None,
    };
    let img = blobtree_trace::render(&tracer, &s.shading(), &settings).unwrap();
    assert!(img.depth.iter().all(|d| !d.is_finite()));
    let px = img.rgb8(blobtree_trace::Encoding::Linear);
    assert_eq!(&px[..3], &[51, 77, 102]);
}

/// `max_trace_level` is the scene's depth limit: that many surfaces on a
/// path, the first and `max_depth` more; POV-Ray's default is 5. Outside
/// POV-Ray's 1 to 256 it is a located error.
#[test]
fn max_trace_level_is_the_scenes_depth() {
    let depth = |g: &str| ok(&format!("global_settings {{ {g} }}\nsphere {{ 0, 1 }}")).max_depth();
    assert_eq!(depth("max_trace_level 12"), 11);
    assert_eq!(depth("max_trace_level 1"), 0);
    assert_eq!(depth("assumed_gamma 1"), 4);
    let e = err("global_settings { max_trace_level 0 }");
    assert!(e.contains("max_trace_level from 1 to 256, got 0"), "{e}");
}

/// `adc_bailout`: a ray that would add less than that share of the pixel
/// is not traced and adds black (POV-Ray's default 1/255); a mirror of
/// reflection 0.5 shows the red wall behind the camera at a bailout of
/// 0.4, not at 0.6. Outside [0, 1] it is a located error.
#[test]
fn adc_bailout_drops_faint_rays() {
    let centre = |adc: f64| {
        let src = format!(
            "global_settings {{ adc_bailout {adc} }}\n\
             camera {{ location <0, 0, -5> look_at 0 angle 20 }}\n\
             plane {{ z, -10 pigment {{ rgb <1, 0, 0> }} finish {{ ambient 1 diffuse 0 }} }}\n\
             sphere {{ 0, 1 pigment {{ rgb 0 }} finish {{ ambient 0 diffuse 0 reflection 0.5 }} }}\n"
        );
        render_image(&src, 9).color[4 * 9 + 4]
    };
    assert_eq!(centre(0.4), [0.5, 0.0, 0.0]);
    assert_eq!(centre(0.6), [0.0, 0.0, 0.0]);
    assert_eq!(ok("sphere { 0, 1 }").adc_bailout, 1.0 / 255.0);
    let e = err("global_settings { adc_bailout 2 }");
    assert!(e.contains("adc_bailout in [0, 1], got 2"), "{e}");
}

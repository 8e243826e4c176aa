//! The peer benchmark scenes render like POV-Ray 3.7's reference images
//! (data/reference, 640x480, no AA, linear): hit/miss differs on at most
//! 0.5 % of pixels and the mean absolute difference is at most 2/255. Both
//! our RON versions (data/scenes) and the very .pov files POV-Ray rendered
//! (data/pov, through the importer) are checked.

use blobtree::trace::{render, Encoding, RenderSettings, Tracer};
use std::path::Path;

/// Hit/miss fraction, mean absolute difference (fraction of 255) and the
/// fraction of pixels off by more than 8/255 in some channel.
fn compare(file: &str, name: &str) -> (f64, f64, f64) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    compare_scene(&blobtree::scene::load(&root.join(file)).unwrap(), name)
}

fn compare_scene(scene: &blobtree::Scene, name: &str) -> (f64, f64, f64) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let reference = image::open(root.join(format!("data/reference/{name}.png")))
        .unwrap()
        .to_rgb8();
    let (w, h) = reference.dimensions();
    let tracer = Tracer::new(&scene.blob_tree()).unwrap();
    let settings = RenderSettings {
        width: w,
        height: h,
        samples: 1,
        max_depth: 4,
        threads: None,
        region: None,
    };
    let img = render(&tracer, &scene.shading(), &settings).unwrap();
    let ours = img.rgb8(Encoding::Linear);
    let bg: Vec<u8> = scene
        .background
        .to_array()
        .iter()
        .map(|c| (255.0 * c).round() as u8)
        .collect();
    let mut hitmiss = 0usize;
    let mut abs = 0u64;
    let mut off = 0usize;
    // With a sky sphere a miss is no one colour: the reference misses where
    // it shows our sky (within 2/255), which counts only the misses of ours
    // POV-Ray hits; the mean difference counts the rest.
    // A fog colours the misses too: they are told apart the same way.
    let sky = !scene.sky.is_empty() || !scene.fog.is_empty();
    for (i, px) in reference.pixels().enumerate() {
        let our_hit = img.depth[i].is_finite();
        let ref_hit = if sky {
            our_hit || (0..3).any(|c| px.0[c].abs_diff(ours[3 * i + c]) > 2)
        } else {
            px.0[..] != bg[..]
        };
        hitmiss += usize::from(ref_hit != our_hit);
        let mut worst = 0;
        for c in 0..3 {
            let d = px.0[c].abs_diff(ours[3 * i + c]);
            abs += u64::from(d);
            worst = worst.max(d);
        }
        off += usize::from(worst > 8);
    }
    let n = (w * h) as f64;
    (
        hitmiss as f64 / n,
        abs as f64 / (3.0 * n) / 255.0,
        off as f64 / n,
    )
}

fn check(name: &str) {
    check_file(&format!("data/scenes/{name}.ron"), name);
}

fn check_pov(name: &str) {
    check_file(&format!("data/pov/{name}.pov"), name);
}

fn check_file(file: &str, name: &str) {
    judge(file, name, compare(file, name));
}

fn judge(file: &str, name: &str, (hitmiss, mad, _): (f64, f64, f64)) {
    println!(
        "{file}: hit/miss differs on {:.4} % of pixels, mean |diff| {:.4}/255",
        hitmiss * 100.0,
        mad * 255.0
    );
    assert!(
        hitmiss <= 0.005,
        "{name}: hit/miss differs on {:.3} %",
        hitmiss * 100.0
    );
    assert!(
        mad <= 2.0 / 255.0,
        "{name}: mean absolute difference {:.3}/255",
        mad * 255.0
    );
}

#[test]
fn blobs_n100_matches_povray() {
    check("blobs_N100");
}

#[test]
fn blobs_n1000_matches_povray() {
    check("blobs_N1000");
}

#[test]
fn blobs_n10000_matches_povray() {
    check("blobs_N10000");
}

#[test]
fn pov_blobs_n10_matches_povray() {
    check_pov("blobs_N10");
}

#[test]
fn pov_blobs_n100_matches_povray() {
    check_pov("blobs_N100");
}

#[test]
fn pov_blobs_n1000_matches_povray() {
    check_pov("blobs_N1000");
}

#[test]
fn pov_blobs_n10000_matches_povray() {
    check_pov("blobs_N10000");
}

#[test]
fn pov_csg_matches_povray() {
    check_pov("csg");
}

/// The SDL language (macros, loops, arrays, #switch, a declared function,
/// colour forms, a quartic with bounded_by): POV-Ray 3.7's picture at
/// 320x240.
#[test]
fn pov_language_matches_povray() {
    check_pov("language");
}

/// The isosurface (a gyroid shell in a ball, `contained_by` a box, with
/// max_gradient 5) as a function leaf, traced through its bounds.
#[test]
fn pov_isosurface_matches_povray() {
    check_pov("iso");
}

/// Triangle objects: a closed mesh2 with inside_vector cut by a sphere, an
/// open mesh of smooth triangles built by a loop, a polygon with a hole
/// (even-odd) and a lone triangle, each drawn at its triangles.
#[test]
fn pov_meshes_match_povray() {
    check_pov("meshes");
}

/// Prisms of the four splines, swept linearly and conically, one with a
/// hole: linear ones are their exact meshes; curved ones are cut into 24
/// chords a segment, shaded with the curve's normals.
#[test]
fn pov_prisms_match_povray() {
    check_pov("prisms");
}

/// Prisms whose sub-prisms cross one another, read by the even-odd rule:
/// overlapping squares, prism3a's trapezoid and crossing squares, and two
/// crossing Bezier ovals swept conically.
#[test]
fn pov_crossing_prisms_match_povray() {
    check_pov("crossing_prisms");
}

/// Sphere sweeps of the three splines (linear, b_spline, cubic_spline)
/// with changing radii: spheres and the cones tangent to each two.
#[test]
fn pov_sphere_sweeps_match_povray() {
    check_pov("sphere_sweeps");
}

/// Parametric surfaces (a torus, a wavy sheet) as thin shells cut to
/// their containers: POV-Ray traces them in 16.5 s, we mesh and trace them
/// in a fraction of a second.
#[test]
fn pov_parametric_surfaces_match_povray() {
    check_pov("parametric");
}

/// f_noise3d as a surface and as a pigment: POV-Ray's noise, value for
/// value.
#[test]
fn pov_noise_matches_povray() {
    check_pov("noise");
}

/// POV-Ray's noise patterns (agate, granite, wrinkles, dents, spotted),
/// marble and wood with turbulence, ripples, waves, a spiral, quilted,
/// radial, a turbulence warp, bricks and hexagons: POV-Ray 3.7's picture
/// at 640x480.
#[test]
fn pov_patterns_match_povray() {
    check_pov("patterns");
}

/// POV-Ray's normals: bumps, dents, wrinkles, ripples, waves and quilted
/// by their own rules, granite, marble, agate (through a slope map),
/// leopard, spotted and wood by their slopes: POV-Ray 3.7's picture at
/// 640x480.
#[test]
fn pov_normals_match_povray() {
    check_pov("normals");
}

/// POV-Ray's finishes: Phong highlights of three sizes, a specular one,
/// brilliance, metallic highlights, reflection added (with and without
/// conserve_energy) on a reflecting checkered floor: POV-Ray 3.7's picture
/// at 640x480.
#[test]
fn pov_finishes_match_povray() {
    check_pov("finishes");
}

/// POV-Ray's sky_sphere: a gradient's pigment map of turbulent clouds
/// under a haze whose colour map filters and transmits, reflected in a
/// ball, by a left-handed camera: POV-Ray 3.7's picture at 640x480.
#[test]
fn pov_sky_matches_povray() {
    check_pov("sky");
}

/// Transparency: balls and a box that filter and transmit (a pattern's
/// colour map too), bent by their interiors' indices with total internal
/// reflection, their shadows tinted by what they let through: POV-Ray
/// 3.7's picture at 640x480.
#[test]
fn pov_glass_matches_povray() {
    check_pov("glass");
}

/// Julia fractals of the three kinds POV-Ray draws the same way
/// (quaternion q² + c off the k = 0 slice, quaternion q³ + c, hypercomplex
/// q² + c), traced through their interval bounds: POV-Ray 3.7's picture at
/// 240x180.
#[test]
fn pov_julia_fractals_match_povray() {
    check_pov("julia");
}

/// Surfaces of revolution (a capped sor, an open one) and a bicubic patch,
/// as mesh leaves with the surfaces' own normals.
#[test]
fn pov_sors_and_patches_match_povray() {
    check_pov("sweeps");
}

/// Height fields from the four kinds of pixels POV-Ray reads (a palette
/// index, 16-bit grey, red-and-green RGB, a binary PGM), two smooth, one
/// cut at its water level: POV-Ray 3.7's picture at 320x240.
#[test]
fn pov_height_fields_match_povray() {
    check_pov("height_fields");
}

/// What users scatter on terrains: a function height field made from a
/// pigment, trees placed on it by `trace()` where a pattern function and
/// the normal allow, a slope-and-altitude texture map, a wall of
/// repeat-warped pigment_pattern bricks, and a no_shadow sky sphere:
/// POV-Ray 3.7's picture at 320x240.
#[test]
fn pov_scatter_matches_povray() {
    check_pov("scatter");
}

/// A filtering constant fog and a turbulent ground fog with a transmit
/// floor over a checker floor: POV-Ray 3.7's picture at 320x240.
#[test]
fn pov_fog_matches_povray() {
    check_pov("fog");
}

/// Interiors that fade the light inside them (fade_distance, fade_power
/// 2 and 1001, fade_colour, a declared interior): POV-Ray 3.7's picture
/// at 320x240.
#[test]
fn pov_interior_matches_povray() {
    check_pov("interior");
}

/// POV-Ray's cell patterns: crackle in its default form, with metric 1
/// and 3, forms, an offset, turbulence, solid, as a normal and in a
/// texture map, and cells: POV-Ray 3.7's picture at 320x240.
#[test]
fn pov_crackle_matches_povray() {
    check_pov("crackle");
}

/// TrueType text in two of POV-Ray's fonts, laid out and kerned as POV-Ray
/// lays it out, and centred through min_extent/max_extent. The fonts come
/// from povray-includes, so the scene lives apart from data/pov.
#[test]
fn pov_text_matches_povray() {
    let font = Path::new("/usr/share/povray-3.7/include/timrom.ttf");
    if !blobtree_testing::tools::file(font, "POV-Ray's fonts", "povray-includes") {
        return;
    }
    check_file("data/pov/text/text.pov", "text");
}

/// Every construct of the subset in one scene: a left-handed camera,
/// declared values, textures, pigments, finishes and objects, all the
/// shapes, CSG with inverse, merge, matrix / rotate / scale / translate,
/// and a blob with sphere, cylinder and legacy components. A ground plane
/// fills the frame, so hit/miss does not apply; pixels off by more than
/// 8/255 (silhouettes, shadow edges, and blob colour blending, which
/// POV-Ray weights linearly and we by cubes) stay under 1.5 %.
#[test]
fn pov_features_match_povray() {
    let (_, mad, off) = compare("data/pov/features.pov", "features");
    println!(
        "features.pov: mean |diff| {:.4}/255, {:.3} % of pixels off by > 8/255",
        mad * 255.0,
        off * 100.0
    );
    assert!(
        mad <= 2.0 / 255.0,
        "mean absolute difference {:.3}/255",
        mad * 255.0
    );
    assert!(off <= 0.015, "{:.3} % of pixels differ", off * 100.0);
}

/// A clock-driven file renders the frames POV-Ray renders with
/// `+KFI0 +KFF47 +SF12 +EF12` (and frame 30): the references are POV-Ray
/// 3.7's, 320x240, -A, linear.
#[test]
fn pov_clock_frames_match_povray() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let file = "data/pov/animated/clock_blob.pov";
    let text = std::fs::read_to_string(root.join(file)).unwrap();
    for frame in [12, 30] {
        let clock = blobtree::scene::PovClock::frame(frame, (0, 47), (0.0, 1.0));
        let scene = blobtree::scene::parse_pov_at(&text, file, &clock).unwrap();
        let name = format!("clock_blob_f{frame}");
        judge(file, &name, compare_scene(&scene, &name));
    }
    // The wrong frame does not match: the clock moved the blob.
    let clock = blobtree::scene::PovClock::frame(12, (0, 47), (0.0, 1.0));
    let scene = blobtree::scene::parse_pov_at(&text, file, &clock).unwrap();
    let (hitmiss, _, _) = compare_scene(&scene, "clock_blob_f30");
    assert!(hitmiss > 0.005, "frame 12 against frame 30: {hitmiss}");
    let a = image::open(root.join("data/reference/clock_blob_f12.png")).unwrap();
    let b = image::open(root.join("data/reference/clock_blob_f30.png")).unwrap();
    assert_ne!(a.to_rgb8().into_raw(), b.to_rgb8().into_raw());
}

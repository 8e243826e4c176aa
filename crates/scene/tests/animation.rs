//! Keyed scenes: interpolation against known answers, `Scene::at`, and the
//! located errors of bad keys.

use blobtree_scene::{parse, Format, Interpolation, Key, KeyValue, SceneError, Track};
use glam::DVec3;

fn track(interpolation: Interpolation, keys: &[(f64, f64)]) -> Track {
    Track {
        target: "iso".into(),
        interpolation,
        keys: keys
            .iter()
            .map(|&(time, v)| Key {
                time,
                value: KeyValue::Number(v),
            })
            .collect(),
    }
}

fn num(v: Option<KeyValue>) -> f64 {
    match v.expect("a value") {
        KeyValue::Number(x) => x,
        KeyValue::Vector(_) => panic!("a vector"),
    }
}

#[test]
fn step_linear_and_smooth_known_answers() {
    let keys = [(0.0, 0.0), (1.0, 2.0), (3.0, 2.0), (4.0, 0.0)];
    let step = track(Interpolation::Step, &keys);
    assert_eq!(num(step.sample(0.99)), 0.0);
    assert_eq!(num(step.sample(1.0)), 2.0);
    assert_eq!(num(step.sample(-5.0)), 0.0);
    assert_eq!(num(step.sample(9.0)), 0.0);
    let lin = track(Interpolation::Linear, &keys);
    assert_eq!(num(lin.sample(0.25)), 0.5);
    assert_eq!(num(lin.sample(2.0)), 2.0);
    assert_eq!(num(lin.sample(3.5)), 1.0);
    let smooth = track(Interpolation::Smooth, &keys);
    // Through every key.
    for (t, v) in keys {
        assert_eq!(num(smooth.sample(t)), v, "{t}");
    }
    // Segment [1, 3]: p0 = p1 = 2, tangents (2 - 0)/(3 - 0)·2 and
    // (0 - 2)/(4 - 1)·2; at s = 1/2 the Hermite basis gives
    // 2 + (m0 - m1)/8 = 2 + (4/3 + 4/3)/8 = 2 + 1/3.
    assert!((num(smooth.sample(2.0)) - (2.0 + 1.0 / 3.0)).abs() < 1e-12);
    // Evenly spaced keys on a line: Catmull–Rom reproduces the line.
    let line = track(
        Interpolation::Smooth,
        &[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (3.0, 3.0)],
    );
    for t in [0.3, 1.5, 2.7] {
        assert!((num(line.sample(t)) - t).abs() < 1e-12, "{t}");
    }
}

const MERGE: &str = include_str!("../../../data/scenes/animated/merge.ron");

#[test]
fn scene_at_moves_the_targets_and_leaves_a_still_scene() {
    let s = parse(MERGE, Format::Ron, "merge.ron").unwrap();
    assert_eq!(s.frame_count(), 120);
    assert_eq!(s.time_of(60), 2.0);
    let center = |s: &blobtree_scene::Scene, i: usize| match &s.tree {
        blobtree_field::Node::Blend { children } => match &children[i] {
            blobtree_field::Node::Primitive(p) => match p.skeleton {
                blobtree_field::Skeleton::Point { center } => center,
                _ => panic!(),
            },
            _ => panic!(),
        },
        _ => panic!(),
    };
    let mid = s.at(2.0).unwrap();
    assert!(mid.animation.is_none());
    assert_eq!(center(&mid, 0), DVec3::new(-0.5, 0.0, 0.0));
    assert_eq!(center(&mid, 1), DVec3::new(0.5, 0.0, 0.0));
    let start = s.at(0.0).unwrap();
    assert_eq!(center(&start, 0), DVec3::new(-2.2, 0.0, 0.0));
    // Everything else is the still scene's.
    assert_eq!(start.camera, s.camera);
    assert_eq!(start.materials, s.materials);
    // A static scene is its own snapshot, and writes no animation field.
    let still = s.at(1.0).unwrap();
    assert_eq!(still.at(5.0).unwrap(), still);
    assert!(!ron::to_string(&still).unwrap().contains("animation"));
}

fn err(text: &str) -> (usize, String) {
    match parse(text, Format::Ron, "a.ron").unwrap_err() {
        SceneError::Invalid {
            line,
            path,
            message,
            ..
        } => (line, format!("{path}: {message}")),
        e => panic!("{e}"),
    }
}

fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).expect("needle")]
        .matches('\n')
        .count()
        + 1
}

#[test]
fn bad_keys_are_located() {
    let t = MERGE.replace("(time: 2.0, value: (-0.5", "(time: 0.0, value: (-0.5");
    let (line, msg) = err(&t);
    assert_eq!(line, line_of(&t, "(time: 0.0, value: (-0.5"));
    assert!(
        msg.contains("keys[1].time") && msg.contains("after the previous key"),
        "{msg}"
    );
    let t = MERGE.replace("children[1].skeleton.center", "children[7].skeleton.center");
    let (line, msg) = err(&t);
    assert_eq!(line, line_of(&t, "children[7]"));
    assert!(
        msg.contains("no number or vector at `tree.children[7]"),
        "{msg}"
    );
    let t = MERGE.replace(
        "(time: 2.0, value: (0.5, 0.0, 0.0))",
        "(time: 2.0, value: 0.5)",
    );
    let (_, msg) = err(&t);
    assert!(
        msg.contains("expected a vector") && msg.contains("got a number"),
        "{msg}"
    );
    let t = MERGE.replace("duration: 4.0", "duration: -4.0");
    assert!(err(&t).1.contains("animation.duration"));
    let t = MERGE.replace("fps: 30.0", "fps: 0.0");
    assert!(err(&t).1.contains("animation.fps"));
    // A key value the scene cannot take: a negative radius.
    let t = MERGE.replace(
        "target: \"tree.children[1].skeleton.center\",\n                interpolation: Smooth,\n                keys: [",
        "target: \"tree.children[1].radius\",\n                interpolation: Smooth,\n                keys: [(time: 0.5, value: -1.0), ",
    );
    let t = t.replace("(time: 0.0, value: (2.2, 0.0, 0.0)),\n                    (time: 2.0, value: (0.5, 0.0, 0.0)),\n                    (time: 4.0, value: (2.2, 0.0, 0.0)),", "(time: 1.0, value: 1.0),");
    let (_, msg) = err(&t);
    assert!(
        msg.contains("keys[0].value") && msg.contains("radius"),
        "{msg}"
    );
}

#[test]
fn an_overshoot_into_a_bad_value_names_the_time() {
    let mut s = parse(MERGE, Format::Ron, "merge.ron").unwrap();
    let a = s.animation.as_mut().unwrap();
    // Smooth through 1, 0.01, 1, with 0.01 reached fast: the curve dips
    // below zero just after the dip key.
    a.tracks = vec![Track {
        target: "tree.children[0].radius".into(),
        interpolation: Interpolation::Smooth,
        keys: vec![
            Key {
                time: 0.0,
                value: KeyValue::Number(5.0),
            },
            Key {
                time: 0.1,
                value: KeyValue::Number(0.01),
            },
            Key {
                time: 4.0,
                value: KeyValue::Number(0.01),
            },
        ],
    }];
    // Times that are not times are refused, not a panic.
    assert!(s.at(f64::NAN).is_err());
    assert!(track(Interpolation::Linear, &[]).sample(1.0).is_none());
    assert!(track(Interpolation::Linear, &[(0.0, 1.0)])
        .sample(f64::NAN)
        .is_none());
    // Keys out of order, built in code: an error, not a panic.
    let mut unsorted = s.clone();
    unsorted.animation.as_mut().unwrap().tracks[0]
        .keys
        .reverse();
    for t in [0.05, 1.0, 3.0] {
        let _ = unsorted.at(t);
    }
    let dips = (0..400)
        .map(|i| f64::from(i) * 0.01)
        .find(|&t| s.at(t).is_err());
    let t = dips.expect("the smooth curve dips below zero");
    let e = s.at(t).unwrap_err();
    assert!(
        e.path.ends_with("radius") && e.message.contains("at t = "),
        "{e}"
    );
}

/// Any number or vector can be keyed: the camera, a light, a colour, a
/// transform part, a radius.
#[test]
fn camera_lights_colours_and_transforms_are_targets() {
    let text = r#"(
    camera: (position: (0.0, 0.0, 6.0), look_at: (0.0, 0.0, 0.0), fov: 40.0),
    lights: [Point(position: (5.0, 5.0, 5.0))],
    materials: { "red": (color: (0.9, 0.2, 0.1)) },
    iso: 0.5,
    tree: Blend(children: [
        Transform(transform: (translate: (1.0, 0.0, 0.0)), child: Primitive(skeleton: Point(center: (0.0, 0.0, 0.0)), potential: Wyvill, radius: 2.0, material: "red")),
    ]),
    animation: (fps: 10.0, tracks: [
        (target: "camera.position", keys: [(time: 0.0, value: (0.0, 0.0, 6.0)), (time: 1.0, value: (0.0, 0.0, 8.0))]),
        (target: "lights[0].position", keys: [(time: 0.0, value: (5.0, 5.0, 5.0)), (time: 1.0, value: (-5.0, 5.0, 5.0))]),
        (target: "materials.red.color", interpolation: Step, keys: [(time: 0.0, value: (0.9, 0.2, 0.1)), (time: 0.5, value: (0.1, 0.2, 0.9))]),
        (target: "tree.children[0].transform.translate", keys: [(time: 0.0, value: (1.0, 0.0, 0.0)), (time: 1.0, value: (3.0, 0.0, 0.0))]),
        (target: "tree.children[0].child.radius", keys: [(time: 0.0, value: 2.0), (time: 1.0, value: 1.0)]),
    ]),
)"#;
    let s = parse(text, Format::Ron, "a.ron").unwrap();
    // No duration or frame count: enough frames to reach the last key.
    assert_eq!(s.frame_count(), 11);
    let h = s.at(0.5).unwrap();
    assert_eq!(h.camera.position, DVec3::new(0.0, 0.0, 7.0));
    match &h.lights[0] {
        blobtree_trace::Light::Point { position, .. } => {
            assert_eq!(*position, DVec3::new(0.0, 5.0, 5.0))
        }
        l => panic!("{l:?}"),
    }
    assert_eq!(h.materials["red"].color, DVec3::new(0.1, 0.2, 0.9));
    assert_eq!(
        s.at(0.49).unwrap().materials["red"].color,
        DVec3::new(0.9, 0.2, 0.1)
    );
    let blobtree_field::Node::Blend { children } = &h.tree else {
        panic!()
    };
    let blobtree_field::Node::Transform { transform, child } = &children[0] else {
        panic!()
    };
    assert_eq!(transform.translate, DVec3::new(2.0, 0.0, 0.0));
    let blobtree_field::Node::Primitive(p) = child.as_ref() else {
        panic!()
    };
    assert_eq!(p.radius, 1.5);
}

/// A keyed scene whose tree was built in code a million levels deep is
/// refused by `Scene::at`, not a stack overflow in its serde pass.
#[test]
fn a_deep_tree_built_in_code_is_refused() {
    let mut s = parse(MERGE, Format::Ron, "merge.ron").unwrap();
    let mut node =
        blobtree_field::Node::Primitive(blobtree_field::Primitive::point(DVec3::ZERO, 1.0));
    for _ in 0..1_000_000 {
        node = blobtree_field::Node::Complement {
            child: Box::new(node),
        };
    }
    s.tree = node;
    let e = s.at(1.0).unwrap_err();
    assert!(e.message.contains("nesting deeper"), "{e}");
}

/// The snapshot's serde pass loses nothing: every data scene, given a track
/// that keys `iso` to its own value, comes back equal (every node, shape,
/// potential, warp and material type goes through it).
#[test]
fn every_data_scene_survives_the_snapshot() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes");
    let mut n = 0;
    for dir in [root.clone(), root.join("variants")] {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_none_or(|x| x != "ron") {
                continue;
            }
            let still = blobtree_scene::load(&p).unwrap();
            let mut keyed = still.clone();
            keyed.animation = Some(blobtree_scene::Animation {
                fps: 24.0,
                duration: Some(1.0),
                frames: None,
                tracks: vec![Track {
                    target: "iso".into(),
                    interpolation: Interpolation::Smooth,
                    keys: vec![Key {
                        time: 0.0,
                        value: KeyValue::Number(still.iso),
                    }],
                }],
            });
            // At t = 0: function leaves read the time, which a still
            // scene leaves at 0.
            assert_eq!(keyed.at(0.0).unwrap(), still, "{}", p.display());
            n += 1;
        }
    }
    assert!(n >= 19, "{n}");
}

/// A function leaf's `t` is the scene's time: a keyed scene at t has its
/// function leaves at t, and a parameter can be keyed by its path.
#[test]
fn function_leaves_read_the_time_and_keyed_parameters() {
    let text = r#"(
        camera: (position: (0, 0, 5), look_at: (0, 0, 0), fov: 40),
        iso: 0.5,
        tree: Transform(transform: (translate: (1, 0, 0)), child: Shape(shape: Function(
            expr: "sqrt(x*x + y*y + z*z) - r - 0.1 * t",
            params: {"r": 1.0},
            clip: (min: (-3, -3, -3), max: (3, 3, 3)),
        ))),
        animation: (fps: 10, duration: 2, tracks: [
            (target: "tree.child.shape.params.r", interpolation: Linear, keys: [(time: 0, value: 1), (time: 2, value: 2)]),
        ]),
    )"#;
    let scene = parse(text, Format::Ron, "f.ron").unwrap();
    let value = |t: f64| {
        let s = scene.at(t).unwrap();
        let field = blobtree_field::Field::compile(&s.blob_tree()).unwrap();
        // On the surface F = iso: the radius at time t is r(t) + 0.1 t.
        let r = 1.0 + 0.5 * t + 0.1 * t;
        field.value(DVec3::new(1.0 + r, 0.0, 0.0))
    };
    for t in [0.0, 0.5, 1.5] {
        assert!((value(t) - 0.5).abs() < 1e-12, "t = {t}: {}", value(t));
    }
}

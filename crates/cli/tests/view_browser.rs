//! `blobtree view` in a real browser: headless Chromium, driven over the
//! DevTools protocol, loads the page, drags to orbit, sees a save redraw
//! and a broken save's error, and its screenshot of the shaded view agrees
//! with `blobtree render` of the camera the page copies.

use blobtree_testing::browser::{decode, start_chromium, Cdp, Killed, Rgb};
use serde_json::json;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

const SCENE: &str = r#"(
    camera: (position: (0, 1.5, 7), look_at: (0, 0, 0), up: (0, 1, 0), fov: 50.0),
    lights: [Point(position: (5.0, 6.0, 8.0))],
    materials: {"warm": (color: (0.9, 0.45, 0.2), specular: 0.4, shininess: 40.0)},
    iso: 0.5,
    tree: Blend(children: [
        Primitive(skeleton: Point(center: (-0.9, 0, 0)), potential: Quartic, radius: 1.6, strength: 1.0, material: "warm"),
        Primitive(skeleton: Point(center: (0.9, 0.3, 0)), potential: Quartic, radius: 1.6, strength: 1.0),
    ]),
)"#;

const WIDTH: u32 = 640;
const HEIGHT: u32 = 480;

fn start_view(scene: &Path) -> (Killed, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_blobtree"))
        .args(["view", scene.to_str().unwrap(), "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap();
    let out = child.stdout.take().unwrap();
    let child = Killed(child);
    let mut out = BufReader::new(out);
    let mut line = String::new();
    out.read_line(&mut line).unwrap();
    // The rest is read as it comes: a closed pipe would end the server.
    std::thread::spawn(move || std::io::copy(&mut out, &mut std::io::sink()));
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .unwrap_or_else(|| panic!("a URL in `{line}`"))
        .to_string();
    (child, url)
}

fn render(dir: &Path, scene_text: &str, name: &str) -> Rgb {
    let scene = dir.join(format!("{name}.ron"));
    std::fs::write(&scene, scene_text).unwrap();
    let out = dir.join(format!("{name}.png"));
    let st = Command::new(env!("CARGO_BIN_EXE_blobtree"))
        .args([
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
        .args(["--size", &format!("{WIDTH}x{HEIGHT}"), "--samples", "16"])
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(st.success());
    decode(&std::fs::read(out).unwrap())
}

/// Checks that `shown` (the page's picture) is what `blobtree render` draws
/// from the camera line the page's "Copy camera" gives (mean ≤ 2/255).
fn like_render(cdp: &mut Cdp, dir: &Path, shown: &Rgb, name: &str) {
    let line = cdp.eval("ronCamera()");
    let own = SCENE
        .lines()
        .find(|l| l.trim_start().starts_with("camera:"))
        .unwrap();
    let reference = render(
        dir,
        &SCENE.replace(own.trim(), line.as_str().unwrap()),
        name,
    );
    let d = shown.mean_diff(&reference);
    println!("{name}: the page against blobtree render: {d:.4}/255");
    assert!(
        d <= 2.0,
        "{name}: the page differs from `blobtree render` by {d:.3}/255 on average"
    );
}

#[test]
fn the_page_in_headless_chromium() {
    if !blobtree_testing::browser::available() {
        return;
    }
    let dir: PathBuf =
        std::env::temp_dir().join(format!("blobtree-view-browser-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("two.ron");
    std::fs::write(&scene, SCENE).unwrap();
    let (_view, url) = start_view(&scene);
    let (_chromium, mut cdp) = start_chromium(&dir, WIDTH + 200, HEIGHT + 200);
    let shots = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    // The picture area is exactly WIDTH x HEIGHT: the page's bars are
    // measured and the window sized around them.
    cdp.call(
        "Emulation.setDeviceMetricsOverride",
        json!({"width": WIDTH + 200, "height": HEIGHT + 200, "deviceScaleFactor": 1, "mobile": false}),
    );
    cdp.call("Page.navigate", json!({"url": url}));
    cdp.wait_for(
        "!!(window.viewState && window.viewState.shown)",
        "a first picture",
    );
    // The bars around the picture are measured and the window sized so
    // that the picture is WIDTH x HEIGHT (the header wraps with the width).
    let (mut ww, mut wh) = (i64::from(WIDTH + 200), i64::from(HEIGHT + 200));
    for _ in 0..5 {
        let stage = cdp.eval("(() => { const r = document.getElementById('stage').getBoundingClientRect(); return [r.width, r.height]; })()");
        let (sw, sh) = (
            stage[0].as_f64().unwrap() as i64,
            stage[1].as_f64().unwrap() as i64,
        );
        if (sw, sh) == (i64::from(WIDTH), i64::from(HEIGHT)) {
            break;
        }
        ww += i64::from(WIDTH) - sw;
        wh += i64::from(HEIGHT) - sh;
        cdp.call(
            "Emulation.setDeviceMetricsOverride",
            json!({"width": ww, "height": wh, "deviceScaleFactor": 1, "mobile": false}),
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    let done = "window.viewState.done && window.viewState.shown.samples === 16";
    cdp.wait_for(
        &format!("{done} && window.viewState.shown.width === {WIDTH} && window.viewState.shown.height === {HEIGHT}"),
        "the 16-sample pass at the window's size",
    );
    let rect = cdp.eval("(() => { const r = document.getElementById('picture').getBoundingClientRect(); return [r.x, r.y, r.width, r.height]; })()");
    let r: Vec<usize> = rect
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap() as usize)
        .collect();
    assert_eq!((r[2], r[3]), (WIDTH as usize, HEIGHT as usize), "{rect}");
    let crop = |img: &Rgb| img.crop(r[0], r[1], r[2], r[3]);
    let first = crop(&cdp.screenshot(&shots.join("view-first.png")));
    assert!(
        first.colours() > 100,
        "a blank picture: {} colours",
        first.colours()
    );

    // The shaded view is what `blobtree render` draws from the camera the
    // page copies.
    like_render(&mut cdp, &dir, &first, "first");
    assert!(
        cdp.eval("ronCamera()")
            .as_str()
            .unwrap()
            .starts_with("camera: (position: ("),
        "the copied camera line"
    );

    // Left drag orbits: the picture changes and is not blank.
    let runs = cdp.eval("window.viewState.runs").as_u64().unwrap();
    let (cx, cy) = ((r[0] + r[2] / 2) as f64, (r[1] + r[3] / 2) as f64);
    cdp.mouse("mouseMoved", cx, cy, 0);
    cdp.mouse("mousePressed", cx, cy, 1);
    for k in 1..=12 {
        cdp.mouse("mouseMoved", cx + 12.0 * k as f64, cy + 3.0 * k as f64, 1);
        std::thread::sleep(Duration::from_millis(15));
    }
    cdp.mouse("mouseReleased", cx + 144.0, cy + 36.0, 0);
    cdp.wait_for(
        &format!("window.viewState.runs > {runs} && {done}"),
        "the orbited picture",
    );
    let orbited = crop(&cdp.screenshot(&shots.join("view-orbited.png")));
    assert!(orbited.colours() > 100, "blank after orbiting");
    let moved = orbited.mean_diff(&first);
    assert!(
        moved > 3.0,
        "orbiting changed the picture by only {moved:.2}/255"
    );
    // Still the renderer's picture, from the new camera.
    like_render(&mut cdp, &dir, &orbited, "orbited");

    // The wheel zooms, a right drag pans, and Home goes back to the
    // scene's camera: the first picture again.
    let runs = cdp.eval("window.viewState.runs").as_u64().unwrap();
    cdp.call(
        "Input.dispatchMouseEvent",
        json!({"type": "mouseWheel", "x": cx, "y": cy, "deltaX": 0, "deltaY": -400}),
    );
    cdp.wait_for(
        &format!("window.viewState.runs > {runs} && {done}"),
        "the zoomed picture",
    );
    let zoomed = crop(&cdp.screenshot(&shots.join("view-zoomed.png")));
    assert!(zoomed.mean_diff(&orbited) > 3.0, "the wheel did not zoom");
    let runs = cdp.eval("window.viewState.runs").as_u64().unwrap();
    let right = |kind: &str, x: f64, buttons: u32| json!({"type": kind, "x": x, "y": cy, "button": "right", "buttons": buttons, "clickCount": 1});
    cdp.call("Input.dispatchMouseEvent", right("mousePressed", cx, 2));
    for k in 1..=8 {
        cdp.call(
            "Input.dispatchMouseEvent",
            right("mouseMoved", cx + 10.0 * f64::from(k), 2),
        );
    }
    cdp.call(
        "Input.dispatchMouseEvent",
        right("mouseReleased", cx + 80.0, 0),
    );
    cdp.wait_for(
        &format!("window.viewState.runs > {runs} && {done}"),
        "the panned picture",
    );
    let panned = crop(&cdp.screenshot(&shots.join("view-panned.png")));
    assert!(
        panned.mean_diff(&zoomed) > 3.0,
        "the right drag did not pan"
    );
    let runs = cdp.eval("window.viewState.runs").as_u64().unwrap();
    for kind in ["keyDown", "keyUp"] {
        cdp.call(
            "Input.dispatchKeyEvent",
            json!({"type": kind, "key": "Home", "code": "Home", "windowsVirtualKeyCode": 36}),
        );
    }
    cdp.wait_for(
        &format!("window.viewState.runs > {runs} && {done}"),
        "the reset camera",
    );
    let reset = crop(&cdp.screenshot(&shots.join("view-reset.png")));
    let back = reset.mean_diff(&first);
    assert!(
        back < 0.5,
        "Home did not give the scene's camera back: {back:.3}/255 off"
    );

    // A save draws again.
    std::fs::write(&scene, SCENE.replace("(0.9, 0.3, 0)", "(1.3, 0.9, 0)")).unwrap();
    cdp.wait_for(
        &format!("window.viewState.shown.generation === 2 && {done}"),
        "the edited scene",
    );
    let edited = crop(&cdp.screenshot(&shots.join("view-edited.png")));
    assert!(edited.mean_diff(&reset) > 1.0, "the edit does not show");

    // A broken save shows its error, located, over the last good picture.
    std::fs::write(&scene, SCENE.replace("iso: 0.5,", "iso: 0.5")).unwrap();
    cdp.wait_for("!!window.viewState.error", "the error");
    let shown = cdp.eval("document.getElementById('error').hidden ? '' : document.getElementById('error').textContent");
    assert!(shown.as_str().unwrap().contains("two.ron:"), "{shown}");
    let broken = crop(&cdp.screenshot(&shots.join("view-error.png")));
    // The error lies over the picture's top; below it, the last good picture.
    let low = |i: &Rgb| i.crop(0, i.height / 2, i.width, i.height / 2);
    assert!(
        low(&broken).mean_diff(&low(&edited)) < 0.5,
        "the last good picture stays"
    );
    std::fs::write(&scene, SCENE).unwrap();
    cdp.wait_for(
        "window.viewState.error === null && document.getElementById('error').hidden",
        "the error to clear",
    );

    // Keys make a timeline: Play steps through the frames, Pause stops.
    let keyed = SCENE.replace(
        "\n)",
        r#"
    animation: (fps: 4.0, frames: 4, tracks: [
        (target: "tree.children[1].skeleton.center", keys: [
            (time: 0.0, value: (0.9, 0.3, 0)), (time: 0.75, value: (1.5, 1.4, 0)),
        ]),
    ]),
)"#,
    );
    std::fs::write(&scene, keyed).unwrap();
    cdp.wait_for(
        "!document.getElementById('timeline').hidden",
        "the timeline",
    );
    cdp.eval("document.getElementById('play').click()");
    cdp.wait_for(
        "window.viewState.shown.frame >= 2 && window.viewState.shown.pass === 1",
        "frame 2 playing",
    );
    cdp.eval("document.getElementById('play').click()");
    let paused = cdp.eval("document.getElementById('play').textContent");
    assert_eq!(
        paused,
        json!("Play"),
        "the button says Play again once paused"
    );
    let label = cdp.eval("document.getElementById('timelabel').textContent");
    assert!(label.as_str().unwrap().starts_with("frame "), "{label}");
}

/// The README's pictures of the page, written to docs/: run by hand with
/// `cargo test --release -p blobtree-cli --test view_browser -- --ignored`.
#[test]
#[ignore = "writes docs/view_*.png; run by hand after changing the page"]
fn docs_screenshots() {
    assert!(blobtree_testing::browser::available(), "chromium is needed");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = std::env::temp_dir().join(format!("blobtree-view-docs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("shapes.ron");
    let text = std::fs::read_to_string(root.join("data/scenes/shapes.ron")).unwrap();
    std::fs::write(&scene, &text).unwrap();
    let (_view, url) = start_view(&scene);
    let (_chromium, mut cdp) = start_chromium(&dir, 1100, 720);
    cdp.call(
        "Emulation.setDeviceMetricsOverride",
        json!({"width": 1100, "height": 720, "deviceScaleFactor": 1, "mobile": false}),
    );
    // The shaded view at its 4-sample pass (the 16-sample one takes long
    // for these superquadrics), the others at full size.
    for (view, pass) in [("shaded", 2), ("deviation", 1), ("slice", 1), ("mesh", 1)] {
        cdp.call(
            "Page.navigate",
            json!({"url": format!("{url}&view={view}")}),
        );
        cdp.wait_for(
            &format!("!!(window.viewState && window.viewState.shown && window.viewState.shown.pass === {pass} && window.viewState.shown.view === '{view}')"),
            view,
        );
        cdp.screenshot(&root.join(format!("docs/view_{view}.png")));
    }
    cdp.call("Page.navigate", json!({"url": url}));
    cdp.wait_for(
        "!!(window.viewState && window.viewState.done)",
        "shaded again",
    );
    std::fs::write(&scene, text.replacen("radius: ", "radius: -", 1)).unwrap();
    cdp.wait_for("!!window.viewState.error", "the error");
    cdp.screenshot(&root.join("docs/view_error.png"));
}

//! `blobtree view` in a real browser: headless Chromium, driven over the
//! DevTools protocol, loads the page, drags to orbit, sees a save redraw
//! and a broken save's error, and its screenshot of the shaded view agrees
//! with `blobtree render` of the camera the page copies.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use tungstenite::{stream::MaybeTlsStream, Message, WebSocket};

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

/// A process killed when the test ends, however it ends.
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A DevTools protocol session with one page.
struct Cdp {
    ws: WebSocket<MaybeTlsStream<TcpStream>>,
    next: u64,
    session: String,
}

impl Cdp {
    fn connect(url: &str) -> Cdp {
        let (ws, _) = tungstenite::connect(url).expect("the DevTools socket");
        let mut c = Cdp {
            ws,
            next: 0,
            session: String::new(),
        };
        let targets = c.call("Target.getTargets", json!({}));
        let page = targets["targetInfos"]
            .as_array()
            .unwrap()
            .iter()
            .find(|t| t["type"] == "page")
            .expect("a page target")["targetId"]
            .clone();
        let attached = c.call(
            "Target.attachToTarget",
            json!({"targetId": page, "flatten": true}),
        );
        c.session = attached["sessionId"].as_str().unwrap().to_string();
        c
    }

    fn call(&mut self, method: &str, params: Value) -> Value {
        self.next += 1;
        let mut msg = json!({"id": self.next, "method": method, "params": params});
        if !self.session.is_empty() {
            msg["sessionId"] = json!(self.session);
        }
        self.ws.send(Message::text(msg.to_string())).unwrap();
        loop {
            let Message::Text(t) = self.ws.read().expect("a DevTools reply") else {
                continue;
            };
            let v: Value = serde_json::from_str(&t).unwrap();
            if v["id"] == self.next {
                assert!(v["error"].is_null(), "{method}: {}", v["error"]);
                return v["result"].clone();
            }
        }
    }

    fn eval(&mut self, expr: &str) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": expr, "returnByValue": true, "awaitPromise": true}),
        );
        assert!(
            r["exceptionDetails"].is_null(),
            "{expr}: {}",
            r["exceptionDetails"]
        );
        r["result"]["value"].clone()
    }

    /// Waits until `expr` is true in the page.
    fn wait_for(&mut self, expr: &str, what: &str) {
        let start = Instant::now();
        while self.eval(expr) != json!(true) {
            assert!(
                start.elapsed() < Duration::from_secs(20),
                "{what}: not within 60 s; the page: {}",
                self.eval("JSON.stringify([location.href, document.readyState, window.viewState || null, document.getElementById('status') && document.getElementById('status').textContent])")
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn mouse(&mut self, kind: &str, x: f64, y: f64, buttons: u32) {
        self.call(
            "Input.dispatchMouseEvent",
            json!({"type": kind, "x": x, "y": y, "button": "left", "buttons": buttons, "clickCount": 1}),
        );
    }

    /// The page as RGB pixels (the screenshot's size).
    fn screenshot(&mut self, save: &Path) -> Rgb {
        let r = self.call("Page.captureScreenshot", json!({"format": "png"}));
        let bytes = base64::decode(r["data"].as_str().unwrap()).unwrap();
        std::fs::write(save, &bytes).unwrap();
        decode(&bytes)
    }
}

/// An RGB image.
struct Rgb {
    width: usize,
    height: usize,
    px: Vec<[u8; 3]>,
}

fn decode(bytes: &[u8]) -> Rgb {
    let mut d = png::Decoder::new(std::io::Cursor::new(bytes.to_vec()));
    d.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut r = d.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let px = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|c| [c[0], c[1 % channels], c[2 % channels]])
        .collect();
    Rgb {
        width: info.width as usize,
        height: info.height as usize,
        px,
    }
}

impl Rgb {
    /// The part at (x, y), `w` by `h`.
    fn crop(&self, x: usize, y: usize, w: usize, h: usize) -> Rgb {
        let px = (y..y + h)
            .flat_map(|j| (x..x + w).map(move |i| (i, j)))
            .map(|(i, j)| self.px[j * self.width + i])
            .collect();
        Rgb {
            width: w,
            height: h,
            px,
        }
    }

    /// Mean absolute difference per channel, in 0..255.
    fn mean_diff(&self, other: &Rgb) -> f64 {
        assert_eq!((self.width, self.height), (other.width, other.height));
        let sum: u64 = self
            .px
            .iter()
            .zip(&other.px)
            .map(|(a, b)| (0..3).map(|k| u64::from(a[k].abs_diff(b[k]))).sum::<u64>())
            .sum();
        sum as f64 / (3 * self.px.len()) as f64
    }

    /// Distinct colours: a blank picture has one or two.
    fn colours(&self) -> usize {
        let mut c: Vec<[u8; 3]> = self.px.clone();
        c.sort_unstable();
        c.dedup();
        c.len()
    }
}

fn start_chromium(dir: &Path) -> (Killed, Cdp) {
    let profile = dir.join("profile");
    let child = Command::new("chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--hide-scrollbars",
            "--force-device-scale-factor=1",
            "--force-color-profile=srgb",
            "--remote-debugging-port=0",
            &format!("--window-size={},{}", WIDTH + 200, HEIGHT + 200),
            &format!("--user-data-dir={}", profile.display()),
            "about:blank",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromium starts");
    let child = Killed(child);
    // Chromium writes its DevTools port and path to this file once it listens.
    let port_file = profile.join("DevToolsActivePort");
    let start = Instant::now();
    let text = loop {
        if let Ok(t) = std::fs::read_to_string(&port_file) {
            if t.lines().count() >= 2 {
                break t;
            }
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "chromium did not start"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut lines = text.lines();
    let (port, path) = (lines.next().unwrap(), lines.next().unwrap());
    let cdp = Cdp::connect(&format!("ws://127.0.0.1:{port}{path}"));
    (child, cdp)
}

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
        .status()
        .unwrap();
    assert!(st.success());
    decode(&std::fs::read(out).unwrap())
}

#[test]
fn the_page_in_headless_chromium() {
    if !blobtree_testing::tools::program("chromium", "chromium") {
        return;
    }
    let dir: PathBuf =
        std::env::temp_dir().join(format!("blobtree-view-browser-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("two.ron");
    std::fs::write(&scene, SCENE).unwrap();
    let (_view, url) = start_view(&scene);
    let (_chromium, mut cdp) = start_chromium(&dir);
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
    let camera = cdp.eval("ronCamera()");
    let line = camera.as_str().unwrap();
    assert!(line.starts_with("camera: (position: ("), "{line}");
    let own = SCENE
        .lines()
        .find(|l| l.trim_start().starts_with("camera:"))
        .unwrap();
    let reference = render(&dir, &SCENE.replace(own.trim(), line), "first");
    let d = first.mean_diff(&reference);
    assert!(
        d <= 2.0,
        "the page differs from `blobtree render` by {d:.3}/255 on average"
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
    let line = cdp.eval("ronCamera()");
    let reference = render(
        &dir,
        &SCENE.replace(own.trim(), line.as_str().unwrap()),
        "orbited",
    );
    let d = orbited.mean_diff(&reference);
    assert!(
        d <= 2.0,
        "after orbiting the page differs from `blobtree render` by {d:.3}/255"
    );

    // A save draws again.
    std::fs::write(&scene, SCENE.replace("(0.9, 0.3, 0)", "(1.3, 0.9, 0)")).unwrap();
    cdp.wait_for(
        &format!("window.viewState.shown.generation === 2 && {done}"),
        "the edited scene",
    );
    let edited = crop(&cdp.screenshot(&shots.join("view-edited.png")));
    assert!(edited.mean_diff(&orbited) > 1.0, "the edit does not show");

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
}

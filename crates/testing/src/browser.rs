//! Headless Chromium driven over the DevTools protocol (a WebSocket,
//! through tungstenite): what the live preview's browser test and its
//! screenshots for the docs use. The program is Debian's `chromium`; a
//! caller asks [`available`] first, which skips with one line where it is
//! missing, or fails under `BLOBTREE_REQUIRE_TOOLS=1` ([`crate::tools`]).

use serde_json::{json, Value};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use tungstenite::{stream::MaybeTlsStream, Message, WebSocket};

/// Whether Chromium is here: false prints the skip line; under
/// `BLOBTREE_REQUIRE_TOOLS=1` a missing Chromium fails the test instead.
pub fn available() -> bool {
    crate::tools::program("chromium", "chromium")
}

/// A process killed when the test ends, however it ends.
pub struct Killed(pub Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A DevTools protocol session with one page.
pub struct Cdp {
    ws: WebSocket<MaybeTlsStream<TcpStream>>,
    next: u64,
    session: String,
}

impl Cdp {
    pub fn connect(url: &str) -> Cdp {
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

    pub fn call(&mut self, method: &str, params: Value) -> Value {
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

    pub fn eval(&mut self, expr: &str) -> Value {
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
    pub fn wait_for(&mut self, expr: &str, what: &str) {
        let start = Instant::now();
        while self.eval(expr) != json!(true) {
            assert!(
                start.elapsed() < Duration::from_secs(90),
                "{what}: not within 90 s; the page: {}",
                self.eval("JSON.stringify([location.href, document.readyState, window.viewState || null, document.getElementById('status') && document.getElementById('status').textContent])")
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    pub fn mouse(&mut self, kind: &str, x: f64, y: f64, buttons: u32) {
        self.call(
            "Input.dispatchMouseEvent",
            json!({"type": kind, "x": x, "y": y, "button": "left", "buttons": buttons, "clickCount": 1}),
        );
    }

    /// The page as RGB pixels (the screenshot's size).
    pub fn screenshot(&mut self, save: &Path) -> Rgb {
        let r = self.call("Page.captureScreenshot", json!({"format": "png"}));
        let bytes = base64::decode(r["data"].as_str().unwrap()).unwrap();
        std::fs::write(save, &bytes).unwrap();
        decode(&bytes)
    }
}

/// An RGB image.
pub struct Rgb {
    pub width: usize,
    pub height: usize,
    pub px: Vec<[u8; 3]>,
}

pub fn decode(bytes: &[u8]) -> Rgb {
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
    pub fn crop(&self, x: usize, y: usize, w: usize, h: usize) -> Rgb {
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
    pub fn mean_diff(&self, other: &Rgb) -> f64 {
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
    pub fn colours(&self) -> usize {
        let mut c: Vec<[u8; 3]> = self.px.clone();
        c.sort_unstable();
        c.dedup();
        c.len()
    }
}

/// Starts headless Chromium with its profile in `dir`, its window
/// `width` x `height`, one device pixel per CSS pixel and sRGB output, and
/// connects to its page.
pub fn start_chromium(dir: &Path, width: u32, height: u32) -> (Killed, Cdp) {
    let profile = dir.join("profile");
    let child = Command::new("chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            // Containers often have a small /dev/shm.
            "--disable-dev-shm-usage",
            "--no-first-run",
            "--hide-scrollbars",
            "--force-device-scale-factor=1",
            "--force-color-profile=srgb",
            "--remote-debugging-port=0",
            &format!("--window-size={width},{height}"),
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

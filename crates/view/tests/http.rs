//! The preview's HTTP side, through a socket as a browser talks to it: the
//! page, pictures, the event stream on edits (in each editor's way of
//! saving), located errors, and the refusals that keep other web pages
//! out.

use blobtree_view::{Preview, ViewOptions};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const SCENE: &str = r#"(
    camera: (position: (0, 1, 7), look_at: (0, 0, 0), up: (0, 1, 0), fov: 50.0),
    iso: 0.5,
    tree: Blend(children: [
        Primitive(skeleton: Point(center: (-0.8, 0, 0)), potential: Quartic, radius: 1.6, strength: 1.0),
        Primitive(skeleton: Point(center: (0.8, 0, 0)), potential: Quartic, radius: 1.6, strength: 1.0),
    ]),
)"#;

struct Fixture {
    dir: PathBuf,
    scene: PathBuf,
    preview: Preview,
    token: String,
}

fn fixture(name: &str, file: &str, text: &str) -> Fixture {
    fixture_with(name, file, text, &[])
}

/// A scene file (and `others` beside it) in a folder of its own, previewed.
fn fixture_with(name: &str, file: &str, text: &str, others: &[(&str, &str)]) -> Fixture {
    let dir = std::env::temp_dir().join(format!("blobtree-view-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join(file);
    std::fs::write(&scene, text).unwrap();
    for (n, t) in others {
        std::fs::write(dir.join(n), t).unwrap();
    }
    let preview = Preview::start(ViewOptions {
        scene: Some(scene.clone()),
        port: 0,
        ..ViewOptions::default()
    })
    .unwrap();
    let token = preview.url().split("token=").nth(1).unwrap().to_string();
    Fixture {
        dir,
        scene,
        preview,
        token,
    }
}

/// One way of saving a file: its path and new text.
type Save = fn(&Path, &str);

struct Reply {
    status: u16,
    headers: String,
    body: Vec<u8>,
}

impl Reply {
    fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }
    fn header(&self, name: &str) -> Option<String> {
        self.headers.lines().find_map(|l| {
            let (k, v) = l.split_once(':')?;
            k.eq_ignore_ascii_case(name).then(|| v.trim().to_string())
        })
    }
}

impl Fixture {
    fn host(&self) -> String {
        format!("127.0.0.1:{}", self.preview.port())
    }

    /// One request, sent byte for byte as given (no path clean-up).
    fn raw(&self, method: &str, target: &str, extra: &str) -> Reply {
        let mut s = TcpStream::connect(self.host()).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
        let host = if extra.contains("Host:") {
            String::new()
        } else {
            format!("Host: {}\r\n", self.host())
        };
        write!(s, "{method} {target} HTTP/1.1\r\n{host}{extra}Connection: close\r\nContent-Length: 0\r\n\r\n").unwrap();
        let mut all = Vec::new();
        s.read_to_end(&mut all).unwrap();
        let split = all
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .expect("a response head");
        let headers = String::from_utf8_lossy(&all[..split]).into_owned();
        let status = headers.split(' ').nth(1).unwrap().parse().unwrap();
        let mut body = all[split + 4..].to_vec();
        if headers
            .to_ascii_lowercase()
            .contains("transfer-encoding: chunked")
        {
            body = unchunk(&body);
        }
        Reply {
            status,
            headers,
            body,
        }
    }

    fn get(&self, path_and_query: &str) -> Reply {
        let sep = if path_and_query.contains('?') {
            '&'
        } else {
            '?'
        };
        self.raw(
            "GET",
            &format!("{path_and_query}{sep}token={}", self.token),
            "",
        )
    }

    /// The event stream, and its first event's data.
    fn events(&self) -> (BufReader<TcpStream>, String) {
        let mut s = TcpStream::connect(self.host()).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
        write!(
            s,
            "GET /api/events?token={} HTTP/1.1\r\nHost: {}\r\n\r\n",
            self.token,
            self.host()
        )
        .unwrap();
        let mut r = BufReader::new(s);
        let mut line = String::new();
        r.read_line(&mut line).unwrap();
        assert!(line.starts_with("HTTP/1.1 200"), "{line}");
        let first = next_event(&mut r);
        (r, first)
    }
}

impl Drop for Fixture {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn unchunk(mut b: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let end = b.windows(2).position(|w| w == b"\r\n").unwrap();
        let n = usize::from_str_radix(std::str::from_utf8(&b[..end]).unwrap().trim(), 16).unwrap();
        if n == 0 {
            return out;
        }
        out.extend_from_slice(&b[end + 2..end + 2 + n]);
        b = &b[end + 4 + n..];
    }
}

/// The data of the next `scene` event (comments are skipped).
fn next_event(r: &mut BufReader<TcpStream>) -> String {
    let mut line = String::new();
    loop {
        line.clear();
        r.read_line(&mut line).expect("an event within the timeout");
        assert!(!line.is_empty(), "the stream ended");
        if let Some(d) = line.strip_prefix("data: ") {
            let data = d.trim().to_string();
            // The blank line that ends the event.
            line.clear();
            r.read_line(&mut line).unwrap();
            assert_eq!(line, "\n");
            return data;
        }
    }
}

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s).unwrap()
}

fn png_size(b: &[u8]) -> (u32, u32) {
    let d = png::Decoder::new(std::io::Cursor::new(b.to_vec()));
    let r = d.read_info().unwrap();
    (r.info().width, r.info().height)
}

fn frame_query(extra: &str) -> String {
    format!("/api/frame?page=test&w=160&h=120{extra}")
}

#[test]
fn page_picture_and_refusals() {
    let f = fixture("basics", "two.ron", SCENE);
    let page = f.get("/");
    assert_eq!(page.status, 200);
    assert!(page.text().contains("<title>blobtree view</title>"));
    assert!(page
        .header("Content-Security-Policy")
        .unwrap()
        .contains("default-src 'none'"));
    // The page's script names no other site: nothing is fetched from a CDN.
    assert!(!page.text().contains("https://") && !page.text().contains("src=\"http"));

    let coarse = f.get(&frame_query("&scale=8"));
    assert_eq!(coarse.status, 200, "{}", coarse.text());
    assert_eq!(coarse.header("Content-Type").unwrap(), "image/png");
    assert_eq!(png_size(&coarse.body), (20, 15));
    let full = f.get(&frame_query(""));
    assert_eq!(png_size(&full.body), (160, 120));
    for view in blobtree_view::VIEWS {
        let r = f.get(&frame_query(&format!("&view={view}&res=24")));
        assert_eq!(r.status, 200, "{view}: {}", r.text());
        assert_eq!(png_size(&r.body), (160, 120), "{view}");
    }
    let dev = f.get(&frame_query("&view=deviation&res=24"));
    assert!(
        dev.header("X-Note").unwrap().starts_with("deviation: max"),
        "{}",
        dev.headers
    );

    // No token, a wrong one, a foreign Host.
    assert_eq!(f.raw("GET", "/", "").status, 403);
    assert_eq!(f.raw("GET", &frame_query(""), "").status, 403);
    assert_eq!(
        f.raw("GET", &format!("/?token={}x", f.token), "").status,
        403
    );
    let rebound = f.raw(
        "GET",
        &format!("/?token={}", f.token),
        "Host: attacker.example:80\r\n",
    );
    assert_eq!(rebound.status, 403, "DNS rebinding: {}", rebound.text());
    // Paths never reach the file system.
    for t in [
        "/../../etc/passwd",
        "/%2e%2e/%2e%2e/etc/passwd",
        "/api/..%2f..%2fetc/passwd",
        "//etc/passwd",
        "/..\\..\\etc\\passwd",
    ] {
        let r = f.raw("GET", &format!("{t}?token={}", f.token), "");
        assert_eq!(r.status, 400, "{t}: {}", r.text());
        assert!(!r.text().contains("root:"), "{t}");
    }
    for t in ["/etc/passwd", "/two.ron", "/api/../two.ron"] {
        let r = f.get(t);
        assert!(r.status == 404 || r.status == 400, "{t}: {}", r.status);
        assert!(!r.text().contains("Blend"), "{t} served the scene file");
    }
    let absolute = f.raw(
        "GET",
        &format!("http://{}/etc/passwd?token={}", f.host(), f.token),
        "",
    );
    assert!(
        absolute.status >= 400,
        "absolute-form target: {}",
        absolute.status
    );
    // Parameters: each with its own 400.
    let huge = f.get("/api/frame?page=test&w=8193&h=10");
    assert_eq!(huge.status, 400);
    assert!(huge.text().contains("8192"), "{}", huge.text());
    for (q, says) in [
        ("&samples=257", "256"),
        ("&cam=NaN,0,7,0,0,0,0,1,0,50", "finite"),
        ("&cam=0,0,7,0,0,0,0,1,0,inf", "finite"),
        ("&cam=0,0,0,0,0,0,0,1,0,50", "look_at"),
        ("&view=x-ray", "expected one of"),
        ("&w=801", "twice"),
    ] {
        let r = f.get(&frame_query(q));
        assert_eq!(r.status, 400, "{q}: {}", r.text());
        assert!(r.text().contains(says), "{q}: {}", r.text());
    }
    let r = f.get("/api/frame?w=10&h=10&page=../x");
    assert_eq!(r.status, 400);
    // Saving takes POST, from our own page.
    assert_eq!(f.get("/api/save-png?w=32&h=24").status, 405);
    let foreign = f.raw(
        "POST",
        &format!("/api/save-png?w=32&h=24&token={}", f.token),
        "Origin: https://attacker.example\r\n",
    );
    assert_eq!(foreign.status, 403, "{}", foreign.text());
    assert!(!f.dir.join("two-view.png").exists());
}

#[test]
fn edits_redraw_and_errors_are_located() {
    let f = fixture("edits", "two.ron", SCENE);
    let (mut events, first) = f.events();
    let first = json(&first);
    assert_eq!(first["scene"]["generation"], 1);
    assert!(first["error"].is_null());
    let before = f.get(&frame_query("")).body;

    // Each editor's way of saving gives one new scene.
    let styles: [(&str, Save); 4] = [
        ("in place (nano, VS Code's default)", |p, t| {
            std::fs::write(p, t).unwrap()
        }),
        (
            "new file renamed over it (vim's writebackup, atomic savers)",
            |p, t| {
                let tmp = p.with_extension("ron.tmp~");
                std::fs::write(&tmp, t).unwrap();
                std::fs::rename(&tmp, p).unwrap();
            },
        ),
        ("removed and created (vim's backupcopy=no)", |p, t| {
            std::fs::remove_file(p).unwrap();
            std::fs::write(p, t).unwrap();
        }),
        ("moved to a backup, then written (Emacs)", |p, t| {
            std::fs::rename(p, p.with_extension("ron~")).unwrap();
            std::fs::write(p, t).unwrap();
        }),
    ];
    let mut generation = 1;
    for (i, (style, save)) in styles.iter().enumerate() {
        let x = 0.8 + 0.15 * (i + 1) as f64;
        save(
            &f.scene,
            &SCENE.replace("(0.8, 0, 0)", &format!("({x}, 0, 0)")),
        );
        let e = json(&next_event(&mut events));
        assert!(e["error"].is_null(), "{style}: {e}");
        generation += 1;
        assert_eq!(
            e["scene"]["generation"], generation,
            "{style}: one event per save"
        );
    }
    let after = f.get(&frame_query(""));
    assert_eq!(
        after.header("X-Generation").unwrap(),
        generation.to_string()
    );
    assert_ne!(after.body, before, "the moved blob shows");

    // A broken edit: the located error, and the last good picture stays.
    std::fs::write(&f.scene, SCENE.replace("radius: 1.6,", "radius: 1.6 oops")).unwrap();
    let e = json(&next_event(&mut events));
    let msg = e["error"].as_str().expect("an error");
    assert!(msg.contains(&format!("{}:5:", f.scene.display())), "{msg}");
    assert_eq!(e["scene"]["generation"], generation, "the good scene stays");
    let kept = f.get(&frame_query(""));
    assert_eq!(kept.status, 200);
    assert_eq!(kept.body, after.body, "the last good picture");
    // A bad value is located too.
    std::fs::write(&f.scene, SCENE.replace("radius: 1.6,", "radius: -1.6,")).unwrap();
    let e = json(&next_event(&mut events));
    assert!(e["error"].as_str().unwrap().contains("radius"), "{e}");
    // Fixing it clears the error.
    std::fs::write(&f.scene, SCENE).unwrap();
    let e = json(&next_event(&mut events));
    assert!(e["error"].is_null(), "{e}");
    assert_eq!(e["scene"]["generation"], generation + 1);
    assert_eq!(f.get(&frame_query("")).body, before);
    // Nothing changed: no event (the preview's own reads are not saves).
    let stream = events.get_ref();
    stream
        .set_read_timeout(Some(Duration::from_millis(300)))
        .unwrap();
    let mut line = String::new();
    assert!(
        events.read_line(&mut line).is_err(),
        "an event without a save: {line}"
    );
}

#[test]
fn pov_includes_are_watched() {
    let pov = "#include \"part.inc\"\ncamera { location <0, 1, -6> look_at 0 }\nlight_source { <5, 5, -5> color rgb 1 }\nobject { Part pigment { rgb <1, 0.5, 0.2> } }\n";
    let f = fixture_with(
        "inc",
        "scene.pov",
        pov,
        &[("part.inc", "#declare Part = sphere { 0, 1 }\n")],
    );
    let (mut events, e) = f.events();
    let e = json(&e);
    assert!(e["error"].is_null(), "{e}");
    let files = e["files"].to_string();
    assert!(files.contains("part.inc"), "{files}");
    let g = e["scene"]["generation"].as_u64().unwrap();
    std::fs::write(
        f.dir.join("part.inc"),
        "#declare Part = sphere { 0, 1.5 }\n",
    )
    .unwrap();
    let e = json(&next_event(&mut events));
    assert_eq!(e["scene"]["generation"].as_u64().unwrap(), g + 1, "{e}");
    // An error inside the include names the include's file and line.
    std::fs::write(f.dir.join("part.inc"), "#declare Part = sphere { 0, }\n").unwrap();
    let e = json(&next_event(&mut events));
    let msg = e["error"].as_str().unwrap();
    assert!(msg.contains("part.inc:1:"), "{msg}");
}

#[test]
fn one_render_per_page_and_the_server_stays_up() {
    let f = fixture("pages", "two.ron", SCENE);
    // A slow picture, replaced by the same page's next request.
    let slow = format!(
        "/api/frame?page=p1&w=2400&h=1800&samples=64&token={}",
        f.token
    );
    let start = Instant::now();
    let handle = {
        let host = f.host();
        std::thread::spawn(move || {
            let mut s = TcpStream::connect(host.clone()).unwrap();
            write!(
                s,
                "GET {slow} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n"
            )
            .unwrap();
            let mut out = String::new();
            let _ = s.read_to_string(&mut out);
            (out, start.elapsed())
        })
    };
    std::thread::sleep(Duration::from_millis(300));
    let quick = f.get("/api/frame?page=p1&w=40&h=30");
    assert_eq!(quick.status, 200);
    let (out, took) = handle.join().unwrap();
    assert!(
        out.starts_with("HTTP/1.1 409"),
        "{}",
        &out[..out.len().min(200)]
    );
    assert!(out.contains("cancelled"));
    assert!(took < Duration::from_secs(20), "{took:?}");
    // A page that goes away mid-stream, and several pages at once.
    {
        let (_gone, _) = f.events();
    }
    let (mut a, _) = f.events();
    let (mut b, _) = f.events();
    std::fs::write(&f.scene, SCENE.replace("1.6", "1.7")).unwrap();
    assert!(json(&next_event(&mut a))["error"].is_null());
    assert!(json(&next_event(&mut b))["error"].is_null());
    assert_eq!(f.get("/api/frame?page=p2&w=40&h=30").status, 200);
    // A broken scene does not stop the server.
    std::fs::write(&f.scene, "(").unwrap();
    assert!(!json(&next_event(&mut a))["error"].is_null());
    assert_eq!(f.get("/?").status, 200);
    assert_eq!(f.get("/api/frame?page=p2&w=40&h=30").status, 200);
}

#[test]
fn exports_are_written_beside_the_scene() {
    let f = fixture("exports", "two.ron", SCENE);
    let origin = format!("Origin: http://{}\r\n", f.host());
    let r = f.raw(
        "POST",
        &format!("/api/save-png?w=64&h=48&samples=2&token={}", f.token),
        &origin,
    );
    assert_eq!(r.status, 200, "{}", r.text());
    let saved = f.dir.join("two-view.png");
    assert!(json(&r.text())["file"]
        .as_str()
        .unwrap()
        .ends_with("two-view.png"));
    assert_eq!(png_size(&std::fs::read(&saved).unwrap()), (64, 48));
    // A second save does not overwrite the first.
    let r = f.raw(
        "POST",
        &format!("/api/save-png?w=64&h=48&token={}", f.token),
        &origin,
    );
    assert!(json(&r.text())["file"]
        .as_str()
        .unwrap()
        .ends_with("two-view-2.png"));
    let r = f.raw(
        "POST",
        &format!("/api/save-mesh?res=32&format=glb&token={}", f.token),
        &origin,
    );
    assert_eq!(r.status, 200, "{}", r.text());
    let j = json(&r.text());
    assert_eq!(j["closed"], true);
    let mesh = blobtree_mesh::Mesh::read(&f.dir.join("two.glb")).unwrap();
    assert_eq!(
        mesh.triangles.len() as u64,
        j["triangles"].as_u64().unwrap()
    );
    // The same bytes as meshing the scene the way `blobtree mesh` does.
    let scene = blobtree_scene::load(&f.scene).unwrap();
    let field = blobtree_field::Field::compile(&scene.blob_tree()).unwrap();
    let (m, _) = scene
        .polygonize(
            &field,
            &field.support(),
            32,
            blobtree_mesh::Extraction::auto(&field),
            None,
            &|_, _| {},
        )
        .unwrap();
    let again = f.dir.join("again.glb");
    m.write(&again).unwrap();
    assert_eq!(
        std::fs::read(&again).unwrap(),
        std::fs::read(f.dir.join("two.glb")).unwrap()
    );
    let r = f.raw(
        "POST",
        &format!("/api/save-mesh?res=4&token={}", f.token),
        &origin,
    );
    assert_eq!(r.status, 400, "{}", r.text());
}

#[test]
fn the_timeline_of_a_keyed_scene() {
    let keyed = SCENE.replace(
        "\n)",
        r#"
    animation: (fps: 10.0, duration: 1.0, tracks: [
        (target: "tree.children[0].skeleton.center", keys: [
            (time: 0.0, value: (-0.8, 0, 0)), (time: 1.0, value: (-2.0, 1.0, 0)),
        ]),
    ]),
)"#,
    );
    let f = fixture("timeline", "keyed.ron", &keyed);
    let (_, state) = f.events();
    let state = json(&state);
    assert!(state["error"].is_null(), "{state}");
    assert_eq!(state["scene"]["frames"], 10);
    assert_eq!(state["scene"]["fps"], 10.0);
    let at = |n: u32| f.get(&frame_query(&format!("&frame={n}"))).body;
    let (a, b) = (at(0), at(9));
    assert_ne!(a, b, "frame 9 moves the blob");
    assert_eq!(at(0), a, "frame 0 again is the same picture");
    // Past the end is the last frame; a number that is not one is refused.
    assert_eq!(at(500), b);
    assert_eq!(f.get(&frame_query("&frame=-1")).status, 400);
}

#[test]
fn a_pov_file_that_reads_the_clock_has_a_timeline() {
    let pov = "camera { location <0, 1, -6> look_at 0 }\nlight_source { <5, 5, -5> color rgb 1 }\nsphere { <-1 + 2 * clock, 0, 0>, 0.8 pigment { rgb <1, 0.5, 0.2> } }\n";
    let f = fixture("clock", "moving.pov", pov);
    let (_, state) = f.events();
    let state = json(&state);
    assert!(state["error"].is_null(), "{state}");
    assert_eq!(state["scene"]["frames"], blobtree_view::POV_FRAMES);
    assert_eq!(state["scene"]["clock"], true);
    let at = |n: u64| f.get(&frame_query(&format!("&frame={n}"))).body;
    assert_ne!(
        at(0),
        at(blobtree_view::POV_FRAMES - 1),
        "clock 1 moves the sphere"
    );
    assert_eq!(state["scene"]["warning_count"], 0);
    // What is left out of the picture is listed, each warning once.
    let warned = fixture(
        "warned",
        "warned.pov",
        &format!("light_source {{ <1, 2, 3> color rgb 1 fade_distance 4 }}\nlight_source {{ <1, 2, 3> color rgb 1 fade_power 2 fade_power 2 }}\n{pov}"),
    );
    let (_, state) = warned.events();
    let state = json(&state);
    assert_eq!(state["scene"]["warning_count"], 2, "{state}");
    let first = state["scene"]["warnings"][0].as_str().unwrap();
    assert!(
        first.contains("warned.pov:1:") && first.contains("left out"),
        "{first}"
    );
    let second = state["scene"]["warnings"][1].as_str().unwrap();
    assert!(
        second.contains("warned.pov:2:38:") && second.ends_with("(1 more times)"),
        "{second}"
    );
    // A still .pov file has no timeline.
    let still = fixture("still", "still.pov", &pov.replace("clock", "0.5"));
    let (_, state) = still.events();
    assert_eq!(json(&state)["scene"]["frames"], 1);
}

/// The pixel at (x, y) of a PNG.
fn pixel(b: &[u8], x: usize, y: usize) -> [u8; 3] {
    let mut r = png::Decoder::new(std::io::Cursor::new(b.to_vec()))
        .read_info()
        .unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    let i = 3 * (y * info.width as usize + x);
    [buf[i], buf[i + 1], buf[i + 2]]
}

#[test]
fn the_mesh_views_show_the_mesh() {
    let f = fixture("meshview", "two.ron", SCENE);
    for view in ["mesh", "deviation"] {
        let b = f.get(&frame_query(&format!("&view={view}&res=32"))).body;
        let (centre, corner) = (pixel(&b, 80, 60), pixel(&b, 2, 2));
        assert_ne!(
            centre, corner,
            "{view}: the blobs at the centre, background in the corner"
        );
        if view == "deviation" {
            // A mesh on a 32 grid is well within half a cell: blue, not red.
            assert!(centre[2] > centre[0], "{view}: {centre:?}");
        }
    }
    let slice = f.get(&frame_query("&view=slice")).body;
    let (inside, outside) = (pixel(&slice, 80, 60), pixel(&slice, 2, 2));
    assert!(
        inside[0] > inside[2] && outside[2] > outside[0],
        "{inside:?} {outside:?}"
    );
}

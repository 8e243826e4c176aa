//! The routes: the page, the scene's state, pictures, the event stream and
//! the two exports. Every request passes [`crate::http::Gate`] first.

use crate::http::{refuse, Params, Refusal, Route};
use crate::views::{self, Draw, DrawError};
use crate::{Frame, Good, Shared, State};
use blobtree_mesh::{Extraction, Mesh, MeshBvh, RayChecker};
use blobtree_trace::Camera;
use glam::DVec3;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Requests that may wait for the renderer; more get 503.
pub const MAX_WAITING: usize = 8;
/// The largest side of a picture or an export.
pub const MAX_SIZE: u32 = 8192;
/// The most samples per pixel the page may ask for.
pub const MAX_SAMPLES: u32 = 256;
/// The finest mesh the page may ask for (the export's too).
pub const MAX_RESOLUTION: u32 = 1024;

/// The page: HTML, style and script in one file, all ours.
const PAGE: &str = include_str!("page.html");

type Reply = tiny_http::Response<std::io::Cursor<Vec<u8>>>;

fn header(k: &str, v: &str) -> tiny_http::Header {
    tiny_http::Header::from_bytes(k.as_bytes(), v.as_bytes()).expect("an ASCII header")
}

fn reply(status: u16, kind: &str, body: Vec<u8>) -> Reply {
    tiny_http::Response::from_data(body)
        .with_status_code(status)
        .with_header(header("Content-Type", kind))
        .with_header(header("Cache-Control", "no-store"))
        .with_header(header("X-Content-Type-Options", "nosniff"))
        .with_header(header("Referrer-Policy", "no-referrer"))
}

fn text(r: Refusal) -> Reply {
    reply(
        r.status,
        "text/plain; charset=utf-8",
        format!("{}\n", r.message).into_bytes(),
    )
}

fn json_reply(v: &serde_json::Value) -> Reply {
    reply(200, "application/json", v.to_string().into_bytes())
}

/// Answers one request; nothing here panics on what a request holds.
pub(crate) fn answer(shared: &Shared, rq: tiny_http::Request) {
    let get = |name: &'static str| {
        rq.headers()
            .iter()
            .find(|h| h.field.equiv(name))
            .map(|h| h.value.as_str().to_string())
    };
    let (host, origin) = (get("Host"), get("Origin"));
    let method = rq.method().as_str().to_string();
    let checked = shared
        .gate
        .check(&method, rq.url(), host.as_deref(), origin.as_deref());
    let c = match checked {
        Ok(c) => c,
        Err(r) => {
            let _ = rq.respond(text(r));
            return;
        }
    };
    if c.route == Route::Events {
        let first = state_json(shared, &shared.state.lock().expect("state lock"));
        if !shared.events.add(rq.into_writer(), &first) {
            return;
        }
        return;
    }
    let response = match c.route {
        Route::Page => Ok(reply(200, "text/html; charset=utf-8", PAGE.as_bytes().to_vec())
            .with_header(header(
                "Content-Security-Policy",
                "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src blob:; connect-src 'self'; frame-ancestors 'none'",
            ))
            .with_header(header("X-Frame-Options", "DENY"))),
        Route::Scene => Ok(reply(
            200,
            "application/json",
            state_json(shared, &shared.state.lock().expect("state lock")).into_bytes(),
        )),
        Route::Frame => frame(shared, &c.query),
        Route::SavePng => save_png(shared, &c.query),
        Route::SaveMesh => save_mesh(shared, &c.query),
        Route::Events => unreachable!("answered above"),
    };
    let _ = rq.respond(response.unwrap_or_else(text));
}

/// The scene's state as one line of JSON: what the page shows beside the
/// picture, and the event stream's data.
pub(crate) fn state_json(shared: &Shared, st: &State) -> String {
    let good = st.good.as_ref().map(|g| {
        let s = &g.loaded.scene;
        let stats = s.blob_tree().stats();
        let c = &s.camera;
        let v = |d: DVec3| [d.x, d.y, d.z];
        json!({
            "generation": g.generation,
            "camera": {
                "position": v(c.position), "look_at": v(c.look_at), "up": v(c.up),
                "fov": c.fov, "aspect": c.aspect, "orthographic": c.orthographic,
            },
            "frames": g.loaded.frames,
            "fps": g.loaded.fps,
            "clock": g.loaded.pov_text.is_some() && g.loaded.frames > 1,
            "primitives": stats.skeletons.values().sum::<usize>(),
            "shapes": stats.shapes.values().sum::<usize>(),
            "mesh_resolution": s.mesh.resolution,
            "warnings": g.loaded.warnings.iter().take(crate::source::MAX_WARNINGS).collect::<Vec<_>>(),
            "warning_count": g.loaded.warnings.len(),
        })
    });
    json!({
        "name": shared.origin.name(),
        "reads": st.reads,
        "read_ms": st.read_ms,
        "error": st.error.as_ref().map(|e| e.message.clone()),
        "files": st.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        "scene": good,
    })
    .to_string()
}

/// The camera the request names, over the scene's (its aspect and
/// orthographic settings stay the scene's).
fn camera(p: &Params, scene: &Camera) -> Result<Camera, Refusal> {
    let Some(v) = p.numbers("cam", 10, 1)? else {
        return Ok(scene.clone());
    };
    let d = |i: usize| DVec3::new(v[i], v[i + 1], v[i + 2]);
    let cam = Camera {
        position: d(0),
        look_at: d(3),
        up: d(6),
        fov: v[9],
        aspect: scene.aspect,
        orthographic: v.get(10).copied().or(scene.orthographic),
    };
    let dir = cam.look_at - cam.position;
    if dir.length() == 0.0
        || dir.cross(cam.up).length() == 0.0
        || !(cam.fov > 0.0 && cam.fov < 180.0)
    {
        return Err(refuse(
            400,
            "cam: the position must differ from look_at, up must not lie along the view, and fov must be between 0 and 180",
        ));
    }
    if cam.orthographic.is_some_and(|o| o <= 0.0) {
        return Err(refuse(400, "cam: an orthographic height must be positive"));
    }
    Ok(cam)
}

/// The good scene, or the reason there is none.
fn good(shared: &Shared) -> Result<Good, Refusal> {
    let st = shared.state.lock().expect("state lock");
    st.good.clone().ok_or_else(|| {
        let why = st
            .error
            .as_ref()
            .map_or("no scene yet", |e| e.message.as_str());
        refuse(409, format!("the scene does not read: {why}"))
    })
}

/// Frame `n` of the good scene, traced once per (generation, frame).
fn frame_of(shared: &Shared, g: &Good, n: u64) -> Result<Arc<Frame>, Refusal> {
    let key = (g.generation, n.min(g.loaded.frames - 1));
    if let Some((k, f)) = &*shared.frame.lock().expect("frame lock") {
        if *k == key {
            return Ok(f.clone());
        }
    }
    let scene = shared
        .origin
        .at(&g.loaded, key.1)
        .map_err(|e| refuse(409, e))?;
    let tracer = blobtree_trace::Tracer::new(&scene.blob_tree())
        .map_err(|e| refuse(409, format!("the scene does not trace: {e}")))?;
    let shading = scene.shading();
    let f = Arc::new(Frame {
        scene,
        tracer,
        shading,
    });
    *shared.frame.lock().expect("frame lock") = Some((key, f.clone()));
    Ok(f)
}

/// The scene's mesh at `resolution`, made as `blobtree mesh` makes it
/// (the scene's bounds, sharpness and simplification).
fn mesh_of(f: &Frame, resolution: u32) -> Result<Mesh, Refusal> {
    let s = &f.scene;
    let field = f.tracer.field();
    let bounds = match s.mesh.bounds {
        Some(b) => b,
        None if field.support().is_finite() => field.support(),
        None => {
            return Err(refuse(
                409,
                "the field is unbounded: give mesh.bounds in the scene to mesh it",
            ))
        }
    };
    blobtree_mesh::check_memory(
        field,
        &bounds,
        resolution,
        blobtree_mesh::available_memory(),
    )
    .map_err(|e| refuse(400, e.to_string()))?;
    let extraction = match s.mesh.sharp {
        Some(true) => Extraction::Sharp,
        Some(false) => Extraction::MarchingCubes,
        None => Extraction::auto(field),
    };
    s.polygonize(
        field,
        &bounds,
        resolution,
        extraction,
        s.mesh.simplify,
        &|_, _| {},
    )
    .map(|(m, _)| m)
    .map_err(|e| refuse(409, e.to_string()))
}

/// The mesh for the mesh views, with its BVH, kept for the next picture.
fn cached_mesh(
    shared: &Shared,
    g: &Good,
    n: u64,
    f: &Frame,
    res: u32,
) -> Result<Arc<RayChecker<'static>>, Refusal> {
    let key = (g.generation, n, res);
    if let Some((k, m)) = &*shared.mesh.lock().expect("mesh lock") {
        if *k == key {
            return Ok(m.clone());
        }
    }
    let mesh = mesh_of(f, res)?;
    let grid = mesh
        .grid
        .ok_or_else(|| refuse(500, "the mesh records no grid"))?;
    let m = Arc::new(RayChecker::new(MeshBvh::owning(mesh), &grid));
    *shared.mesh.lock().expect("mesh lock") = Some((key, m.clone()));
    Ok(m)
}

/// Holds the renderer for one request of one page: a newer request from
/// the same page cancels it, and at most [`MAX_WAITING`] wait.
struct Turn<'a> {
    shared: &'a Shared,
    page: String,
    flag: Arc<AtomicBool>,
    _lock: std::sync::MutexGuard<'a, ()>,
}

impl<'a> Turn<'a> {
    fn take(shared: &'a Shared, page: String) -> Result<Turn<'a>, Refusal> {
        let flag = Arc::new(AtomicBool::new(false));
        if let Some(old) = shared
            .pages
            .lock()
            .expect("pages lock")
            .insert(page.clone(), flag.clone())
        {
            old.store(true, Ordering::Relaxed);
        }
        if shared.waiting.fetch_add(1, Ordering::SeqCst) >= MAX_WAITING {
            shared.waiting.fetch_sub(1, Ordering::SeqCst);
            return Err(refuse(503, "too many pictures are waiting: try again"));
        }
        let lock = shared.render.lock().unwrap_or_else(|p| p.into_inner());
        shared.waiting.fetch_sub(1, Ordering::SeqCst);
        if flag.load(Ordering::Relaxed) {
            return Err(refuse(
                409,
                "cancelled: a newer request from this page replaced it",
            ));
        }
        Ok(Turn {
            shared,
            page,
            flag,
            _lock: lock,
        })
    }

    fn cancelled(&self, generation: u64) -> bool {
        self.flag.load(Ordering::Relaxed)
            || self.shared.generation.load(Ordering::Relaxed) != generation
            || self.shared.stopping.load(Ordering::Relaxed)
    }
}

impl Drop for Turn<'_> {
    fn drop(&mut self) {
        let mut pages = self.shared.pages.lock().expect("pages lock");
        if pages
            .get(&self.page)
            .is_some_and(|f| Arc::ptr_eq(f, &self.flag))
        {
            pages.remove(&self.page);
        }
    }
}

/// `GET /api/frame`: one pass of one view, as PNG.
fn frame(shared: &Shared, q: &BTreeMap<String, String>) -> Result<Reply, Refusal> {
    let p = Params(q);
    let view = p.choice("view", &views::VIEWS)?;
    let (w, h) = (p.int("w", 1, MAX_SIZE, 640)?, p.int("h", 1, MAX_SIZE, 480)?);
    let scale = p.int("scale", 1, 64, 1)?;
    let samples = p.int("samples", 1, MAX_SAMPLES, 1)?;
    let n = u64::from(p.int("frame", 0, u32::MAX, 0)?);
    let res = p.int("res", 8, MAX_RESOLUTION, 64)?;
    let page = p.page()?;
    let g = good(shared)?;
    let cam = camera(&p, &g.loaded.scene.camera)?;
    let turn = Turn::take(shared, page)?;
    let start = Instant::now();
    let f = frame_of(shared, &g, n)?;
    let mesh = match view {
        "mesh" | "deviation" => Some(cached_mesh(shared, &g, n, &f, res)?),
        _ => None,
    };
    let d = Draw {
        view,
        width: w.div_ceil(scale),
        height: h.div_ceil(scale),
        samples,
        camera: cam,
        max_depth: f.scene.max_depth(),
    };
    let stop = || turn.cancelled(g.generation);
    let pic = views::draw(
        &f.tracer,
        &f.shading,
        f.scene.iso,
        mesh.as_deref(),
        &d,
        &stop,
    )
    .map_err(|e| match e {
        DrawError::Cancelled => refuse(409, "cancelled: the view or the scene changed"),
        DrawError::Failed(m) => refuse(500, m),
    })?;
    let ms = start.elapsed().as_secs_f64() * 1e3;
    let mut r = reply(200, "image/png", pic.png)
        .with_header(header("X-Render-Ms", &format!("{ms:.1}")))
        .with_header(header("X-Size", &format!("{}x{}", d.width, d.height)))
        .with_header(header("X-Generation", &g.generation.to_string()));
    if let Some(m) = &mesh {
        let triangles = m.bvh().mesh().triangles.len();
        r = r.with_header(header("X-Triangles", &triangles.to_string()));
    }
    if !pic.note.is_empty() {
        r = r.with_header(header("X-Note", &pic.note));
    }
    Ok(r)
}

/// A file name beside the scene that is not taken: `stem-suffix.ext`,
/// then `stem-suffix-2.ext`, ... so that no export overwrites a file.
fn fresh(stem: &Path, suffix: &str, ext: &str) -> PathBuf {
    let base = format!("{}{suffix}", stem.display());
    (1..)
        .map(|i| match i {
            1 => PathBuf::from(format!("{base}.{ext}")),
            i => PathBuf::from(format!("{base}-{i}.{ext}")),
        })
        .find(|p| !p.exists())
        .expect("a free name")
}

/// `POST /api/save-png`: the current view at the size and samples asked
/// for, written as `blobtree render` writes it.
fn save_png(shared: &Shared, q: &BTreeMap<String, String>) -> Result<Reply, Refusal> {
    let p = Params(q);
    let (w, h) = (p.int("w", 1, MAX_SIZE, 800)?, p.int("h", 1, MAX_SIZE, 600)?);
    let samples = p.int("samples", 1, MAX_SAMPLES, 1)?;
    let n = u64::from(p.int("frame", 0, u32::MAX, 0)?);
    let g = good(shared)?;
    let cam = camera(&p, &g.loaded.scene.camera)?;
    let turn = Turn::take(shared, "export".into())?;
    let start = Instant::now();
    let f = frame_of(shared, &g, n)?;
    let mut shading = f.shading.clone();
    shading.camera = cam;
    let settings = blobtree_trace::RenderSettings {
        width: w,
        height: h,
        samples,
        ..Default::default()
    };
    let image =
        blobtree_trace::render_cancellable(&f.tracer, &shading, &settings, &|_| {}, &|| {
            turn.cancelled(g.generation)
        })
        .map_err(|e| refuse(409, e.to_string()))?;
    let path = fresh(&shared.origin.export_stem(), "-view", "png");
    image
        .write_png(&path, blobtree_trace::Encoding::Srgb)
        .map_err(|e| refuse(500, e.to_string()))?;
    Ok(json_reply(&json!({
        "file": path.display().to_string(),
        "width": w, "height": h, "samples": samples,
        "ms": start.elapsed().as_secs_f64() * 1e3,
    })))
}

/// `POST /api/save-mesh`: the mesh at the export resolution, written as
/// `blobtree mesh` writes it, atomically.
fn save_mesh(shared: &Shared, q: &BTreeMap<String, String>) -> Result<Reply, Refusal> {
    let p = Params(q);
    let n = u64::from(p.int("frame", 0, u32::MAX, 0)?);
    let format = p.choice("format", &["glb", "gltf", "obj", "ply", "stl"])?;
    let g = good(shared)?;
    let res = p.int(
        "res",
        8,
        MAX_RESOLUTION,
        g.loaded.scene.mesh.resolution.min(MAX_RESOLUTION),
    )?;
    let _turn = Turn::take(shared, "export".into())?;
    let start = Instant::now();
    let f = frame_of(shared, &g, n)?;
    let mesh = mesh_of(&f, res)?;
    let path = fresh(&shared.origin.export_stem(), "", format);
    mesh.write(&path)
        .map_err(|e| refuse(500, format!("{}: cannot write: {e}", path.display())))?;
    let t = mesh.topology();
    Ok(json_reply(&json!({
        "file": path.display().to_string(),
        "resolution": res,
        "triangles": t.triangles,
        "vertices": t.vertices,
        "closed": t.is_closed_manifold(),
        "ms": start.elapsed().as_secs_f64() * 1e3,
    })))
}

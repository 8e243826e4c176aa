//! Mutation fuzzing of every reader, on stable Rust: the RON/JSON scene
//! reader, the POV-Ray reader and the mesh readers (glb, gltf, obj, ply,
//! stl) get mutations of every file in data/ (bit flips, interesting bytes
//! and tokens, deletions, duplications, splices, truncations) and generated
//! token streams. A scene that parses is also compiled, traced along a few
//! rays, evaluated and meshed coarsely (a keyed scene at a few times too,
//! a .pov file also as a frame). Any panic is a crash; its input is
//! kept. `cargo run -p blobtree-fuzz --release -- --seconds 3600` runs for
//! an hour; the tests run a fixed few thousand cases.

use blobtree::glam::DVec3;
use blobtree::scene::Format as SceneFormat;
use blobtree::{Aabb, Mesh, MeshSettings, Ray, Tracer};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// What a case feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// A scene in RON, JSON or POV-Ray syntax.
    Scene(SceneFormat),
    /// A mesh file with this extension.
    Mesh(&'static str),
}

impl Target {
    /// The file extension its inputs are kept under.
    pub fn extension(self) -> &'static str {
        match self {
            Target::Scene(SceneFormat::Ron) => "ron",
            Target::Scene(SceneFormat::Json) => "json",
            Target::Scene(SceneFormat::Pov) => "pov",
            Target::Mesh(ext) => ext,
        }
    }
}

/// A seed input: its bytes and what reads it.
#[derive(Clone, Debug)]
pub struct Seed {
    /// Where it came from.
    pub name: String,
    /// The bytes.
    pub bytes: Vec<u8>,
    /// Its reader.
    pub target: Target,
}

/// SplitMix64.
pub struct Rng(pub u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Every scene file in `data` up to `max_len` bytes, and one small mesh in
/// each file format.
pub fn seeds(data: &Path, max_len: usize) -> Vec<Seed> {
    let mut out = Vec::new();
    let mut dirs = vec![data.to_path_buf()];
    while let Some(d) = dirs.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        let mut paths: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
        paths.sort();
        for p in paths {
            if p.is_dir() {
                dirs.push(p);
                continue;
            }
            let target = match p.extension().and_then(|e| e.to_str()) {
                Some("ron") => Target::Scene(SceneFormat::Ron),
                Some("json") => Target::Scene(SceneFormat::Json),
                Some("pov") => Target::Scene(SceneFormat::Pov),
                _ => continue,
            };
            let bytes = std::fs::read(&p).unwrap_or_default();
            if bytes.len() <= max_len {
                out.push(Seed {
                    name: p.display().to_string(),
                    bytes,
                    target,
                });
            }
        }
    }
    // A scene as JSON too, so that the JSON reader has a seed.
    if let Some(s) = out.iter().find(|s| s.name.ends_with("blobs_N10.pov")) {
        if let Ok(scene) = blobtree::scene::parse(
            &String::from_utf8_lossy(&s.bytes),
            SceneFormat::Pov,
            "seed.pov",
        ) {
            if let Ok(json) = serde_json_string(&scene) {
                out.push(Seed {
                    name: "blobs_N10 as JSON".into(),
                    bytes: json.into_bytes(),
                    target: Target::Scene(SceneFormat::Json),
                });
            }
        }
    }
    let mesh = small_mesh();
    for ext in ["glb", "gltf", "obj", "ply", "stl"] {
        let format = blobtree::mesh::Format::from_path(Path::new(&format!("m.{ext}")))
            .expect("a mesh format");
        out.push(Seed {
            name: format!("small mesh .{ext}"),
            bytes: mesh.encode(format),
            target: Target::Mesh(ext),
        });
    }
    out
}

fn serde_json_string(s: &blobtree::Scene) -> Result<String, String> {
    serde_json::to_string(s).map_err(|e| e.to_string())
}

fn small_mesh() -> Mesh {
    let tree = blobtree::BlobTree {
        root: blobtree::Node::Blend {
            children: vec![
                blobtree::Node::Primitive(blobtree::Primitive::point(DVec3::ZERO, 1.5)),
                blobtree::Node::Primitive(blobtree::Primitive::point(DVec3::X, 1.2)),
            ],
        },
        iso: 0.5,
    };
    let f = blobtree::Field::compile(&tree).expect("a valid tree");
    let colour = |p: DVec3| [p.x as f32, 0.5, 0.5];
    blobtree::polygonize(&f, &f.support(), 10, Some(&colour), &|_, _| {}).expect("meshes")
}

const BYTES: &[u8] = b"\0\xff(){}[]<>,;:.-+*/#\"'eE09nN \n\t\\";
const TOKENS: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e999",
    "-1e308",
    "1e-320",
    "0",
    "-0",
    "0.0",
    "-1",
    "4294967296",
    "18446744073709551616",
    "((((((((",
    "))))",
    "}}}}",
    "{{{{",
    "[[[[",
    "]]]]",
    "\u{0}",
    "\u{FEFF}",
    "é",
    "\u{10FFFF}",
    " union { ",
    " blob { ",
    "#declare X = ",
    "#if (1) ",
    "#end",
    "#include \"colors.inc\"",
    "Union(children: [",
    "Blend(children: [])",
    "])",
    "Primitive(skeleton: Point(center: (0, 0, 0)), potential: Quartic, radius: ",
    "Transform(transform: (scale: (0, 0, 0)), child: ",
    "resolution: 100000000",
    "threshold ",
    "strength ",
    "sphere { <0,0,0>, ",
    "scale 0 ",
    "matrix <",
];

/// One mutation of `seed` (or a generated token stream), 1 to 4 edits.
pub fn mutate(r: &mut Rng, seed: &Seed, seeds: &[Seed]) -> Vec<u8> {
    if r.below(20) == 0 {
        // A generated token stream.
        let n = 1 + r.below(200);
        let mut out = Vec::new();
        for _ in 0..n {
            out.extend_from_slice(TOKENS[r.below(TOKENS.len())].as_bytes());
            out.push(BYTES[r.below(BYTES.len())]);
        }
        return out;
    }
    let mut b = seed.bytes.clone();
    for _ in 0..1 + r.below(4) {
        let len = b.len();
        match r.below(8) {
            0 if len > 0 => {
                let i = r.below(len);
                b[i] ^= 1 << r.below(8);
            }
            1 if len > 0 => {
                let i = r.below(len);
                b[i] = BYTES[r.below(BYTES.len())];
            }
            2 if len > 0 => {
                let i = r.below(len);
                let n = 1 + r.below(16.min(len - i));
                b.drain(i..i + n);
            }
            3 if len > 0 => {
                let i = r.below(len);
                let n = 1 + r.below(64.min(len - i));
                let chunk = b[i..i + n].to_vec();
                let at = r.below(len);
                b.splice(at..at, chunk);
            }
            4 => {
                let at = r.below(len + 1);
                let t = TOKENS[r.below(TOKENS.len())].as_bytes();
                b.splice(at..at, t.iter().copied());
            }
            5 if len > 0 => b.truncate(r.below(len)),
            6 => {
                let other = &seeds[r.below(seeds.len())].bytes;
                if !other.is_empty() {
                    let i = r.below(other.len());
                    let n = 1 + r.below(256.min(other.len() - i));
                    let at = r.below(len + 1);
                    b.splice(at..at, other[i..i + n].iter().copied());
                }
            }
            _ => {
                // A number somewhere replaced by an extreme one.
                if let Some(i) = (0..len)
                    .map(|k| (k + r.below(len)) % len)
                    .find(|&k| b[k].is_ascii_digit())
                {
                    let t = ["NaN", "1e999", "-1e308", "0", "1e-320"][r.below(5)];
                    b.splice(i..i + 1, t.bytes());
                }
            }
        }
    }
    b
}

/// Feeds one input to its reader (and on to the library when it parses).
/// `Err` carries a panic's message: a crash.
pub fn run_case(input: &[u8], target: Target, scratch: &Path) -> Result<(), String> {
    let r = catch_unwind(AssertUnwindSafe(|| match target {
        Target::Scene(format) => {
            let text = String::from_utf8_lossy(input);
            if let Ok(scene) = blobtree::scene::parse(&text, format, "fuzz") {
                exercise(&scene);
                // A keyed scene at a few times, inside and past its range.
                if scene.animation.is_some() {
                    let n = scene.frame_count();
                    for t in [scene.time_of(n / 2), -1.0, scene.time_of(n) + 1.0] {
                        if let Ok(still) = scene.at(t) {
                            exercise(&still);
                        }
                    }
                }
            }
            if format == SceneFormat::Pov {
                // And as a frame of an animation: clock, frame_number, ...
                let clock = blobtree::scene::PovClock::frame(7, (0, 23), (0.0, 1.0));
                let _ = blobtree::scene::parse_pov_at(&text, "fuzz", &clock);
            }
        }
        Target::Mesh(ext) => {
            let p = scratch.join(format!("case.{ext}"));
            if std::fs::write(&p, input).is_ok() {
                if let Ok(m) = Mesh::read(&p) {
                    let _ = m.topology();
                }
            }
        }
    }));
    r.map_err(|e| {
        e.downcast_ref::<String>()
            .cloned()
            .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "a panic".into())
    })
}

/// A parsed scene through the library: compile, trace a few rays,
/// evaluate, and mesh coarsely where the box is finite.
fn exercise(scene: &blobtree::Scene) {
    let Ok(tracer) = Tracer::new(&scene.blob_tree()) else {
        return;
    };
    let cam = scene.camera.basis();
    for (x, y) in [(0.5, 0.5), (8.0, 6.0), (15.5, 11.5)] {
        let ray: Ray = cam.ray(x, y, 16, 12);
        let _ = tracer.first_hit(&ray, 0.0, f64::INFINITY);
    }
    let f = tracer.field();
    let s = f.support();
    let _ = f.value(DVec3::ZERO);
    let _ = f.value_and_gradient(DVec3::new(0.3, -0.2, 0.1));
    let b = scene.mesh.bounds.unwrap_or(s);
    if b.is_finite() && b.size().max_element() < 1e6 {
        let _ = f.bound(&Aabb::new(b.min, b.max));
        let settings = MeshSettings {
            bounds: Some(b),
            resolution: 6,
            sharp: None,
            simplify: None,
        };
        let _ = blobtree::polygonize_with(f, &settings);
    }
}

/// What a run found.
#[derive(Debug, Default)]
pub struct Report {
    /// Cases run.
    pub cases: u64,
    /// Crashes: the seed's name, the panic message, the input, and the
    /// extension it is kept under.
    pub crashes: Vec<(String, String, Vec<u8>, &'static str)>,
}

/// Runs cases from `seed` until `more(cases)` says stop. `starting` sees
/// each input before it runs, so a watchdog can keep the one that hangs.
pub fn fuzz(
    seeds: &[Seed],
    seed: u64,
    scratch: &Path,
    mut more: impl FnMut(u64) -> bool,
    mut starting: impl FnMut(&Seed, &[u8]),
) -> Report {
    let mut r = Rng(seed);
    let mut report = Report::default();
    // Panics are caught and reported; keep the default hook quiet.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    while more(report.cases) {
        let s = &seeds[r.below(seeds.len())];
        let input = mutate(&mut r, s, seeds);
        starting(s, &input);
        if let Err(msg) = run_case(&input, s.target, scratch) {
            report
                .crashes
                .push((s.name.clone(), msg, input, s.target.extension()));
        }
        report.cases += 1;
    }
    std::panic::set_hook(hook);
    report
}

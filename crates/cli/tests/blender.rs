//! What a Blender user gets: every data scene meshed by `blobtree mesh` at
//! 64, imported by headless Blender 3.4 with its default options (glTF,
//! OBJ, and PLY for the scenes with several materials) through
//! tools/blender_mesh_check.py, is one mesh, closed and 2-manifold, with
//! the components of the mesh we wrote and the scene's colours on screen.
//! .ci/run installs Blender; elsewhere the test skips with one line, and
//! fails instead under BLOBTREE_REQUIRE_TOOLS=1 (blobtree_testing::tools).

use std::path::{Path, PathBuf};
use std::process::Command;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn srgb(c: f64) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (255.0 * s).round() as u8
}

/// Every scene file under data/scenes, sorted.
fn scenes() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "ron") {
                out.push(p);
            }
        }
    }
    let mut v = Vec::new();
    walk(&Path::new(ROOT).join("data/scenes"), &mut v);
    v.sort();
    v
}

/// The RGB pixels of a PNG.
fn pixels(png: &Path) -> Vec<[u8; 3]> {
    let file = std::fs::File::open(png).unwrap_or_else(|e| panic!("{}: {e}", png.display()));
    let mut d = png::Decoder::new(std::io::BufReader::new(file));
    d.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut r = d.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| [p[0], p[1], p[2]])
        .collect()
}

/// The colour of each vertex (linear RGB) of a glb we wrote: its COLOR_0,
/// or its material's base colour where it has none.
fn glb_colours(glb: &Path) -> Vec<[f32; 3]> {
    let (doc, buffers, _) = gltf::import(glb).unwrap();
    let mut out = Vec::new();
    for mesh in doc.meshes() {
        for prim in mesh.primitives() {
            let r = prim.reader(|b| Some(&buffers[b.index()]));
            match r.read_colors(0) {
                Some(c) => out.extend(c.into_rgb_f32()),
                None => {
                    let [cr, cg, cb, _] =
                        prim.material().pbr_metallic_roughness().base_color_factor();
                    let n = r.read_positions().map_or(0, |p| p.len());
                    out.extend(std::iter::repeat_n([cr, cg, cb], n));
                }
            }
        }
    }
    out
}

/// The number after `"key": ` in a JSON line.
fn field(json: &str, key: &str) -> String {
    let at = json
        .find(&format!("\"{key}\": "))
        .unwrap_or_else(|| panic!("no {key} in {json}"))
        + key.len()
        + 4;
    json[at..]
        .chars()
        .take_while(|c| !matches!(c, ',' | '}'))
        .collect()
}

/// A mesh file we wrote, our own topology of it, and the colours (by
/// material name, as sRGB bytes) that should show in Blender.
type Written = (PathBuf, blobtree_mesh::Topology, Vec<(String, [u8; 3])>);

#[test]
fn blender_imports_every_scene_closed_with_its_colours() {
    if !blobtree_testing::tools::program("blender", "blender python3-numpy") {
        return;
    }
    let dir = std::env::temp_dir().join(format!("blobtree-blender-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut files: Vec<Written> = Vec::new();
    for scene_file in scenes() {
        let scene = blobtree_scene::load(&scene_file).unwrap();
        let stem = scene_file
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let mut used = std::collections::BTreeSet::new();
        scene.blob_tree().for_each_material("tree", &mut |_, m| {
            used.insert(m.map(str::to_string));
        });
        let shading = scene.shading();
        let mut colours: Vec<(String, [f64; 3])> = used
            .iter()
            .map(|n| {
                let m = shading.material(n.as_deref());
                (
                    n.clone()
                        .unwrap_or_else(|| blobtree_scene::DEFAULT_MATERIAL.into()),
                    m.color.to_array(),
                )
            })
            .collect();
        let mut formats = vec!["glb", "obj"];
        if used.len() > 1 {
            formats.extend(["gltf", "ply"]);
        }
        for ext in formats {
            let out = dir.join(format!("{stem}.{ext}"));
            let run = Command::new(env!("CARGO_BIN_EXE_blobtree"))
                .args(["mesh"])
                .arg(&scene_file)
                .args(["--resolution", "64", "-o"])
                .arg(&out)
                .current_dir(ROOT)
                .output()
                .unwrap();
            assert!(
                run.status.success(),
                "{}: {}",
                scene_file.display(),
                String::from_utf8_lossy(&run.stderr)
            );
            let ours = blobtree_mesh::Mesh::read(&out).unwrap().topology();
            assert!(ours.is_closed_manifold(), "{}: {ours:?}", out.display());
            if ext == "glb" {
                // The colours to look for: the materials that colour at
                // least 1 % of the mesh's vertices unblended (a part the
                // mesh box leaves out, or a primitive of zero strength at
                // this frame, shows nowhere).
                let vertex = glb_colours(&out);
                colours.retain(|(_, c)| {
                    let near = vertex
                        .iter()
                        .filter(|v| (0..3).all(|k| (f64::from(v[k]) - c[k]).abs() < 1e-3))
                        .count();
                    100 * near >= vertex.len()
                });
                assert!(!colours.is_empty(), "{}: no colours", out.display());
            }
            let shown = colours
                .iter()
                .map(|(n, c)| (n.clone(), c.map(srgb)))
                .collect();
            files.push((out, ours, shown));
        }
    }
    // One Blender start for every file.
    let mut blender = Command::new("blender");
    blender.args([
        "-b",
        "--factory-startup",
        "--python",
        "tools/blender_mesh_check.py",
        "--",
    ]);
    for (f, _, _) in &files {
        blender
            .arg(f)
            .arg(f.with_extension(format!("{}.png", f.extension().unwrap().to_string_lossy())));
    }
    let out = blender.current_dir(ROOT).output().unwrap();
    let log = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{log}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut failures = Vec::new();
    for (f, ours, colours) in &files {
        let name = f.file_name().unwrap().to_string_lossy();
        let line = log
            .lines()
            .find(|l| l.starts_with(&format!("TOPOLOGY {} ", f.display())))
            .unwrap_or_else(|| panic!("{name}: no report\n{log}"));
        let got = |k: &str| field(line, k);
        println!("{name}: {line}");
        let want = [
            ("meshes", "1".to_string()),
            ("boundary_edges", "0".into()),
            ("non_manifold_edges", "0".into()),
            ("faces", ours.triangles.to_string()),
            ("components", ours.components.to_string()),
        ];
        for (k, v) in want {
            if got(k) != v {
                failures.push(format!("{name}: {k} {} in Blender, want {v}", got(k)));
            }
        }
        let ext = f.extension().unwrap().to_string_lossy();
        // Several colours travel as vertex colours (one as the
        // material's); PLY has them always.
        let blended = colours.len() > 1 || ext == "ply";
        if matches!(&*ext, "glb" | "gltf" | "ply") && blended && got("color_attributes") != "true" {
            failures.push(format!("{name}: no colour attribute in Blender"));
        }
        if matches!(&*ext, "glb" | "gltf") && blended && got("material_reads_colors") != "true" {
            failures.push(format!("{name}: the material does not show the colours"));
        }
        let px = pixels(&f.with_extension(format!("{ext}.png")));
        for (material, want) in colours {
            let n = px
                .iter()
                .filter(|p| (0..3).all(|k| p[k].abs_diff(want[k]) <= 6))
                .count();
            println!("  {material} {want:?}: {n} pixels");
            if n < 40 {
                failures.push(format!(
                    "{name}: {material} {want:?} in {n} pixels of the Blender picture"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    std::fs::remove_dir_all(&dir).ok();
}

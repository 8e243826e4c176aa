//! What a Blender user sees: a glb from `blobtree mesh` imported with
//! Blender's own glTF importer (headless Blender 3.4, tools/blender_colours.py)
//! and rendered flat with the materials' colours shows every colour of the
//! scene. .ci/run installs Blender.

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

#[test]
fn blender_shows_the_scene_colours() {
    if !blobtree_testing::tools::program("blender", "blender python3-numpy") {
        return;
    }
    let dir = std::env::temp_dir().join(format!("blobtree-blender-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let glb = dir.join("shapes.glb");
    let png = dir.join("shapes.png");
    let scene_file = "data/scenes/shapes.ron";
    let out = Command::new(env!("CARGO_BIN_EXE_blobtree"))
        .args(["mesh", scene_file, "--resolution", "96", "-o"])
        .arg(&glb)
        .current_dir(ROOT)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = Command::new("blender")
        .args([
            "-b",
            "--factory-startup",
            "--python",
            "tools/blender_colours.py",
            "--",
        ])
        .arg(&glb)
        .arg(&png)
        .current_dir(ROOT)
        .output()
        .expect(
            "Blender (Debian packages `blender python3-numpy`) is installed; .ci/run installs it",
        );
    let log = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && png.is_file(), "{log}");
    let mut d = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap()));
    d.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut r = d.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let pixels: Vec<&[u8]> = buf[..info.buffer_size()].chunks(channels).collect();
    let scene = blobtree_scene::load(&std::path::Path::new(ROOT).join(scene_file)).unwrap();
    for (name, m) in &scene.materials {
        if name == blobtree_scene::DEFAULT_MATERIAL {
            continue;
        }
        let want = m.color.to_array().map(srgb);
        let n = pixels
            .iter()
            .filter(|p| (0..3).all(|k| p[k].abs_diff(want[k]) <= 6))
            .count();
        println!("{name}: {want:?} in {n} pixels");
        assert!(n >= 40, "{name} {want:?}: {n} pixels of that colour\n{log}");
        assert!(log.contains(&format!("MATERIAL {name} ")), "{log}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

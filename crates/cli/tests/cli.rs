//! The `blobtree` binary as a user runs it.

use std::process::Command;

fn blobtree(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_blobtree"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn info_on_the_default_scene() {
    let (code, out, err) = blobtree(&["info"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("scene: <builtin:default>"), "{out}");
    assert!(
        out.contains("by skeleton:") && out.contains("ellipsoid 3"),
        "{out}"
    );
    assert!(out.contains("depth: 4"), "{out}");
    assert!(out.contains("surface bounds:"), "{out}");
    assert!(out.contains("field over surface bounds: sampled"), "{out}");
}

#[test]
fn info_on_a_data_scene() {
    let (code, out, err) = blobtree(&["info", "data/scenes/blobs_N100.ron"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("primitives: 100"), "{out}");
    assert!(out.contains("by potential: quartic 100"), "{out}");
}

#[test]
fn help_works_for_every_subcommand() {
    for args in [
        vec!["--help"],
        vec!["info", "--help"],
        vec!["render", "--help"],
        vec!["help", "info"],
    ] {
        let (code, out, _) = blobtree(&args);
        assert_eq!(code, 0, "{args:?}");
        assert!(out.contains("Usage:"), "{args:?}: {out}");
    }
}

#[test]
fn bad_input_exits_2_with_a_located_message() {
    let dir = std::env::temp_dir().join(format!("blobtree-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.ron");
    std::fs::write(
        &bad,
        "(camera: (position: (0.0, 0.0, 5.0), look_at: (0.0, 0.0, 0.0), fov: 40.0), iso: 0.5,\n tree: Primitive(skeleton: Point(center: (0.0, 0.0, 0.0)), potential: Quartic, radius: -1.0))",
    )
    .unwrap();
    let (code, out, err) = blobtree(&["info", bad.to_str().unwrap()]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("bad.ron:2:") && err.contains("tree.radius") && err.contains("> 0"),
        "{err}"
    );
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{err}"
    );
    let (code, _, err) = blobtree(&["info", "/no/such/scene.ron"]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with("error: /no/such/scene.ron: cannot read"),
        "{err}"
    );
    let (code, _, err) = blobtree(&["info", "--bogus"]);
    assert_eq!(code, 2, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_writes_a_png_of_the_default_scene() {
    let dir = std::env::temp_dir().join(format!("blobtree-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("default.png");
    let depth = dir.join("depth.png");
    let normals = dir.join("normals.png");
    let alpha = dir.join("alpha.png");
    let (code, stdout, err) = blobtree(&[
        "render",
        "-o",
        out.to_str().unwrap(),
        "--size",
        "64x48",
        "--samples",
        "2",
        "--threads",
        "2",
        "--depth",
        depth.to_str().unwrap(),
        "--normals",
        normals.to_str().unwrap(),
        "--alpha",
        alpha.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("rendered <builtin:default> at 64x48"),
        "{stdout}"
    );
    for p in [&out, &depth, &normals, &alpha] {
        let bytes = std::fs::read(p).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{}", p.display());
    }
    // No temporary files are left beside the outputs.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 4, "{left:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_refuses_bad_input_before_any_work() {
    let dir = std::env::temp_dir().join(format!("blobtree-render-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("never.png");
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, "(camera: (position: (0.0, 0.0, 5.0), look_at: (0.0, 0.0, 0.0), fov: 40.0), iso: 0.5,\n tree: Blend(children: []))").unwrap();
    let (code, _, err) = blobtree(&["render", bad.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bad.ron:2:") && err.contains("empty blend"),
        "{err}"
    );
    assert!(!out.exists());
    // An output that cannot be written is reported up front.
    let (code, _, err) = blobtree(&["render", "-o", "/nonexistent-dir/x.png", "--size", "8x8"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("/nonexistent-dir/x.png: cannot write"),
        "{err}"
    );
    let (code, _, err) = blobtree(&["render", "--size", "0x10", "-o", out.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("image size"), "{err}");
    let (code, _, err) = blobtree(&["render", "--size", "big", "-o", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(!out.exists());
    // The format follows the file name: PNG bytes never go into a .txt.
    for name in ["picture.txt", "picture", "depth.PNG.gz"] {
        let p = dir.join(name);
        let (code, _, err) = blobtree(&["render", "--size", "8x8", "-o", p.to_str().unwrap()]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains("expected a file name ending in .png"), "{err}");
        assert!(!p.exists(), "{name}");
    }
    let (code, _, err) = blobtree(&[
        "render",
        "--size",
        "8x8",
        "-o",
        out.to_str().unwrap(),
        "--depth",
        dir.join("d.jpg").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn mesh_exports_every_format_and_refuses_huge_resolutions() {
    let dir = std::env::temp_dir().join(format!("blobtree-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for ext in ["glb", "gltf", "obj", "ply", "stl"] {
        let out = dir.join(format!("m.{ext}"));
        let (code, stdout, err) =
            blobtree(&["mesh", "-o", out.to_str().unwrap(), "--resolution", "40"]);
        assert_eq!(code, 0, "{ext}: {err}");
        assert!(stdout.contains("closed and manifold"), "{stdout}");
        assert!(std::fs::metadata(&out).unwrap().len() > 1000);
    }
    let out = dir.join("huge.glb");
    let (code, _, err) = blobtree(&["mesh", "-o", out.to_str().unwrap(), "--resolution", "16384"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("the largest resolution that fits is about"),
        "{err}"
    );
    assert!(!out.exists());
    let (code, _, err) = blobtree(&["mesh", "-o", dir.join("m.xyz").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("expected a .glb"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn pov_scenes_render_mesh_and_check() {
    let dir = std::env::temp_dir().join(format!("blobtree-pov-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("csg.png");
    let (code, _, err) = blobtree(&[
        "render",
        "data/pov/csg.pov",
        "--size",
        "64x48",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(png.exists());
    let glb = dir.join("csg.glb");
    let (code, stdout, err) = blobtree(&[
        "mesh",
        "data/pov/csg.pov",
        "-o",
        glb.to_str().unwrap(),
        "--resolution",
        "64",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("closed and manifold"), "{stdout}");
    let (code, stdout, err) = blobtree(&[
        "check",
        "data/pov/csg.pov",
        glb.to_str().unwrap(),
        "--resolution",
        "64",
        "--rays",
        "2000",
    ]);
    assert_eq!(code, 0, "{stdout}{err}");
    // The ground plane is unbounded: a box is needed, and then it closes.
    let (code, _, err) = blobtree(&["mesh", "data/pov/features.pov", "-o", glb.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("give --bounds"), "{err}");
    let (code, stdout, err) = blobtree(&[
        "mesh",
        "data/pov/features.pov",
        "-o",
        glb.to_str().unwrap(),
        "--resolution",
        "48",
        "--bounds",
        "-4,-1.5,-4,4,3,4",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("closed and manifold"), "{stdout}");
    // The reference is clipped to the same box: the plane beyond it is not
    // counted as missed.
    let (code, stdout, err) = blobtree(&[
        "check",
        "data/pov/features.pov",
        glb.to_str().unwrap(),
        "--resolution",
        "48",
        "--bounds",
        "-4,-1.5,-4,4,3,4",
        "--rays",
        "2000",
    ]);
    assert_eq!(code, 0, "{stdout}{err}");
    let silhouette: f64 = stdout
        .split(" % silhouette")
        .next()
        .and_then(|s| s.rsplit('(').next())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(silhouette < 10.0, "{stdout}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn check_passes_a_good_mesh_and_fails_a_strict_bound() {
    let dir = std::env::temp_dir().join(format!("blobtree-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("m.ply");
    let out_s = out.to_str().unwrap();
    let (code, _, err) = blobtree(&["mesh", "-o", out_s, "--resolution", "48"]);
    assert_eq!(code, 0, "{err}");
    let (code, stdout, err) = blobtree(&[
        "check",
        out_s,
        "--resolution",
        "48",
        "--rays",
        "2000",
        "--max-rms",
        "0.2",
    ]);
    assert_eq!(code, 0, "{stdout}{err}");
    assert!(
        stdout.contains("0 boundary edges, 0 non-manifold edges"),
        "{stdout}"
    );
    let (code, stdout, _) = blobtree(&[
        "check",
        out_s,
        "--resolution",
        "48",
        "--rays",
        "2000",
        "--max-rms",
        "0.0000001",
    ]);
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("FAIL: RMS"), "{stdout}");
    // Without flags, the check measures on the grid the file records (the
    // default scene's own resolution would give another cell).
    let (code, stdout, err) = blobtree(&["check", out_s, "--rays", "2000"]);
    assert_eq!(code, 0, "{stdout}{err}");
    assert!(
        stdout.contains("on the mesh file's grid: 48 samples"),
        "{stdout}"
    );
    let flagged = |s: &str| s.lines().next().map(str::to_string);
    let (_, with_flag, _) = blobtree(&["check", out_s, "--resolution", "48", "--rays", "2000"]);
    let cell =
        |s: &str| flagged(s).and_then(|l| l.split("cell ").nth(1).map(|c| c[..7].to_string()));
    assert_eq!(cell(&stdout), cell(&with_flag), "{stdout}\n{with_flag}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `blobtree info SCENE | head`: a closed pipe ends the command quietly.
#[test]
fn a_closed_pipe_ends_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_blobtree"))
        .args(["info", "data/scenes/blobs_N100.ron"])
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the binary runs");
    // Close the reading end before the first line is written.
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("it ends");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.is_empty(), "{err}");
}

/// SIGKILL at several moments of `blobtree mesh -o out.ply` over an old
/// file: afterwards the file is the old one or the complete new one, and
/// the next run leaves no temporary file behind.
#[test]
fn a_killed_writer_leaves_the_old_file_or_the_new_one() {
    let dir = std::env::temp_dir().join(format!("blobtree-kill-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out.ply");
    let out_s = out.to_str().unwrap();
    let args = [
        "mesh",
        "data/scenes/blobs_N1000.ron",
        "--resolution",
        "160",
        "-o",
        out_s,
    ];
    // The complete new file, from a run left alone.
    let (code, _, err) = blobtree(&args);
    assert_eq!(code, 0, "{err}");
    let new = std::fs::read(&out).unwrap();
    for ms in [0u64, 20, 80, 200, 400, 700, 1000, 1500] {
        std::fs::write(&out, b"old").unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_blobtree"))
            .args(args)
            .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(ms));
        child.kill().unwrap(); // SIGKILL on Unix
        child.wait().unwrap();
        let now = std::fs::read(&out).unwrap();
        assert!(
            now == b"old" || now == new,
            "killed after {ms} ms: {} bytes",
            now.len()
        );
    }
    // A later write cleans up whatever temporary files the kills left.
    let (code, _, err) = blobtree(&args);
    assert_eq!(code, 0, "{err}");
    assert_eq!(std::fs::read(&out).unwrap(), new);
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, ["out.ply"], "{left:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Creases: sharp by default on a CSG scene, plain marching cubes with
/// `--no-sharp`, and the check sees the difference.
#[test]
fn mesh_is_sharp_on_csg_unless_told_otherwise() {
    let dir = std::env::temp_dir().join(format!("blobtree-sharp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rms = |flag: Option<&str>, name: &str| {
        let out = dir.join(name);
        let out_s = out.to_str().unwrap();
        let mut args = vec![
            "mesh",
            "data/scenes/shapes.ron",
            "--resolution",
            "64",
            "-o",
            out_s,
        ];
        args.extend(flag);
        let (code, stdout, err) = blobtree(&args);
        assert_eq!(code, 0, "{err}");
        let said = if flag.is_some() {
            "plain marching cubes"
        } else {
            "sharp"
        };
        assert!(stdout.contains(&format!("(Ply, {said})")), "{stdout}");
        let (code, stdout, err) =
            blobtree(&["check", "data/scenes/shapes.ron", out_s, "--rays", "2000"]);
        assert_eq!(code, 0, "{stdout}{err}");
        assert!(
            stdout.contains("self-intersections: 0 triangles"),
            "{stdout}"
        );
        let line = stdout.lines().find(|l| l.starts_with("deviation")).unwrap();
        line.split("RMS ").nth(1).unwrap()[..7]
            .parse::<f64>()
            .unwrap()
    };
    let (sharp, plain) = (rms(None, "s.ply"), rms(Some("--no-sharp"), "p.ply"));
    assert!(sharp < 0.8 * plain, "RMS sharp {sharp}, plain {plain}");
    let (code, _, err) = blobtree(&["mesh", "--sharp", "--no-sharp", "-o", "x.ply"]);
    assert_eq!(code, 2, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `--simplify [MAX_DEV]`: fewer triangles, still a mesh `check` passes;
/// a bound that is not a positive number is refused before any work.
#[test]
fn mesh_simplify_reports_and_refuses_bad_bounds() {
    let dir = std::env::temp_dir().join(format!("blobtree-simplify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("s.ply");
    let out_s = out.to_str().unwrap();
    let (code, stdout, err) = blobtree(&["mesh", "--resolution", "64", "--simplify", "-o", out_s]);
    assert_eq!(code, 0, "{err}");
    let line = stdout
        .lines()
        .find(|l| l.starts_with("simplified"))
        .unwrap();
    assert!(line.contains("within 0.5 cells"), "{line}");
    let (code, stdout, err) = blobtree(&["check", out_s, "--rays", "2000"]);
    assert_eq!(code, 0, "{stdout}{err}");
    for bad in ["0", "-1", "nan", "inf"] {
        let (code, _, err) = blobtree(&[
            "mesh",
            "--simplify",
            bad,
            "-o",
            dir.join("b.ply").to_str().unwrap(),
        ]);
        assert_ne!(code, 0, "{bad}");
        assert!(err.contains("--simplify"), "{bad}: {err}");
        assert!(!dir.join("b.ply").exists());
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A .pov scene reads the render's `--size` as image_width and
/// image_height, for one frame as for many (a single frame read 640x480
/// whatever its size, so POV-Ray's `right x*image_width/image_height` was
/// framed wrong at other aspects).
#[test]
fn a_pov_scene_reads_the_render_size() {
    let dir = std::env::temp_dir().join(format!("blobtree-size-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pov = dir.join("size.pov");
    std::fs::write(
        &pov,
        "#if (image_width != 96 | image_height != 40)\n  #error concat(\"read \", str(image_width, 0, 0), \"x\", str(image_height, 0, 0))\n#end\ncamera { location <0, 0, -5> look_at 0 right x*image_width/image_height }\nlight_source { <5, 5, -5> rgb 1 }\nsphere { 0, 1 pigment { rgb 1 } }\n",
    )
    .unwrap();
    for frames in [&[][..], &["--frames", "0..=1"][..]] {
        let png = dir.join("size_#.png");
        let mut args = vec![
            "render",
            pov.to_str().unwrap(),
            "--size",
            "96x40",
            "-o",
            png.to_str().unwrap(),
        ];
        args.extend_from_slice(frames);
        let (code, _, err) = blobtree(&args);
        assert_eq!(code, 0, "{frames:?}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The centre pixel of an 8-bit RGB PNG.
fn centre_rgb(path: &std::path::Path) -> [u8; 3] {
    let d = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut r = d.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    let k = 3 * (info.width * (info.height / 2) + info.width / 2) as usize;
    [buf[k], buf[k + 1], buf[k + 2]]
}

/// A .pov scene's `max_trace_level` is the depth limit unless
/// `--max-depth` says otherwise: a mirror ball before a red wall shows the
/// wall at 2 levels and nothing (black) at 1.
#[test]
fn a_pov_scenes_max_trace_level_limits_the_depth() {
    let dir = std::env::temp_dir().join(format!("blobtree-levels-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pov = dir.join("levels.pov");
    let png = dir.join("levels.png");
    let render = |levels: u32, more: &[&str]| {
        std::fs::write(
            &pov,
            format!(
                "global_settings {{ max_trace_level {levels} }}\n\
                 camera {{ location <0, 0, -5> look_at 0 angle 20 }}\n\
                 plane {{ z, -10 pigment {{ rgb <1, 0, 0> }} finish {{ ambient 1 diffuse 0 }} }}\n\
                 sphere {{ 0, 1 pigment {{ rgb 0 }} finish {{ ambient 0 diffuse 0 reflection 1 }} }}\n"
            ),
        )
        .unwrap();
        let mut args = vec!["render", pov.to_str().unwrap(), "--size", "9x9", "--linear"];
        args.extend_from_slice(more);
        args.extend_from_slice(&["-o", png.to_str().unwrap()]);
        let (code, _, err) = blobtree(&args);
        assert_eq!(code, 0, "{err}");
        centre_rgb(&png)
    };
    assert_eq!(render(2, &[]), [255, 0, 0], "the wall in the mirror");
    assert_eq!(render(1, &[]), [0, 0, 0], "no reflection at one level");
    assert_eq!(render(1, &["--max-depth", "1"]), [255, 0, 0], "asked for");
    std::fs::remove_dir_all(&dir).ok();
}

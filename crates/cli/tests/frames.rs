//! Frame ranges as a user (or a render farm) runs them: numbered outputs,
//! subsets, skipping, regions and stitching, mesh sequences, the POV-Ray
//! clock, and GNU parallel spreading frames over job slots.

use std::path::{Path, PathBuf};
use std::process::Command;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
const MERGE: &str = "data/scenes/animated/merge.ron";
const CLOCK: &str = "data/pov/animated/clock_blob.pov";

fn blobtree(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_blobtree"))
        .args(args)
        .current_dir(ROOT)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn ok(args: &[&str]) -> String {
    let (code, out, err) = blobtree(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    out
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("blobtree-frames-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_frame_alone_has_the_bytes_of_the_same_frame_in_the_run() {
    let d = scratch("alone");
    let all = d.join("all/f_####.png");
    ok(&[
        "render",
        MERGE,
        "--frames",
        "30..=40",
        "--size",
        "80x60",
        "-o",
        s(&all),
    ]);
    assert_eq!(files(&d.join("all")).len(), 11);
    assert_eq!(files(&d.join("all"))[0], "f_0030.png");
    let one = d.join("one/f_####.png");
    ok(&[
        "render",
        MERGE,
        "--frames",
        "37",
        "--size",
        "80x60",
        "--threads",
        "1",
        "-o",
        s(&one),
    ]);
    let a = std::fs::read(d.join("all/f_0037.png")).unwrap();
    let b = std::fs::read(d.join("one/f_0037.png")).unwrap();
    assert_eq!(a, b);
    // The blobs move: frames differ.
    assert_ne!(a, std::fs::read(d.join("all/f_0030.png")).unwrap());
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn subset_and_skip_existing() {
    let d = scratch("subset");
    let out = d.join("f_###.png");
    let log = ok(&[
        "render",
        MERGE,
        "--frames",
        "--subset",
        "100..=102",
        "--size",
        "40x30",
        "-o",
        s(&out),
    ]);
    assert!(log.contains("frames 100..=102 (3 rendered"), "{log}");
    assert_eq!(files(&d), ["f_100.png", "f_101.png", "f_102.png"]);
    // A subset outside the range is refused before any work.
    let (code, _, err) = blobtree(&[
        "render",
        MERGE,
        "--frames",
        "0..=9",
        "--subset",
        "5..=12",
        "-o",
        s(&out),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("not inside the frame range 0..=9"), "{err}");
    // Existing frames are left alone: their files keep their times.
    let before = std::fs::metadata(d.join("f_101.png"))
        .unwrap()
        .modified()
        .unwrap();
    let log = ok(&[
        "render",
        MERGE,
        "--frames",
        "99..=103",
        "--skip-existing",
        "--size",
        "40x30",
        "-o",
        s(&out),
    ]);
    assert!(log.contains("(2 rendered, 3 existing left alone)"), "{log}");
    let after = std::fs::metadata(d.join("f_101.png"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(before, after);
    // Several frames need a place for the number.
    let (code, _, err) = blobtree(&[
        "render",
        MERGE,
        "--frames",
        "0..=3",
        "-o",
        s(&d.join("x.png")),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("`#`s in the output name"), "{err}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn regions_stitch_into_the_bytes_of_the_whole_frame() {
    let d = scratch("stitch");
    let scene = "data/scenes/csg_warps.ron";
    let whole = d.join("whole.png");
    ok(&["render", scene, "--size", "90x70", "-o", s(&whole)]);
    let parts = [
        ("0,0,50,70", "a"),
        ("50,0,90,33", "b"),
        ("50,33,90,70", "c"),
    ];
    let mut paths = Vec::new();
    for (r, n) in parts {
        let p = d.join(format!("{n}.png"));
        ok(&[
            "render",
            scene,
            "--size",
            "90x70",
            "--region",
            r,
            "-o",
            s(&p),
        ]);
        paths.push(p);
    }
    let joined = d.join("joined.png");
    ok(&[
        "stitch",
        s(&paths[2]),
        s(&paths[0]),
        s(&paths[1]),
        "-o",
        s(&joined),
    ]);
    assert_eq!(
        std::fs::read(&joined).unwrap(),
        std::fs::read(&whole).unwrap()
    );
    // Gaps and overlaps are refused.
    let (code, _, err) = blobtree(&["stitch", s(&paths[0]), s(&paths[1]), "-o", s(&joined)]);
    assert_eq!(code, 2);
    assert!(err.contains("in no part"), "{err}");
    let (code, _, err) = blobtree(&["stitch", s(&paths[0]), s(&paths[0]), "-o", s(&joined)]);
    assert_eq!(code, 2);
    assert!(err.contains("also in an earlier part"), "{err}");
    let (code, _, err) = blobtree(&[
        "render",
        scene,
        "--size",
        "90x70",
        "--region",
        "80,0,100,10",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("non-empty part of the 90x70 frame"), "{err}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn frames_assemble_into_an_animated_png() {
    let d = scratch("apng");
    ok(&[
        "render",
        MERGE,
        "--frames",
        "0..=5",
        "--size",
        "40x30",
        "-o",
        s(&d.join("f_#.png")),
    ]);
    let frames: Vec<String> = (0..6)
        .map(|i| s(&d.join(format!("f_{i}.png"))).to_string())
        .collect();
    let out = d.join("anim.png");
    let mut args = vec!["assemble", "--fps", "12", "-o", s(&out)];
    args.extend(frames.iter().map(String::as_str));
    ok(&args);
    let bytes = std::fs::read(&out).unwrap();
    // An APNG: acTL says 6 frames, looping forever; 6 fcTL chunks.
    let at = bytes.windows(4).position(|w| w == b"acTL").expect("acTL");
    assert_eq!(
        u32::from_be_bytes(bytes[at + 4..at + 8].try_into().unwrap()),
        6
    );
    assert_eq!(
        u32::from_be_bytes(bytes[at + 8..at + 12].try_into().unwrap()),
        0
    );
    assert_eq!(bytes.windows(4).filter(|w| w == b"fcTL").count(), 6);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn mesh_sequences_as_files_and_as_one_gltf() {
    let d = scratch("meshes");
    let log = ok(&[
        "mesh",
        MERGE,
        "--frames",
        "0..=11",
        "--resolution",
        "32",
        "-o",
        s(&d.join("m_##.ply")),
    ]);
    assert!(log.contains("12 meshed"), "{log}");
    assert_eq!(files(&d).len(), 12);
    let one = d.join("anim.glb");
    ok(&[
        "mesh",
        MERGE,
        "--frames",
        "0..=11",
        "--resolution",
        "32",
        "-o",
        s(&one),
    ]);
    let (doc, buffers, _) = gltf::import(&one).expect("a valid glTF");
    assert_eq!(doc.meshes().count(), 12);
    assert_eq!(doc.nodes().count(), 12);
    let anim = doc.animations().next().expect("an animation");
    assert_eq!(anim.channels().count(), 12);
    // Each node shows on its own frame only: scale 1 from its time, 0 at
    // the next frame's (30 fps).
    for (i, ch) in anim.channels().enumerate() {
        assert_eq!(ch.target().node().index(), i);
        assert_eq!(
            ch.sampler().interpolation(),
            gltf::animation::Interpolation::Step
        );
        let r = ch.reader(|b| Some(&buffers[b.index()]));
        let times: Vec<f32> = r.read_inputs().unwrap().collect();
        let gltf::animation::util::ReadOutputs::Scales(sc) = r.read_outputs().unwrap() else {
            panic!("scales")
        };
        let on: Vec<f32> = sc.map(|v| v[0]).collect();
        let t = i as f32 / 30.0;
        let k = times
            .iter()
            .position(|&x| x == t)
            .expect("a key at the frame's time");
        assert_eq!(on[k], 1.0);
        assert!(on.iter().enumerate().all(|(j, &v)| j == k || v == 0.0));
    }
    // The frames of the one file are the files' meshes.
    let a = blobtree_mesh::Mesh::read(&d.join("m_05.ply")).unwrap();
    let prim = doc.meshes().nth(5).unwrap().primitives().next().unwrap();
    let n = prim
        .reader(|b| Some(&buffers[b.index()]))
        .read_positions()
        .unwrap()
        .count();
    assert_eq!(n, a.positions.len());
    // One file for many frames is glTF only.
    let (code, _, err) = blobtree(&[
        "mesh",
        MERGE,
        "--frames",
        "0..=3",
        "-o",
        s(&d.join("x.obj")),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("glTF only"), "{err}");
    std::fs::remove_dir_all(&d).ok();
}

/// POV-Ray's clock for +KFI0 +KFF47 at frame 12 is 12/47; the frame the
/// .pov file gives then is the still file with that clock written in.
#[test]
fn the_pov_clock_runs_as_povray_s() {
    let c = blobtree_scene::PovClock::frame(12, (0, 47), (0.0, 1.0));
    assert_eq!(c.clock, 12.0 / 47.0);
    let c = blobtree_scene::PovClock::frame(5, (1, 9), (2.0, 4.0));
    assert_eq!(c.clock, 2.0 + 2.0 * 4.0 / 8.0);
    assert_eq!(
        blobtree_scene::PovClock::frame(3, (3, 3), (0.5, 1.0)).clock,
        0.5
    );
    let d = scratch("clock");
    ok(&[
        "render",
        CLOCK,
        "--frames",
        "0..=47",
        "--subset",
        "12",
        "--size",
        "64x48",
        "-o",
        s(&d.join("c_##.png")),
    ]);
    let text = std::fs::read_to_string(Path::new(ROOT).join(CLOCK)).unwrap();
    let still = text.replace("clock * 2", &format!("{:?} * 2", 12.0f64 / 47.0));
    assert_ne!(still, text);
    let p = d.join("still.pov");
    std::fs::write(&p, still).unwrap();
    ok(&[
        "render",
        s(&p),
        "--size",
        "64x48",
        "-o",
        s(&d.join("still.png")),
    ]);
    assert_eq!(
        std::fs::read(d.join("c_12.png")).unwrap(),
        std::fs::read(d.join("still.png")).unwrap()
    );
    std::fs::remove_dir_all(&d).ok();
}

/// A farm's way of working, run locally: GNU parallel with two job slots,
/// a frame per job, gives the bytes of a sequential run. Without GNU
/// parallel it skips with one line, or fails under
/// BLOBTREE_REQUIRE_TOOLS=1 (blobtree_testing::tools).
#[test]
fn gnu_parallel_fans_frames_out_to_the_same_bytes() {
    if !blobtree_testing::tools::program("parallel", "parallel") {
        return;
    }
    let d = scratch("parallel");
    let seq = d.join("seq/f_####.png");
    ok(&[
        "render",
        MERGE,
        "--frames",
        "0..=119",
        "--subset",
        "20..=27",
        "--size",
        "64x48",
        "-o",
        s(&seq),
    ]);
    let bin = env!("CARGO_BIN_EXE_blobtree");
    let farm = d.join("farm/f_####.png");
    let status = Command::new("parallel")
        .current_dir(ROOT)
        .args([
            "--will-cite",
            "-j",
            "2",
            bin,
            "render",
            MERGE,
            "--frames",
            "0..=119",
            "--subset",
            "{}",
            "--size",
            "64x48",
            "--threads",
            "1",
            "-o",
            s(&farm),
            ":::",
        ])
        .args((20..=27).map(|i| i.to_string()))
        .stdout(std::process::Stdio::null())
        .status()
        .expect("GNU parallel (Debian package `parallel`) is installed; .ci/run installs it");
    assert!(status.success());
    let names = files(&d.join("seq"));
    assert_eq!(names.len(), 8);
    assert_eq!(names, files(&d.join("farm")));
    for n in names {
        assert_eq!(
            std::fs::read(d.join("seq").join(&n)).unwrap(),
            std::fs::read(d.join("farm").join(&n)).unwrap(),
            "{n}"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}

/// `check --frame` measures a frame's mesh against that frame's surface.
#[test]
fn check_knows_the_frame() {
    let d = scratch("check");
    let scene = "data/scenes/animated/iso_sweep.ron";
    ok(&[
        "mesh",
        scene,
        "--frames",
        "45",
        "--resolution",
        "64",
        "-o",
        s(&d.join("i_##.glb")),
    ]);
    let m = d.join("i_45.glb");
    let (code, out, err) = blobtree(&["check", scene, s(&m), "--frame", "45", "--max-rms", "0.05"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("frame 45"), "{out}");
    // Against the still scene (iso 0.3, not 0.55) it fails.
    let (code, out, _) = blobtree(&["check", scene, s(&m), "--max-rms", "0.05"]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("nothing could be measured"), "{out}");
    let (code, out, _) = blobtree(&[
        "check",
        scene,
        s(&m),
        "--frame",
        "44",
        "--max-silhouette",
        "0.01",
    ]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("exceeds --max-silhouette"), "{out}");
    std::fs::remove_dir_all(&d).ok();
}

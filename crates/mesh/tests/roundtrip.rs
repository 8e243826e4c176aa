//! Exported files read back by the gltf crate and tobj, with the same
//! counts and bounds; PLY and STL sizes and headers checked.

use blobtree_field::{Aabb, BlobTree, Field, Node, Potential, Primitive, Skeleton};
use blobtree_mesh::{polygonize, Format, Mesh};
use glam::DVec3;

fn mesh() -> Mesh {
    let ball = |x: f64| {
        Node::Primitive(Primitive {
            skeleton: Skeleton::Point {
                center: DVec3::new(x, 0.0, 0.0),
            },
            potential: Potential::Wyvill,
            radius: 1.6,
            strength: 1.0,
            material: None,
        })
    };
    let tree = BlobTree {
        root: Node::Blend {
            children: vec![ball(-0.5), ball(0.6)],
        },
        iso: 0.5,
    };
    let f = Field::compile(&tree).unwrap();
    let colour = |p: DVec3| [if p.x < 0.0 { 1.0 } else { 0.0 }, 0.5, 0.25];
    polygonize(
        &f,
        &Aabb::new(DVec3::splat(-2.0), DVec3::splat(2.0)),
        40,
        Some(&colour),
        &|_, _| {},
    )
    .unwrap()
}

fn close(a: [f32; 3], b: DVec3) -> bool {
    (0..3).all(|k| (f64::from(a[k]) - b[k]).abs() < 1e-5)
}

#[test]
fn glb_and_gltf_read_back() {
    let m = mesh();
    let b = m.bounds();
    for format in [Format::Glb, Format::Gltf] {
        let bytes = m.encode(format);
        let (doc, buffers, _) = gltf::import_slice(&bytes).unwrap();
        let mesh = doc.meshes().next().unwrap();
        let prim = mesh.primitives().next().unwrap();
        let reader = prim.reader(|buf| Some(&buffers[buf.index()]));
        let pos: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        let nrm: Vec<[f32; 3]> = reader.read_normals().unwrap().collect();
        let idx: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
        let col = reader.read_colors(0).unwrap().into_rgb_f32().count();
        assert_eq!(pos.len(), m.positions.len());
        assert_eq!(nrm.len(), m.positions.len());
        assert_eq!(col, m.positions.len());
        assert_eq!(idx.len(), m.triangles.len() * 3);
        let bb = prim.bounding_box();
        assert!(
            close(bb.min, b.min) && close(bb.max, b.max),
            "{format:?}: {bb:?} vs {b:?}"
        );
    }
}

#[test]
fn obj_reads_back_with_tobj() {
    let m = mesh();
    let dir = std::env::temp_dir().join(format!("blobtree-obj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("m.obj");
    m.write(&path).unwrap();
    let (models, _) = tobj::load_obj(
        &path,
        &tobj::LoadOptions {
            single_index: true,
            triangulate: true,
            ..Default::default()
        },
    )
    .unwrap();
    let mm = &models[0].mesh;
    assert_eq!(mm.positions.len(), m.positions.len() * 3);
    assert_eq!(mm.normals.len(), m.normals.len() * 3);
    assert_eq!(mm.indices.len(), m.triangles.len() * 3);
    let b = m.bounds();
    let xs: Vec<f32> = mm.positions.iter().step_by(3).copied().collect();
    let lo = xs.iter().copied().fold(f32::INFINITY, f32::min);
    assert!((f64::from(lo) - b.min.x).abs() < 1e-5);
    // No temporary file is left behind.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn ply_and_stl_have_the_right_sizes() {
    let m = mesh();
    let ply = m.encode(Format::Ply);
    let end = ply.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let head = std::str::from_utf8(&ply[..end]).unwrap();
    assert!(head.contains(&format!("element vertex {}", m.positions.len())));
    assert!(head.contains(&format!("element face {}", m.triangles.len())));
    assert_eq!(
        ply.len() - end,
        m.positions.len() * (24 + 3) + m.triangles.len() * 13
    );
    let stl = m.encode(Format::Stl);
    assert_eq!(stl.len(), 84 + 50 * m.triangles.len());
    assert_eq!(
        u32::from_le_bytes(stl[80..84].try_into().unwrap()) as usize,
        m.triangles.len()
    );
    let e = m.write(std::path::Path::new("/tmp/x.unknown")).unwrap_err();
    assert!(e.to_string().contains("expected a .glb"), "{e}");
}

#[test]
fn every_format_reads_back_with_the_same_topology() {
    let m = mesh();
    let want = m.topology();
    let dir = std::env::temp_dir().join(format!("blobtree-read-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for ext in ["glb", "gltf", "obj", "ply", "stl"] {
        let p = dir.join(format!("m.{ext}"));
        m.write(&p).unwrap();
        let back = Mesh::read(&p).unwrap();
        let t = back.topology();
        assert_eq!(
            (t.vertices, t.triangles, t.euler),
            (want.vertices, want.triangles, want.euler),
            "{ext}"
        );
        assert!(t.is_closed_manifold(), "{ext}: {t:?}");
        assert!((t.volume - want.volume).abs() < 1e-4 * want.volume, "{ext}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn same_bytes_for_any_thread_count() {
    let bytes: Vec<Vec<u8>> = [1, 2, 3]
        .iter()
        .map(|&n| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .unwrap();
            pool.install(|| mesh().encode(Format::Glb))
        })
        .collect();
    assert_eq!(bytes[0], bytes[1]);
    assert_eq!(bytes[0], bytes[2]);
}

/// Every format with room for it records the grid the mesh was made on,
/// and `Mesh::read` gets it back exactly; STL has no room and gives none.
#[test]
fn files_record_their_grid() {
    let m = mesh();
    let grid = m.grid.expect("the polygonizer records its grid");
    assert_eq!(grid.dims, glam::UVec3::splat(40));
    let dir = std::env::temp_dir().join(format!("blobtree-grid-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for ext in ["glb", "gltf", "obj", "ply", "stl"] {
        let p = dir.join(format!("m.{ext}"));
        m.write(&p).unwrap();
        let back = Mesh::read(&p).unwrap();
        let want = (ext != "stl").then_some(grid);
        assert_eq!(back.grid, want, "{ext}");
        assert_eq!(back.triangles.len(), m.triangles.len(), "{ext}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A file whose triangles name vertices it does not have is an error, not
/// a panic later (found by fuzzing: glb, gltf and ply inputs).
#[test]
fn out_of_range_indices_are_refused() {
    let m = mesh();
    let dir = std::env::temp_dir().join(format!("blobtree-badidx-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for format in [Format::Glb, Format::Ply] {
        let mut bytes = m.encode(format);
        // The last index of the last triangle: the file's final 4 bytes.
        let n = bytes.len();
        bytes[n - 4..].copy_from_slice(&999_999u32.to_le_bytes());
        let p = dir.join(format!(
            "bad.{}",
            if format == Format::Glb { "glb" } else { "ply" }
        ));
        std::fs::write(&p, &bytes).unwrap();
        let e = Mesh::read(&p).unwrap_err().to_string();
        assert!(e.contains("refers to vertex 999999"), "{format:?}: {e}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Damaged files say what is wrong in the user's terms, not the readers'.
#[test]
fn damaged_files_are_explained() {
    let m = mesh();
    let dir = std::env::temp_dir().join(format!("blobtree-damaged-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let read = |name: &str, bytes: &[u8]| {
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        Mesh::read(&p).unwrap_err().to_string()
    };
    let glb = m.encode(Format::Glb);
    let e = read("short.glb", &glb[..glb.len() / 2]);
    assert!(e.contains("short.glb") && e.contains("truncated"), "{e}");
    let mut wrong = glb.clone();
    wrong[..4].copy_from_slice(b"glTX");
    let e = read("magic.glb", &wrong);
    assert!(e.contains("not a binary glTF"), "{e}");
    let e = read(
        "external.gltf",
        br#"{"asset":{"version":"2.0"},"buffers":[{"uri":"gone.bin","byteLength":12}]}"#,
    );
    assert!(e.contains("gone.bin, which is missing"), "{e}");
    let e = read("bad.obj", b"v 1 2\nf 1 2 3\n");
    assert!(e.contains("vertex line `v`"), "{e}");
    let e = read("ascii.stl", b"solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid x\n");
    assert!(e.contains("only binary STL is read"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

fn two_materials() -> Mesh {
    let mut m = mesh();
    let mats = vec![
        blobtree_mesh::MeshMaterial {
            name: "left red".into(),
            color: [0.8, 0.1, 0.1],
            metallic: 0.0,
            roughness: 0.9,
        },
        blobtree_mesh::MeshMaterial {
            name: "right".into(),
            color: [0.1, 0.2, 0.8],
            metallic: 0.5,
            roughness: 0.3,
        },
    ];
    m.assign_materials(mats, |[a, b, c]| u32::from((a + b + c).x > 0.0));
    m
}

/// Triangles are grouped by material (stable). A glTF keeps one primitive
/// with the vertex colours in COLOR_0 under one white material (the
/// factors are the triangle-weighted means); OBJ has `usemtl` groups with
/// a .mtl beside; PLY has sRGB colour bytes.
#[test]
fn materials_reach_every_format() {
    let plain = mesh();
    let m = two_materials();
    assert_eq!(m.triangles.len(), plain.triangles.len());
    assert!(m.triangle_materials.windows(2).all(|w| w[0] <= w[1]));
    let runs = m.material_runs();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0].0, Some(0));
    // Every triangle of the left run has its centre at x < 0.
    for t in &m.triangles[runs[0].1..runs[0].2] {
        let c: DVec3 = t.iter().map(|&i| m.positions[i as usize]).sum();
        assert!(c.x <= 0.0);
    }
    let dir = std::env::temp_dir().join(format!("blobtree-materials-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let glb = dir.join("m.glb");
    m.write(&glb).unwrap();
    let (doc, _, _) = gltf::import(&glb).unwrap();
    let mats: Vec<_> = doc.materials().collect();
    assert_eq!(mats.len(), 1);
    assert_eq!(mats[0].name(), Some("blobtree"));
    let pbr = mats[0].pbr_metallic_roughness();
    assert_eq!(pbr.base_color_factor(), [1.0; 4]);
    let left = (runs[0].2 - runs[0].1) as f32;
    let right = (runs[1].2 - runs[1].1) as f32;
    let mean = |a: f32, b: f32| (a * left + b * right) / (left + right);
    assert!((pbr.metallic_factor() - mean(0.0, 0.5)).abs() < 1e-6);
    assert!((pbr.roughness_factor() - mean(0.9, 0.3)).abs() < 1e-6);
    let prims: Vec<_> = doc.meshes().next().unwrap().primitives().collect();
    assert_eq!(prims.len(), 1);
    assert_eq!(prims[0].material().index(), Some(0));
    assert!(prims[0].get(&gltf::Semantic::Colors(0)).is_some());
    // Read back: one primitive, its vertices shared, still closed.
    let back = Mesh::read(&glb).unwrap();
    assert_eq!(back.triangles.len(), plain.triangles.len());
    assert_eq!(back.positions.len(), plain.positions.len());
    assert!(back.topology().is_closed_manifold());
    let obj = dir.join("m.obj");
    m.write(&obj).unwrap();
    let text = std::fs::read_to_string(&obj).unwrap();
    assert!(text.contains("mtllib m.mtl"));
    assert_eq!(text.matches("usemtl ").count(), 2);
    assert!(text.contains("usemtl left_red"));
    let (models, mtls) = tobj::load_obj(
        &obj,
        &tobj::LoadOptions {
            single_index: true,
            triangulate: true,
            ..Default::default()
        },
    )
    .unwrap();
    let mtls = mtls.unwrap();
    assert_eq!(mtls.len(), 2);
    assert_eq!(mtls[1].diffuse, Some([0.1, 0.2, 0.8]));
    // tobj splits the groups into models with their own vertices; read
    // back, the file's one vertex list joins them again: still closed.
    assert_eq!(models.len(), 2);
    let back = Mesh::read(&obj).unwrap();
    assert_eq!(back.positions.len(), plain.positions.len());
    assert_eq!(back.triangles.len(), plain.triangles.len());
    assert!(back.topology().is_closed_manifold());
    // PLY colours are sRGB bytes: linear 0.5 is 188, 0.25 is 137.
    let ply = plain.encode(Format::Ply);
    let head =
        std::str::from_utf8(&ply[..ply.windows(10).position(|w| w == b"end_header").unwrap()])
            .unwrap();
    assert!(head.contains("property uchar red"));
    let body = &ply[head.len() + 11..];
    assert_eq!(
        &body[24..27],
        &[if plain.positions[0].x < 0.0 { 255 } else { 0 }, 188, 137]
    );
    std::fs::remove_dir_all(&dir).ok();
}

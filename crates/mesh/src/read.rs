//! Reading meshes back: glTF through the gltf crate, OBJ through tobj,
//! and the binary PLY and STL layouts that [`Mesh::encode`] writes.

use crate::{Format, Mesh, GRID_KEY};
use blobtree_field::Grid;
use glam::DVec3;
use std::collections::HashMap;
use std::path::Path;

fn bad(path: &Path, msg: impl std::fmt::Display) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidData,
        format!("{}: {msg}", path.display()),
    )
}

impl Mesh {
    /// Reads a mesh file; the format comes from the extension. The grid the
    /// mesh was made on comes back where the file records it.
    pub fn read(path: &Path) -> std::io::Result<Mesh> {
        let format = Format::from_path(path)
            .ok_or_else(|| bad(path, "expected a .glb, .gltf, .obj, .ply or .stl file"))?;
        let mut m = Mesh::read_geometry(path, format)?;
        // A file may claim anything: refuse what the mesh type cannot hold.
        let n = m.positions.len();
        if let Some((i, t)) = m
            .triangles
            .iter()
            .enumerate()
            .find(|(_, t)| t.iter().any(|&v| v as usize >= n))
        {
            return Err(bad(
                path,
                format!(
                    "triangle {i} refers to vertex {} but there are {n} vertices",
                    t.iter().max().copied().unwrap_or(0)
                ),
            ));
        }
        if !m.normals.is_empty() && m.normals.len() != n {
            return Err(bad(
                path,
                format!("{} normals for {n} vertices", m.normals.len()),
            ));
        }
        m.grid = read_grid(path, format)?;
        Ok(m)
    }

    fn read_geometry(path: &Path, format: Format) -> std::io::Result<Mesh> {
        match format {
            Format::Glb | Format::Gltf => {
                check_gltf_references(path, format)?;
                // The gltf crate can panic on damaged files, in its
                // validation and in its readers (an accessor index past the
                // end; an index accessor of floats: both found by fuzzing).
                // The references are checked above; any other panic in
                // there becomes an error rather than ending the caller.
                std::panic::catch_unwind(|| read_gltf(path)).unwrap_or_else(|_| {
                    Err(bad(
                        path,
                        "a damaged glTF file (the gltf crate failed on it)",
                    ))
                })
            }
            Format::Obj => {
                let opts = tobj::LoadOptions {
                    single_index: true,
                    triangulate: true,
                    ..Default::default()
                };
                // tobj 4 resolves a relative index before the first
                // vertex (`f 1//-200` with fewer normals) to a huge one and
                // multiplies it, overflowing (a panic in debug builds; found
                // by fuzzing): any panic in there becomes an error.
                let loaded = std::panic::catch_unwind(|| tobj::load_obj(path, &opts))
                    .map_err(|_| bad(path, "a damaged OBJ file (the tobj crate failed on it)"))?;
                let (models, _) = loaded.map_err(|e| bad(path, obj_message(&e)))?;
                Ok(join_obj_models(models))
            }
            Format::Ply => read_ply(path, &std::fs::read(path)?),
            Format::Stl => read_stl(path, &std::fs::read(path)?),
        }
    }
}

/// One mesh from tobj's models. tobj starts a model at each `usemtl`
/// group and gives it its own copy of the vertices it uses, while the file
/// (and Blender's importer) has one vertex list: a vertex of a later model
/// with exactly the position and normal of one in an earlier model is that
/// vertex, so the groups stay joined along material borders. Within a
/// model nothing is merged.
fn join_obj_models(models: Vec<tobj::Model>) -> Mesh {
    let mut m = Mesh::default();
    let mut earlier: HashMap<([u32; 3], [u32; 3]), u32> = HashMap::new();
    for model in models {
        let mm = model.mesh;
        let first = m.positions.len();
        let mut map = Vec::with_capacity(mm.positions.len() / 3);
        for (k, c) in mm.positions.chunks_exact(3).enumerate() {
            let n = mm
                .normals
                .get(3 * k..3 * k + 3)
                .map_or([0.0; 3], |n| [n[0], n[1], n[2]]);
            let key = ([c[0], c[1], c[2]].map(f32::to_bits), n.map(f32::to_bits));
            if let Some(&i) = earlier.get(&key) {
                map.push(i);
                continue;
            }
            map.push(m.positions.len() as u32);
            m.positions
                .push(DVec3::new(c[0].into(), c[1].into(), c[2].into()));
            if !mm.normals.is_empty() {
                m.normals.push(glam::Vec3::from_array(n));
            }
        }
        for (k, p) in m.positions[first..].iter().enumerate() {
            let n = m.normals.get(first + k).map_or([0.0; 3], |n| n.to_array());
            earlier
                .entry((
                    p.as_vec3().to_array().map(f32::to_bits),
                    n.map(f32::to_bits),
                ))
                .or_insert((first + k) as u32);
        }
        m.triangles.extend(
            mm.indices.chunks_exact(3).map(|c| {
                [c[0], c[1], c[2]].map(|i| map.get(i as usize).copied().unwrap_or(u32::MAX))
            }),
        );
    }
    m
}

/// The triangles of every primitive of a glTF file.
fn read_gltf(path: &Path) -> std::io::Result<Mesh> {
    let (doc, buffers, _) = gltf::import(path).map_err(|e| bad(path, gltf_message(&e)))?;
    let mut m = Mesh::default();
    // Primitives that share one POSITION accessor (a primitive per
    // material) share their vertices: read them once.
    let mut bases: HashMap<usize, (u32, u32)> = HashMap::new();
    for mesh in doc.meshes() {
        for prim in mesh.primitives() {
            let r = prim.reader(|b| Some(&buffers[b.index()]));
            let accessor = prim
                .get(&gltf::Semantic::Positions)
                .ok_or_else(|| bad(path, "a primitive without POSITION"))?
                .index();
            let (base, count) = match bases.get(&accessor) {
                Some(&b) => b,
                None => {
                    let base = m.positions.len() as u32;
                    let pos = r
                        .read_positions()
                        .ok_or_else(|| bad(path, "a primitive without POSITION"))?;
                    m.positions
                        .extend(pos.map(|p| DVec3::from(p.map(f64::from))));
                    if let Some(n) = r.read_normals() {
                        m.normals.extend(n.map(glam::Vec3::from));
                    }
                    let b = (base, m.positions.len() as u32 - base);
                    bases.insert(accessor, b);
                    b
                }
            };
            let idx: Vec<u32> = match r.read_indices() {
                Some(i) => i.into_u32().collect(),
                None => (0..count).collect(),
            };
            m.triangles.extend(
                idx.chunks_exact(3)
                    .map(|c| [c[0] + base, c[1] + base, c[2] + base]),
            );
        }
    }
    Ok(m)
}

/// The JSON of a .gltf file or a .glb's JSON chunk (empty if there is none).
fn gltf_json(b: &[u8], format: Format) -> &[u8] {
    if format == Format::Glb {
        // Header (12 bytes), then the JSON chunk: length, type, data.
        let len = b
            .get(12..16)
            .map(|s| u32::from_le_bytes(s.try_into().expect("four bytes")) as usize);
        len.and_then(|n| b.get(20..20 + n)).unwrap_or(&[])
    } else {
        b
    }
}

/// Every accessor a mesh primitive names exists (the gltf crate indexes
/// them unchecked while validating).
fn check_gltf_references(path: &Path, format: Format) -> std::io::Result<()> {
    let b = std::fs::read(path)?;
    let text = b.trim_ascii_start().starts_with(b"{");
    if format == Format::Glb && !b.starts_with(b"glTF") && !text {
        return Err(bad(
            path,
            "not a binary glTF file: it lacks the `glTF` header that .glb files start with",
        ));
    }
    let Ok(v) = serde_json::from_slice::<serde_json::Value>(gltf_json(&b, format)) else {
        // Not JSON at all: the gltf crate says so itself.
        return Ok(());
    };
    // External buffers: name the one that is missing (the gltf crate's
    // error does not).
    for (i, b) in v["buffers"].as_array().into_iter().flatten().enumerate() {
        if let Some(uri) = b["uri"].as_str().filter(|u| !u.starts_with("data:")) {
            let file = path.parent().unwrap_or(Path::new(".")).join(uri);
            if !file.is_file() {
                return Err(bad(
                    path,
                    format!(
                        "buffer {i} refers to {}, which is missing: keep the .gltf's files beside it, or export a .glb",
                        file.display()
                    ),
                ));
            }
        }
    }
    let accessors = v["accessors"].as_array().map_or(0, Vec::len);
    let prims = v["meshes"]
        .as_array()
        .into_iter()
        .flatten()
        .flat_map(|m| m["primitives"].as_array().into_iter().flatten());
    for p in prims {
        let attrs = p["attributes"]
            .as_object()
            .into_iter()
            .flatten()
            .map(|(_, i)| i);
        for i in attrs.chain(std::iter::once(&p["indices"])) {
            if let Some(i) = i.as_u64() {
                if i as usize >= accessors {
                    return Err(bad(
                        path,
                        format!("a mesh names accessor {i} but there are {accessors}"),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// What a gltf crate error means for the file, in a user's terms.
fn gltf_message(e: &gltf::Error) -> String {
    use gltf::binary::Error as B;
    use gltf::Error as G;
    let truncated = "the file ends early: it is truncated or damaged".to_string();
    match e {
        G::Io(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => truncated,
        G::Binary(B::Magic(_)) => {
            "not a binary glTF file (it lacks the `glTF` header): a text glTF needs the .gltf extension".into()
        }
        G::Binary(B::Version(v)) => format!("binary glTF version {v}: only version 2 is read"),
        G::Binary(B::Length { .. } | B::ChunkLength { .. } | B::Io(_)) => truncated,
        G::Binary(B::ChunkType(_) | B::UnknownChunkType(_)) => {
            "the binary glTF's chunks are out of order or unknown: the file is damaged".into()
        }
        G::Deserialize(j) => format!("its JSON is not glTF: {j}"),
        G::BufferLength {
            buffer,
            expected,
            actual,
        } => format!(
            "buffer {buffer} holds {actual} bytes but declares {expected}: the file or its .bin is truncated"
        ),
        G::MissingBlob => "it refers to a binary chunk it does not hold".into(),
        G::UnsupportedScheme => "a buffer's URI is neither a file nor a data: URI".into(),
        G::Validation(v) => match v.first() {
            Some((path, err)) => format!(
                "not valid glTF ({} problem{}), first at {}: {err}",
                v.len(),
                if v.len() == 1 { "" } else { "s" },
                path.as_str()
            ),
            None => "not valid glTF".into(),
        },
        other => other.to_string(),
    }
}

/// What a tobj error means for the file.
fn obj_message(e: &tobj::LoadError) -> String {
    use tobj::LoadError as L;
    match e {
        L::OpenFileFailed | L::ReadError => "the file cannot be read".into(),
        L::PositionParseError => "a vertex line `v` does not hold three numbers".into(),
        L::NormalParseError => "a normal line `vn` does not hold three numbers".into(),
        L::TexcoordParseError => "a texture coordinate line `vt` does not hold numbers".into(),
        L::ColorParseError => "a vertex colour does not hold three numbers".into(),
        L::FaceParseError | L::InvalidPolygon => {
            "a face line `f` is malformed: expected three or more vertex indices".into()
        }
        L::FaceVertexOutOfBounds | L::FaceNormalOutOfBounds | L::FaceTexCoordOutOfBounds => {
            "a face refers to a vertex, normal or texture coordinate that the file does not hold"
                .into()
        }
        L::MaterialParseError => "its material library (.mtl) cannot be parsed".into(),
        other => other.to_string(),
    }
}

/// The grid record of a mesh file, if it has one.
fn read_grid(path: &Path, format: Format) -> std::io::Result<Option<Grid>> {
    let line = |text: &str, prefix: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(prefix))
            .and_then(Grid::from_record)
    };
    Ok(match format {
        Format::Stl => None,
        Format::Ply => {
            let b = std::fs::read(path)?;
            let end = b
                .windows(11)
                .position(|w| w == b"end_header\n")
                .unwrap_or(0);
            line(
                &String::from_utf8_lossy(&b[..end]),
                &format!("comment {GRID_KEY} "),
            )
        }
        Format::Obj => {
            let text = String::from_utf8_lossy(&std::fs::read(path)?).into_owned();
            // The record sits in the leading comments.
            let head: String = text
                .lines()
                .take_while(|l| l.starts_with('#'))
                .collect::<Vec<_>>()
                .join("\n");
            line(&head, &format!("# {GRID_KEY} "))
        }
        Format::Glb | Format::Gltf => {
            let b = std::fs::read(path)?;
            serde_json::from_slice::<serde_json::Value>(gltf_json(&b, format))
                .ok()
                .and_then(|v| {
                    v["asset"]["extras"][GRID_KEY]
                        .as_str()
                        .and_then(Grid::from_record)
                })
        }
    })
}

fn f32_at(b: &[u8], at: usize) -> Option<f32> {
    Some(f32::from_le_bytes(b.get(at..at + 4)?.try_into().ok()?))
}

fn read_ply(path: &Path, b: &[u8]) -> std::io::Result<Mesh> {
    let end = b
        .windows(11)
        .position(|w| w == b"end_header\n")
        .ok_or_else(|| bad(path, "no PLY header"))?
        + 11;
    let head = std::str::from_utf8(&b[..end]).map_err(|e| bad(path, e))?;
    if !head.contains("format binary_little_endian 1.0") {
        return Err(bad(
            path,
            "only binary little-endian PLY is read: export it as binary PLY",
        ));
    }
    let count = |what: &str| -> std::io::Result<usize> {
        head.lines()
            .find_map(|l| l.strip_prefix(&format!("element {what} ")))
            .and_then(|n| n.trim().parse().ok())
            .ok_or_else(|| bad(path, format!("no element {what}")))
    };
    let (nv, nf) = (count("vertex")?, count("face")?);
    let floats = head
        .lines()
        .filter(|l| l.starts_with("property float"))
        .count();
    let bytes = head
        .lines()
        .filter(|l| l.starts_with("property uchar") && !l.contains("list"))
        .count();
    let stride = floats * 4 + bytes;
    let mut m = Mesh::default();
    let mut at = end;
    for _ in 0..nv {
        let v = |k: usize| {
            f32_at(b, at + 4 * k)
                .map(f64::from)
                .ok_or_else(|| bad(path, "truncated vertices"))
        };
        m.positions.push(DVec3::new(v(0)?, v(1)?, v(2)?));
        if floats >= 6 {
            m.normals.push(DVec3::new(v(3)?, v(4)?, v(5)?).as_vec3());
        }
        at += stride;
    }
    for _ in 0..nf {
        if b.get(at) != Some(&3) {
            return Err(bad(path, "only triangle faces are read"));
        }
        let i = |k: usize| -> std::io::Result<u32> {
            let s = b
                .get(at + 1 + 4 * k..at + 5 + 4 * k)
                .ok_or_else(|| bad(path, "truncated faces"))?;
            Ok(i32::from_le_bytes(s.try_into().expect("four bytes")) as u32)
        };
        m.triangles.push([i(0)?, i(1)?, i(2)?]);
        at += 13;
    }
    Ok(m)
}

fn read_stl(path: &Path, b: &[u8]) -> std::io::Result<Mesh> {
    let n = b
        .get(80..84)
        .map(|s| u32::from_le_bytes(s.try_into().expect("four bytes")) as usize);
    let n = n.ok_or_else(|| bad(path, "too short for a binary STL: only binary STL is read"))?;
    if b.len() < 84 + 50 * n {
        return Err(bad(
            path,
            "the file ends early for its triangle count: it is truncated, or an ASCII STL (only binary STL is read)",
        ));
    }
    // STL repeats vertices per facet: merge equal positions back.
    let mut m = Mesh::default();
    let mut index: HashMap<[u32; 3], u32> = HashMap::new();
    for f in 0..n {
        let at = 84 + 50 * f + 12;
        let mut t = [0u32; 3];
        for (k, slot) in t.iter_mut().enumerate() {
            let p: [f32; 3] =
                std::array::from_fn(|c| f32_at(b, at + 12 * k + 4 * c).expect("length checked"));
            *slot = *index.entry(p.map(f32::to_bits)).or_insert_with(|| {
                m.positions.push(DVec3::from(p.map(f64::from)));
                m.positions.len() as u32 - 1
            });
        }
        m.triangles.push(t);
    }
    Ok(m)
}

//! Mesh files: glTF 2.0 (.glb and .gltf, through the gltf crate's JSON
//! types), Wavefront OBJ with normals, binary little-endian PLY, binary
//! STL. Every file is written atomically (temporary file, then rename).

use crate::Mesh;
use gltf_json as json;
use json::validation::{Checked::Valid, USize64};
use std::path::Path;

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Binary glTF 2.0.
    Glb,
    /// glTF 2.0 JSON with the buffer embedded as a data URI.
    Gltf,
    /// Wavefront OBJ.
    Obj,
    /// Binary little-endian PLY.
    Ply,
    /// Binary STL.
    Stl,
}

impl Format {
    /// The format named by a path's extension.
    pub fn from_path(p: &Path) -> Option<Format> {
        let ext = p.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "glb" => Format::Glb,
            "gltf" => Format::Gltf,
            "obj" => Format::Obj,
            "ply" => Format::Ply,
            "stl" => Format::Stl,
            _ => return None,
        })
    }
}

impl Mesh {
    /// The file's bytes in `format`.
    pub fn encode(&self, format: Format) -> Vec<u8> {
        match format {
            Format::Glb => self.to_glb(),
            Format::Gltf => self.to_gltf().into_bytes(),
            Format::Obj => self.to_obj().into_bytes(),
            Format::Ply => self.to_ply(),
            Format::Stl => self.to_stl(),
        }
    }

    /// Writes the mesh in the format its extension names, atomically.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let format = Format::from_path(path).ok_or_else(|| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!(
                    "{}: expected a .glb, .gltf, .obj, .ply or .stl file name",
                    path.display()
                ),
            )
        })?;
        write_atomic(path, &self.encode(format))
    }

    /// Byte lengths of the buffer's sections: positions, normals,
    /// colours, indices (each padded to 4 bytes in the buffer; all are
    /// multiples of 4 already).
    fn section_sizes(&self) -> [usize; 4] {
        [
            12 * self.positions.len(),
            12 * self.normals.len(),
            12 * self.colors.len(),
            12 * self.triangles.len(),
        ]
    }

    /// Appends the binary buffer: f32 positions, normals and colours, then
    /// u32 indices, little endian.
    fn write_bin(&self, b: &mut Vec<u8>) {
        for p in self.positions.iter().chain(&self.normals) {
            p.as_vec3()
                .to_array()
                .iter()
                .for_each(|c| b.extend(c.to_le_bytes()));
        }
        for c in self.colors.iter().flatten() {
            b.extend(c.to_le_bytes());
        }
        for i in self.triangles.iter().flatten() {
            b.extend(i.to_le_bytes());
        }
    }

    /// The glTF JSON for the buffer [`Mesh::write_bin`] writes.
    fn gltf_root(&self, uri: Option<String>) -> json::Root {
        let sizes = self.section_sizes();
        let targets = [
            json::buffer::Target::ArrayBuffer,
            json::buffer::Target::ArrayBuffer,
            json::buffer::Target::ArrayBuffer,
            json::buffer::Target::ElementArrayBuffer,
        ];
        let mut views = Vec::new();
        let mut offset = 0;
        for (len, target) in sizes.into_iter().zip(targets) {
            views.push((offset, len, target));
            offset += len;
        }
        let bin_len = offset;
        let mut root = json::Root::default();
        root.asset.generator = Some(format!("blobtree {}", env!("CARGO_PKG_VERSION")));
        let buffer = root.push(json::Buffer {
            byte_length: USize64(bin_len as u64),
            name: None,
            uri,
            extensions: None,
            extras: Default::default(),
        });
        let mut view_ix = Vec::new();
        for (offset, len, target) in &views {
            view_ix.push(root.push(json::buffer::View {
                buffer,
                byte_length: USize64(*len as u64),
                byte_offset: Some(USize64(*offset as u64)),
                byte_stride: None,
                name: None,
                target: Some(Valid(*target)),
                extensions: None,
                extras: Default::default(),
            }));
        }
        // The f32 values written, so that min and max match them exactly.
        let (lo, hi) = if self.positions.is_empty() {
            ([0.0f32; 3], [0.0f32; 3])
        } else {
            let mut lo = [f32::INFINITY; 3];
            let mut hi = [f32::NEG_INFINITY; 3];
            for p in &self.positions {
                let p = p.as_vec3().to_array();
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            (lo, hi)
        };
        let accessor = |root: &mut json::Root,
                        view,
                        count: usize,
                        ty,
                        comp,
                        min: Option<[f32; 3]>,
                        max: Option<[f32; 3]>| {
            root.push(json::Accessor {
                buffer_view: Some(view),
                byte_offset: None,
                count: USize64(count as u64),
                component_type: Valid(json::accessor::GenericComponentType(comp)),
                extensions: None,
                extras: Default::default(),
                type_: Valid(ty),
                min: min.map(|m| json::Value::from(m.to_vec())),
                max: max.map(|m| json::Value::from(m.to_vec())),
                name: None,
                normalized: false,
                sparse: None,
            })
        };
        use json::accessor::{ComponentType, Type};
        let n = self.positions.len();
        let a_pos = accessor(
            &mut root,
            view_ix[0],
            n,
            Type::Vec3,
            ComponentType::F32,
            Some(lo),
            Some(hi),
        );
        let a_nrm = accessor(
            &mut root,
            view_ix[1],
            n,
            Type::Vec3,
            ComponentType::F32,
            None,
            None,
        );
        let a_col = (!self.colors.is_empty()).then(|| {
            accessor(
                &mut root,
                view_ix[2],
                n,
                Type::Vec3,
                ComponentType::F32,
                None,
                None,
            )
        });
        let a_idx = accessor(
            &mut root,
            view_ix[3],
            self.triangles.len() * 3,
            Type::Scalar,
            ComponentType::U32,
            None,
            None,
        );
        let mut attributes = std::collections::BTreeMap::new();
        attributes.insert(Valid(json::mesh::Semantic::Positions), a_pos);
        attributes.insert(Valid(json::mesh::Semantic::Normals), a_nrm);
        if let Some(c) = a_col {
            attributes.insert(Valid(json::mesh::Semantic::Colors(0)), c);
        }
        let mesh = root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some("blobtree".into()),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: Default::default(),
                indices: Some(a_idx),
                material: None,
                mode: Valid(json::mesh::Mode::Triangles),
                targets: None,
            }],
            weights: None,
        });
        let node = root.push(json::Node {
            mesh: Some(mesh),
            ..Default::default()
        });
        let scene = root.push(json::Scene {
            extensions: None,
            extras: Default::default(),
            name: None,
            nodes: vec![node],
        });
        root.scene = Some(scene);
        root
    }

    /// Binary glTF: header, JSON chunk, BIN chunk.
    pub fn to_glb(&self) -> Vec<u8> {
        let root = self.gltf_root(None);
        let mut js = json::serialize::to_vec(&root).expect("glTF JSON serialises");
        while js.len() % 4 != 0 {
            js.push(b' ');
        }
        let bin_len: usize = self.section_sizes().iter().sum();
        let total = 12 + 8 + js.len() + 8 + bin_len;
        // One buffer, the binary chunk written straight into it.
        let mut out = Vec::with_capacity(total);
        out.extend_from_slice(b"glTF");
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&(total as u32).to_le_bytes());
        out.extend_from_slice(&(js.len() as u32).to_le_bytes());
        out.extend_from_slice(b"JSON");
        out.extend_from_slice(&js);
        out.extend_from_slice(&(bin_len as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        self.write_bin(&mut out);
        debug_assert_eq!(out.len(), total);
        out
    }

    /// glTF JSON with the buffer embedded as a base64 data URI.
    pub fn to_gltf(&self) -> String {
        let mut bin = Vec::with_capacity(self.section_sizes().iter().sum());
        self.write_bin(&mut bin);
        let uri = format!("data:application/octet-stream;base64,{}", base64(&bin));
        let root = self.gltf_root(Some(uri));
        json::serialize::to_string_pretty(&root).expect("glTF JSON serialises")
    }

    /// Wavefront OBJ with `vn` normals (1-based `f v//vn`).
    pub fn to_obj(&self) -> String {
        use std::fmt::Write;
        let mut s = String::with_capacity(self.positions.len() * 80);
        s.push_str("# blobtree mesh\n");
        for p in &self.positions {
            let _ = writeln!(s, "v {} {} {}", p.x as f32, p.y as f32, p.z as f32);
        }
        for n in &self.normals {
            let _ = writeln!(s, "vn {} {} {}", n.x as f32, n.y as f32, n.z as f32);
        }
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| i + 1);
            let _ = writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}");
        }
        s
    }

    /// Binary little-endian PLY with normals (and colours when present).
    pub fn to_ply(&self) -> Vec<u8> {
        let colors = !self.colors.is_empty();
        let mut h = format!(
            "ply\nformat binary_little_endian 1.0\ncomment blobtree mesh\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n",
            self.positions.len()
        );
        if colors {
            h.push_str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
        }
        h.push_str(&format!(
            "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
            self.triangles.len()
        ));
        let mut out = h.into_bytes();
        for (i, (p, n)) in self.positions.iter().zip(&self.normals).enumerate() {
            for v in [p.x, p.y, p.z, n.x, n.y, n.z] {
                out.extend_from_slice(&(v as f32).to_le_bytes());
            }
            if colors {
                out.extend(self.colors[i].map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8));
            }
        }
        for t in &self.triangles {
            out.push(3);
            for i in t {
                out.extend_from_slice(&(*i as i32).to_le_bytes());
            }
        }
        out
    }

    /// Binary STL (facet normals from the winding).
    pub fn to_stl(&self) -> Vec<u8> {
        let mut out = vec![0u8; 80];
        out[..16].copy_from_slice(b"blobtree mesh   ");
        out.extend_from_slice(&(self.triangles.len() as u32).to_le_bytes());
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            let n = (b - a).cross(c - a).normalize_or_zero();
            for v in [n, a, b, c] {
                for k in 0..3 {
                    out.extend_from_slice(&(v[k] as f32).to_le_bytes());
                }
            }
            out.extend_from_slice(&[0, 0]);
        }
        out
    }
}

fn base64(data: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(data.len().div_ceil(3) * 4);
    for c in data.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// Writes through a temporary file beside `path`, then renames it over
/// `path`: an interrupted run never leaves a partial file there.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let r = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r
}

#[cfg(test)]
mod tests {
    #[test]
    fn base64_known() {
        assert_eq!(super::base64(b"Man"), "TWFu");
        assert_eq!(super::base64(b"Ma"), "TWE=");
        assert_eq!(super::base64(b"M"), "TQ==");
    }
}

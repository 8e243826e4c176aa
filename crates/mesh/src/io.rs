//! Mesh files: glTF 2.0 (.glb and .gltf, through the gltf crate's JSON
//! types), Wavefront OBJ with normals, binary little-endian PLY, binary
//! STL. Every file is written atomically (temporary file, then rename).
//! Where the format has room (glTF `asset.extras`, a PLY or OBJ comment),
//! the file records the grid the mesh was made on ([`GRID_KEY`]).

use crate::Mesh;
use gltf_json as json;
use json::validation::{Checked::Valid, USize64};
use std::io::Write;
use std::path::Path;

/// The key of the grid record in mesh files: `blobtree_grid` in glTF's
/// `asset.extras`, `comment blobtree_grid …` in PLY, `# blobtree_grid …`
/// in OBJ, followed by [`blobtree_field::Grid::to_record`]'s line.
pub const GRID_KEY: &str = "blobtree_grid";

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
        let mut out = Vec::new();
        self.write_to(format, &mut out)
            .expect("writing to a Vec cannot fail");
        out
    }

    /// Streams the file in `format` to `w`: no copy of the whole file is
    /// held in memory.
    pub fn write_to(&self, format: Format, w: &mut dyn Write) -> std::io::Result<()> {
        match format {
            Format::Glb => self.write_glb(w),
            Format::Gltf => w.write_all(self.to_gltf().as_bytes()),
            Format::Obj => self.write_obj(w, None),
            Format::Ply => self.write_ply(w),
            Format::Stl => self.write_stl(w),
        }
    }

    /// Writes the mesh in the format its extension names (.glb, .gltf,
    /// .obj, .ply, .stl), atomically: a temporary file beside it, then a
    /// rename, so an interrupted run never leaves half a file.
    ///
    /// ```
    /// use blobtree_field::glam::DVec3;
    /// use blobtree_field::{BlobTree, Field, Node, Primitive};
    /// use blobtree_mesh::{polygonize_with, Mesh, MeshSettings};
    ///
    /// let tree = BlobTree { root: Node::Primitive(Primitive::point(DVec3::ZERO, 2.0)), iso: 0.5 };
    /// let field = Field::compile(&tree)?;
    /// let mesh = polygonize_with(&field, &MeshSettings { resolution: 32, ..Default::default() })?;
    /// let dir = std::env::temp_dir().join(format!("blobtree-write-doc-{}", std::process::id()));
    /// std::fs::create_dir_all(&dir)?;
    /// for name in ["ball.glb", "ball.obj", "ball.ply", "ball.stl"] {
    ///     mesh.write(&dir.join(name))?;
    ///     // Read back: the same triangles, still closed.
    ///     let back = Mesh::read(&dir.join(name))?;
    ///     assert_eq!(back.triangle_count(), mesh.triangle_count());
    ///     assert!(back.topology().is_closed_manifold(), "{name}");
    /// }
    /// // An unknown extension is refused before anything is written.
    /// assert!(mesh.write(&dir.join("ball.txt")).is_err());
    /// # std::fs::remove_dir_all(&dir).ok();
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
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
        if format == Format::Obj && !self.materials.is_empty() {
            // The .mtl beside it, named after it, written first so that the
            // OBJ never names a missing file.
            let lib = path.with_extension("mtl");
            let name = lib
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            blobtree_field::write_atomic(&lib, |w| w.write_all(self.mtl().as_bytes()))?;
            return blobtree_field::write_atomic(path, |w| self.write_obj(w, Some(&name)));
        }
        blobtree_field::write_atomic(path, |w| self.write_to(format, w))
    }

    /// Whether the glTF carries COLOR_0: whenever the mesh has colours,
    /// unless it has materials and one colour everywhere (one scene
    /// material), which the material's base colour then carries. They are
    /// the colours the tracer blends at each vertex; the one material is
    /// white where they are, so glTF's product of the two is the vertex
    /// colour.
    pub(crate) fn gltf_colors(&self) -> bool {
        !self.colors.is_empty() && (self.materials.is_empty() || self.uniform_color().is_none())
    }

    /// The colour of every vertex, when they all have the same.
    fn uniform_color(&self) -> Option<[f32; 3]> {
        let first = *self.colors.first()?;
        self.colors.iter().all(|c| *c == first).then_some(first)
    }

    /// The one glTF material of the mesh (`colors`: whether it has
    /// COLOR_0), if it has materials: named after
    /// the scene's material when there is one, `blobtree` when there are
    /// several; base colour white under COLOR_0 (else the one vertex
    /// colour, or the first material's), metallic and roughness the
    /// triangle-weighted means (glTF has no per-vertex factors).
    fn gltf_material(&self, colors: bool) -> Option<crate::MeshMaterial> {
        let first = self.materials.first()?;
        let mut count = vec![0usize; self.materials.len()];
        for &m in &self.triangle_materials {
            if let Some(c) = count.get_mut(m as usize) {
                *c += 1;
            }
        }
        let total = count.iter().sum::<usize>();
        let mean = |f: fn(&crate::MeshMaterial) -> f32| {
            if total == 0 {
                return f(first);
            }
            let s: f64 = self
                .materials
                .iter()
                .zip(&count)
                .map(|(m, &c)| f64::from(f(m)) * c as f64)
                .sum();
            (s / total as f64) as f32
        };
        Some(crate::MeshMaterial {
            name: if self.materials.len() == 1 {
                first.name.clone()
            } else {
                "blobtree".into()
            },
            color: if colors {
                [1.0; 3]
            } else {
                self.uniform_color().unwrap_or(first.color)
            },
            metallic: mean(|m| m.metallic),
            roughness: mean(|m| m.roughness),
        })
    }

    /// Byte lengths of the buffer's sections: positions, normals,
    /// colours, indices (each padded to 4 bytes in the buffer; all are
    /// multiples of 4 already), `colors` as [`Mesh::gltf_colors`] says.
    pub(crate) fn section_sizes(&self, colors: bool) -> [usize; 4] {
        [
            12 * self.positions.len(),
            12 * self.normals.len(),
            if colors { 12 * self.colors.len() } else { 0 },
            12 * self.triangles.len(),
        ]
    }

    /// Writes the binary buffer: f32 positions, normals and colours, then
    /// u32 indices, little endian.
    pub(crate) fn write_bin(&self, w: &mut dyn Write, colors: bool) -> std::io::Result<()> {
        put_triples(w, &self.positions, |p| {
            p.as_vec3().to_array().map(f32::to_le_bytes)
        })?;
        put_triples(w, &self.normals, |n| n.to_array().map(f32::to_le_bytes))?;
        if colors {
            put_triples(w, &self.colors, |c| c.map(f32::to_le_bytes))?;
        }
        put_triples(w, &self.triangles, |t| t.map(u32::to_le_bytes))
    }

    /// The glTF JSON for the buffer [`Mesh::write_bin`] writes.
    fn gltf_root(&self, uri: Option<String>, colors: bool) -> json::Root {
        let bin_len: usize = self.section_sizes(colors).iter().sum();
        let mut root = json::Root::default();
        root.asset.generator = Some(format!("blobtree {}", env!("CARGO_PKG_VERSION")));
        if let Some(g) = &self.grid {
            let extras = serde_json::json!({ GRID_KEY: g.to_record() });
            root.asset.extras = serde_json::value::to_raw_value(&extras).ok();
        }
        let buffer = push_buffer(&mut root, bin_len, uri);
        let mesh = self.push_gltf_mesh(&mut root, buffer, 0, "blobtree", colors);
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

    /// Adds this mesh's views, accessors and mesh to `root`, for the
    /// sections [`Mesh::write_bin`] writes at `base` in `buffer`.
    pub(crate) fn push_gltf_mesh(
        &self,
        root: &mut json::Root,
        buffer: json::Index<json::Buffer>,
        base: usize,
        name: &str,
        colors: bool,
    ) -> json::Index<json::Mesh> {
        let sizes = self.section_sizes(colors);
        let targets = [
            json::buffer::Target::ArrayBuffer,
            json::buffer::Target::ArrayBuffer,
            json::buffer::Target::ArrayBuffer,
            json::buffer::Target::ElementArrayBuffer,
        ];
        let mut views = Vec::new();
        let mut offset = base;
        for (len, target) in sizes.into_iter().zip(targets) {
            views.push((offset, len, target));
            offset += len;
        }
        let mut view_ix = Vec::new();
        for (k, (offset, len, target)) in views.iter().enumerate() {
            if k == 2 && !colors {
                // No colour section: a stand-in index, never referenced.
                view_ix.push(json::Index::new(u32::MAX));
                continue;
            }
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
            root,
            view_ix[0],
            n,
            Type::Vec3,
            ComponentType::F32,
            Some(lo),
            Some(hi),
        );
        let a_nrm = accessor(
            root,
            view_ix[1],
            n,
            Type::Vec3,
            ComponentType::F32,
            None,
            None,
        );
        let a_col = colors.then(|| {
            accessor(
                root,
                view_ix[2],
                n,
                Type::Vec3,
                ComponentType::F32,
                None,
                None,
            )
        });
        let mut attributes = std::collections::BTreeMap::new();
        attributes.insert(Valid(json::mesh::Semantic::Positions), a_pos);
        attributes.insert(Valid(json::mesh::Semantic::Normals), a_nrm);
        if let Some(c) = a_col {
            attributes.insert(Valid(json::mesh::Semantic::Colors(0)), c);
        }
        // One primitive: importers (Blender's among them) split vertices
        // per primitive, so a primitive per material would open the mesh
        // along every material border.
        let idx = root.push(json::Accessor {
            buffer_view: Some(view_ix[3]),
            byte_offset: None,
            count: USize64(3 * self.triangles.len() as u64),
            component_type: Valid(json::accessor::GenericComponentType(ComponentType::U32)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(Type::Scalar),
            min: None,
            max: None,
            name: None,
            normalized: false,
            sparse: None,
        });
        let material = self.gltf_material(colors).map(|m| push_material(root, &m));
        root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.into()),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: Default::default(),
                indices: Some(idx),
                material,
                mode: Valid(json::mesh::Mode::Triangles),
                targets: None,
            }],
            weights: None,
        })
    }

    /// Binary glTF: header, JSON chunk, BIN chunk.
    fn write_glb(&self, w: &mut dyn Write) -> std::io::Result<()> {
        let colors = self.gltf_colors();
        let root = self.gltf_root(None, colors);
        let bin_len: usize = self.section_sizes(colors).iter().sum();
        w.write_all(&glb_head(&root, bin_len)?)?;
        self.write_bin(w, colors)
    }

    /// glTF JSON with the buffer embedded as a base64 data URI.
    pub fn to_gltf(&self) -> String {
        let colors = self.gltf_colors();
        let mut bin = Vec::with_capacity(self.section_sizes(colors).iter().sum());
        self.write_bin(&mut bin, colors)
            .expect("writing to a Vec cannot fail");
        let uri = format!(
            "data:application/octet-stream;base64,{}",
            base64::encode(&bin)
        );
        let root = self.gltf_root(Some(uri), colors);
        json::serialize::to_string_pretty(&root).expect("glTF JSON serialises")
    }

    /// Wavefront OBJ with `vn` normals (1-based `f v//vn`), and a
    /// `usemtl` group per material; `mtllib` names the .mtl file beside it.
    fn write_obj(&self, w: &mut dyn Write, mtllib: Option<&str>) -> std::io::Result<()> {
        let mut w = std::io::BufWriter::with_capacity(1 << 16, w);
        writeln!(w, "# blobtree mesh")?;
        if let Some(g) = &self.grid {
            writeln!(w, "# {GRID_KEY} {}", g.to_record())?;
        }
        if let (Some(lib), false) = (mtllib, self.materials.is_empty()) {
            writeln!(w, "mtllib {lib}")?;
        }
        for p in &self.positions {
            writeln!(w, "v {} {} {}", p.x as f32, p.y as f32, p.z as f32)?;
        }
        for n in &self.normals {
            writeln!(w, "vn {} {} {}", n.x, n.y, n.z)?;
        }
        for (m, first, end) in self.material_runs() {
            if let Some(m) = m {
                writeln!(w, "usemtl {}", mtl_name(&self.materials[m as usize].name))?;
            }
            for t in &self.triangles[first..end] {
                let [a, b, c] = t.map(|i| i + 1);
                writeln!(w, "f {a}//{a} {b}//{b} {c}//{c}")?;
            }
        }
        w.flush()
    }

    /// The .mtl file [`Mesh::write`] puts beside an OBJ with materials: Kd
    /// from the base colour, a Phong exponent and specular from the
    /// roughness, Pm and Pr (the PBR extension Blender reads) as they are.
    pub fn mtl(&self) -> String {
        let mut out = String::from("# blobtree materials\n");
        for m in &self.materials {
            let [r, g, b] = m.color;
            let ns = (2.0 / (m.roughness.max(0.01).powi(4)) - 2.0).clamp(1.0, 1000.0);
            let ks = 0.5 * (1.0 - m.roughness);
            out.push_str(&format!(
                "\nnewmtl {}\nKd {r} {g} {b}\nKa 0 0 0\nKs {ks} {ks} {ks}\nNs {ns}\nPm {}\nPr {}\nd 1\nillum 2\n",
                mtl_name(&m.name),
                m.metallic,
                m.roughness
            ));
        }
        out
    }

    /// Binary little-endian PLY with normals (and colours when present).
    fn write_ply(&self, w: &mut dyn Write) -> std::io::Result<()> {
        let colors = !self.colors.is_empty();
        let grid = self
            .grid
            .map(|g| format!("comment {GRID_KEY} {}\n", g.to_record()))
            .unwrap_or_default();
        let mut h = format!(
            "ply\nformat binary_little_endian 1.0\ncomment blobtree mesh\n{grid}element vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n",
            self.positions.len()
        );
        if colors {
            h.push_str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
        }
        h.push_str(&format!(
            "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
            self.triangles.len()
        ));
        w.write_all(h.as_bytes())?;
        let mut b = Chunked::new(w);
        for (i, (p, n)) in self.positions.iter().zip(&self.normals).enumerate() {
            b.put_f32s(p.as_vec3().to_array())?;
            b.put_f32s(n.to_array())?;
            if colors {
                // Vertex colour bytes are sRGB to the viewers (MeshLab).
                b.put(&self.colors[i].map(srgb_byte))?;
            }
        }
        for t in &self.triangles {
            b.put(&[3])?;
            for i in t {
                b.put(&(*i as i32).to_le_bytes())?;
            }
        }
        b.finish()
    }

    /// Binary STL (facet normals from the winding).
    fn write_stl(&self, w: &mut dyn Write) -> std::io::Result<()> {
        let mut head = [0u8; 84];
        head[..16].copy_from_slice(b"blobtree mesh   ");
        let count = u32::try_from(self.triangles.len())
            .map_err(|_| std::io::Error::other("too many triangles for STL"))?;
        head[80..].copy_from_slice(&count.to_le_bytes());
        w.write_all(&head)?;
        let mut b = Chunked::new(w);
        for t in &self.triangles {
            let [a, c1, c2] = t.map(|i| self.positions[i as usize]);
            let n = (c1 - a).cross(c2 - a).normalize_or_zero();
            for v in [n, a, c1, c2] {
                b.put_f32s(v.as_vec3().to_array())?;
            }
            b.put(&[0, 0])?;
        }
        b.finish()
    }
}

/// Writes three 4-byte values per item, encoded a chunk at a time into a
/// fixed buffer (a loop the compiler unrolls, one write per chunk).
fn put_triples<T>(
    w: &mut dyn Write,
    items: &[T],
    enc: impl Fn(&T) -> [[u8; 4]; 3],
) -> std::io::Result<()> {
    const CHUNK: usize = 4096;
    let mut buf = vec![0u8; 12 * CHUNK];
    for part in items.chunks(CHUNK) {
        for (out, item) in buf.chunks_exact_mut(12).zip(part) {
            out.copy_from_slice(&le12(enc(item)));
        }
        w.write_all(&buf[..12 * part.len()])?;
    }
    Ok(())
}

/// Three 4-byte values side by side.
#[inline]
fn le12(v: [[u8; 4]; 3]) -> [u8; 12] {
    let mut out = [0; 12];
    for (k, b) in v.iter().enumerate() {
        out[4 * k..4 * k + 4].copy_from_slice(b);
    }
    out
}

/// A fixed buffer in front of a writer, for the many small little-endian
/// values of binary formats.
struct Chunked<'a> {
    w: &'a mut dyn Write,
    buf: Vec<u8>,
}

impl<'a> Chunked<'a> {
    const SIZE: usize = 1 << 16;

    fn new(w: &'a mut dyn Write) -> Self {
        Chunked {
            w,
            buf: Vec::with_capacity(Self::SIZE),
        }
    }

    #[inline]
    fn put(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        if self.buf.len() + bytes.len() > Self::SIZE {
            self.w.write_all(&self.buf)?;
            self.buf.clear();
        }
        self.buf.extend_from_slice(bytes);
        Ok(())
    }

    #[inline]
    fn put_f32s(&mut self, v: [f32; 3]) -> std::io::Result<()> {
        self.put(&le12(v.map(f32::to_le_bytes)))
    }

    fn finish(mut self) -> std::io::Result<()> {
        self.w.write_all(&self.buf)?;
        self.buf.clear();
        Ok(())
    }
}

/// The one buffer of a glTF file.
pub(crate) fn push_buffer(
    root: &mut json::Root,
    len: usize,
    uri: Option<String>,
) -> json::Index<json::Buffer> {
    root.push(json::Buffer {
        byte_length: USize64(len as u64),
        name: None,
        uri,
        extensions: None,
        extras: Default::default(),
    })
}

/// `m` as a glTF material, or the equal one already in `root` (a sequence's
/// frames share their materials).
fn push_material(root: &mut json::Root, m: &crate::MeshMaterial) -> json::Index<json::Material> {
    let [r, g, b] = m.color;
    let want = json::Material {
        name: Some(m.name.clone()),
        pbr_metallic_roughness: json::material::PbrMetallicRoughness {
            base_color_factor: json::material::PbrBaseColorFactor([r, g, b, 1.0]),
            metallic_factor: json::material::StrengthFactor(m.metallic),
            roughness_factor: json::material::StrengthFactor(m.roughness),
            ..Default::default()
        },
        ..Default::default()
    };
    if let Some(i) = root.materials.iter().position(|x| {
        x.name == want.name
            && x.pbr_metallic_roughness.base_color_factor.0
                == want.pbr_metallic_roughness.base_color_factor.0
            && x.pbr_metallic_roughness.metallic_factor.0 == m.metallic
            && x.pbr_metallic_roughness.roughness_factor.0 == m.roughness
    }) {
        return json::Index::new(i as u32);
    }
    root.push(want)
}

/// A linear value as an sRGB byte.
fn srgb_byte(c: f32) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (255.0 * s).round() as u8
}

/// A material name as OBJ and MTL take it: one word.
fn mtl_name(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect()
}

/// A .glb file up to its BIN chunk's data: the header, the JSON chunk
/// (padded with spaces) and the BIN chunk's header for `bin_len` bytes.
pub(crate) fn glb_head(root: &json::Root, bin_len: usize) -> std::io::Result<Vec<u8>> {
    let mut js = json::serialize::to_vec(root).map_err(std::io::Error::other)?;
    while js.len() % 4 != 0 {
        js.push(b' ');
    }
    let total = 12 + 8 + js.len() + 8 + bin_len;
    let total = u32::try_from(total)
        .map_err(|_| std::io::Error::other("the mesh is too large for a .glb (4 GiB)"))?;
    let mut head = Vec::with_capacity(28 + js.len());
    head.extend_from_slice(b"glTF");
    head.extend_from_slice(&2u32.to_le_bytes());
    head.extend_from_slice(&total.to_le_bytes());
    head.extend_from_slice(&(js.len() as u32).to_le_bytes());
    head.extend_from_slice(b"JSON");
    head.extend_from_slice(&js);
    head.extend_from_slice(&(bin_len as u32).to_le_bytes());
    head.extend_from_slice(b"BIN\0");
    Ok(head)
}

//! A mesh sequence in one glTF file: a node per frame, each shown for its
//! frame alone by a STEP animation of its scale (1 on its frame, 0
//! elsewhere). The topology changes from frame to frame, so morph targets
//! (one vertex layout for all frames) cannot hold it; Blender's glTF
//! importer plays this on its timeline.

use crate::io::push_buffer;
use crate::{Format, Mesh};
use gltf_json as json;
use json::validation::{Checked::Valid, USize64};
use std::io::Write;
use std::path::Path;

/// The file's bytes: `format` must be [`Format::Glb`] or [`Format::Gltf`].
pub fn encode_sequence(frames: &[Mesh], fps: f64, format: Format) -> std::io::Result<Vec<u8>> {
    let invalid = |m: String| std::io::Error::new(std::io::ErrorKind::InvalidInput, m);
    if !matches!(format, Format::Glb | Format::Gltf) {
        return Err(invalid(
            "a mesh sequence in one file is glTF only: use .glb or .gltf, or put #### in the name for a file per frame".into(),
        ));
    }
    if frames.is_empty() {
        return Err(invalid("no frames".into()));
    }
    if !(fps.is_finite() && fps > 0.0) {
        return Err(invalid(format!(
            "expected frames per second > 0, got {fps}"
        )));
    }
    let n = frames.len();
    let time = |i: usize| (i as f64 / fps) as f32;
    // Each node's keys: hidden until its frame (unless it is the first),
    // shown on it, hidden after it (unless it is the last).
    let keys: Vec<Vec<(f32, f32)>> = (0..n)
        .map(|i| {
            let mut k = Vec::with_capacity(3);
            if i > 0 {
                k.push((0.0, 0.0));
            }
            k.push((time(i), 1.0));
            if i + 1 < n {
                k.push((time(i + 1), 0.0));
            }
            k
        })
        .collect();
    let colors: Vec<bool> = frames.iter().map(Mesh::gltf_colors).collect();
    let mesh_bytes: usize = frames
        .iter()
        .zip(&colors)
        .map(|(m, &c)| m.section_sizes(c).iter().sum::<usize>())
        .sum();
    let key_bytes: usize = keys.iter().map(|k| 16 * k.len()).sum();
    let mut bin = Vec::with_capacity(mesh_bytes + key_bytes);
    for (m, &c) in frames.iter().zip(&colors) {
        m.write_bin(&mut bin, c)?;
    }
    let mut root = json::Root::default();
    root.asset.generator = Some(format!("blobtree {}", env!("CARGO_PKG_VERSION")));
    let uri = (format == Format::Gltf).then_some(String::new());
    let buffer = push_buffer(&mut root, mesh_bytes + key_bytes, uri);
    let digits = (n - 1).to_string().len().max(4);
    let mut base = 0;
    let mut nodes = Vec::with_capacity(n);
    for (i, m) in frames.iter().enumerate() {
        let name = format!("frame_{i:0digits$}");
        let mesh = m.push_gltf_mesh(&mut root, buffer, base, &name, colors[i]);
        base += m.section_sizes(colors[i]).iter().sum::<usize>();
        nodes.push(root.push(json::Node {
            mesh: Some(mesh),
            name: Some(name),
            scale: (i > 0).then_some([0.0; 3]),
            ..Default::default()
        }));
    }
    let mut channels = Vec::with_capacity(n);
    let mut samplers = Vec::with_capacity(n);
    for (i, k) in keys.iter().enumerate() {
        let times_at = bin.len();
        for (t, _) in k {
            bin.write_all(&t.to_le_bytes())?;
        }
        let scales_at = bin.len();
        for (_, s) in k {
            for _ in 0..3 {
                bin.write_all(&s.to_le_bytes())?;
            }
        }
        let view = |root: &mut json::Root, at: usize, len: usize| {
            root.push(json::buffer::View {
                buffer,
                byte_length: USize64(len as u64),
                byte_offset: Some(USize64(at as u64)),
                byte_stride: None,
                name: None,
                target: None,
                extensions: None,
                extras: Default::default(),
            })
        };
        let tv = view(&mut root, times_at, 4 * k.len());
        let sv = view(&mut root, scales_at, 12 * k.len());
        use json::accessor::{ComponentType, GenericComponentType, Type};
        let accessor = |root: &mut json::Root, v, ty, min: Option<f32>, max: Option<f32>| {
            root.push(json::Accessor {
                buffer_view: Some(v),
                byte_offset: None,
                count: USize64(k.len() as u64),
                component_type: Valid(GenericComponentType(ComponentType::F32)),
                extensions: None,
                extras: Default::default(),
                type_: Valid(ty),
                min: min.map(|m| json::Value::from(vec![m])),
                max: max.map(|m| json::Value::from(vec![m])),
                name: None,
                normalized: false,
                sparse: None,
            })
        };
        let input = accessor(
            &mut root,
            tv,
            Type::Scalar,
            k.first().map(|p| p.0),
            k.last().map(|p| p.0),
        );
        let output = accessor(&mut root, sv, Type::Vec3, None, None);
        samplers.push(json::animation::Sampler {
            extensions: None,
            extras: Default::default(),
            input,
            interpolation: Valid(json::animation::Interpolation::Step),
            output,
        });
        channels.push(json::animation::Channel {
            sampler: json::Index::new(i as u32),
            target: json::animation::Target {
                extensions: None,
                extras: Default::default(),
                node: nodes[i],
                path: Valid(json::animation::Property::Scale),
            },
            extensions: None,
            extras: Default::default(),
        });
    }
    root.push(json::Animation {
        extensions: None,
        extras: Default::default(),
        channels,
        name: Some("frames".into()),
        samplers,
    });
    let scene = root.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: None,
        nodes,
    });
    root.scene = Some(scene);
    match format {
        Format::Gltf => {
            root.buffers[0].uri = Some(format!(
                "data:application/octet-stream;base64,{}",
                base64::encode(&bin)
            ));
            Ok(json::serialize::to_string_pretty(&root)
                .map_err(std::io::Error::other)?
                .into_bytes())
        }
        _ => {
            let mut out = crate::io::glb_head(&root, bin.len())?;
            out.extend_from_slice(&bin);
            Ok(out)
        }
    }
}

/// Writes [`encode_sequence`]'s bytes atomically, the format following the
/// extension.
pub fn write_sequence(frames: &[Mesh], fps: f64, path: &Path) -> std::io::Result<()> {
    let format = Format::from_path(path).unwrap_or(Format::Obj);
    let bytes = encode_sequence(frames, fps, format)?;
    blobtree_field::write_atomic(path, |w| w.write_all(&bytes))
}

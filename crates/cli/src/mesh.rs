//! `blobtree mesh`: polygonize a scene and export it.

use crate::frames::{Pattern, Source};
use anyhow::{bail, Context};
use blobtree_mesh::{check_memory, Extraction, Format, Mesh};
use blobtree_scene::Scene;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::PathBuf;
use std::time::Instant;

/// Options of `blobtree mesh`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// Scene file (.ron, .json, or a POV-Ray .pov), or builtin:NAME (default, forest, forest-flat); the built-in default scene when absent.
    scene: Option<PathBuf>,
    /// Output mesh; the format comes from the extension (.glb, .gltf, .obj, .ply, .stl).
    #[arg(short, long)]
    output: PathBuf,
    /// Samples along the longest side of the mesh box (default: the scene's).
    #[arg(long, conflicts_with = "cell_size")]
    resolution: Option<u32>,
    /// Cell size instead of a resolution.
    #[arg(long)]
    cell_size: Option<f64>,
    /// Mesh box as MINX,MINY,MINZ,MAXX,MAXY,MAXZ (default: the scene's, else
    /// the field's support); needed for unbounded shapes such as planes.
    #[arg(long, value_parser = crate::parse_bounds, allow_hyphen_values = true)]
    bounds: Option<blobtree_field::Aabb>,
    /// Plain marching cubes: no feature vertices on creases (the default is
    /// sharp where the model has CSG, shapes or clip boxes, or as the
    /// scene's `mesh.sharp` says).
    #[arg(long, conflicts_with = "sharp")]
    no_sharp: bool,
    /// Feature vertices on creases even where the model is all blends.
    #[arg(long)]
    sharp: bool,
    /// Fewer triangles where the surface is flat, each kept within MAX_DEV
    /// cells of the surface (estimated from the normals; default 0.5).
    #[arg(
        long,
        value_name = "MAX_DEV",
        num_args = 0..=1,
        default_missing_value = "0.5",
        allow_negative_numbers = true
    )]
    simplify: Option<f64>,
    #[command(flatten)]
    frame: crate::frames::FrameArgs,
    /// Frames per second of a one-file sequence (default: the scene's, else 24).
    #[arg(long, allow_negative_numbers = true)]
    fps: Option<f64>,
}

pub(crate) fn run(a: Args) -> anyhow::Result<()> {
    let Some(frames) = a.frame.frames else {
        return still(&a);
    };
    let (name, source) = Source::load(a.scene.as_deref())?;
    let range = frames.or(source.own_range());
    let chosen = crate::frames::chosen(range, a.frame.subset)?;
    let pattern = Pattern::new(&a.output);
    let Some(format) = Format::from_path(&a.output) else {
        bail!(
            "{}: expected a .glb, .gltf, .obj, .ply or .stl file name",
            a.output.display()
        );
    };
    let one_file = !pattern.has_number();
    if one_file && !matches!(format, Format::Glb | Format::Gltf) && chosen.len() > 1 {
        bail!(
            "{}: several frames in one file is glTF only: use .glb or .gltf, or put #### in the name for a file per frame",
            a.output.display()
        );
    }
    let todo: Vec<u64> = chosen
        .iter()
        .filter(|&f| one_file || !(a.frame.skip_existing && pattern.path(f).is_file()))
        .collect();
    // Every frame's scene is read and checked before any is meshed.
    let scenes: Vec<(u64, Scene)> = todo
        .iter()
        .map(|&f| Ok((f, source.at(f, range, a.frame.clock)?)))
        .collect::<anyhow::Result<_>>()?;
    let fps = a
        .fps
        .or_else(|| match &source {
            Source::Scene(s) => s.animation.as_ref().map(|an| an.fps),
            Source::Pov { .. } => None,
        })
        .unwrap_or(24.0);
    if !(fps.is_finite() && fps > 0.0) {
        bail!("--fps must be a positive number, got {fps}");
    }
    if let Some(p) = pattern.first_in_place(&todo)? {
        probe(&p)?;
    }
    let start = Instant::now();
    let bar = ProgressBar::new(scenes.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{spinner} meshing frames {bar:40} {pos}/{len} ({eta})")
            .expect("a valid template"),
    );
    // Frames on the worker threads, each meshed (and, one file per frame,
    // written) on its own: the bytes do not depend on the order.
    let meshes: Vec<Mesh> = scenes
        .par_iter()
        .map(|(f, scene)| {
            let (mesh, ..) = make(scene, &format!("{name} frame {f}"), &a, None)?;
            let mesh = if one_file {
                mesh
            } else {
                mesh.write(&pattern.path(*f))
                    .with_context(|| format!("{}: cannot write", pattern.path(*f).display()))?;
                Mesh::default()
            };
            bar.inc(1);
            Ok(mesh)
        })
        .collect::<anyhow::Result<_>>()?;
    bar.finish_and_clear();
    if one_file {
        blobtree_mesh::write_sequence(&meshes, fps, &a.output)
            .with_context(|| format!("{}: cannot write", a.output.display()))?;
    }
    let secs = start.elapsed().as_secs_f64();
    say!(
        "meshed {name} frames {}..={} ({} meshed{}) to {}{} in {secs:.3} s ({:.1} frames/s)",
        chosen.first,
        chosen.last,
        scenes.len(),
        if one_file {
            String::new()
        } else {
            format!(", {} existing left alone", chosen.len() - todo.len() as u64)
        },
        a.output.display(),
        if one_file {
            format!(" (one glTF, a node per frame, {fps} fps)")
        } else {
            String::new()
        },
        scenes.len() as f64 / secs.max(1e-9)
    );
    Ok(())
}

/// Fails on an unwritable output before the work.
fn probe(output: &std::path::Path) -> anyhow::Result<()> {
    let tmp = output.with_file_name(format!(
        ".{}.probe-{}",
        output
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        std::process::id()
    ));
    std::fs::write(&tmp, b"").with_context(|| format!("{}: cannot write", output.display()))?;
    std::fs::remove_file(&tmp).ok();
    Ok(())
}

/// One still scene's mesh, with the resolution used, the estimated
/// triangle count and the extraction.
fn make(
    scene: &Scene,
    name: &str,
    a: &Args,
    bar: Option<&ProgressBar>,
) -> anyhow::Result<(Mesh, u32, u64, Extraction)> {
    let tree = scene.blob_tree();
    let field = blobtree_field::Field::compile(&tree)?;
    let bounds = match a.bounds.or(scene.mesh.bounds) {
        Some(b) => b,
        None if field.support().is_finite() => field.support(),
        None => bail!("{name}: the field is unbounded; give --bounds or mesh.bounds in the scene"),
    };
    let resolution = match (a.resolution, a.cell_size) {
        (Some(r), _) => r,
        (None, Some(h)) => {
            if !(h.is_finite() && h > 0.0) {
                bail!("--cell-size must be a positive number, got {h}");
            }
            let n = (bounds.size().max_element() / h).ceil() + 1.0;
            if n > f64::from(u32::MAX) {
                bail!(
                    "--cell-size {h} gives more than {} samples per axis",
                    u32::MAX
                );
            }
            n as u32
        }
        (None, None) => scene.mesh.resolution,
    };
    let simplify = a.simplify.or(scene.mesh.simplify);
    if let Some(d) = simplify {
        if !(d.is_finite() && d > 0.0) {
            bail!("--simplify takes the largest deviation in cells, a positive number; got {d}");
        }
    }
    let estimate = check_memory(
        &field,
        &bounds,
        resolution,
        blobtree_mesh::available_memory(),
    )?;
    let extraction = match (a.sharp, a.no_sharp, scene.mesh.sharp) {
        (true, _, _) | (false, false, Some(true)) => Extraction::Sharp,
        (_, true, _) | (false, false, Some(false)) => Extraction::MarchingCubes,
        (false, false, None) => Extraction::auto(&field),
    };
    let (mesh, simplified) = scene.polygonize(
        &field,
        &bounds,
        resolution,
        extraction,
        simplify,
        &|done, total| {
            if let Some(bar) = bar {
                bar.set_length(total as u64);
                bar.set_position(done as u64);
            }
        },
    )?;
    if let (Some(cells), Some(r)) = (simplify, simplified) {
        say!(
            "simplified from {} to {} triangles ({:.1}x fewer) within {cells} cells, in {} passes",
            r.before,
            r.after,
            r.before as f64 / r.after.max(1) as f64,
            r.passes
        );
    }
    Ok((mesh, resolution, estimate.triangles as u64, extraction))
}

/// A still scene to one file, with the full report.
fn still(a: &Args) -> anyhow::Result<()> {
    let (name, scene) = crate::load_scene(a.scene.as_deref())?;
    let Some(format) = Format::from_path(&a.output) else {
        bail!(
            "{}: expected a .glb, .gltf, .obj, .ply or .stl file name",
            a.output.display()
        );
    };
    probe(&a.output)?;
    let start = Instant::now();
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("{spinner} meshing {bar:40} {percent}% ({eta})")
            .expect("a valid template"),
    );
    let (mesh, resolution, estimate, extraction) = make(&scene, &name, a, Some(&bar))?;
    bar.finish_and_clear();
    // The report is worked out while the file is written.
    let (written, t) = rayon::join(|| mesh.write(&a.output), || mesh.topology());
    written.with_context(|| format!("{}: cannot write", a.output.display()))?;
    say!(
        "meshed {name} at resolution {resolution} ({:?}, {}) to {}: {} vertices, {} triangles (estimated {}), {} components, Euler {}, {}; volume {:.4}, area {:.4}; {:.3} s",
        format,
        match extraction {
            Extraction::Sharp => "sharp",
            Extraction::MarchingCubes => "plain marching cubes",
        },
        a.output.display(),
        t.vertices,
        t.triangles,
        estimate,
        t.components,
        t.euler,
        if t.is_closed_manifold() { "closed and manifold" } else { "NOT closed" },
        t.volume,
        t.area,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

//! `blobtree mesh`: polygonize a scene and export it.

use anyhow::{bail, Context};
use blobtree_mesh::{check_memory, polygonize, Format};
use indicatif::{ProgressBar, ProgressStyle};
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
}

/// Memory the kernel says is available, in bytes.
fn available_memory() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemAvailable:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<u64>().ok())
        })
        .map_or(u64::MAX, |kb| kb * 1024)
}

pub(crate) fn run(a: Args) -> anyhow::Result<()> {
    let (name, scene) = crate::load_scene(a.scene.as_deref())?;
    let Some(format) = Format::from_path(&a.output) else {
        bail!(
            "{}: expected a .glb, .gltf, .obj, .ply or .stl file name",
            a.output.display()
        );
    };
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
    let estimate = check_memory(&field, &bounds, resolution, available_memory())?;
    // Fail on an unwritable output before the work.
    let tmp = a.output.with_file_name(format!(
        ".{}.probe-{}",
        a.output
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        std::process::id()
    ));
    std::fs::write(&tmp, b"").with_context(|| format!("{}: cannot write", a.output.display()))?;
    std::fs::remove_file(&tmp).ok();
    let start = Instant::now();
    let shading = scene.shading();
    // One material for every primitive: a constant colour, no blending.
    let mut names = std::collections::BTreeSet::new();
    tree.for_each_material("tree", &mut |_, m| {
        names.insert(m.map(str::to_string));
    });
    let uniform = (names.len() == 1).then(|| {
        let name = names.iter().next().expect("one name").as_deref();
        shading.material(name).color.as_vec3().to_array()
    });
    let colour = |p: glam::DVec3| match uniform {
        Some(c) => c,
        None => shading.material_at(&field, p).color.as_vec3().to_array(),
    };
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("{spinner} meshing {bar:40} {percent}% ({eta})")
            .expect("a valid template"),
    );
    let mesh = polygonize(
        &field,
        &bounds,
        resolution,
        Some(&colour),
        &|done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        },
    )?;
    bar.finish_and_clear();
    // The report is worked out while the file is written.
    let (written, t) = rayon::join(|| mesh.write(&a.output), || mesh.topology());
    written.with_context(|| format!("{}: cannot write", a.output.display()))?;
    say!(
        "meshed {name} at resolution {resolution} ({:?}) to {}: {} vertices, {} triangles (estimated {}), {} components, Euler {}, {}; volume {:.4}, area {:.4}; {:.3} s",
        format,
        a.output.display(),
        t.vertices,
        t.triangles,
        estimate.triangles,
        t.components,
        t.euler,
        if t.is_closed_manifold() { "closed and manifold" } else { "NOT closed" },
        t.volume,
        t.area,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

//! `blobtree render`: trace a scene to a PNG.

use anyhow::{bail, Context};
use blobtree_trace::{render_with_progress, Encoding, RenderSettings, Tracer};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of `blobtree render`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// Scene file (.ron, .json, or a POV-Ray .pov), or builtin:NAME (default, forest, forest-flat); the built-in default scene when absent.
    scene: Option<PathBuf>,
    /// Output PNG.
    #[arg(short, long, default_value = "out.png")]
    output: PathBuf,
    /// Image size as WIDTHxHEIGHT.
    #[arg(long, default_value = "640x480", value_parser = parse_size)]
    size: (u32, u32),
    /// Samples per pixel.
    #[arg(long, default_value_t = 1)]
    samples: u32,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Write linear values instead of sRGB.
    #[arg(long)]
    linear: bool,
    /// Also write a 16-bit depth image here.
    #[arg(long)]
    depth: Option<PathBuf>,
    /// Also write a normal image here.
    #[arg(long)]
    normals: Option<PathBuf>,
    /// Reflection depth limit.
    #[arg(long, default_value_t = 4)]
    max_depth: u32,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT, got `{s}`"))?;
    let p = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("expected WIDTHxHEIGHT, got `{s}`"))
    };
    Ok((p(w)?, p(h)?))
}

/// Fails early when `path` cannot be written: creates and removes the
/// temporary file the atomic write will use.
fn check_writable(path: &Path) -> anyhow::Result<()> {
    if path.is_dir() {
        bail!(
            "{}: is a directory, expected an image file name",
            path.display()
        );
    }
    // The format follows the file name: only PNG is written.
    let png = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !png {
        bail!(
            "{}: images are written as PNG: expected a file name ending in .png",
            path.display()
        );
    }
    let tmp = blobtree_field::temp_path(path);
    std::fs::write(&tmp, b"").with_context(|| format!("{}: cannot write", path.display()))?;
    std::fs::remove_file(&tmp).ok();
    Ok(())
}

pub(crate) fn run(a: Args) -> anyhow::Result<()> {
    let (name, scene) = crate::load_scene(a.scene.as_deref())?;
    let settings = RenderSettings {
        width: a.size.0,
        height: a.size.1,
        samples: a.samples,
        max_depth: a.max_depth,
        threads: a.threads,
    };
    settings.validate()?;
    for p in std::iter::once(&a.output).chain(&a.depth).chain(&a.normals) {
        check_writable(p)?;
    }
    let start = Instant::now();
    let tracer = Tracer::new(&scene.blob_tree())?;
    let total = u64::from(settings.width) * u64::from(settings.height);
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{spinner} rendering {bar:40} {percent}% ({eta})")
            .expect("a valid template"),
    );
    let image = render_with_progress(&tracer, &scene.shading(), &settings, &|n| {
        bar.set_position(n as u64)
    })?;
    bar.finish_and_clear();
    let encoding = if a.linear {
        Encoding::Linear
    } else {
        Encoding::Srgb
    };
    image.write_png(&a.output, encoding)?;
    if let Some(p) = &a.depth {
        image.write_depth_png(p)?;
    }
    if let Some(p) = &a.normals {
        image.write_normal_png(p)?;
    }
    say!(
        "rendered {name} at {}x{}, {} sample(s) per pixel, to {} in {:.3} s",
        settings.width,
        settings.height,
        settings.samples,
        a.output.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

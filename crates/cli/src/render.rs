//! `blobtree render`: trace a scene to a PNG.

use crate::frames::{Pattern, Source};
use anyhow::{bail, Context};
use blobtree_scene::Scene;
use blobtree_trace::{render_with_progress, Encoding, Region, RenderSettings, Tracer};
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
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
    /// Also write the coverage (alpha) as a 16-bit grey image here: 0
    /// where the background shows, as POV-Ray's +UA.
    #[arg(long)]
    alpha: Option<PathBuf>,
    /// Reflection depth limit [default: the scene's, a .pov file's
    /// max_trace_level - 1, else 4].
    #[arg(long)]
    max_depth: Option<u32>,
    #[command(flatten)]
    frame: crate::frames::FrameArgs,
    /// Only pixels X0..X1 × Y0..Y1 of the frame, as X0,Y0,X1,Y1 (ends
    /// excluded); `blobtree stitch` joins such parts into the whole frame.
    #[arg(long, value_parser = parse_region)]
    region: Option<Region>,
}

fn parse_region(s: &str) -> Result<Region, String> {
    let v: Vec<u32> = s
        .split(',')
        .map(|p| p.trim().parse().ok())
        .collect::<Option<_>>()
        .ok_or_else(|| format!("expected X0,Y0,X1,Y1 in pixels, got `{s}`"))?;
    let [x0, y0, x1, y1] = v[..] else {
        return Err(format!("expected four numbers X0,Y0,X1,Y1, got `{s}`"));
    };
    Ok(Region { x0, y0, x1, y1 })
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
    // A .pov scene reads the render's size as image_width and image_height
    // (POV-Ray frames its camera by them), one frame or many.
    crate::pov::set_image_size(a.size);
    let settings = RenderSettings {
        width: a.size.0,
        height: a.size.1,
        samples: a.samples,
        max_depth: a.max_depth.unwrap_or(4),
        threads: a.threads,
        region: a.region,
    };
    settings.validate()?;
    let encoding = if a.linear {
        Encoding::Linear
    } else {
        Encoding::Srgb
    };
    let Some(frames) = a.frame.frames else {
        let (name, scene) = crate::load_scene(a.scene.as_deref())?;
        for p in std::iter::once(&a.output)
            .chain(&a.depth)
            .chain(&a.normals)
            .chain(&a.alpha)
        {
            check_writable(p)?;
        }
        let start = Instant::now();
        let bar = ProgressBar::new(0);
        one(&scene, &settings, encoding, &a, &a.output, &bar)?;
        say!(
            "rendered {name} at {}x{}, {} sample(s) per pixel, to {} in {:.3} s",
            settings.width,
            settings.height,
            settings.samples,
            a.output.display(),
            start.elapsed().as_secs_f64()
        );
        return Ok(());
    };
    let (name, source) = Source::load(a.scene.as_deref())?;
    let range = frames.or(source.own_range());
    let chosen = crate::frames::chosen(range, a.frame.subset)?;
    let pattern = Pattern::new(&a.output);
    if chosen.len() > 1 && !pattern.has_number() {
        bail!(
            "{}: several frames need `#`s in the output name where the frame number goes, e.g. frame_####.png",
            a.output.display()
        );
    }
    if a.depth.is_some() || a.normals.is_some() || a.alpha.is_some() {
        bail!("--depth, --normals and --alpha write one image: leave them out with --frames");
    }
    let todo: Vec<u64> = chosen
        .iter()
        .filter(|&f| !(a.frame.skip_existing && pattern.path(f).is_file()))
        .collect();
    // Every frame's scene is checked before the first is rendered.
    for &f in &todo {
        source.at(f, range, a.frame.clock)?;
    }
    if let Some(p) = pattern.first_in_place(&todo)? {
        check_writable(&p)?;
    }
    let start = Instant::now();
    let multi = MultiProgress::new();
    let all = multi.add(ProgressBar::new(todo.len() as u64));
    all.set_style(
        ProgressStyle::with_template("frames {bar:40} {pos}/{len} ({eta})")
            .expect("a valid template"),
    );
    let bar = multi.add(ProgressBar::new(0));
    for &f in &todo {
        let scene = source.at(f, range, a.frame.clock)?;
        one(&scene, &settings, encoding, &a, &pattern.path(f), &bar)?;
        all.inc(1);
    }
    all.finish_and_clear();
    say!(
        "rendered {name} frames {}..={} ({} rendered, {} existing left alone) at {}x{} to {} in {:.3} s",
        chosen.first,
        chosen.last,
        todo.len(),
        chosen.len() - todo.len() as u64,
        settings.width,
        settings.height,
        a.output.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Renders one still scene to `output` (and the depth and normal images).
fn one(
    scene: &Scene,
    settings: &RenderSettings,
    encoding: Encoding,
    a: &Args,
    output: &Path,
    bar: &ProgressBar,
) -> anyhow::Result<()> {
    let tracer = Tracer::new(&scene.blob_tree())?;
    let total = match settings.region {
        Some(r) => u64::from(r.x1 - r.x0) * u64::from(r.y1 - r.y0),
        None => u64::from(settings.width) * u64::from(settings.height),
    };
    bar.set_length(total);
    bar.set_position(0);
    bar.set_style(
        ProgressStyle::with_template("{spinner} rendering {bar:40} {percent}% ({eta})")
            .expect("a valid template"),
    );
    // The scene's own depth limit, unless one is asked for.
    let settings = &RenderSettings {
        max_depth: a.max_depth.unwrap_or(scene.max_depth()),
        ..settings.clone()
    };
    let image = render_with_progress(&tracer, &scene.shading(), settings, &|n| {
        bar.set_position(n as u64)
    })?;
    bar.finish_and_clear();
    image.write_png(output, encoding)?;
    if let Some(p) = &a.depth {
        image.write_depth_png(p)?;
    }
    if let Some(p) = &a.normals {
        image.write_normal_png(p)?;
    }
    if let Some(p) = &a.alpha {
        image.write_alpha_png(p)?;
    }
    Ok(())
}

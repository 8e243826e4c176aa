//! `blobtree`: trace, mesh and inspect BlobTree scenes.

/// `println!` that ends the command quietly when standard output is closed
/// (`blobtree info | head`), as Unix tools do, instead of panicking.
macro_rules! say {
    ($($t:tt)*) => {
        $crate::say(format_args!($($t)*))
    };
}

mod check;
mod frames;
mod info;
mod mesh;
mod pov;
mod render;
mod report;
mod view;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// BlobTree implicit modelling: trace, mesh and inspect blob scenes.
#[derive(Parser)]
#[command(name = "blobtree", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// A folder searched for a .pov scene's `#include` files, after the
    /// scene's own folder and before POV-Ray's installed include files
    /// (like POV-Ray's +L); repeatable.
    #[arg(long = "include-path", short = 'L', global = true, value_name = "DIR")]
    include_path: Vec<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Trace a scene to a PNG image.
    Render(render::Args),
    /// Polygonize a scene to a watertight mesh (.glb, .gltf, .obj, .ply, .stl).
    Mesh(mesh::Args),
    /// Compare a mesh with the traced surface; exit 1 when it fails.
    Check(check::Args),
    /// Join region images (`render --region`) into the whole frame.
    Stitch {
        /// The parts, in any order; together they cover the frame once.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// The whole frame's PNG.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Join frames (PNG files of one size, in order) into an animated PNG.
    Assemble {
        /// The frames, in order.
        #[arg(required = true)]
        frames: Vec<PathBuf>,
        /// The animated PNG.
        #[arg(short, long)]
        output: PathBuf,
        /// Frames per second.
        #[arg(long, default_value_t = 24.0, allow_negative_numbers = true)]
        fps: f64,
    },
    /// Show the scene in the browser, traced live: it draws again on every save.
    View(view::Args),
    /// Print primitive counts, tree depth, surface bounds and field range.
    Info {
        /// Scene file (.ron, .json, or a POV-Ray .pov), or builtin:NAME (default, forest, forest-flat); the built-in default scene when absent.
        scene: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    pov::set_include_paths(cli.include_path.clone());
    let result = match cli.command {
        Command::Info { scene } => info::run(scene.as_deref()),
        Command::Stitch { parts, output } => stitch(&parts, &output),
        Command::Assemble {
            frames,
            output,
            fps,
        } => assemble(&frames, &output, fps),
        Command::Render(a) => render::run(a),
        Command::View(a) => view::run(a, cli.include_path),
        Command::Mesh(a) => mesh::run(a),
        Command::Check(a) => match check::run(a) {
            Ok(true) => Ok(()),
            Ok(false) => return ExitCode::from(1),
            Err(e) => Err(e),
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", report::report(&e));
            ExitCode::from(2)
        }
    }
}

fn stitch(parts: &[PathBuf], output: &std::path::Path) -> anyhow::Result<()> {
    png_name(output)?;
    blobtree_trace::stitch(parts, output)?;
    say!("stitched {} parts into {}", parts.len(), output.display());
    Ok(())
}

fn assemble(frames: &[PathBuf], output: &std::path::Path, fps: f64) -> anyhow::Result<()> {
    png_name(output)?;
    blobtree_trace::write_apng(frames, fps, output)?;
    say!(
        "assembled {} frames at {fps} fps into {} (animated PNG)",
        frames.len(),
        output.display()
    );
    Ok(())
}

fn png_name(p: &std::path::Path) -> anyhow::Result<()> {
    let png = p.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !png {
        anyhow::bail!("{}: expected a file name ending in .png", p.display());
    }
    Ok(())
}

/// Writes one line to standard output: a closed pipe ends the process with
/// success and no message; any other failure is reported.
pub(crate) fn say(line: std::fmt::Arguments) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(line).and_then(|_| out.write_all(b"\n")) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(2);
    }
}

/// Loads a scene file, or the built-in default when no path is given.
pub(crate) fn load_scene(
    path: Option<&std::path::Path>,
) -> anyhow::Result<(String, blobtree_scene::Scene)> {
    match path {
        Some(p) if p.to_string_lossy().starts_with("builtin:") => {
            let name = p.to_string_lossy()["builtin:".len()..].to_string();
            match blobtree_scene::builtin(&name) {
                Some(s) => Ok((format!("<builtin:{name}>"), s?)),
                None => anyhow::bail!(
                    "no built-in scene `{name}`: expected one of {}",
                    blobtree_scene::BUILTIN_NAMES.join(", ")
                ),
            }
        }
        Some(p) if pov::is_pov(p) => Ok((p.display().to_string(), pov::load(p)?)),
        Some(p) => Ok((p.display().to_string(), blobtree_scene::load(p)?)),
        None => Ok(("<builtin:default>".into(), blobtree_scene::default_scene())),
    }
}

/// `--bounds MINX,MINY,MINZ,MAXX,MAXY,MAXZ`.
pub(crate) fn parse_bounds(s: &str) -> Result<blobtree_field::Aabb, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("expected six numbers MINX,MINY,MINZ,MAXX,MAXY,MAXZ: {e}"))?;
    if v.len() != 6 {
        return Err(format!(
            "expected six numbers MINX,MINY,MINZ,MAXX,MAXY,MAXZ, got {}",
            v.len()
        ));
    }
    let (lo, hi) = (
        glam::DVec3::new(v[0], v[1], v[2]),
        glam::DVec3::new(v[3], v[4], v[5]),
    );
    if !(lo.is_finite() && hi.is_finite() && lo.cmplt(hi).all()) {
        return Err(format!("expected finite bounds with min < max, got {s}"));
    }
    Ok(blobtree_field::Aabb::new(lo, hi))
}

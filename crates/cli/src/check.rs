//! `blobtree check`: a mesh file against the traced surface of its scene.

use anyhow::Context;
use blobtree_mesh::{check, random_rays, Mesh};
use blobtree_trace::Tracer;
use std::path::PathBuf;

/// Options of `blobtree check`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// Scene file, then the mesh; with one path, the built-in default
    /// scene and that mesh.
    #[arg(num_args = 1..=2, required = true, value_names = ["SCENE", "MESH"])]
    paths: Vec<PathBuf>,
    /// Fail (exit 1) when the RMS deviation exceeds this many cells.
    #[arg(long)]
    max_rms: Option<f64>,
    /// Fail (exit 1) when more than this percentage of the rays see the
    /// mesh and the surface differently (missed, extra or another sheet).
    #[arg(long)]
    max_silhouette: Option<f64>,
    /// Samples along the longest side the mesh was made with (sets the
    /// cell size; default: the grid the mesh file records, else the
    /// scene's mesh resolution).
    #[arg(long)]
    resolution: Option<u32>,
    /// Random rays through the domain, besides the camera's.
    #[arg(long, default_value_t = 20_000)]
    rays: usize,
    /// The mesh box the mesh was made with, as MINX,MINY,MINZ,MAXX,MAXY,MAXZ
    /// (default: the grid the mesh file records, else the scene's, else the
    /// field's support).
    #[arg(long, value_parser = crate::parse_bounds, allow_hyphen_values = true)]
    bounds: Option<blobtree_field::Aabb>,
    /// Check against this frame of an animated scene (a frame of a
    /// `mesh --frames` run); the still scene when absent.
    #[arg(long)]
    frame: Option<u64>,
    /// The range that frame came from (sets POV-Ray's clock; default: the
    /// scene's own).
    #[arg(long, value_parser = crate::frames::parse_frames, requires = "frame")]
    frames: Option<crate::frames::FrameSpec>,
    /// POV-Ray's clock over the range, as INITIAL,FINAL (+KI, +KF).
    #[arg(long, value_parser = crate::frames::parse_clock, default_value = "0,1", allow_hyphen_values = true)]
    clock: (f64, f64),
}

/// Runs the check; `Ok(false)` means the mesh failed it.
pub(crate) fn run(a: Args) -> anyhow::Result<bool> {
    let (scene_path, mesh_path) = match a.paths.as_slice() {
        [m] => (None, m.clone()),
        [s, m] => (Some(s.clone()), m.clone()),
        _ => unreachable!("clap takes one or two paths"),
    };
    let (name, scene) = match a.frame {
        None => crate::load_scene(scene_path.as_deref())?,
        Some(f) => {
            let (name, source) = crate::frames::Source::load(scene_path.as_deref())?;
            let range = a
                .frames
                .unwrap_or(crate::frames::FrameSpec::All)
                .or(source.own_range());
            (format!("{name} frame {f}"), source.at(f, range, a.clock)?)
        }
    };
    let mesh = Mesh::read(&mesh_path)
        .with_context(|| format!("{}: cannot read the mesh", mesh_path.display()))?;
    let tracer = Tracer::new(&scene.blob_tree())?;
    // The grid the mesh file records, unless flags say otherwise.
    let recorded = mesh.grid.map(|g| {
        let far = g.point(g.dims.x - 1, g.dims.y - 1, g.dims.z - 1);
        (
            blobtree_field::Aabb::new(g.origin, far),
            g.dims.max_element(),
        )
    });
    let bounds = a
        .bounds
        .or(recorded.map(|r| r.0))
        .or(scene.mesh.bounds)
        .unwrap_or(tracer.field().support());
    if !bounds.is_finite() {
        anyhow::bail!("{name}: the field is unbounded; give --bounds or mesh.bounds in the scene");
    }
    let resolution = a
        .resolution
        .or(recorded.map(|r| r.1))
        .unwrap_or(scene.mesh.resolution)
        .max(2);
    // The mesh is the surface inside its grid, closed where the grid cuts
    // it: the reference is the traced surface clipped the same way.
    let (grid, from) = match (mesh.grid, a.bounds, a.resolution) {
        (Some(g), None, None) => (g, "the mesh file's grid"),
        _ => (
            blobtree_field::Grid::covering(&bounds, resolution),
            "the grid of the flags and the scene",
        ),
    };
    let cell = grid.step.max_element();
    let cam = scene.camera.basis();
    let mut rays: Vec<_> = (0..160 * 120)
        .map(|i| cam.ray((i % 160) as f64 + 0.5, (i / 160) as f64 + 0.5, 160, 120))
        .collect();
    rays.extend(random_rays(&bounds, a.rays, 7));
    let r = check(&mesh, &rays, &tracer, &grid);
    let t = &r.topology;
    say!(
        "mesh {} against {name} (cell {cell:.5}, on {from}: {} samples)",
        mesh_path.display(),
        grid.dims.max_element()
    );
    say!(
        "deviation along the normal: mean {:.5}, RMS {:.5}, max {:.5} cells over {} rays",
        r.mean + 0.0,
        r.rms + 0.0,
        r.max + 0.0,
        r.compared
    );
    say!(
        "rays: {} cast, {} missed, {} extra, {} on another sheet ({:.4} % silhouette), {} grazing (worst {:.3} cells)",
        r.rays,
        r.missed,
        r.extra,
        r.other_sheet,
        r.silhouette_fraction() * 100.0,
        r.grazing,
        r.grazing_max
    );
    say!(
        "topology: {} vertices, {} triangles, {} boundary edges, {} non-manifold edges, {} components, Euler {}, volume {:.5}, area {:.5}",
        t.vertices, t.triangles, t.boundary_edges, t.non_manifold_edges, t.components, t.euler, t.volume, t.area
    );
    say!("self-intersections: {} triangles", r.self_intersections);
    let mut ok = t.is_closed_manifold();
    if !ok {
        say!("FAIL: the mesh is not closed and manifold");
    }
    if r.self_intersections > 0 {
        say!(
            "FAIL: {} triangles cross other triangles of the mesh",
            r.self_intersections
        );
        ok = false;
    }
    if r.compared == 0 && r.missed + r.extra + r.other_sheet > 0 {
        say!("FAIL: no ray meets the mesh and the surface at the same place: nothing could be measured");
        ok = false;
    }
    if let Some(max) = a.max_rms {
        if r.rms > max {
            say!("FAIL: RMS {:.5} exceeds --max-rms {max}", r.rms);
            ok = false;
        }
    }
    if let Some(max) = a.max_silhouette {
        let pct = r.silhouette_fraction() * 100.0;
        if pct > max {
            say!("FAIL: silhouette mismatch {pct:.4} % exceeds --max-silhouette {max}");
            ok = false;
        }
    }
    Ok(ok)
}

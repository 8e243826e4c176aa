//! The pictures the page can show: the shaded render (what `render`
//! writes), normals and depth from the same trace, the mesh `mesh` would
//! make traced through its BVH, the mesh's distance from the traced
//! surface per pixel (what `check` measures), and a slice of the field
//! through the look-at point with its iso contour.

use blobtree_field::Ray;
use blobtree_mesh::{Mesh, MeshBvh};
use blobtree_trace::{
    encode_rgb8, render_cancellable, Camera, Encoding, RenderError, RenderSettings, Shading, Tracer,
};
use glam::DVec3;
use rayon::prelude::*;

/// Names of the views, as the page sends them.
pub const VIEWS: [&str; 6] = ["shaded", "normals", "depth", "mesh", "deviation", "slice"];

/// What to draw.
pub(crate) struct Draw<'a> {
    pub view: &'a str,
    pub width: u32,
    pub height: u32,
    pub samples: u32,
    pub camera: Camera,
    pub max_depth: u32,
}

/// A drawn picture and what the page says about it.
pub(crate) struct Picture {
    pub png: Vec<u8>,
    /// A short line for the status bar (deviation statistics), or empty.
    pub note: String,
}

/// Why a picture was not drawn.
#[derive(Debug)]
pub(crate) enum DrawError {
    Cancelled,
    Failed(String),
}

impl From<RenderError> for DrawError {
    fn from(e: RenderError) -> Self {
        match e {
            RenderError::Cancelled => DrawError::Cancelled,
            e => DrawError::Failed(e.to_string()),
        }
    }
}

/// Draws `d` of the scene (`tracer`, `shading`); `mesh` is the mesh for
/// the mesh and deviation views; `stop` cancels.
pub(crate) fn draw(
    tracer: &Tracer,
    shading: &Shading,
    iso: f64,
    mesh: Option<&Mesh>,
    d: &Draw,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Picture, DrawError> {
    let mut shading = shading.clone();
    shading.camera = d.camera.clone();
    let settings = RenderSettings {
        width: d.width,
        height: d.height,
        samples: d.samples,
        max_depth: d.max_depth,
        threads: None,
        region: None,
    };
    let plain = |png| Picture {
        png,
        note: String::new(),
    };
    match d.view {
        "shaded" | "normals" | "depth" => {
            let image = render_cancellable(tracer, &shading, &settings, &|_| {}, stop)?;
            Ok(plain(match d.view {
                "shaded" => image.png(Encoding::Srgb),
                "normals" => encode_rgb8(d.width, d.height, &image.normal_rgb8()),
                _ => {
                    let grey: Vec<u8> = image
                        .depth_grey16()
                        .iter()
                        .flat_map(|v| [(v >> 8) as u8; 3])
                        .collect();
                    encode_rgb8(d.width, d.height, &grey)
                }
            }))
        }
        "mesh" | "deviation" => {
            let mesh = mesh.ok_or_else(|| DrawError::Failed("no mesh".into()))?;
            let bvh = MeshBvh::new(mesh);
            if d.view == "mesh" {
                let rgb = per_pixel(d, stop, |ray| {
                    mesh_pixel(mesh, &bvh, ray, shading.background)
                })?;
                Ok(plain(encode_rgb8(d.width, d.height, &rgb.concat())))
            } else {
                deviation(tracer, mesh, &bvh, d, shading.background, stop)
            }
        }
        "slice" => slice(tracer, iso, d, stop),
        v => Err(DrawError::Failed(format!("no view `{v}`"))),
    }
}

/// `pixel` of every pixel's centre ray, in row order, rows in parallel.
fn per_pixel<T: Send>(
    d: &Draw,
    stop: &(dyn Fn() -> bool + Sync),
    pixel: impl Fn(&Ray) -> T + Sync,
) -> Result<Vec<T>, DrawError> {
    let basis = d.camera.basis();
    let (w, h) = (d.width, d.height);
    let rows: Option<Vec<Vec<T>>> = (0..h)
        .into_par_iter()
        .map(|y| {
            (!stop()).then(|| {
                (0..w)
                    .map(|x| pixel(&basis.ray(f64::from(x) + 0.5, f64::from(y) + 0.5, w, h)))
                    .collect()
            })
        })
        .collect();
    rows.map(|r| r.into_iter().flatten().collect())
        .ok_or(DrawError::Cancelled)
}

fn byte(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn srgb(c: DVec3) -> [u8; 3] {
    let f = |v: f64| {
        let v = v.clamp(0.0, 1.0);
        if v <= 0.003_130_8 {
            12.92 * v
        } else {
            1.055 * v.powf(1.0 / 2.4) - 0.055
        }
    };
    [byte(f(c.x)), byte(f(c.y)), byte(f(c.z))]
}

/// The unit normal of triangle `k`.
fn face_normal(mesh: &Mesh, k: u32) -> DVec3 {
    let [a, b, c] = mesh.triangles[k as usize].map(|i| mesh.positions[i as usize]);
    (b - a).cross(c - a).normalize_or_zero()
}

/// Flat shading with a light at the eye, in the triangle's colour.
fn mesh_pixel(mesh: &Mesh, bvh: &MeshBvh, ray: &Ray, background: DVec3) -> [u8; 3] {
    let Some((_, k)) = bvh.first_hit_triangle(ray) else {
        return srgb(background);
    };
    let light = face_normal(mesh, k).dot(ray.dir.normalize()).abs();
    let base = if mesh.colors.is_empty() {
        DVec3::splat(0.8)
    } else {
        let t = mesh.triangles[k as usize];
        t.iter()
            .map(|&i| DVec3::from(mesh.colors[i as usize].map(f64::from)))
            .sum::<DVec3>()
            / 3.0
    };
    srgb(base * (0.15 + 0.85 * light))
}

/// The colour of a deviation of `cells` cells: blue at 0, green, yellow,
/// red at one cell and beyond.
fn ramp(cells: f64) -> DVec3 {
    let stops = [
        DVec3::new(0.1, 0.25, 0.9),
        DVec3::new(0.1, 0.8, 0.2),
        DVec3::new(0.95, 0.85, 0.1),
        DVec3::new(0.95, 0.1, 0.05),
    ];
    let x = cells.clamp(0.0, 1.0) * 3.0;
    let i = (x as usize).min(2);
    stops[i].lerp(stops[i + 1], x - i as f64)
}

/// Magenta: one of the mesh and the surface is hit, the other missed.
const MISMATCH: DVec3 = DVec3::new(1.0, 0.0, 1.0);

/// The mesh's distance from the traced surface along each pixel's ray, in
/// cells of the mesh grid, as colour.
fn deviation(
    tracer: &Tracer,
    mesh: &Mesh,
    bvh: &MeshBvh,
    d: &Draw,
    background: DVec3,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Picture, DrawError> {
    let cell = mesh
        .grid
        .map_or(tracer.size() / 100.0, |g| g.step.max_element());
    // Per pixel: the colour, and the deviation in cells (NaN for a
    // mismatch) or none.
    let pixels = per_pixel(d, stop, |ray| {
        let s = tracer.first_hit(ray, 0.0, f64::INFINITY);
        let m = bvh.first_hit_triangle(ray);
        let len = ray.dir.length();
        let (c, dev) = match (s, m) {
            (None, None) => return (srgb(background), None),
            (Some(s), Some((tm, _))) => {
                let cells = (tm - s.t).abs() * len / cell;
                let light = s.normal.dot(ray.dir / len).abs();
                (ramp(cells) * (0.35 + 0.65 * light), cells)
            }
            _ => (MISMATCH, f64::NAN),
        };
        (srgb(c), Some(dev))
    })?;
    let found: Vec<f64> = pixels.iter().filter_map(|p| p.1).collect();
    let rgb: Vec<u8> = pixels.iter().flat_map(|p| p.0).collect();
    let hits: Vec<f64> = found.iter().copied().filter(|v| v.is_finite()).collect();
    let max = hits.iter().copied().fold(0.0, f64::max);
    let mean = hits.iter().sum::<f64>() / hits.len().max(1) as f64;
    let wrong = found.len() - hits.len();
    let note = format!(
        "deviation: max {max:.3} cells, mean {mean:.4} cells over {} pixels; {} pixels ({:.2} %) hit one and miss the other",
        hits.len(),
        wrong,
        100.0 * wrong as f64 / found.len().max(1) as f64
    );
    Ok(Picture {
        png: encode_rgb8(d.width, d.height, &rgb),
        note,
    })
}

/// The field on the plane through the look-at point facing the camera,
/// where each pixel's ray crosses it: warm inside, cool outside, banded
/// every quarter of the iso value, the iso contour in black.
fn slice(
    tracer: &Tracer,
    iso: f64,
    d: &Draw,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Picture, DrawError> {
    let basis = d.camera.basis();
    let forward = (d.camera.look_at - d.camera.position).normalize_or_zero();
    let (w, h) = (d.width as usize, d.height as usize);
    let field = tracer.field();
    let rows: Vec<Option<Vec<f64>>> = (0..h)
        .into_par_iter()
        .map(|y| {
            if stop() {
                return None;
            }
            let points: Vec<DVec3> = (0..w)
                .map(|x| {
                    let r = basis.ray(x as f64 + 0.5, y as f64 + 0.5, d.width, d.height);
                    let t = (d.camera.look_at - r.origin).dot(forward) / r.dir.dot(forward);
                    r.at(if t.is_finite() { t } else { 0.0 })
                })
                .collect();
            let mut v = vec![0.0; w];
            field.values(&points, &mut v);
            Some(v.into_iter().map(|f| f - iso).collect())
        })
        .collect();
    let values: Vec<f64> = rows
        .into_iter()
        .collect::<Option<Vec<_>>>()
        .ok_or(DrawError::Cancelled)?
        .concat();
    let step = if iso.abs() > 0.0 {
        iso.abs() / 4.0
    } else {
        0.25
    };
    let mut rgb = Vec::with_capacity(3 * w * h);
    for y in 0..h {
        for x in 0..w {
            let s = values[y * w + x];
            let crosses = [(x + 1, y), (x, y + 1)]
                .iter()
                .filter(|&&(i, j)| i < w && j < h)
                .any(|&(i, j)| (values[j * w + i] > 0.0) != (s > 0.0));
            let c = if crosses {
                DVec3::ZERO
            } else {
                let band = 0.75 + 0.25 * (std::f64::consts::TAU * s / step).cos();
                let base = if s > 0.0 {
                    DVec3::new(1.0, 0.55, 0.25)
                } else {
                    DVec3::new(0.3, 0.5, 0.95)
                };
                base * band
            };
            rgb.extend(srgb(c));
        }
    }
    Ok(Picture {
        png: encode_rgb8(d.width, d.height, &rgb),
        note: format!("slice through the look-at point; bands every {step:.3} of the field"),
    })
}

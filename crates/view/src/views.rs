//! The pictures the page can show: the shaded render (what `render`
//! writes), normals and depth from the same trace, the mesh `mesh` would
//! make traced through its BVH, the mesh's distance from the traced
//! surface per pixel (what `check` measures), and a slice of the field
//! through the look-at point with its iso contour.

use blobtree_field::Ray;
use blobtree_mesh::{Mesh, MeshBvh, RayCheck, RayChecker};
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
    mesh: Option<&RayChecker>,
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
            let checker = mesh.ok_or_else(|| DrawError::Failed("no mesh".into()))?;
            if d.view == "mesh" {
                let bvh = checker.bvh();
                let rgb = per_pixel(d, stop, |ray| {
                    mesh_pixel(bvh.mesh(), bvh, ray, shading.background)
                })?;
                Ok(plain(encode_rgb8(d.width, d.height, &rgb.concat())))
            } else {
                deviation(tracer, checker, d, shading.background, stop)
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
/// red at [`RED_CELLS`] and beyond.
fn ramp(cells: f64) -> DVec3 {
    let stops = [
        DVec3::new(0.1, 0.25, 0.9),
        DVec3::new(0.1, 0.8, 0.2),
        DVec3::new(0.95, 0.85, 0.1),
        DVec3::new(0.95, 0.1, 0.05),
    ];
    let x = (cells / RED_CELLS).clamp(0.0, 1.0) * 3.0;
    let i = (x as usize).min(2);
    stops[i].lerp(stops[i + 1], x - i as f64)
}

/// The deviation drawn red: half a cell, the most a mesh on its grid
/// should be off (`check`'s usual bound).
pub const RED_CELLS: f64 = 0.5;

/// Magenta: one of the mesh and the surface is hit, the other missed.
const MISMATCH: DVec3 = DVec3::new(1.0, 0.0, 1.0);

/// The mesh's distance from the traced surface per pixel, as `check`
/// measures it along each ray ([`RayChecker`]): in cells of the mesh's
/// grid along the surface normal, as colour; grazing pixels are drawn but
/// left out of the figures, as `check` leaves them out.
fn deviation(
    tracer: &Tracer,
    checker: &RayChecker,
    d: &Draw,
    background: DVec3,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Picture, DrawError> {
    let pixels = per_pixel(d, stop, |ray| checker.ray(ray, tracer))?;
    let basis = d.camera.basis();
    let mut rgb = Vec::with_capacity(3 * pixels.len());
    let (mut compared, mut wrong, mut sum, mut max) = (0usize, 0usize, 0.0, 0.0f64);
    for (k, (c, hit)) in pixels.iter().enumerate() {
        let shade = |cells: f64| {
            let (x, y) = ((k % d.width as usize) as f64, (k / d.width as usize) as f64);
            let dir = basis
                .ray(x + 0.5, y + 0.5, d.width, d.height)
                .dir
                .normalize();
            let light = hit.map_or(1.0, |h| h.normal.dot(dir).abs());
            ramp(cells) * (0.35 + 0.65 * light)
        };
        let colour = match *c {
            RayCheck::Neither => background,
            RayCheck::Missed | RayCheck::Extra | RayCheck::OtherSheet(_) => {
                wrong += 1;
                MISMATCH
            }
            RayCheck::Grazing(dev) => shade(dev),
            RayCheck::Compared(dev) => {
                compared += 1;
                sum += dev;
                max = max.max(dev);
                shade(dev)
            }
        };
        rgb.extend(srgb(colour));
    }
    let seen = compared + wrong;
    let note = format!(
        "deviation: max {max:.3} cells, mean {:.4} cells over {compared} pixels; {wrong} pixels ({:.2} %) hit one and miss the other",
        sum / compared.max(1) as f64,
        100.0 * wrong as f64 / seen.max(1) as f64
    );
    Ok(Picture {
        png: encode_rgb8(d.width, d.height, &rgb),
        note,
    })
}

/// The field on the plane through the look-at point facing the camera,
/// where each pixel's ray crosses it: warm inside (darker deeper in), cool
/// outside banded every quarter of the iso value, the iso contour in black.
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
            } else if s > 0.0 {
                // Inside: darker deeper in, up to twice the iso value.
                let depth = (s / (2.0 * step * 4.0)).min(1.0);
                DVec3::new(1.0, 0.55, 0.25) * (1.0 - 0.45 * depth)
            } else {
                // Outside: a band per quarter of the iso value, so the
                // reach of each blob's field shows.
                let band = 0.75 + 0.25 * (std::f64::consts::TAU * s / step).cos();
                DVec3::new(0.3, 0.5, 0.95) * band
            };
            rgb.extend(srgb(c));
        }
    }
    Ok(Picture {
        png: encode_rgb8(d.width, d.height, &rgb),
        note: format!(
            "slice through the look-at point; bands outside every {step:.3} of the field"
        ),
    })
}

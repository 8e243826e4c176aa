//! Shading and image rendering: Blinn-Phong with point and directional
//! lights, hard shadows, reflections, materials blended by field
//! contribution, supersampling, rayon over tiles. Every pixel depends only
//! on its own rays, so the image is the same for any thread count.

use crate::camera::Camera;
use crate::material::{Light, Material};
use crate::tracer::Tracer;
use glam::DVec3;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// Image and sampling settings.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Samples per pixel (1 = the pixel centre).
    pub samples: u32,
    /// Reflection depth limit.
    pub max_depth: u32,
    /// Worker threads (`None`: rayon's default).
    pub threads: Option<usize>,
    /// Only this part of the frame (`None`: all of it). Its pixels are the
    /// whole frame's to the bit, so parts rendered apart stitch into the
    /// whole ([`crate::stitch`]).
    pub region: Option<Region>,
}

/// Pixels `x0..x1` × `y0..y1` of a frame (ends excluded).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Region {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            width: 640,
            height: 480,
            samples: 1,
            max_depth: 4,
            threads: None,
            region: None,
        }
    }
}

/// Largest image side accepted.
pub const MAX_SIDE: u32 = 16384;
/// Largest samples per pixel accepted.
pub const MAX_SAMPLES: u32 = 1024;

/// Why an image could not be rendered or written.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// Impossible settings, refused before any work.
    #[error("invalid render settings: {0}")]
    Settings(String),
    /// The thread pool could not start.
    #[error("cannot start {0} worker threads")]
    Threads(usize),
    /// Images that cannot be stitched or assembled as given.
    #[error("{0}")]
    Images(String),
    /// An input image could not be read.
    #[error("{path}: cannot read: {message}")]
    Read {
        /// The image's path.
        path: String,
        /// What is wrong with it.
        message: String,
    },
    /// The caller's stop flag was set before the image was finished
    /// ([`render_cancellable`]).
    #[error("the render was cancelled")]
    Cancelled,
    /// The output could not be written.
    #[error("{path}: cannot write: {source}")]
    Write {
        /// The output path.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// What the picture looks like: camera, lights, materials, background.
#[derive(Clone, Debug)]
pub struct Shading {
    /// The viewpoint.
    pub camera: Camera,
    /// Light sources.
    pub lights: Vec<Light>,
    /// Materials by the names primitives use.
    pub materials: BTreeMap<String, Material>,
    /// For primitives that name no material.
    pub default_material: Material,
    /// Colour of rays that miss.
    pub background: DVec3,
    /// POV-Ray's `sky_sphere`: pigments read at a missing ray's unit
    /// direction, each over the ones before it and the first over the
    /// background (empty: the background alone).
    pub sky: Vec<crate::Pigment>,
    /// The gamma the colours are shaded in (POV-Ray's `assumed_gamma`):
    /// a pixel's shaded value v, clamped to [0, 1], is the linear v^γ.
    /// 1: the colours are linear.
    pub working_gamma: f64,
    /// Fogs in the air between the eye and what it sees (POV-Ray's
    /// `fog`); shadow rays pass them unchanged, as POV-Ray's do.
    pub fog: Vec<crate::Fog>,
    /// A reflected or transmitted ray that would add less than this share
    /// of a pixel is not traced and adds black (POV-Ray's `adc_bailout`,
    /// 1/255 by default there): it bounds the rays of deep glass paths,
    /// each surface of which both reflects and refracts. 0: every ray to
    /// the depth limit.
    pub adc_bailout: f64,
}

/// How 8-bit colour values encode the linear ones.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// The sRGB transfer curve: what viewers expect.
    #[default]
    Srgb,
    /// Linear values, as POV-Ray writes with `File_Gamma=1.0`.
    Linear,
}

impl Default for Shading {
    /// The default camera, one white light above and behind it on the
    /// left, the default material, a dark blue background.
    fn default() -> Self {
        Shading {
            camera: Camera::default(),
            lights: vec![Light::Point {
                position: DVec3::new(-10.0, 15.0, -15.0),
                color: DVec3::ONE,
                shadowless: false,
            }],
            materials: BTreeMap::new(),
            default_material: Material::default(),
            background: DVec3::new(0.1, 0.12, 0.18),
            sky: Vec::new(),
            working_gamma: 1.0,
            fog: Vec::new(),
            adc_bailout: 0.0,
        }
    }
}

/// A rendered image: linear RGB, plus depth (ray t, `inf` on a miss) and
/// unit normals (zero on a miss) per pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear RGB per pixel, row-major from the top left.
    pub color: Vec<[f32; 3]>,
    /// Coverage per pixel, as POV-Ray's +UA alpha: 0 where the pixel's
    /// rays see the background (past nothing, or straight through clear
    /// surfaces), 1 where they meet what hides it; a mirror hides it.
    pub alpha: Vec<f32>,
    /// Distance along the primary ray of the pixel centre.
    pub depth: Vec<f32>,
    /// Unit outward normal at the pixel centre's hit.
    pub normal: Vec<[f32; 3]>,
    /// Where this image sits in its frame when it is a region of one.
    pub part: Option<Part>,
}

/// A region image's place in its frame, recorded in the PNG it writes so
/// that [`crate::stitch`] needs nothing else.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Part {
    /// The pixels it holds.
    pub region: Region,
    /// The whole frame's width.
    pub frame_width: u32,
    /// The whole frame's height.
    pub frame_height: u32,
}

impl RenderSettings {
    /// Refuses impossible settings.
    pub fn validate(&self) -> Result<(), RenderError> {
        if self.width == 0 || self.height == 0 || self.width > MAX_SIDE || self.height > MAX_SIDE {
            return Err(RenderError::Settings(format!(
                "image size {}x{} must be between 1x1 and {MAX_SIDE}x{MAX_SIDE}",
                self.width, self.height
            )));
        }
        if self.samples == 0 || self.samples > MAX_SAMPLES {
            return Err(RenderError::Settings(format!(
                "samples per pixel {} must be between 1 and {MAX_SAMPLES}",
                self.samples
            )));
        }
        if self.threads == Some(0) {
            return Err(RenderError::Settings("threads must be at least 1".into()));
        }
        if let Some(r) = self.region {
            if !(r.x0 < r.x1 && r.y0 < r.y1 && r.x1 <= self.width && r.y1 <= self.height) {
                return Err(RenderError::Settings(format!(
                    "region {},{},{},{} must be a non-empty part of the {}x{} frame",
                    r.x0, r.y0, r.x1, r.y1, self.width, self.height
                )));
            }
        }
        Ok(())
    }
}

/// Rows per parallel band.
const TILE: u32 = 8;

/// Renders the model: one image of `settings`' size seen through
/// `shading`'s camera, lit by its lights, in parallel over bands of rows.
/// The bytes do not depend on the number of threads.
///
/// ```
/// use blobtree_field::glam::DVec3;
/// use blobtree_field::{BlobTree, Node, Primitive};
/// use blobtree_trace::{render, Encoding, RenderSettings, Shading, Tracer};
///
/// let tree = BlobTree { root: Node::Primitive(Primitive::point(DVec3::ZERO, 2.0)), iso: 0.5 };
/// let tracer = Tracer::new(&tree)?;
/// let settings = RenderSettings { width: 64, height: 48, ..Default::default() };
/// // The default camera looks at the origin from ten units back along -z.
/// let image = render(&tracer, &Shading::default(), &settings)?;
/// let centre = (24 * 64 + 32) as usize;
/// assert!(image.depth[centre] < 10.0, "the ball is in the middle");
/// assert!(image.depth[0].is_infinite(), "and not in the corner");
/// let out = std::env::temp_dir().join("blobtree-render-doc.png");
/// image.write_png(&out, Encoding::Srgb)?;
/// # std::fs::remove_file(&out).ok();
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn render(
    tracer: &Tracer,
    shading: &Shading,
    settings: &RenderSettings,
) -> Result<Image, RenderError> {
    render_with_progress(tracer, shading, settings, &|_| {})
}

/// Renders the model, calling `progress` with the number of pixels
/// finished so far, from worker threads.
pub fn render_with_progress(
    tracer: &Tracer,
    shading: &Shading,
    settings: &RenderSettings,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Image, RenderError> {
    render_cancellable(tracer, shading, settings, progress, &|| false)
}

/// Renders the model as [`render_with_progress`] does, but gives up with
/// [`RenderError::Cancelled`] once `stop` says so: it is asked before each
/// band of rows, so a live preview drops an out-of-date pass within a band's
/// time. A finished image is the same as [`render`]'s.
pub fn render_cancellable(
    tracer: &Tracer,
    shading: &Shading,
    settings: &RenderSettings,
    progress: &(dyn Fn(usize) + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Image, RenderError> {
    settings.validate()?;
    let run = || render_tiles(tracer, shading, settings, progress, stop);
    match settings.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|_| RenderError::Threads(n))
            .map(|pool| pool.install(run)),
        None => Ok(run()),
    }?
    .ok_or(RenderError::Cancelled)
}

fn render_tiles(
    tracer: &Tracer,
    shading: &Shading,
    s: &RenderSettings,
    progress: &(dyn Fn(usize) + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Option<Image> {
    let (fw, fh) = (s.width, s.height);
    let r = s.region.unwrap_or(Region {
        x0: 0,
        y0: 0,
        x1: fw,
        y1: fh,
    });
    let (w, h) = (r.x1 - r.x0, r.y1 - r.y0);
    let n = (w * h) as usize;
    let mut img = Image {
        width: w,
        height: h,
        color: vec![[0.0; 3]; n],
        alpha: vec![0.0; n],
        depth: vec![f32::INFINITY; n],
        normal: vec![[0.0; 3]; n],
        part: s.region.map(|region| Part {
            region,
            frame_width: fw,
            frame_height: fh,
        }),
    };
    let done = std::sync::atomic::AtomicUsize::new(0);
    let sh = crate::shade::Shader::new(tracer, shading, s.max_depth);
    // Bands of TILE rows, each written in place: no per-pixel buffers.
    let band = (TILE * w) as usize;
    img.color
        .par_chunks_mut(band)
        .zip(img.alpha.par_chunks_mut(band))
        .zip(img.depth.par_chunks_mut(band))
        .zip(img.normal.par_chunks_mut(band))
        .enumerate()
        .for_each(|(b, (((color, alpha), depth), normal))| {
            if stop() {
                return;
            }
            let y0 = b as u32 * TILE;
            for (k, (((c, a), d), nm)) in color
                .iter_mut()
                .zip(alpha.iter_mut())
                .zip(depth.iter_mut())
                .zip(normal.iter_mut())
                .enumerate()
            {
                let (x, y) = (r.x0 + k as u32 % w, r.y0 + y0 + k as u32 / w);
                let p = sh.pixel(x, y, fw, fh, s.samples);
                *c = p.color.as_vec3().to_array();
                *a = p.alpha as f32;
                *d = p.depth as f32;
                *nm = p.normal.as_vec3().to_array();
            }
            let total =
                done.fetch_add(color.len(), std::sync::atomic::Ordering::Relaxed) + color.len();
            progress(total);
        });
    // A band skipped for the stop flag leaves the image unfinished.
    (done.into_inner() == n).then_some(img)
}

impl Shading {
    /// The colour a ray of direction `dir` sees when it misses: the sky
    /// sphere's layers over the background.
    pub fn sky_colour(&self, dir: DVec3) -> DVec3 {
        let d = dir.normalize_or_zero();
        self.sky
            .iter()
            .fold(self.background, |under, p| p.rgbft_at(d).over(under))
    }

    /// The material at a surface point: the primitives' materials blended
    /// by their field contributions there, cubed, so that each primitive's
    /// colour holds on its own part of the surface and blends only where
    /// the fields are close.
    pub fn material_at(&self, field: &blobtree_field::Field, p: DVec3, n: DVec3) -> Material {
        self.blended_material(field, p, n)
            .unwrap_or_else(|| self.default_material.at(p, n))
    }

    /// [`Shading::material_at`]'s blend, or `None` where no leaf
    /// contributes at `p`: a point off the surface by more than the
    /// contribution test's 1e-6, such as a mesh's crease vertex, which
    /// then asks [`blobtree_field::Field::material_near`] with its own
    /// tolerance.
    pub fn blended_material(
        &self,
        field: &blobtree_field::Field,
        p: DVec3,
        n: DVec3,
    ) -> Option<Material> {
        let mut parts: Vec<(f64, Option<String>)> = Vec::new();
        field.contributions(p, &mut |material, v| {
            if v > 0.0 {
                parts.push((v * v * v, material.map(str::to_string)));
            }
        });
        let mats: Vec<(f64, &Material)> = parts
            .iter()
            .map(|(w, m)| (*w, self.material(m.as_deref())))
            .collect();
        if mats.is_empty() {
            return None;
        }
        Some(Material::mix_at(&mats, p, n))
    }

    /// The material a primitive names (or the default).
    pub fn material(&self, name: Option<&str>) -> &Material {
        name.and_then(|n| self.materials.get(n))
            .unwrap_or(&self.default_material)
    }
}

/// sRGB encoding of a linear value in [0, 1].
fn srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

fn to_byte(c: f32) -> u8 {
    (255.0 * c.clamp(0.0, 1.0)).round() as u8
}

/// `to_byte(srgb(c.clamp(0, 1)))` without a powf: that function steps up
/// at 255 thresholds, found once by bisection over the f32s of [0, 1] with
/// the function itself, so the bytes are the same; a byte is then the
/// count of thresholds at or below `c`.
fn srgb_byte(c: f32) -> u8 {
    static STEPS: std::sync::OnceLock<[f32; 255]> = std::sync::OnceLock::new();
    let steps = STEPS.get_or_init(|| {
        let f = |c: f32| to_byte(srgb(c.clamp(0.0, 1.0)));
        std::array::from_fn(|k| {
            // The least f32 in [0, 1] whose byte exceeds k: non-negative
            // f32s order like their bits.
            let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if f(f32::from_bits(mid)) > k as u8 {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            f32::from_bits(lo)
        })
    });
    if c.is_nan() {
        return to_byte(srgb(c));
    }
    steps.partition_point(|&t| t <= c) as u8
}

impl Image {
    /// 8-bit RGB bytes in `encoding`.
    pub fn rgb8(&self, encoding: Encoding) -> Vec<u8> {
        let linear = encoding == Encoding::Linear;
        let mut out = vec![0u8; 3 * self.color.len()];
        // Three powf a pixel: in parallel, or it is a serial tail of
        // several per cent after the parallel trace.
        out.par_chunks_mut(3)
            .zip(self.color.par_iter())
            .for_each(|(o, c)| {
                for (o, v) in o.iter_mut().zip(c) {
                    *o = if linear { to_byte(*v) } else { srgb_byte(*v) };
                }
            });
        out
    }

    /// Encodes `bytes` as a PNG of this image's size, atomically; a region
    /// records its place in the frame.
    fn save_png(
        &self,
        path: &Path,
        bytes: &[u8],
        color: crate::png::Pixels,
    ) -> Result<(), RenderError> {
        let err = |e: std::io::Error| RenderError::Write {
            path: path.display().to_string(),
            source: e,
        };
        let text = self.part.map(|p| p.to_record());
        let png = crate::png::encode(self.width, self.height, color, bytes, text.as_deref())
            .map_err(err)?;
        blobtree_field::write_atomic(path, |w| w.write_all(&png)).map_err(err)
    }

    /// The colour image as PNG bytes, as [`Image::write_png`] writes them.
    pub fn png(&self, encoding: Encoding) -> Vec<u8> {
        crate::png::encode_rgb8(self.width, self.height, &self.rgb8(encoding))
    }

    /// Normals as 8-bit RGB = (n + 1) / 2 (misses black): what
    /// [`Image::write_normal_png`] writes.
    pub fn normal_rgb8(&self) -> Vec<u8> {
        self.normal
            .iter()
            .flat_map(|n| {
                let miss = n.iter().all(|v| *v == 0.0);
                n.map(|v| if miss { 0 } else { to_byte(0.5 * (v + 1.0)) })
            })
            .collect()
    }

    /// Depth as 16-bit values, near dark and misses white, scaled to the
    /// hits' range: what [`Image::write_depth_png`] writes.
    pub fn depth_grey16(&self) -> Vec<u16> {
        let finite = self.depth.iter().copied().filter(|d| d.is_finite());
        let (lo, hi) = finite.fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), d| {
            (a.min(d), b.max(d))
        });
        let span = (hi - lo).max(1e-12);
        self.depth
            .iter()
            .map(|d| {
                if d.is_finite() {
                    (((d - lo) / span) * 65000.0) as u16
                } else {
                    u16::MAX
                }
            })
            .collect()
    }

    /// Writes the colour image as an 8-bit PNG, atomically.
    pub fn write_png(&self, path: &Path, encoding: Encoding) -> Result<(), RenderError> {
        let bytes = self.rgb8(encoding);
        self.save_png(path, &bytes, crate::png::Pixels::Rgb8)
    }

    /// Writes depth as a 16-bit grey PNG (near is dark, misses white), atomically.
    pub fn write_depth_png(&self, path: &Path) -> Result<(), RenderError> {
        // PNG stores 16-bit samples big-endian.
        let bytes: Vec<u8> = self
            .depth_grey16()
            .iter()
            .flat_map(|v| v.to_be_bytes())
            .collect();
        self.save_png(path, &bytes, crate::png::Pixels::Grey16)
    }

    /// Writes coverage ([`Image::alpha`]) as a 16-bit grey PNG, atomically:
    /// a matte for compositing, as POV-Ray's +UA alpha channel.
    pub fn write_alpha_png(&self, path: &Path) -> Result<(), RenderError> {
        let bytes: Vec<u8> = self
            .alpha
            .iter()
            .flat_map(|a| ((a.clamp(0.0, 1.0) * 65535.0).round() as u16).to_be_bytes())
            .collect();
        self.save_png(path, &bytes, crate::png::Pixels::Grey16)
    }

    /// Writes normals as RGB = (n + 1) / 2 (misses black), atomically.
    pub fn write_normal_png(&self, path: &Path) -> Result<(), RenderError> {
        self.save_png(path, &self.normal_rgb8(), crate::png::Pixels::Rgb8)
    }
}

#[cfg(test)]
mod tests {

    use super::*;

    /// The table's bytes are the powf formula's: around every threshold,
    /// at the ends, outside [0, 1], and at 200,000 spread values.
    #[test]
    fn srgb_bytes_match_the_formula() {
        let direct = |c: f32| to_byte(srgb(c.clamp(0.0, 1.0)));
        let check = |c: f32| assert_eq!(srgb_byte(c), direct(c), "{c:e}");
        for c in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            2.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ] {
            check(c);
        }
        for k in 0..=1.0f32.to_bits() / 5_000 {
            check(f32::from_bits(k * 5_000));
        }
        let mut r = 1u64;
        for _ in 0..200_000 {
            r = r
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            check((r >> 40) as f32 / (1u64 << 24) as f32);
        }
        // Every step (found here by the formula, apart from the table),
        // and the floats beside it.
        let steps: Vec<f32> = (1..=255u8)
            .map(|k| {
                let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
                while lo < hi {
                    let mid = lo + (hi - lo) / 2;
                    if direct(f32::from_bits(mid)) >= k {
                        hi = mid;
                    } else {
                        lo = mid + 1;
                    }
                }
                f32::from_bits(lo)
            })
            .collect();
        for t in steps {
            let b = t.to_bits();
            for x in b.saturating_sub(3)..=b + 3 {
                check(f32::from_bits(x));
            }
        }
    }
}

//! PNG files through the png crate directly (the image crate's encoder
//! cannot add text chunks or write APNG): one encoder setting for every
//! file, so a stitched frame has the bytes of the frame rendered whole;
//! region records; stitching; and animated PNG from frames.

use crate::render::{Part, Region, RenderError};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The text chunk keyword of a region's record.
pub const PART_KEY: &str = "blobtree:part";

/// The pixel layouts we write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Pixels {
    Rgb8,
    Grey16,
}

fn encoder<W: Write>(w: W, width: u32, height: u32, pixels: Pixels) -> png::Encoder<'static, W> {
    let mut e = png::Encoder::new(w, width, height);
    match pixels {
        Pixels::Rgb8 => {
            e.set_color(png::ColorType::Rgb);
            e.set_depth(png::BitDepth::Eight);
        }
        Pixels::Grey16 => {
            e.set_color(png::ColorType::Grayscale);
            e.set_depth(png::BitDepth::Sixteen);
        }
    }
    // Fast deflate (fdeflate) with adaptive filters, the image crate's
    // default and the bytes blobtree wrote before it used png directly:
    // Balanced (zlib level 6) cost 36.6 M instructions for a 320x240
    // frame of blobs_N1000 against 2.6 M, a tenth of the whole render.
    e.set_compression(png::Compression::Fast);
    e.set_filter(png::Filter::Adaptive);
    e
}

/// The PNG bytes of 8-bit RGB pixels, `width` by `height`, with the encoder
/// settings of every file blobtree writes.
///
/// # Panics
///
/// When `rgb` does not hold `3 * width * height` bytes.
pub fn encode_rgb8(width: u32, height: u32, rgb: &[u8]) -> Vec<u8> {
    assert_eq!(rgb.len(), 3 * width as usize * height as usize, "RGB bytes");
    encode(width, height, Pixels::Rgb8, rgb, None).expect("encoding into memory does not fail")
}

/// The PNG bytes of an image; `text` becomes a [`PART_KEY`] chunk.
pub(crate) fn encode(
    width: u32,
    height: u32,
    pixels: Pixels,
    data: &[u8],
    text: Option<&str>,
) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut e = encoder(&mut out, width, height, pixels);
    if let Some(t) = text {
        e.add_text_chunk(PART_KEY.into(), t.into())
            .map_err(std::io::Error::other)?;
    }
    let mut w = e.write_header().map_err(std::io::Error::other)?;
    w.write_image_data(data).map_err(std::io::Error::other)?;
    w.finish().map_err(std::io::Error::other)?;
    Ok(out)
}

impl Part {
    /// `x0,y0,x1,y1,WIDTH,HEIGHT`.
    pub fn to_record(&self) -> String {
        let r = self.region;
        format!(
            "{},{},{},{},{},{}",
            r.x0, r.y0, r.x1, r.y1, self.frame_width, self.frame_height
        )
    }

    /// Reads [`Part::to_record`]'s text back.
    pub fn from_record(s: &str) -> Option<Part> {
        let v: Vec<u32> = s
            .split(',')
            .map(|p| p.trim().parse().ok())
            .collect::<Option<_>>()?;
        let [x0, y0, x1, y1, frame_width, frame_height] = v[..] else {
            return None;
        };
        Some(Part {
            region: Region { x0, y0, x1, y1 },
            frame_width,
            frame_height,
        })
    }
}

/// An 8-bit RGB PNG read back: size, pixels and its part record.
struct Read {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
    part: Option<Part>,
}

fn read_rgb8(path: &Path) -> Result<Read, RenderError> {
    let bad = |m: String| RenderError::Read {
        path: path.display().to_string(),
        message: m,
    };
    let file = std::fs::File::open(path).map_err(|e| bad(e.to_string()))?;
    let mut d = png::Decoder::new(std::io::BufReader::new(file));
    d.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut r = d
        .read_info()
        .map_err(|e| bad(format!("not a readable PNG: {e}")))?;
    let size = r
        .output_buffer_size()
        .ok_or_else(|| bad("an image too large to read".into()))?;
    let mut buf = vec![0; size];
    let info = r
        .next_frame(&mut buf)
        .map_err(|e| bad(format!("damaged image data: {e}")))?;
    if info.color_type != png::ColorType::Rgb || info.bit_depth != png::BitDepth::Eight {
        return Err(bad(format!(
            "expected an 8-bit RGB image, as `blobtree render` writes, got {:?} {:?}",
            info.color_type, info.bit_depth
        )));
    }
    buf.truncate(info.buffer_size());
    let part = r
        .info()
        .uncompressed_latin1_text
        .iter()
        .find(|t| t.keyword == PART_KEY)
        .and_then(|t| Part::from_record(&t.text));
    Ok(Read {
        width: info.width,
        height: info.height,
        rgb: buf,
        part,
    })
}

/// Joins region images (from `render --region`) into the whole frame and
/// writes it atomically: the same bytes as the frame rendered whole. Every
/// pixel must be covered exactly once, by parts of the same frame size.
pub fn stitch(parts: &[PathBuf], out: &Path) -> Result<(), RenderError> {
    let settings = RenderError::Images;
    let mut frame: Option<(u32, u32, Vec<u8>, Vec<u8>)> = None;
    for p in parts {
        let r = read_rgb8(p)?;
        let Some(part) = r.part else {
            return Err(settings(format!(
                "{}: not a region image (it has no {PART_KEY} record): render it with --region",
                p.display()
            )));
        };
        let reg = part.region;
        if (reg.x1 - reg.x0, reg.y1 - reg.y0) != (r.width, r.height) {
            return Err(settings(format!(
                "{}: its record does not match its size",
                p.display()
            )));
        }
        let (fw, fh) = (part.frame_width, part.frame_height);
        let (w, h, rgb, seen) = frame.get_or_insert_with(|| {
            let n = fw as usize * fh as usize;
            (fw, fh, vec![0; 3 * n], vec![0; n])
        });
        if (*w, *h) != (fw, fh) || reg.x1 > fw || reg.y1 > fh {
            return Err(settings(format!(
                "{}: a part of a {fw}x{fh} frame, the others are {w}x{h}",
                p.display()
            )));
        }
        for y in reg.y0..reg.y1 {
            for x in reg.x0..reg.x1 {
                let i = (y * fw + x) as usize;
                if seen[i] != 0 {
                    return Err(settings(format!(
                        "{}: pixel {x},{y} is also in an earlier part",
                        p.display()
                    )));
                }
                seen[i] = 1;
                let j = (((y - reg.y0) * r.width + (x - reg.x0)) * 3) as usize;
                rgb[3 * i..3 * i + 3].copy_from_slice(&r.rgb[j..j + 3]);
            }
        }
    }
    let Some((w, h, rgb, seen)) = frame else {
        return Err(settings("no parts to stitch".into()));
    };
    if let Some(i) = seen.iter().position(|&s| s == 0) {
        return Err(settings(format!(
            "pixel {},{} is in no part: the parts do not cover the {w}x{h} frame",
            i as u32 % w,
            i as u32 / w
        )));
    }
    let werr = |e: std::io::Error| RenderError::Write {
        path: out.display().to_string(),
        source: e,
    };
    let png = encode(w, h, Pixels::Rgb8, &rgb, None).map_err(werr)?;
    blobtree_field::write_atomic(out, |f| f.write_all(&png)).map_err(werr)
}

/// Writes the frames (8-bit RGB PNGs of one size, in order) as one
/// animated PNG at `fps` that loops, atomically. Browsers and GitHub play
/// it; viewers without APNG show the first frame.
pub fn write_apng(frames: &[PathBuf], fps: f64, out: &Path) -> Result<(), RenderError> {
    if frames.is_empty() {
        return Err(RenderError::Images("no frames to assemble".into()));
    }
    if !(fps.is_finite() && fps > 0.0 && fps <= 1000.0) {
        return Err(RenderError::Images(format!(
            "expected frames per second in (0, 1000], got {fps}"
        )));
    }
    let werr = |e: std::io::Error| RenderError::Write {
        path: out.display().to_string(),
        source: e,
    };
    let first = read_rgb8(&frames[0])?;
    let mut bytes = Vec::new();
    {
        let mut e = encoder(&mut bytes, first.width, first.height, Pixels::Rgb8);
        let n = u32::try_from(frames.len())
            .map_err(|_| RenderError::Settings("too many frames".into()))?;
        e.set_animated(n, 0)
            .map_err(|e| werr(std::io::Error::other(e)))?;
        // Delay as a fraction: 1000/(1000·fps) s, in 1/1000 s units.
        let ms = (1000.0 / fps).round().clamp(1.0, 65535.0) as u16;
        e.set_frame_delay(ms, 1000)
            .map_err(|e| werr(std::io::Error::other(e)))?;
        let mut w = e
            .write_header()
            .map_err(|e| werr(std::io::Error::other(e)))?;
        for (i, p) in frames.iter().enumerate() {
            let f = if i == 0 { None } else { Some(read_rgb8(p)?) };
            let f = f.as_ref().unwrap_or(&first);
            if (f.width, f.height) != (first.width, first.height) {
                return Err(RenderError::Images(format!(
                    "{}: {}x{}, but the first frame is {}x{}",
                    p.display(),
                    f.width,
                    f.height,
                    first.width,
                    first.height
                )));
            }
            w.write_image_data(&f.rgb)
                .map_err(|e| werr(std::io::Error::other(e)))?;
        }
        w.finish().map_err(|e| werr(std::io::Error::other(e)))?;
    }
    blobtree_field::write_atomic(out, |f| f.write_all(&bytes)).map_err(werr)
}

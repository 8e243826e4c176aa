//! POV-Ray's `height_field { [png | pgm | jpeg] "file" | function W, H { }
//! [smooth] [water_level L] [hierarchy B] }`: a terrain over the unit
//! square, its heights the pixels of an image (or of one made from a
//! function or pigment, see [`function_heights`]), as POV-Ray reads them (checked against POV-Ray 3.7
//! with its `trace`):
//!
//! - pixel column c is at x = c / (W − 1), and row r at z = 1 − r / (H − 1)
//!   (the image's top row is the far edge);
//! - the height is the pixel's value over its largest: a grey value (8 or
//!   16 bits), a palette index (over 255, whatever the palette holds), or
//!   for colour pixels red as the high byte and green as the low one,
//!   (256 r + g) / 65535;
//! - each square of four pixels is cut into two triangles along the
//!   diagonal from (x₁, z₀) to (x₀, z₁);
//! - it is a solid: what lies below the surface is inside, so CSG cuts
//!   with it (a cylinder clipped by one ends at the terrain); `smooth`
//!   shades it with vertex normals, and `water_level` takes away what lies
//!   below it: the triangles whose corners are all at or below it.
//!
//! Here it becomes a closed mesh leaf: the surface, walls down its four
//! edges and a floor a thousandth below its lowest point, so that it stays
//! a solid where the terrain reaches 0. POV-Ray draws the surface alone:
//! the walls and the floor show here where POV-Ray shows what is behind
//! them. With a `water_level` above 0 the terrain is no longer closed, and
//! it becomes its surface alone (a shell). Other image types are refused
//! where they are written.

use super::cursor::{Cursor, Result};
use super::lexer::{Pos, Tok};
use super::mesh::Soup;
use blobtree_field::{Node, Shape, ShapeLeaf};
use glam::DVec3;
use std::path::Path;

/// Heights in [0, 1], row-major from the image's top row.
#[derive(Debug)]
struct Heights {
    w: usize,
    h: usize,
    v: Vec<f64>,
}

impl Heights {
    fn at(&self, c: usize, r: usize) -> f64 {
        self.v[r * self.w + c]
    }
}

/// The largest image a height field reads: 2048² pixels, 8 M triangles
/// (each with its own three corners: about 1 GB with the mesh's tree).
const MAX_PIXELS: usize = 1 << 22;

/// The body of `height_field` after its `{`, up to its object modifiers.
pub(crate) fn height_field(c: &mut Cursor, pos: Pos) -> Result<Node> {
    let kind = match c.peek().clone() {
        Tok::Ident(w) => {
            c.next();
            w.to_string()
        }
        // A bare file name: POV-Ray takes the type from its extension.
        _ => String::new(),
    };
    if kind == "function" {
        let heights = function_heights(c)?;
        let (smooth, water) = options(c)?;
        return surface(c, &heights, smooth, water, pos);
    }
    let file_at = c.pos();
    let file = c.string()?;
    let kind = if kind.is_empty() {
        Path::new(&file)
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase()
    } else {
        kind
    };
    let (smooth, water) = options(c)?;
    let path = c.find_file(&file, file_at, "the height_field image")?;
    let bytes = std::fs::read(&path).map_err(|e| format!("{} cannot be read: {e}", path.display()));
    let heights = bytes.and_then(|b| match kind.as_str() {
        "png" => read_png(&b),
        "pgm" => read_pgm(&b),
        "jpeg" | "jpg" => read_jpeg(&b),
        other => Err(format!(
            "height_field images of type `{other}` are not read: png, pgm and jpeg are"
        )),
    });
    let heights = match heights {
        Ok(h) => h,
        Err(e) => return c.err(file_at, format!("height_field `{file}`: {e}")),
    };
    surface(c, &heights, smooth, water, pos)
}

/// `[smooth] [water_level L] [hierarchy B] [gamma G] [premultiplied B]`.
fn options(c: &mut Cursor) -> Result<(bool, f64)> {
    let mut smooth = false;
    let mut water = 0.0;
    loop {
        if c.eat_ident("smooth") {
            smooth = true;
        } else if c.eat_ident("water_level") {
            water = c.float()?;
        } else if c.eat_ident("hierarchy") {
            c.optional_bool()?;
        } else if c.eat_ident("gamma") {
            if !c.eat_ident("srgb") && !c.eat_ident("bt709") && !c.eat_ident("bt2020") {
                c.float()?;
            }
        } else if c.eat_ident("premultiplied") {
            c.optional_bool()?;
        } else {
            break;
        }
    }
    Ok((smooth, water))
}

/// `function W, H { pigment { } | expression }` after `function`: the
/// heights of a W × H image made as POV-Ray makes it. Pixel (column i,
/// row j) holds the function at (i / (W − 1), j / (H − 1), 0), or the
/// pigment's grey there (0.297 r + 0.589 g + 0.114 b, in single
/// precision); as in POV-Ray the value is stored in 16 bits, wrapping
/// (1.7 gives 0.7, −0.2 gives 0.8), and read back over 65536 (checked
/// against POV-Ray 3.7's `trace`: 0.3 gives 0.2999878).
fn function_heights(c: &mut Cursor) -> Result<Heights> {
    let size_at = c.pos();
    let w = c.float()?;
    c.comma();
    let h = c.float()?;
    let whole = |v: f64| v.fract() == 0.0 && v >= 2.0 && v <= MAX_PIXELS as f64;
    if !whole(w) || !whole(h) {
        return c.err(
            size_at,
            format!(
                "a function height_field's size is two whole numbers of at least 2, got {w}, {h}"
            ),
        );
    }
    let (w, h) = (w as usize, h as usize);
    if let Err(e) = checked(w, h) {
        return c.err(size_at, e);
    }
    c.make(size_at, w * h, &format!("a {w}x{h} function height_field"))?;
    let open = c.pos();
    c.punct('{')?;
    let value: Box<dyn Fn(DVec3) -> f64 + Sync> = if c.eat_ident("pigment") {
        let g = super::texture::as_pigment(super::texture::pigment_body(c)?);
        c.punct('}')?;
        Box::new(move |p| {
            let col = g.colour_at(p).as_vec3();
            f64::from(col.x * 0.297 + col.y * 0.589 + col.z * 0.114)
        })
    } else {
        let toks = super::isosurface::block(c, open)?;
        let (_, tape) = super::isosurface::body_function(c, &toks, open, false)?;
        Box::new(move |p| f64::from(tape.value(p) as f32))
    };
    use rayon::prelude::*;
    let v: Vec<f64> = (0..w * h)
        .into_par_iter()
        .map(|k| {
            let (i, j) = (k % w, k / w);
            let p = DVec3::new(i as f64 / (w - 1) as f64, j as f64 / (h - 1) as f64, 0.0);
            let stored = (value(p) * 65535.0) as i64;
            stored.rem_euclid(65536) as f64 / 65536.0
        })
        .collect();
    Ok(Heights { w, h, v })
}

/// The solid: the top surface (with vertex normals when `smooth`), walls
/// and a floor, drawn open as POV-Ray draws it (the top only).
fn surface(c: &mut Cursor, hf: &Heights, smooth: bool, water: f64, pos: Pos) -> Result<Node> {
    let (w, h) = (hf.w, hf.h);
    let (sx, sz) = (1.0 / (w - 1) as f64, 1.0 / (h - 1) as f64);
    let water = water.clamp(0.0, 1.0);
    let height = |c: usize, r: usize| hf.at(c, r);
    let floor = hf.v.iter().fold(1.0, |m: f64, &v| m.min(v)) - 1e-3;
    // Column c and row r of the image, in space.
    let point = |c: usize, r: usize| DVec3::new(c as f64 * sx, height(c, r), 1.0 - r as f64 * sz);
    // A vertex normal from the heights' central differences (one-sided at
    // the borders), in the unit square's own scale.
    let normal = |c: usize, r: usize| {
        let (c0, c1) = (c.saturating_sub(1), (c + 1).min(w - 1));
        let (r0, r1) = (r.saturating_sub(1), (r + 1).min(h - 1));
        let dx = (height(c1, r) - height(c0, r)) / ((c1 - c0) as f64 * sx);
        // z falls as r grows.
        let dz = -(height(c, r1) - height(c, r0)) / ((r1 - r0) as f64 * sz);
        DVec3::new(-dx, 1.0, -dz).normalize()
    };
    let mut soup = Soup::default();
    for r in 0..h - 1 {
        for col in 0..w - 1 {
            // (x₀, z₀) is the nearer row: r + 1.
            let corners = [(col, r + 1), (col + 1, r + 1), (col, r), (col + 1, r)];
            let [p00, p10, p01, p11] = corners.map(|(a, b)| point(a, b));
            let n = smooth.then(|| corners.map(|(a, b)| normal(a, b)));
            // Counter-clockwise seen from above (+y): the normals face up.
            let t1 = ([p00, p01, p10], n.map(|n| [n[0], n[2], n[1]]));
            let t2 = ([p10, p01, p11], n.map(|n| [n[1], n[2], n[3]]));
            for (p, n) in [t1, t2] {
                if water == 0.0 {
                    soup.push(p, n);
                } else {
                    above_water(&mut soup, p, n, water);
                }
            }
        }
    }
    if water > 0.0 {
        return soup.leaf(c, "height_field", false, pos);
    }
    // The walls: the border, counter-clockwise seen from above, each
    // segment a quad down to the floor, facing out.
    let mut border: Vec<(usize, usize)> = (0..w).map(|c| (c, h - 1)).collect();
    border.extend((1..h).rev().map(|r| (w - 1, r - 1)));
    border.extend((0..w - 1).rev().map(|c| (c, 0)));
    border.extend((1..h - 1).map(|r| (0, r)));
    let down = |p: DVec3| DVec3::new(p.x, floor, p.z);
    let flat = |p: [DVec3; 3]| {
        let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        Some([n; 3])
    };
    let shade = |p: [DVec3; 3]| if smooth { flat(p) } else { None };
    let centre = DVec3::new(0.5, floor, 0.5);
    for k in 0..border.len() {
        let (a, b) = (border[k], border[(k + 1) % border.len()]);
        let (pa, pb) = (point(a.0, a.1), point(b.0, b.1));
        let t1 = [pa, pb, down(pa)];
        let t2 = [pb, down(pb), down(pa)];
        soup.push(t1, shade(t1));
        soup.push(t2, shade(t2));
        // The floor, facing down: a fan from its centre to the walls'
        // bottom edges, so that the edges match.
        let f = [centre, down(pa), down(pb)];
        soup.push(f, shade(f));
    }
    // POV-Ray draws only the top: the walls and floor that close the
    // solid are left open, by a clip just inside them (the solid stays
    // whole for CSG, inside tests and meshing).
    let solid = soup.leaf(c, "height_field", true, pos)?;
    let d = 1e-9;
    let inner = Shape::Box {
        min: DVec3::new(d, floor + 0.5e-3, d),
        max: DVec3::new(1.0 - d, 2.0, 1.0 - d),
    };
    Ok(Node::Clip {
        children: vec![
            solid,
            Node::Shape(ShapeLeaf {
                shape: inner,
                material: None,
            }),
        ],
    })
}

/// The part of a triangle at or above `y = water`, as POV-Ray draws it (it
/// drops the hits below the level): the triangle, a smaller one, or a
/// quadrilateral cut in two; normals are interpolated along the cut edges.
fn above_water(soup: &mut Soup, p: [DVec3; 3], n: Option<[DVec3; 3]>, water: f64) {
    let mut poly: Vec<(DVec3, DVec3)> = Vec::with_capacity(4);
    let nn = n.unwrap_or([DVec3::ZERO; 3]);
    for i in 0..3 {
        let (a, b) = (p[i], p[(i + 1) % 3]);
        let (na, nb) = (nn[i], nn[(i + 1) % 3]);
        if a.y >= water {
            poly.push((a, na));
        }
        if (a.y >= water) != (b.y >= water) {
            let t = (water - a.y) / (b.y - a.y);
            poly.push((a.lerp(b, t), na.lerp(nb, t)));
        }
    }
    for k in 1..poly.len().saturating_sub(1) {
        let (q, m) = (
            [poly[0].0, poly[k].0, poly[k + 1].0],
            [poly[0].1, poly[k].1, poly[k + 1].1],
        );
        // A sliver of no area (a corner just touching the level) is left out.
        if (q[1] - q[0]).cross(q[2] - q[0]).length_squared() > 0.0 {
            soup.push(q, n.map(|_| m.map(|v| v.normalize_or_zero())));
        }
    }
}

fn checked(w: usize, h: usize) -> std::result::Result<(), String> {
    if w < 2 || h < 2 {
        return Err(format!(
            "the image is {w}x{h}: a height field needs at least 2x2 pixels"
        ));
    }
    if w.saturating_mul(h) > MAX_PIXELS {
        return Err(format!(
            "the image is {w}x{h}: more than {MAX_PIXELS} pixels"
        ));
    }
    Ok(())
}

/// A PNG's heights: grey, palette index, or red-and-green, as POV-Ray.
fn read_png(bytes: &[u8]) -> std::result::Result<Heights, String> {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::IDENTITY);
    let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
    let size = reader
        .output_buffer_size()
        .ok_or("the image is too large to decode")?;
    let (w, h) = (reader.info().width as usize, reader.info().height as usize);
    checked(w, h)?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    let bits = info.bit_depth as usize;
    let channels = info.color_type.samples();
    let line = info.line_size;
    // Sample k of row r (of `bits` bits each).
    let sample = |r: usize, k: usize| -> u32 {
        let row = &buf[r * line..(r + 1) * line];
        match bits {
            16 => u32::from(u16::from_be_bytes([row[2 * k], row[2 * k + 1]])),
            8 => u32::from(row[k]),
            b => {
                let per = 8 / b;
                let byte = row[k / per];
                let shift = 8 - b * (k % per + 1);
                u32::from((byte >> shift) & ((1u8 << b) - 1))
            }
        }
    };
    let max = f64::from((1u32 << bits) - 1);
    let mut v = Vec::with_capacity(w * h);
    for r in 0..h {
        for col in 0..w {
            let k = col * channels;
            let height = match info.color_type {
                png::ColorType::Grayscale | png::ColorType::GrayscaleAlpha => {
                    f64::from(sample(r, k)) / max
                }
                // The index, over 255 whatever the bit depth (a 4-bit
                // palette reaches 15/255).
                png::ColorType::Indexed => f64::from(sample(r, k)) / 255.0,
                png::ColorType::Rgb | png::ColorType::Rgba => {
                    let (red, green) = (sample(r, k), sample(r, k + 1));
                    if bits == 16 {
                        f64::from(red) / max
                    } else {
                        f64::from(red * 256 + green) / 65535.0
                    }
                }
            };
            v.push(height);
        }
    }
    Ok(Heights { w, h, v })
}

/// A JPEG's heights (through the image crate): grey over 255, or for
/// colour pixels red and green as in a PNG.
fn read_jpeg(bytes: &[u8]) -> std::result::Result<Heights, String> {
    let img = image::load_from_memory_with_format(bytes, image::ImageFormat::Jpeg)
        .map_err(|e| e.to_string())?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    checked(w, h)?;
    let v = match img {
        image::DynamicImage::ImageLuma8(g) => {
            g.pixels().map(|p| f64::from(p.0[0]) / 255.0).collect()
        }
        other => other
            .to_rgb8()
            .pixels()
            .map(|p| f64::from(u32::from(p.0[0]) * 256 + u32::from(p.0[1])) / 65535.0)
            .collect(),
    };
    Ok(Heights { w, h, v })
}

/// A PGM (P2 text or P5 binary, 8 or 16 bits): grey over the file's
/// largest value.
fn read_pgm(bytes: &[u8]) -> std::result::Result<Heights, String> {
    let mut at = 0;
    // The header's words, past `#` comments.
    let mut word = || -> std::result::Result<String, String> {
        loop {
            while at < bytes.len() && bytes[at].is_ascii_whitespace() {
                at += 1;
            }
            if at < bytes.len() && bytes[at] == b'#' {
                while at < bytes.len() && bytes[at] != b'\n' {
                    at += 1;
                }
                continue;
            }
            break;
        }
        let start = at;
        while at < bytes.len() && !bytes[at].is_ascii_whitespace() {
            at += 1;
        }
        if start == at {
            return Err("the PGM header ends early".into());
        }
        Ok(String::from_utf8_lossy(&bytes[start..at]).into_owned())
    };
    let magic = word()?;
    let number = |s: String| {
        s.parse::<usize>()
            .map_err(|_| format!("`{s}` in the PGM header is not a whole number"))
    };
    let (w, h, max) = (number(word()?)?, number(word()?)?, number(word()?)?);
    checked(w, h)?;
    if !(1..=65535).contains(&max) {
        return Err(format!("a PGM's largest value is 1 to 65535, got {max}"));
    }
    let n = w * h;
    let values: Vec<f64> = match magic.as_str() {
        "P2" => (0..n)
            .map(|_| {
                let s = word()?;
                s.parse::<f64>()
                    .map_err(|_| format!("`{s}` is not a PGM sample"))
            })
            .collect::<std::result::Result<_, _>>()?,
        "P5" => {
            // One whitespace byte after the header.
            let data = bytes.get(at + 1..).unwrap_or(&[]);
            let wide = max > 255;
            let need = if wide { 2 * n } else { n };
            if data.len() < need {
                return Err(format!(
                    "the PGM holds {} bytes of samples, {need} needed",
                    data.len()
                ));
            }
            (0..n)
                .map(|i| {
                    if wide {
                        f64::from(u16::from_be_bytes([data[2 * i], data[2 * i + 1]]))
                    } else {
                        f64::from(data[i])
                    }
                })
                .collect()
        }
        m => return Err(format!("`{m}` is not a PGM (P2 or P5)")),
    };
    let max = max as f64;
    Ok(Heights {
        w,
        h,
        v: values
            .into_iter()
            .map(|x| (x / max).clamp(0.0, 1.0))
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png(
        w: u32,
        h: u32,
        color: u8,
        depth: u8,
        palette: Option<&[u8]>,
        rows: &[Vec<u8>],
    ) -> Vec<u8> {
        let mut out = Vec::new();
        {
            let mut e = png::Encoder::new(&mut out, w, h);
            e.set_color(match color {
                0 => png::ColorType::Grayscale,
                2 => png::ColorType::Rgb,
                _ => png::ColorType::Indexed,
            });
            e.set_depth(if depth == 16 {
                png::BitDepth::Sixteen
            } else {
                png::BitDepth::Eight
            });
            if let Some(p) = palette {
                e.set_palette(p.to_vec());
            }
            let mut wr = e.write_header().unwrap();
            wr.write_image_data(&rows.concat()).unwrap();
        }
        out
    }

    /// The heights POV-Ray 3.7's `trace` found on 4x3 test images (see the
    /// module doc): grey over 255, a palette index over 255 whatever the
    /// colour, (256 r + g) / 65535 for RGB, grey over 65535 at 16 bits.
    #[test]
    fn pixels_read_as_povray_reads_them() {
        let grey: Vec<Vec<u8>> = (0..3)
            .map(|r| (0..4).map(|c| 20 * c + 80 * r).collect())
            .collect();
        let h = read_png(&png(4, 3, 0, 8, None, &grey)).unwrap();
        assert_eq!((h.w, h.h), (4, 3));
        assert_eq!(h.at(1, 2), 180.0 / 255.0);
        let palette: Vec<u8> = (0..=255u8).flat_map(|i| [255 - i, i / 2, 7]).collect();
        let h = read_png(&png(4, 3, 3, 8, Some(&palette), &grey)).unwrap();
        assert_eq!(h.at(3, 1), 140.0 / 255.0);
        let rgb: Vec<Vec<u8>> = (0..3u8)
            .map(|r| {
                (0..4u8)
                    .flat_map(|c| [10 * c + 100 * r, 7 * c + 30 * r + 5, 200 - 9 * c])
                    .collect()
            })
            .collect();
        let h = read_png(&png(4, 3, 2, 8, None, &rgb)).unwrap();
        assert_eq!(h.at(0, 2), f64::from(200 * 256 + 65) / 65535.0);
        let wide: Vec<Vec<u8>> = (0..3u16)
            .map(|r| {
                (0..4u16)
                    .flat_map(|c| (5000 * c + 20000 * r).to_be_bytes())
                    .collect()
            })
            .collect();
        let h = read_png(&png(4, 3, 0, 16, None, &wide)).unwrap();
        assert_eq!(h.at(2, 1), 30000.0 / 65535.0);
        // PGM, text and binary, 8 and 16 bits.
        let h = read_pgm(b"P2\n# c\n2 2\n10\n0 5\n10 2\n").unwrap();
        assert_eq!(h.v, vec![0.0, 0.5, 1.0, 0.2]);
        let h = read_pgm(b"P5 2 2 1000\n\x00\x00\x01\xf4\x03\xe8\x00\x64").unwrap();
        assert_eq!(h.v, vec![0.0, 0.5, 1.0, 0.1]);
    }

    /// A grey JPEG's heights are its values over 255 (within the loss of
    /// its compression at quality 100).
    #[test]
    fn jpeg_greys_are_heights() {
        let grey = image::GrayImage::from_fn(16, 8, |x, y| image::Luma([(x * 12 + y * 6) as u8]));
        let mut bytes = Vec::new();
        image::codecs::jpeg::JpegEncoder::new_with_quality(&mut bytes, 100)
            .encode_image(&grey)
            .unwrap();
        let h = read_jpeg(&bytes).unwrap();
        assert_eq!((h.w, h.h), (16, 8));
        for (i, v) in h.v.iter().enumerate() {
            let want = f64::from(grey.as_raw()[i]) / 255.0;
            assert!((v - want).abs() <= 3.0 / 255.0, "pixel {i}: {v} vs {want}");
        }
        assert!(read_jpeg(b"not a jpeg").is_err());
    }

    #[test]
    fn bad_images_are_named() {
        assert!(read_png(b"not a png").is_err());
        let one = png(1, 4, 0, 8, None, &[vec![0], vec![1], vec![2], vec![3]]);
        assert!(read_png(&one).unwrap_err().contains("at least 2x2"));
        assert!(read_pgm(b"P5 2 2 255\n\x00")
            .unwrap_err()
            .contains("bytes of samples"));
        assert!(read_pgm(b"P6 2 2 255\n").unwrap_err().contains("not a PGM"));
        assert!(read_pgm(b"P2 2").unwrap_err().contains("ends early"));
    }
}

//! POV-Ray's `text { ttf "font.ttf" "string" thickness, offset }`: the
//! string's glyphs from a TrueType font (read by ttf-parser), laid on the
//! x-y plane from the origin along +x, one em high, and extruded from z = 0
//! to z = thickness. Each glyph advances by its advance width plus
//! `offset` (and the font's kerning, as POV-Ray applies it).
//!
//! The outlines' curves are cut into [`CHORDS`] chords each and the rings
//! swept by the prism's code (holes and islands by nesting), so a glyph is
//! a closed mesh leaf.

use super::cursor::{Cursor, Result};
use super::lexer::Pos;
use super::prism::{sweep, OutlinePoint};
use blobtree_field::{Node, Shape, ShapeLeaf, Transform};
use glam::{DVec2, DVec3};

/// Chords per quadratic or cubic piece of an outline.
const CHORDS: usize = 8;

/// The body of `text` after its `{`, up to its modifiers.
pub(crate) fn text(c: &mut Cursor, pos: Pos) -> Result<Node> {
    if c.eat_ident("internal") {
        return c.err(
            pos,
            "POV-Ray's internal fonts are not in the supported subset: name a .ttf file",
        );
    }
    if !c.eat_ident("ttf") {
        return c.expected("`ttf`");
    }
    let font_at = c.pos();
    // POV-Ray takes commas between the items or none.
    let font = c.string()?;
    c.comma();
    let string = c.string()?;
    c.comma();
    let thickness = c.float()?;
    c.comma();
    let offset = c.vector()?;
    if !(thickness.is_finite() && thickness != 0.0) {
        return c.err(
            pos,
            format!("a text needs a thickness other than 0, got {thickness}"),
        );
    }
    // POV-Ray adds .ttf to a name without it.
    let name = if font.to_ascii_lowercase().ends_with(".ttf") || font.contains('.') {
        font.clone()
    } else {
        format!("{font}.ttf")
    };
    let path = c.find_file(&name, font_at, "the font")?;
    let data = match std::fs::read(&path) {
        Ok(d) => d,
        Err(e) => {
            return c.err(
                font_at,
                format!("the font {} cannot be read: {e}", path.display()),
            )
        }
    };
    let face = match ttf_parser::Face::parse(&data, 0) {
        Ok(f) => f,
        Err(e) => {
            return c.err(
                font_at,
                format!("the font {} is not a TrueType font: {e}", path.display()),
            )
        }
    };
    let (placed, pens) = match layout(&face, &string, offset) {
        Ok(r) => r,
        Err(m) => return c.err(pos, m),
    };
    if placed.is_empty() && pens.is_empty() {
        return c.err(pos, "an empty text string draws nothing");
    }
    let (lo, hi) = (0.0f64.min(thickness), 0.0f64.max(thickness));
    // POV-Ray's box of a text holds a glyph with no outline (a space) as
    // the point where it stands: a lone space has a box, and a leading or
    // trailing one widens it. Where such points reach beyond the
    // outlines, the text carries an empty part with that box, which
    // min_extent and max_extent see.
    let outlines = placed
        .iter()
        .flat_map(|(_, r)| r.iter().flatten())
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(a, b), q| {
            (a.min(q.p), b.max(q.p))
        });
    let beyond = pens
        .iter()
        .any(|p| p.truncate().cmplt(outlines.0).any() || p.truncate().cmpgt(outlines.1).any());
    let marker = beyond.then(|| {
        let (a, b) = pens.iter().fold((outlines.0, outlines.1), |(a, b), p| {
            (a.min(p.truncate()), b.max(p.truncate()))
        });
        let z = pens
            .iter()
            .fold((0.0f64, 0.0f64), |(a, b), p| (a.min(p.z), b.max(p.z)));
        let min = DVec3::new(a.x, a.y, lo + z.0);
        let max = DVec3::new(b.x, b.y, hi + z.1);
        // A point stays a box: its flat sides are grown a hair.
        let grow = DVec3::select(max.cmpgt(min), DVec3::ZERO, DVec3::splat(1e-6));
        empty_with_box(min - grow, max + grow)
    });
    let mut parts = Vec::new();
    for (z, rings) in &placed {
        // The prism sweeps along y in (x, z): turn it onto text's (x, y)
        // plane, extruded along z from the glyphs' place.
        let prism = sweep(c, rings, lo, hi, false, false, false, "text", pos)?;
        parts.push(Node::Transform {
            transform: Transform {
                matrix: Some([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, *z]),
                ..Transform::default()
            },
            child: std::sync::Arc::new(prism),
        });
    }
    parts.extend(marker);
    Ok(if parts.len() == 1 {
        parts.pop().expect("one part")
    } else {
        Node::Union { children: parts }
    })
}

/// Nothing, with the box `[min, max]` as its extent: the box less a box
/// that holds it (a difference's extent is its first part's).
fn empty_with_box(min: DVec3, max: DVec3) -> Node {
    let shape = |min: DVec3, max: DVec3| {
        Node::Shape(ShapeLeaf {
            shape: Shape::Box { min, max },
            material: None,
        })
    };
    let pad = DVec3::splat(1.0) + 0.5 * (max - min);
    Node::Difference {
        children: vec![shape(min, max), shape(min - pad, max + pad)],
    }
}

/// The rings of the string's glyphs, in ems, placed as POV-Ray places
/// them, by the z of their place (`offset` may step in z too).
///
/// POV-Ray's layout: the first glyph is moved so that its left edge is at
/// the origin, and the pen then stands at its advance less its left side
/// bearing; every later glyph is placed at the pen plus its bearing less
/// its left edge plus the pair's kerning, and moves the pen by its advance
/// plus the kerning; after each glyph the pen moves by `offset`.
type Placed = Vec<(f64, Vec<Vec<OutlinePoint>>)>;

/// The placed rings, and where each glyph with no outline stands.
fn layout(
    face: &ttf_parser::Face,
    s: &str,
    offset: DVec3,
) -> std::result::Result<(Placed, Vec<DVec3>), String> {
    let scale = 1.0 / f64::from(face.units_per_em());
    let mut pen = DVec3::ZERO;
    let mut out: Placed = Vec::new();
    let mut pens = Vec::new();
    let mut last: Option<ttf_parser::GlyphId> = None;
    for (i, ch) in s.chars().enumerate() {
        // A character the font lacks is its glyph 0, as in POV-Ray.
        let g = face.glyph_index(ch).unwrap_or(ttf_parser::GlyphId(0));
        let x_min = face
            .glyph_bounding_box(g)
            .map_or(0.0, |b| f64::from(b.x_min));
        let lsb = f64::from(face.glyph_hor_side_bearing(g).unwrap_or(0));
        let advance = f64::from(face.glyph_hor_advance(g).unwrap_or(0));
        let at = if i == 0 {
            let at = DVec3::new(-x_min * scale, 0.0, 0.0);
            pen.x = (advance - lsb) * scale;
            at
        } else {
            let kern = last.map_or(0.0, |l| kerning(face, l, g)) * scale;
            let at = pen + DVec3::new((lsb - x_min) * scale + kern, 0.0, 0.0);
            pen.x += advance * scale + kern;
            at
        };
        pen += offset;
        let mut b = Rings {
            scale,
            at: DVec2::new(at.x, at.y),
            rings: Vec::new(),
            ring: Vec::new(),
            last: DVec2::ZERO,
        };
        face.outline_glyph(g, &mut b);
        b.finish_ring();
        if b.rings.iter().flatten().any(|p| !p.p.is_finite()) {
            return Err("the font's outlines give points that are not finite".into());
        }
        if b.rings.is_empty() {
            pens.push(at);
        }
        match out.iter_mut().find(|(z, _)| *z == at.z) {
            Some((_, r)) => r.extend(b.rings),
            None => out.push((at.z, b.rings)),
        }
        last = Some(g);
    }
    out.retain(|(_, r)| !r.is_empty());
    Ok((out, pens))
}

/// The horizontal kerning of a glyph pair, in font units, read from the
/// `kern` table's format-0 subtables as POV-Ray reads them: pairs scanned in
/// file order up to the first with a greater left glyph (fonts do not all
/// sort their pairs, so a binary search, ttf-parser's, misses some that
/// POV-Ray finds); cross-stream and minimum subtables left out; an
/// override subtable replaces the sum so far.
fn kerning(face: &ttf_parser::Face, left: ttf_parser::GlyphId, right: ttf_parser::GlyphId) -> f64 {
    let Some(t) = face.raw_face().table(ttf_parser::Tag::from_bytes(b"kern")) else {
        return 0.0;
    };
    let u16_at = |i: usize| t.get(i..i + 2).map(|b| u16::from_be_bytes([b[0], b[1]]));
    let (Some(0), Some(n)) = (u16_at(0), u16_at(2)) else {
        return 0.0;
    };
    let (mut at, mut value) = (4usize, 0i32);
    for _ in 0..n {
        let (Some(len), Some(coverage), Some(pairs)) =
            (u16_at(at + 2), u16_at(at + 4), u16_at(at + 6))
        else {
            break;
        };
        let format = coverage >> 8;
        if format == 0 && coverage & 0x1 != 0 && coverage & 0x6 == 0 {
            for k in 0..usize::from(pairs) {
                let p = at + 14 + 6 * k;
                let (Some(l), Some(r), Some(v)) = (u16_at(p), u16_at(p + 2), u16_at(p + 4)) else {
                    break;
                };
                if l == left.0 && r == right.0 {
                    let v = i32::from(v as i16);
                    value = if coverage & 0x8 != 0 { v } else { value + v };
                    break;
                }
                if l > left.0 {
                    break;
                }
            }
        }
        if len < 6 {
            break;
        }
        at += usize::from(len);
    }
    f64::from(value)
}

/// An outline builder collecting flattened rings.
struct Rings {
    scale: f64,
    at: DVec2,
    rings: Vec<Vec<OutlinePoint>>,
    ring: Vec<OutlinePoint>,
    last: DVec2,
}

impl Rings {
    fn point(&self, x: f32, y: f32) -> DVec2 {
        self.at + DVec2::new(f64::from(x), f64::from(y)) * self.scale
    }

    fn push(&mut self, p: DVec2) {
        if self.ring.last().map(|q| q.p) != Some(p) {
            self.ring.push(OutlinePoint { p, n: DVec2::ZERO });
        }
        self.last = p;
    }

    fn finish_ring(&mut self) {
        let mut ring = std::mem::take(&mut self.ring);
        while ring.len() > 1 && ring.last().map(|q| q.p) == Some(ring[0].p) {
            ring.pop();
        }
        if ring.len() >= 3 {
            self.rings.push(ring);
        }
    }
}

impl ttf_parser::OutlineBuilder for Rings {
    fn move_to(&mut self, x: f32, y: f32) {
        self.finish_ring();
        let p = self.point(x, y);
        self.push(p);
    }

    fn line_to(&mut self, x: f32, y: f32) {
        let p = self.point(x, y);
        self.push(p);
    }

    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let (p0, p1, p2) = (self.last, self.point(x1, y1), self.point(x, y));
        for i in 1..=CHORDS {
            let t = i as f64 / CHORDS as f64;
            let s = 1.0 - t;
            self.push(p0 * (s * s) + p1 * (2.0 * s * t) + p2 * (t * t));
        }
    }

    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let (p0, p1, p2, p3) = (
            self.last,
            self.point(x1, y1),
            self.point(x2, y2),
            self.point(x, y),
        );
        for i in 1..=CHORDS {
            let t = i as f64 / CHORDS as f64;
            let s = 1.0 - t;
            self.push(
                p0 * (s * s * s)
                    + p1 * (3.0 * s * s * t)
                    + p2 * (3.0 * s * t * t)
                    + p3 * (t * t * t),
            );
        }
    }

    fn close(&mut self) {
        self.finish_ring();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Times Roman's kerning pair T-r is −30 units, and layout honours it.
    #[test]
    fn kerning_pairs_are_read() {
        let path = std::path::Path::new("/usr/share/povray-3.7/include/timrom.ttf");
        let Ok(data) = std::fs::read(path) else {
            eprintln!("skipped: timrom.ttf is not installed (Debian package `povray-includes`)");
            return;
        };
        let face = ttf_parser::Face::parse(&data, 0).unwrap();
        let (t, r) = (
            face.glyph_index('T').unwrap(),
            face.glyph_index('r').unwrap(),
        );
        assert_eq!(kerning(&face, t, r), -30.0);
        let with = layout(&face, "Tr", DVec3::ZERO).unwrap().0;
        let x = |p: &Placed| {
            p[0].1
                .iter()
                .flatten()
                .map(|q| q.p.x)
                .fold(f64::MIN, f64::max)
        };
        let plain = layout(&face, "T r", DVec3::ZERO).unwrap().0;
        assert!(x(&with) < x(&plain));
    }
}

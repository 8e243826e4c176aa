//! Colours, pigments, finishes and textures.

use super::cursor::{Cursor, Result};
use super::values::{Declared, FinishSpec, TexSpec};
use glam::DVec3;

/// `color rgb <r, g, b>`, `rgb v`, `color v`, or a declared colour.
pub(crate) fn colour(c: &mut Cursor) -> Result<DVec3> {
    let pos = c.pos();
    let _ = c.eat_ident("color") || c.eat_ident("colour");
    match c.ident() {
        Some("rgb") => {
            c.next();
        }
        Some(
            w @ ("rgbf" | "rgbt" | "rgbft" | "srgb" | "srgbf" | "srgbt" | "srgbft" | "red"
            | "green" | "blue" | "filter" | "transmit"),
        ) => {
            return c.err(
                c.pos(),
                format!("the colour form `{w}` is not in the supported POV-Ray subset (rgb only)"),
            )
        }
        _ => {}
    }
    let v = c.vector()?;
    if v.min_element() < 0.0 {
        return c.err(pos, format!("expected colour components >= 0, got {v}"));
    }
    Ok(v)
}

pub(crate) fn pigment_body(c: &mut Cursor) -> Result<DVec3> {
    c.punct('{')?;
    let pos = c.pos();
    let v = match c.ident().map(str::to_string) {
        Some(w) if matches!(c.names.get(&w), Some(Declared::Pigment(_))) => {
            c.next();
            match c.names.get(&w) {
                Some(Declared::Pigment(p)) => *p,
                _ => unreachable!("checked above"),
            }
        }
        Some(w)
            if w == "color" || w == "colour" || w.starts_with("rgb") || w.starts_with("srgb") =>
        {
            colour(c)?
        }
        Some(w) if c.names.contains_key(&w) => colour(c)?,
        Some(w) => {
            return c.err(
                pos,
                format!(
                    "the pigment `{w}` is not in the supported POV-Ray subset (a plain rgb colour)"
                ),
            )
        }
        None if c.is_punct('<') => colour(c)?,
        None => return c.expected("a colour"),
    };
    c.punct('}')?;
    Ok(v)
}

pub(crate) fn finish_body(c: &mut Cursor) -> Result<FinishSpec> {
    c.punct('{')?;
    let mut f = FinishSpec::default();
    if let Some(w) = c.ident().map(str::to_string) {
        if let Some(Declared::Finish(d)) = c.names.get(&w) {
            f = d.clone();
            c.next();
        }
    }
    while !c.eat_punct('}') {
        let pos = c.pos();
        let Some(w) = c.ident().map(str::to_string) else {
            return c.expected("a finish item or `}`");
        };
        c.next();
        let v = c.float()?;
        if v < 0.0 {
            return c.err(pos, format!("`{w}` must be >= 0, got {v}"));
        }
        match w.as_str() {
            "ambient" => f.ambient = Some(v),
            "diffuse" => f.diffuse = Some(v),
            "specular" => f.specular = Some(v),
            "roughness" if v > 0.0 => f.roughness = Some(v),
            "phong" => f.phong = Some(v),
            "phong_size" if v > 0.0 => f.phong_size = Some(v),
            "reflection" if v <= 1.0 => f.reflection = Some(v),
            "roughness" | "phong_size" | "reflection" => {
                return c.err(pos, format!("`{w}` out of range: got {v}"))
            }
            _ => {
                return c.err(
                    pos,
                    format!("the finish item `{w}` is not in the supported POV-Ray subset (ambient, diffuse, specular, roughness, phong, phong_size, reflection)"),
                )
            }
        }
    }
    Ok(f)
}

/// `{ [Name] [pigment {..}] [finish {..}] }`; the name when it is a
/// declared texture used as is.
pub(crate) fn texture_body(c: &mut Cursor) -> Result<(TexSpec, Option<String>)> {
    c.punct('{')?;
    let mut t = TexSpec::default();
    let mut name = None;
    if let Some(w) = c.ident().map(str::to_string) {
        match c.names.get(&w) {
            Some(Declared::Texture(d, n)) => {
                t = d.clone();
                name = n.clone();
                c.next();
            }
            Some(other) => {
                return c.err(
                    c.pos(),
                    format!("`{w}` is a declared {}, expected a texture", other.kind()),
                )
            }
            None => {}
        }
    }
    while !c.eat_punct('}') {
        let pos = c.pos();
        match c.ident() {
            Some("pigment") => {
                c.next();
                t.pigment = Some(pigment_body(c)?);
                name = None;
            }
            Some("finish") => {
                c.next();
                let f = finish_body(c)?;
                t.finish.merge(&f);
                name = None;
            }
            Some(w) if !c.names.contains_key(w) => {
                let w = w.to_string();
                return c.err(
                    pos,
                    format!("the texture item `{w}` is not in the supported POV-Ray subset (pigment and finish)"),
                );
            }
            _ => return c.expected("`pigment`, `finish` or `}`"),
        }
    }
    Ok((t, name))
}

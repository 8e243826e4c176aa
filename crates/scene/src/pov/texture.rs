//! Colours, pigments, finishes, textures and `#default`.

use super::cursor::{Cursor, Result};
use super::expr::is_colour_word;
use super::lexer::Tok;
use super::transform::is_transform;
use super::values::{Declared, FinishSpec, TexSpec, Val};
use glam::DVec3;

/// A colour: red, green, blue (filter and transmit are read; transparency
/// is left out with a warning).
pub(crate) fn colour(c: &mut Cursor) -> Result<DVec3> {
    let pos = c.pos();
    let v = c.colour_value()?;
    let rgb = DVec3::new(v[0], v[1], v[2]);
    if !rgb.is_finite() || rgb.min_element() < 0.0 {
        return c.err(pos, format!("expected colour components >= 0, got {rgb}"));
    }
    if v[3] > 0.0 || v[4] > 0.0 {
        c.warn(
            pos,
            "filter and transmit (transparency) are left out: the colour is opaque",
        );
    }
    Ok(rgb)
}

/// Whether the next tokens start a colour.
fn starts_colour(c: &mut Cursor) -> bool {
    match c.peek().clone() {
        Tok::Ident(w) if is_colour_word(&w) => true,
        Tok::Ident(w) => matches!(c.lookup(&w), Some(Declared::Value(Val::Vector(_)))),
        Tok::Punct('<') | Tok::Number(_) => true,
        _ => false,
    }
}

pub(crate) fn pigment_body(c: &mut Cursor) -> Result<DVec3> {
    c.punct('{')?;
    let pos = c.pos();
    let mut v = None;
    if let Some(w) = c.word() {
        match c.lookup(&w).cloned() {
            Some(Declared::Pigment(p)) => {
                c.next();
                v = Some(p);
            }
            Some(d @ Declared::Unsupported { .. }) => {
                return c.err(pos, super::objects::unsupported_use(c, &w, &d))
            }
            _ => {}
        }
    }
    if v.is_none() {
        if !starts_colour(c) {
            return match c.word() {
                Some(w) => c.err(
                    pos,
                    format!(
                        "the pigment `{w}` is not in the supported POV-Ray subset (a plain colour)"
                    ),
                ),
                None => c.expected("a colour"),
            };
        }
        v = Some(colour(c)?);
    }
    // A plain colour ignores transforms; `quick_color` is for previews.
    while !c.eat_punct('}') {
        if c.ident().is_some_and(is_transform) {
            super::transform::transform(c)?;
        } else if c.eat_ident("quick_color") || c.eat_ident("quick_colour") {
            colour(c)?;
        } else {
            return c.expected("`}` after the pigment's colour");
        }
    }
    Ok(v.expect("read above"))
}

pub(crate) fn finish_body(c: &mut Cursor) -> Result<FinishSpec> {
    c.punct('{')?;
    let mut f = FinishSpec::default();
    if let Some(w) = c.word() {
        match c.lookup(&w).cloned() {
            Some(Declared::Finish(d)) => {
                f = d;
                c.next();
            }
            Some(d @ Declared::Unsupported { .. }) => {
                return c.err_here(super::objects::unsupported_use(c, &w, &d))
            }
            _ => {}
        }
    }
    while !c.eat_punct('}') {
        let pos = c.pos();
        let Some(w) = c.word() else {
            return c.expected("a finish item or `}`");
        };
        c.next();
        c.eat_ident("albedo");
        let v = match w.as_str() {
            // A colour's mean stands for coloured ambient and reflection.
            "ambient" | "emission" | "reflection" if !c.is_punct('{') => mean_of(c)?,
            "reflection" if c.is_punct('{') => reflection_block(c)?,
            "metallic" => {
                c.optional_bool()?;
                continue;
            }
            "conserve_energy" => continue,
            "irid" | "subsurface" => {
                c.warn(pos, format!("the finish item `{w}` is left out"));
                c.skip_block()?;
                continue;
            }
            _ => c.float()?,
        };
        if v < 0.0 {
            return c.err(pos, format!("`{w}` must be >= 0, got {v}"));
        }
        match w.as_str() {
            "ambient" => f.ambient = Some(v),
            "emission" => f.ambient = Some(f.ambient.unwrap_or(0.0) + v),
            "diffuse" => {
                f.diffuse = Some(v);
                // An optional backside diffuse.
                if c.eat_punct(',') {
                    c.float()?;
                }
            }
            "specular" => f.specular = Some(v),
            "roughness" if v > 0.0 => f.roughness = Some(v),
            "phong" => f.phong = Some(v),
            "phong_size" if v > 0.0 => f.phong_size = Some(v),
            "reflection" => f.reflection = Some(v.min(1.0)),
            "brilliance" | "crand" | "metallic" | "fresnel" => {
                if w == "crand" && v > 0.0 {
                    c.warn(pos, "`crand` is left out");
                }
            }
            "roughness" | "phong_size" => {
                return c.err(pos, format!("`{w}` out of range: got {v}"))
            }
            _ => {
                return c.err(
                    pos,
                    format!("the finish item `{w}` is not in the supported POV-Ray subset (ambient, diffuse, brilliance, specular, roughness, phong, phong_size, reflection, metallic)"),
                )
            }
        }
    }
    Ok(f)
}

/// A float, or a colour's mean (coloured ambient and reflection).
fn mean_of(c: &mut Cursor) -> Result<f64> {
    let pos = c.pos();
    if c.ident().is_some_and(is_colour_word) {
        let col = colour(c)?;
        return Ok((col.x + col.y + col.z) / 3.0);
    }
    match c.expr()? {
        Val::Float(v) => Ok(v),
        Val::Vector(v) => Ok(v.iter().take(3).sum::<f64>() / 3.0),
        Val::Str(_) => c.err(pos, "expected a number or colour, found a string"),
    }
}

/// `reflection { [min,] max [fresnel] [falloff f] [exponent f] [metallic f] }`:
/// the largest reflection.
fn reflection_block(c: &mut Cursor) -> Result<f64> {
    c.punct('{')?;
    let mut values = Vec::new();
    while !c.eat_punct('}') {
        if let Some(w) = c.word() {
            if !is_colour_word(&w) && !matches!(c.lookup(&w), Some(Declared::Value(_))) {
                c.next();
                if !c.is_punct('}') && !matches!(c.peek(), Tok::Ident(_)) {
                    c.optional_bool()?;
                }
                continue;
            }
        }
        let col = colour(c)?;
        values.push((col.x + col.y + col.z) / 3.0);
        c.comma();
    }
    Ok(values.into_iter().fold(0.0, f64::max))
}

/// `{ [Name] [pigment {..}] [finish {..}] }`; the name when it is a
/// declared texture used as is.
pub(crate) fn texture_body(c: &mut Cursor) -> Result<(TexSpec, Option<String>)> {
    c.punct('{')?;
    let mut t = TexSpec::default();
    let mut name = None;
    if let Some(w) = c.word() {
        match c.lookup(&w).cloned() {
            Some(Declared::Texture(d, n)) => {
                t = d;
                name = n;
                c.next();
            }
            Some(d @ Declared::Unsupported { .. }) => {
                return c.err_here(super::objects::unsupported_use(c, &w, &d))
            }
            Some(other) => {
                return c.err_here(format!(
                    "`{w}` is a declared {}, expected a texture",
                    other.kind()
                ))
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
            Some("normal") => {
                c.next();
                c.warn(pos, "`normal` is left out: the surface is shaded smooth");
                c.skip_block()?;
            }
            Some(w) if is_transform(w) => {
                super::transform::transform(c)?;
            }
            Some(w) => {
                let w = w.to_string();
                return c.err(
                    pos,
                    format!("the texture item `{w}` is not in the supported POV-Ray subset (pigment, normal and finish)"),
                );
            }
            _ => return c.expected("`pigment`, `finish` or `}`"),
        }
    }
    Ok((t, name))
}

/// `#default { texture {..} | pigment {..} | finish {..} }`.
pub(crate) fn default_directive(c: &mut Cursor) -> Result<()> {
    c.punct('{')?;
    while !c.eat_punct('}') {
        let pos = c.pos();
        match c.word().as_deref() {
            Some("texture") => {
                c.next();
                let (t, _) = texture_body(c)?;
                if t.pigment.is_some() {
                    c.s.default.pigment = t.pigment;
                }
                c.s.default.finish.merge(&t.finish);
            }
            Some("pigment") => {
                c.next();
                c.s.default.pigment = Some(pigment_body(c)?);
            }
            Some("finish") => {
                c.next();
                let f = finish_body(c)?;
                c.s.default.finish.merge(&f);
            }
            Some("normal") => {
                c.next();
                c.warn(pos, "`normal` is left out: the surface is shaded smooth");
                c.skip_block()?;
            }
            _ => return c.expected("`texture`, `pigment`, `finish` or `}` in `#default`"),
        }
    }
    Ok(())
}

//! Colours, pigments, finishes, textures and `#default`.

use super::cursor::{Cursor, Result};
use super::expr::is_colour_word;
use super::lexer::Tok;
use super::pattern::{default_map, is_other_pattern, pattern_head, PatternMods};
use super::transform::is_transform;
use super::values::{Declared, FinishSpec, PigmentSpec, TexSpec, Val};
use blobtree_trace::{Pattern, Pigment};
use glam::DVec3;

/// A colour: red, green, blue (filter and transmit are read; transparency
/// is left out with a warning).
pub(crate) fn colour(c: &mut Cursor) -> Result<DVec3> {
    let pos = c.pos();
    let v = c.colour_value()?;
    let rgb = DVec3::new(v[0], v[1], v[2]);
    // Negative components are POV-Ray's too: a negative light takes
    // light away.
    if !rgb.is_finite() {
        return c.err(pos, format!("expected finite colour components, got {rgb}"));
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
pub(crate) fn starts_colour(c: &mut Cursor) -> bool {
    match c.peek().clone() {
        Tok::Ident(w) if is_colour_word(&w) => true,
        // An array's element: `Colours[i] * 0.5`.
        Tok::Ident(w) => matches!(
            c.lookup(&w),
            Some(Declared::Value(Val::Vector(_)) | Declared::Array(_))
        ),
        Tok::Punct('<') | Tok::Number(_) => true,
        _ => false,
    }
}

pub(crate) fn pigment_body(c: &mut Cursor) -> Result<PigmentSpec> {
    c.punct('{')?;
    pigment_items(c, '}')
}

/// A pigment's items up to `close` (`}`, or `]` in a pigment map).
fn pigment_items(c: &mut Cursor, close: char) -> Result<PigmentSpec> {
    let pos = c.pos();
    let mut base: Option<PigmentSpec> = None;
    if let Some(w) = c.word() {
        match c.lookup(&w).cloned() {
            Some(Declared::Pigment(p)) => {
                c.next();
                c.used(&w);
                base = Some(p);
            }
            Some(d @ Declared::Unsupported { .. }) => {
                return c.err(pos, super::objects::unsupported_use(c, &w, &d))
            }
            _ => {}
        }
    }
    // uv_mapping reads the pattern at the surface's (u, v): meshes'
    // uv_vectors are not kept, so the pattern stays in space.
    if c.raw_is_word("uv_mapping") {
        let at = c.pos();
        c.next();
        c.warn(
            at,
            "`uv_mapping` is left out: the pattern is read at the surface point",
        );
    }
    // The pattern and its map, if any.
    let mut pattern: Option<Pattern> = None;
    let mut other: Option<String> = None;
    let mut list: Vec<[f64; 5]> = Vec::new();
    if base.is_none() {
        pattern = pattern_head(c, &mut list)?;
        if pattern.is_none() {
            if let Some(w) = c.word().filter(|w| is_other_pattern(w)) {
                c.next();
                // Arguments some of them take.
                match w.as_str() {
                    "mandel" | "julia" | "tiling" | "pavement" | "magnet" => {
                        if w == "julia" {
                            c.vector_n(2)?;
                            c.comma();
                        }
                        c.float()?;
                    }
                    "function" | "pigment_pattern" | "object" | "average" if c.is_punct('{') => {
                        c.skip_block()?;
                    }
                    _ => {}
                }
                other = Some(w);
            }
        }
        if pattern.is_none() && other.is_none() {
            if !starts_colour(c) {
                return match c.word() {
                    Some(w) => c.err(
                        pos,
                        format!("the pigment `{w}` is not in the supported POV-Ray subset (a colour or one of the patterns {})", super::pattern::PATTERNS),
                    ),
                    None => c.expected("a colour or a pattern"),
                };
            }
            let v = rgbft(c)?;
            base = Some(PigmentSpec::Plain(
                DVec3::new(v[0], v[1], v[2]),
                [v[3].max(0.0), v[4].max(0.0)],
            ));
        }
    }
    let mut map: Option<Vec<(f64, [f64; 5])>> = None;
    let mut pigments: Vec<(f64, Pigment)> = Vec::new();
    let mut mods = PatternMods::default();
    let mut target = match (&pattern, &mut base) {
        (Some(_), _) => pattern.as_mut(),
        (None, Some(PigmentSpec::Pattern(p))) => Some(&mut p.place.pattern),
        _ => None,
    };
    while !c.eat_punct(close) {
        let ipos = c.pos();
        if mods.item(c, target.as_deref_mut())? {
            continue;
        }
        let Some(w) = c.word() else {
            return c.expected("a pigment item or `}`");
        };
        match w.as_str() {
            "color_map" | "colour_map" => {
                c.next();
                map = Some(colour_map(c)?);
            }
            "pigment_map" => {
                c.next();
                pigments = pigment_map(c)?;
            }
            "pigment" if target.as_deref().is_some_and(Pattern::is_discrete) => {
                // `checker pigment { } pigment { }`: the pigments in the
                // pattern's order.
                c.next();
                let e = as_pigment(pigment_body(c)?);
                pigments.push((pigments.len() as f64, e));
            }
            "quick_color" | "quick_colour" => {
                c.next();
                colour(c)?;
            }
            "colour_map_name" => {
                c.next();
                c.warn(ipos, format!("`{w}` is left out"));
                c.skip_block()?;
            }
            _ => return c.expected("a pigment item or `}`"),
        }
    }
    // The colour map: colours, and filter and transmit where any is set.
    let transparent = map
        .as_ref()
        .is_some_and(|m| m.iter().any(|e| e.1[3] != 0.0 || e.1[4] != 0.0));
    let transparency: Vec<[f64; 2]> = match (&map, transparent) {
        (Some(m), true) => m.iter().map(|e| [e.1[3], e.1[4]]).collect(),
        _ => Vec::new(),
    };
    let map: Option<Vec<(f64, DVec3)>> = map.map(|m| {
        m.iter()
            .map(|e| (e.0, DVec3::new(e.1[0], e.1[1], e.1[2])))
            .collect()
    });
    if let Some(w) = other {
        let m = map.unwrap_or_else(|| {
            if list.is_empty() {
                vec![(0.0, DVec3::splat(0.5))]
            } else {
                list.iter()
                    .map(|v| (0.0, DVec3::new(v[0], v[1], v[2])))
                    .collect()
            }
        });
        let mean = m.iter().map(|e| e.1).sum::<DVec3>() / m.len().max(1) as f64;
        c.warn(
            pos,
            format!("the pattern `{w}` is left out: the pigment is its colour map's mean"),
        );
        return Ok(PigmentSpec::Plain(mean, [0.0, 0.0]));
    }
    let Some(pattern) = pattern else {
        // A plain or declared pigment; a pattern one takes the modifiers.
        return Ok(match base.expect("read above") {
            PigmentSpec::Pattern(mut p) => {
                if let Some(m) = map {
                    p.map = m;
                    p.transparency = transparency;
                }
                // A new pigment map replaces the declared one.
                if !pigments.is_empty() {
                    p.pigment_map = pigments;
                }
                let inv = mods.placement().inverse();
                p.pigment_map.iter_mut().for_each(|e| e.1.move_by(&inv));
                mods.apply(c, &mut p.place);
                PigmentSpec::Pattern(p)
            }
            plain => plain,
        });
    };
    let mut transparency = transparency;
    let map = match (&pattern, map) {
        (Pattern::Checker | Pattern::Hexagon | Pattern::Brick { .. }, None) if !list.is_empty() => {
            let mut m = default_map(&pattern);
            for (e, v) in m.iter_mut().zip(&list) {
                e.1 = DVec3::new(v[0], v[1], v[2]);
            }
            // The listed colours' filter and transmit (the default ones
            // left in the list are opaque).
            if list.iter().any(|v| v[3] != 0.0 || v[4] != 0.0) {
                transparency = (0..m.len())
                    .map(|k| list.get(k).map_or([0.0; 2], |v| [v[3], v[4]]))
                    .collect();
            }
            m
        }
        (_, Some(m)) => m,
        (p, None) => default_map(p),
    };
    let mut p = Pigment::new(pattern, map);
    p.transparency = transparency;
    // A pigment map's pigments move with the pigment's transforms.
    let inv = mods.placement().inverse();
    pigments.iter_mut().for_each(|e| e.1.move_by(&inv));
    p.pigment_map = pigments;
    mods.apply(c, &mut p.place);
    Ok(PigmentSpec::Pattern(Box::new(p)))
}

/// `sky_sphere { [declared] pigment { } ... transforms }`: the pigments,
/// each over the ones before it, read at a ray's direction.
pub(crate) fn sky_sphere(c: &mut Cursor) -> Result<Vec<Pigment>> {
    c.punct('{')?;
    let mut sky: Vec<Pigment> = Vec::new();
    if let Some(w) = c.word() {
        if let Some(Declared::Sky(d)) = c.lookup(&w).cloned() {
            c.next();
            c.used(&w);
            sky = d;
        }
    }
    while !c.eat_punct('}') {
        let pos = c.pos();
        match c.word().as_deref() {
            Some("pigment") => {
                c.next();
                c.punct('{')?;
                sky.push(as_pigment(pigment_items(c, '}')?));
            }
            Some(w) if is_transform(w) => {
                let inv = super::transform::transform(c)?.inverse();
                sky.iter_mut().for_each(|p| p.move_by(&inv));
            }
            Some("emission") => {
                c.next();
                c.warn(pos, "a sky sphere's `emission` is left out");
                c.colour_value()?;
            }
            _ => return c.expected("`pigment`, a transform or `}` in a sky sphere"),
        }
    }
    Ok(sky)
}

/// A pigment as a [`Pigment`]: a plain colour as a constant one.
pub(crate) fn as_pigment(p: PigmentSpec) -> Pigment {
    match p {
        PigmentSpec::Pattern(p) => *p,
        PigmentSpec::Plain(rgb, [f, t]) => Pigment::constant(rgb, f, t),
    }
}

/// `{ [v pigment items] ... }`: each entry a pigment's items (a declared
/// pigment, a colour or a pattern, and modifiers) up to its `]`.
fn pigment_map(c: &mut Cursor) -> Result<Vec<(f64, Pigment)>> {
    map_entries(c, "pigment", |c| Ok(as_pigment(pigment_items(c, ']')?)))
}

/// A map's `{ [v entry] ... }`, at most 256 entries, in increasing value.
fn map_entries<T>(
    c: &mut Cursor,
    what: &str,
    mut entry: impl FnMut(&mut Cursor) -> Result<T>,
) -> Result<Vec<(f64, T)>> {
    c.punct('{')?;
    let mut m = Vec::new();
    while !c.eat_punct('}') {
        let pos = c.pos();
        c.punct('[')?;
        let v = c.float()?;
        c.comma();
        m.push((v, entry(c)?));
        if m.len() > 256 {
            return c.err(pos, format!("a {what} map has at most 256 entries"));
        }
    }
    if m.is_empty() {
        return c.expected(&format!("`[` and a {what} map entry"));
    }
    m.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(m)
}

/// `{ [v colour] ... }`, the old `[v1 v2 colour1 colour2]` form, or a
/// declared map: `(value, rgbft)` entries.
pub(crate) fn colour_map(c: &mut Cursor) -> Result<Vec<(f64, [f64; 5])>> {
    c.punct('{')?;
    let mut m: Vec<(f64, [f64; 5])> = Vec::new();
    if let Some(w) = c.word() {
        if let Some(Declared::ColourMap(d)) = c.lookup(&w) {
            m = d.clone();
            c.next();
        }
    }
    while !c.eat_punct('}') {
        let pos = c.pos();
        c.punct('[')?;
        let v = c.float()?;
        c.comma();
        if matches!(c.peek(), Tok::Number(_)) {
            let v2 = c.float()?;
            c.comma();
            let a = rgbft(c)?;
            c.comma();
            let b = rgbft(c)?;
            m.push((v, a));
            m.push((v2, b));
        } else {
            m.push((v, rgbft(c)?));
        }
        c.punct(']')?;
        if m.len() > 256 {
            return c.err(pos, "a colour map has at most 256 entries");
        }
    }
    if m.is_empty() {
        return c.expected("`[` and a colour map entry");
    }
    // Entries in increasing value, as POV-Ray requires.
    m.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(m)
}

/// A colour with its filter and transmit, checked.
pub(crate) fn rgbft(c: &mut Cursor) -> Result<[f64; 5]> {
    let pos = c.pos();
    let v = c.colour_value()?;
    if !v.iter().all(|x| x.is_finite()) {
        return c.err(pos, format!("expected finite colour components, got {v:?}"));
    }
    Ok(v)
}

pub(crate) fn finish_body(c: &mut Cursor) -> Result<FinishSpec> {
    c.punct('{')?;
    let mut f = FinishSpec::default();
    if let Some(w) = c.word() {
        match c.lookup(&w).cloned() {
            Some(Declared::Finish(d)) => {
                f = d;
                c.next();
                c.used(&w);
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
            "reflection" if c.is_punct('{') => {
                let (max, variable) = reflection_block(c)?;
                f.reflection = Some(max.max(0.0));
                f.variable_reflection = Some(variable);
                continue;
            }
            "metallic" => {
                // `metallic` alone is metallic 1.
                let v = c.optional_float()?.unwrap_or(1.0);
                if v < 0.0 {
                    return c.err(pos, format!("`metallic` must be >= 0, got {v}"));
                }
                f.metallic = Some(v);
                continue;
            }
            "conserve_energy" => {
                // What a transparent surface mirrors, it does not let through.
                f.conserve_energy = Some(c.optional_bool()?);
                continue;
            }
            "irid" | "subsurface" => {
                c.warn(pos, format!("the finish item `{w}` is left out"));
                c.skip_block()?;
                continue;
            }
            _ => c.float()?,
        };
        // A negative ambient darkens (POV-Ray's water in balcony.pov).
        if v < 0.0 && w != "ambient" {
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
            "reflection" => {
                // A plain reflection is the same at every angle.
                f.reflection = Some(v.min(1.0));
                f.variable_reflection = Some(None);
            }
            "brilliance" => f.brilliance = Some(v),
            "crand" | "fresnel" => {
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
fn reflection_block(c: &mut Cursor) -> Result<(f64, Option<blobtree_trace::VariableReflection>)> {
    c.punct('{')?;
    let mut values = Vec::new();
    let mut v = blobtree_trace::VariableReflection::default();
    while !c.eat_punct('}') {
        let pos = c.pos();
        if let Some(w) = c.word() {
            if !is_colour_word(&w) && !matches!(c.lookup(&w), Some(Declared::Value(_))) {
                c.next();
                match w.as_str() {
                    "fresnel" => v.fresnel = c.optional_bool()?,
                    "falloff" => v.falloff = c.float()?,
                    // POV-Ray raises the reflected colour to 1 / exponent.
                    "exponent" => {
                        let e = c.float()?;
                        if !(e.is_finite() && e > 0.0) {
                            return c.err(pos, format!("a reflection exponent must be > 0, got {e}"));
                        }
                        v.exponent = 1.0 / e;
                    }
                    "metallic" => v.metallic = c.optional_float()?.unwrap_or(1.0),
                    _ => {
                        return c.err(
                            pos,
                            format!("expected a reflection item (a colour, fresnel, falloff, exponent, metallic) or `}}`, found `{w}`"),
                        )
                    }
                }
                continue;
            }
        }
        let col = colour(c)?;
        values.push((col.x + col.y + col.z) / 3.0);
        c.comma();
    }
    // One value is both ends; two are min and max.
    let (min, max) = match values[..] {
        [] => (0.0, 0.0),
        [m] => (m, m),
        [a, b, ..] => (a, b),
    };
    v.min = min.min(1.0);
    let constant = min == max && !v.fresnel && v.exponent == 1.0 && v.metallic == 0.0;
    Ok((max.min(1.0), (!constant).then_some(v)))
}

/// `{ [Name] [pigment {..}] [finish {..}] }`; the name when it is a
/// declared texture used as is.
pub(crate) fn texture_body(c: &mut Cursor) -> Result<(TexSpec, Option<String>)> {
    c.punct('{')?;
    texture_items(c, '}')
}

/// A texture's items up to `close` (`}`, or `]` in a texture map): a
/// declared texture, pigment, normal, finish and transforms, or a pattern
/// and its `texture_map`.
fn texture_items(c: &mut Cursor, close: char) -> Result<(TexSpec, Option<String>)> {
    let mut t = TexSpec::default();
    let mut name = None;
    if let Some(w) = c.word() {
        let mut found = match c.lookup(&w) {
            Some(Declared::Array(_)) => None,
            d => d.cloned(),
        };
        if let Some(Declared::Array(_)) = c.lookup(&w) {
            // An element of an array of textures.
            c.next();
            found = c.array_element(&w)?;
            match found {
                Some(Declared::Texture(..)) => c.unread(Tok::Ident(w.as_str().into())),
                _ => return c.err_here(format!("`{w}[..]` is not a texture")),
            }
        }
        match found {
            Some(Declared::Texture(d, n)) => {
                t = d;
                name = n;
                c.next();
                c.used(&w);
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
    // A texture pattern, its modifiers and its map.
    let mut pattern: Option<Pattern> = None;
    let mut mods = PatternMods::default();
    let mut entries: Vec<(f64, blobtree_trace::Material)> = Vec::new();
    let pattern_at = c.pos();
    while !c.eat_punct(close) {
        let pos = c.pos();
        if pattern.is_none() && t.is_empty() {
            pattern = pattern_head(c, &mut Vec::new())?;
            if pattern.is_some() {
                name = None;
                continue;
            }
        }
        if pattern.is_some() && mods.item(c, pattern.as_mut())? {
            continue;
        }
        match c.ident() {
            Some("texture_map") if pattern.is_some() => {
                c.next();
                entries = texture_map(c)?;
            }
            Some("texture") if pattern.as_ref().is_some_and(Pattern::is_discrete) => {
                // `checker texture { } texture { }`: the textures in the
                // pattern's order.
                c.next();
                let (e, _) = texture_body(c)?;
                entries.push((entries.len() as f64, e.material(&c.s.default)));
            }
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
                t.normal = super::normal::normal_body(c)?;
                name = None;
            }
            Some(w) if is_transform(w) => {
                // The texture's transform moves its patterns.
                let m = super::transform::transform(c)?;
                t.move_patterns(&m.inverse());
                name = None;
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
    if let Some(pattern) = pattern {
        if entries.is_empty() {
            return c.err(pattern_at, "a texture's pattern needs a `texture_map`");
        }
        // The entries move with the texture's transforms.
        let inv = mods.placement().inverse();
        entries.iter_mut().for_each(|e| e.1.move_patterns(&inv));
        let mut place = blobtree_trace::Placed::new(pattern);
        mods.apply(c, &mut place);
        t.texture_map = Some(Box::new(blobtree_trace::TextureMap { place, entries }));
    }
    Ok((t, name))
}

/// `{ [v texture items] ... }`: each entry's material, with the scene's
/// `#default` under it.
fn texture_map(c: &mut Cursor) -> Result<Vec<(f64, blobtree_trace::Material)>> {
    map_entries(c, "texture", |c| {
        let (t, _) = texture_items(c, ']')?;
        Ok(t.material(&c.s.default))
    })
}

/// `#default { texture {..} | pigment {..} | finish {..} }`.
pub(crate) fn default_directive(c: &mut Cursor) -> Result<()> {
    c.punct('{')?;
    while !c.eat_punct('}') {
        match c.word().as_deref() {
            Some("texture") => {
                c.next();
                let (t, _) = texture_body(c)?;
                if t.pigment.is_some() {
                    c.s.default.pigment = t.pigment;
                }
                if t.normal.is_some() {
                    c.s.default.normal = t.normal;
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
                c.s.default.normal = super::normal::normal_body(c)?;
            }
            _ => return c.expected("`texture`, `pigment`, `finish` or `}` in `#default`"),
        }
    }
    Ok(())
}

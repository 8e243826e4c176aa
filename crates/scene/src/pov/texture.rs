//! Colours, pigments, finishes, textures and `#default`.

use super::cursor::{Cursor, Result};
use super::expr::is_colour_word;
use super::lexer::Tok;
use super::transform::is_transform;
use super::values::{Declared, FinishSpec, PigmentSpec, TexSpec, Val};
use blobtree_field::noise::Generator;
use blobtree_trace::{Pattern, PatternWarp, Pigment, TurbulenceWarp, Wave};
use glam::{DAffine3, DVec3};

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

/// Patterns outside the subset: the pigment becomes its colour map's mean,
/// with a warning (they change only how the surface looks).
fn is_other_pattern(w: &str) -> bool {
    matches!(
        w,
        "crackle"
            | "mandel"
            | "julia"
            | "cells"
            | "facets"
            | "tiling"
            | "pavement"
            | "square"
            | "triangular"
            | "cubic"
            | "magnet"
            | "average"
            | "slope"
            | "aoi"
            | "function"
            | "pigment_pattern"
            | "object"
    )
}

/// POV-Ray's default colour maps of the patterns read here.
fn default_map(pattern: &Pattern) -> Vec<(f64, DVec3)> {
    let rgb = |r, g, b| DVec3::new(r, g, b);
    match pattern {
        Pattern::Checker => vec![(0.0, rgb(0.0, 0.0, 1.0)), (1.0, rgb(0.0, 1.0, 0.0))],
        Pattern::Hexagon => vec![
            (0.0, rgb(0.0, 0.0, 1.0)),
            (1.0, rgb(0.0, 1.0, 0.0)),
            (2.0, rgb(1.0, 0.0, 0.0)),
        ],
        Pattern::Brick { .. } => vec![(0.0, rgb(0.5, 0.5, 0.5)), (1.0, rgb(0.6, 0.15, 0.15))],
        Pattern::Marble => vec![
            (0.0, rgb(0.9, 0.8, 0.8)),
            (0.9, rgb(0.9, 0.08, 0.08)),
            (0.9, rgb(0.0, 0.0, 0.0)),
        ],
        Pattern::Wood => vec![
            (0.6, rgb(0.666, 0.312, 0.2)),
            (0.6, rgb(0.4, 0.1333, 0.066)),
        ],
        Pattern::Agate { .. } => vec![
            (0.0, rgb(1.0, 1.0, 1.0)),
            (0.5, rgb(0.95, 0.75, 0.5)),
            (0.5, rgb(0.9, 0.7, 0.5)),
            (0.6, rgb(0.9, 0.7, 0.4)),
            (0.6, rgb(1.0, 0.7, 0.4)),
            (1.0, rgb(0.6, 0.3, 0.0)),
        ],
        Pattern::Noise => vec![
            (0.4, rgb(1.0, 1.0, 1.0)),
            (0.4, rgb(0.0, 1.0, 0.0)),
            (0.6, rgb(0.0, 1.0, 0.0)),
            (0.6, rgb(0.0, 0.0, 1.0)),
            (0.8, rgb(0.0, 0.0, 1.0)),
            (0.8, rgb(1.0, 0.0, 0.0)),
        ],
        Pattern::Radial => vec![
            (0.0, rgb(0.0, 1.0, 1.0)),
            (0.333, rgb(1.0, 1.0, 0.0)),
            (0.666, rgb(1.0, 0.0, 1.0)),
            (1.0, rgb(0.0, 1.0, 1.0)),
        ],
        _ => vec![(0.0, DVec3::ZERO), (1.0, DVec3::ONE)],
    }
}

/// The patterns read here, for messages.
const PATTERNS: &str = "agate, boxed, bozo, brick, bumps, checker, cylindrical, dents, function, \
gradient, granite, hexagon, leopard, marble, onion, planar, quilted, radial, ripples, spherical, \
spiral1, spiral2, spotted, waves, wood, wrinkles";

/// A pattern's name and arguments, for the patterns read here.
pub(crate) fn pattern_head(c: &mut Cursor, list: &mut Vec<DVec3>) -> Result<Option<Pattern>> {
    let pos = c.pos();
    let Some(w) = c.word() else {
        return Ok(None);
    };
    let pattern = match w.as_str() {
        "checker" | "hexagon" | "brick" => {
            c.next();
            // Up to three colours follow (two for checker and brick).
            let most = if w == "hexagon" { 3 } else { 2 };
            while list.len() < most && starts_colour(c) {
                list.push(colour(c)?);
                c.comma();
            }
            match w.as_str() {
                "checker" => Pattern::Checker,
                "hexagon" => Pattern::Hexagon,
                _ => Pattern::Brick {
                    size: DVec3::new(8.0, 3.0, 4.5),
                    mortar: 0.5,
                },
            }
        }
        "gradient" => {
            c.next();
            let d = c.vector()?;
            if d.length() == 0.0 {
                return c.err(pos, "a gradient needs a non-zero direction");
            }
            Pattern::Gradient {
                direction: d.normalize(),
            }
        }
        "function" => {
            // A function pattern: the body in x, y and z, as an
            // isosurface's (declared functions and functions.inc's).
            c.next();
            let open = c.pos();
            c.punct('{')?;
            let toks = super::isosurface::block(c, open)?;
            let (f, _) = super::isosurface::body_function(c, &toks, open, false)?;
            Pattern::Function(f)
        }
        "spiral1" | "spiral2" => {
            c.next();
            let arms = c.float()?;
            if w == "spiral1" {
                Pattern::Spiral1 { arms }
            } else {
                Pattern::Spiral2 { arms }
            }
        }
        "agate" => {
            c.next();
            Pattern::Agate { turbulence: 1.0 }
        }
        "quilted" => {
            c.next();
            Pattern::Quilted {
                control0: 1.0,
                control1: 1.0,
            }
        }
        _ => {
            let p = match w.as_str() {
                "bozo" | "spotted" | "bumps" => Pattern::Noise,
                "onion" => Pattern::Onion,
                "wood" => Pattern::Wood,
                "marble" => Pattern::Marble,
                "leopard" => Pattern::Leopard,
                "dents" => Pattern::Dents,
                "granite" => Pattern::Granite,
                "wrinkles" => Pattern::Wrinkles,
                "ripples" => Pattern::Ripples,
                "waves" => Pattern::Waves,
                "radial" => Pattern::Radial,
                "cylindrical" => Pattern::Cylindrical,
                "spherical" => Pattern::Spherical,
                "boxed" => Pattern::Boxed,
                "planar" => Pattern::Planar,
                _ => return Ok(None),
            };
            c.next();
            p
        }
    };
    Ok(Some(pattern))
}

/// A pattern's modifiers as POV-Ray lists them: transforms, warps and
/// turbulence, frequency, phase and wave, noise generator, and the
/// pattern's own parameters. `item` reads one if the next word is one.
#[derive(Default)]
pub(crate) struct PatternMods {
    /// Transforms since the last warp (forward).
    place: Option<DAffine3>,
    /// Each warp with the transforms listed before it.
    warps: Vec<(DAffine3, TurbulenceWarp)>,
    turbulence: Option<TurbulenceWarp>,
    frequency: Option<f64>,
    phase: Option<f64>,
    wave: Option<Wave>,
    generator: Option<Generator>,
}

impl PatternMods {
    /// Reads the modifier at the cursor if there is one.
    pub(crate) fn item(&mut self, c: &mut Cursor, pattern: Option<&mut Pattern>) -> Result<bool> {
        let ipos = c.pos();
        let Some(w) = c.word() else {
            return Ok(false);
        };
        match w.as_str() {
            _ if is_transform(&w) => {
                self.place = Some(super::transform::transform(c)? * self.place.unwrap_or_default())
            }
            "frequency" => {
                c.next();
                self.frequency = Some(c.float()?);
            }
            "phase" => {
                c.next();
                // POV-Ray keeps it in single precision.
                self.phase = Some(c.float()? as f32 as f64);
            }
            "ramp_wave" | "triangle_wave" | "sine_wave" | "scallop_wave" | "cubic_wave" => {
                c.next();
                self.wave = Some(match w.as_str() {
                    "ramp_wave" => Wave::Ramp,
                    "triangle_wave" => Wave::Triangle,
                    "sine_wave" => Wave::Sine,
                    "scallop_wave" => Wave::Scallop,
                    _ => Wave::Cubic,
                });
            }
            "poly_wave" => {
                c.next();
                let e = if matches!(c.peek(), Tok::Number(_) | Tok::Punct('(')) {
                    c.float()?
                } else {
                    1.0
                };
                self.wave = Some(Wave::Poly(e));
            }
            "noise_generator" => {
                c.next();
                self.generator = Some(super::camera::noise_generator(c)?);
            }
            "turbulence" | "octaves" | "omega" | "lambda" => {
                c.next();
                let t = self.turbulence.get_or_insert_with(TurbulenceWarp::default);
                turbulence_item(c, &w, t)?;
            }
            "warp" => {
                c.next();
                let open = c.pos();
                c.punct('{')?;
                if c.eat_ident("turbulence") {
                    let mut t = TurbulenceWarp::default();
                    turbulence_item(c, "turbulence", &mut t)?;
                    while let Some(k) = c.word() {
                        if !matches!(k.as_str(), "octaves" | "omega" | "lambda") {
                            break;
                        }
                        c.next();
                        turbulence_item(c, &k, &mut t)?;
                    }
                    if !c.eat_punct('}') {
                        return c.expected("`octaves`, `omega`, `lambda` or `}`");
                    }
                    let before = self.place.take().unwrap_or_default();
                    self.warps.push((before, t));
                } else {
                    c.warn(
                        ipos,
                        "this `warp` is left out: the pattern is not disturbed",
                    );
                    c.skip_to_close(open)?;
                }
            }
            "agate_turb" => {
                c.next();
                let v = c.float()?;
                if let Some(Pattern::Agate { turbulence }) = pattern {
                    // POV-Ray keeps it in single precision.
                    *turbulence = v as f32 as f64;
                }
            }
            "control0" | "control1" => {
                c.next();
                let v = c.float()?;
                if let Some(Pattern::Quilted { control0, control1 }) = pattern {
                    // POV-Ray keeps them in single precision.
                    let v = v as f32 as f64;
                    if w == "control0" {
                        *control0 = v;
                    } else {
                        *control1 = v;
                    }
                }
            }
            "brick_size" | "mortar" => {
                c.next();
                let (v, pos) = (c.vector()?, ipos);
                if let Some(Pattern::Brick { size, mortar }) = pattern {
                    if w == "mortar" {
                        *mortar = v.x;
                    } else if v.min_element() <= 0.0 {
                        return c.err(pos, format!("a brick_size must be positive, got {v}"));
                    } else {
                        *size = v;
                    }
                }
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// The modifiers applied to a pigment.
    pub(crate) fn apply(self, c: &Cursor, p: &mut Pigment) {
        // POV-Ray applies its list last to first: the transforms after the
        // last warp first (before what the pigment had), then each warp
        // and the transforms listed before it.
        let place = self.place.unwrap_or_default();
        let mut warps: Vec<PatternWarp> = Vec::new();
        for (before, t) in self.warps.into_iter().rev() {
            warps.push(PatternWarp::Turbulence(t));
            if before != DAffine3::IDENTITY {
                warps.push(PatternWarp::Transform(before.inverse()));
            }
        }
        if !warps.is_empty() {
            // The pigment's own transform now comes after these warps.
            if p.to_pattern != DAffine3::IDENTITY {
                warps.push(PatternWarp::Transform(p.to_pattern));
            }
            warps.append(&mut p.warps);
            p.warps = warps;
            p.to_pattern = place.inverse();
        } else {
            p.to_pattern *= place.inverse();
        }
        if let Some(t) = self.turbulence {
            p.turbulence = Some(t);
        }
        if let Some(f) = self.frequency {
            p.frequency = f;
        }
        if let Some(f) = self.phase {
            p.phase = f;
        }
        if let Some(w) = self.wave {
            p.wave = w;
        }
        p.generator = self.generator.unwrap_or(c.s.noise_generator);
    }
}

/// One of `turbulence`, `octaves`, `omega` and `lambda`, as POV-Ray reads
/// them: octaves within 1 to 10, omega and lambda in single precision.
fn turbulence_item(c: &mut Cursor, w: &str, t: &mut TurbulenceWarp) -> Result<()> {
    match w {
        "turbulence" => t.amount = c.vector()?,
        "octaves" => t.sum.octaves = c.float()?.clamp(1.0, 10.0) as u32,
        "omega" => t.sum.omega = c.float()? as f32 as f64,
        _ => t.sum.lambda = c.float()? as f32 as f64,
    }
    Ok(())
}

pub(crate) fn pigment_body(c: &mut Cursor) -> Result<PigmentSpec> {
    c.punct('{')?;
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
    // The pattern and its map, if any.
    let mut pattern: Option<Pattern> = None;
    let mut other: Option<String> = None;
    let mut list: Vec<DVec3> = Vec::new();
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
                    "slope" => {
                        c.vector()?;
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
                        format!("the pigment `{w}` is not in the supported POV-Ray subset (a colour or one of the patterns {PATTERNS})"),
                    ),
                    None => c.expected("a colour or a pattern"),
                };
            }
            base = Some(PigmentSpec::Plain(colour(c)?));
        }
    }
    let mut map: Option<Vec<(f64, DVec3)>> = None;
    let mut mods = PatternMods::default();
    let mut target = match (&pattern, &mut base) {
        (Some(_), _) => pattern.as_mut(),
        (None, Some(PigmentSpec::Pattern(p))) => Some(&mut p.pattern),
        _ => None,
    };
    while !c.eat_punct('}') {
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
            "quick_color" | "quick_colour" => {
                c.next();
                colour(c)?;
            }
            "pigment_map" | "colour_map_name" => {
                c.next();
                c.warn(ipos, format!("`{w}` is left out"));
                c.skip_block()?;
            }
            _ => return c.expected("a pigment item or `}`"),
        }
    }
    if let Some(w) = other {
        let m = map.unwrap_or_else(|| {
            if list.is_empty() {
                vec![(0.0, DVec3::splat(0.5))]
            } else {
                list.iter().map(|&col| (0.0, col)).collect()
            }
        });
        let mean = m.iter().map(|e| e.1).sum::<DVec3>() / m.len().max(1) as f64;
        c.warn(
            pos,
            format!("the pattern `{w}` is left out: the pigment is its colour map's mean"),
        );
        return Ok(PigmentSpec::Plain(mean));
    }
    let Some(pattern) = pattern else {
        // A plain or declared pigment; a pattern one takes the modifiers.
        return Ok(match base.expect("read above") {
            PigmentSpec::Pattern(mut p) => {
                if let Some(m) = map {
                    p.map = m;
                }
                mods.apply(c, &mut p);
                PigmentSpec::Pattern(p)
            }
            plain => plain,
        });
    };
    let map = match (&pattern, map) {
        (Pattern::Checker | Pattern::Hexagon | Pattern::Brick { .. }, None) if !list.is_empty() => {
            let mut m = default_map(&pattern);
            for (e, col) in m.iter_mut().zip(&list) {
                e.1 = *col;
            }
            m
        }
        (_, Some(m)) => m,
        (p, None) => default_map(p),
    };
    let mut p = Pigment::new(pattern, map);
    mods.apply(c, &mut p);
    Ok(PigmentSpec::Pattern(Box::new(p)))
}

/// `{ [v colour] ... }`, the old `[v1 v2 colour1 colour2]` form, or a
/// declared map.
pub(crate) fn colour_map(c: &mut Cursor) -> Result<Vec<(f64, DVec3)>> {
    c.punct('{')?;
    let mut m: Vec<(f64, DVec3)> = Vec::new();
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
            let a = colour(c)?;
            c.comma();
            let b = colour(c)?;
            m.push((v, a));
            m.push((v2, b));
        } else {
            m.push((v, colour(c)?));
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
            "reflection" if c.is_punct('{') => reflection_block(c)?,
            "metallic" => {
                c.optional_float()?;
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

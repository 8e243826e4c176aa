//! Patterns as POV-Ray's pigments and normals name them: the pattern and
//! its arguments, then the modifiers POV-Ray lists after it (transforms,
//! warps and turbulence, frequency, phase and wave, noise generator).

use super::cursor::{Cursor, Result};
use super::lexer::{Pos, Tok};
use super::texture::starts_colour;
use super::transform::is_transform;
use super::values::{Declared, FunctionSource};
use blobtree_field::noise::Generator;
use blobtree_trace::{Channel, Pattern, PatternWarp, Pigment, Placed, TurbulenceWarp, Wave};
use glam::{DAffine3, DVec3};

/// Patterns outside the subset: the pigment becomes its colour map's mean,
/// with a warning (they change only how the surface looks).
pub(crate) fn is_other_pattern(w: &str) -> bool {
    matches!(
        w,
        "mandel"
            | "julia"
            | "facets"
            | "tiling"
            | "pavement"
            | "square"
            | "triangular"
            | "cubic"
            | "magnet"
            | "average"
            | "aoi"
            | "function"
            | "object"
    )
}

/// A function pattern whose body is a pattern or pigment function read at
/// the point, `F(x, y, z)` or `F(x, y, z).gray` (any channel): that
/// pattern or pigment itself.
fn pigment_function(c: &Cursor, toks: &[(Tok, Pos)]) -> Option<Pattern> {
    let t: Vec<&Tok> = toks.iter().map(|(t, _)| t).collect();
    let word = |k: usize| match t.get(k) {
        Some(Tok::Ident(w)) => Some(&**w),
        _ => None,
    };
    let punct = |k: usize, ch: char| matches!(t.get(k), Some(Tok::Punct(p)) if *p == ch);
    let call = punct(1, '(')
        && word(2) == Some("x")
        && punct(3, ',')
        && word(4) == Some("y")
        && punct(5, ',')
        && word(6) == Some("z")
        && punct(7, ')');
    if !call {
        return None;
    }
    let Some(Declared::Function(f)) = c.lookup(word(0)?) else {
        return None;
    };
    let channel = match (t.len(), word(9)) {
        (8, _) => None,
        (10, Some(w)) if punct(8, '.') => Some(match w {
            "red" | "x" => Channel::Red,
            "green" | "y" => Channel::Green,
            "blue" | "z" => Channel::Blue,
            "filter" => Channel::Filter,
            "transmit" => Channel::Transmit,
            "gray" | "grey" => Channel::Gray,
            _ => return None,
        }),
        _ => return None,
    };
    match (f.source.as_ref()?, channel) {
        (FunctionSource::Pigment(g), Some(channel)) => Some(Pattern::Pigment {
            pigment: Box::new(g.clone()),
            channel,
        }),
        (FunctionSource::Pattern(place), None) => {
            let mut g = Pigment::new(
                place.pattern.clone(),
                vec![(0.0, DVec3::ZERO), (1.0, DVec3::ONE)],
            );
            g.place = place.clone();
            Some(Pattern::Pigment {
                pigment: Box::new(g),
                channel: Channel::Red,
            })
        }
        _ => None,
    }
}

/// `repeat <w> [offset <o>] [flip <f>] }` after `repeat`: `w` names the
/// axis (one component not zero) and the slab's width.
fn repeat_warp(c: &mut Cursor, pos: Pos) -> Result<PatternWarp> {
    let w = c.vector()?;
    let axes: Vec<usize> = (0..3).filter(|&k| w[k] != 0.0).collect();
    let [axis] = axes[..] else {
        return c.err(
            pos,
            format!("a repeat warp's vector has one component that is not zero, got {w}"),
        );
    };
    let (mut offset, mut flip) = (DVec3::ZERO, DVec3::ONE);
    loop {
        if c.eat_ident("offset") {
            offset = c.vector()?;
        } else if c.eat_ident("flip") {
            let f = c.vector()?;
            flip = DVec3::select(f.cmpne(DVec3::ZERO), DVec3::NEG_ONE, DVec3::ONE);
        } else if c.eat_punct('}') {
            break;
        } else {
            return c.expected("`offset`, `flip` or `}` in a repeat warp");
        }
    }
    Ok(PatternWarp::Repeat {
        axis,
        width: w[axis].abs(),
        offset,
        flip,
    })
}

/// `planar [<n>, d] }` after `planar` (POV-Ray's default: z, 0).
fn planar_warp(c: &mut Cursor, pos: Pos) -> Result<PatternWarp> {
    let (mut normal, mut distance) = (DVec3::Z, 0.0);
    if !c.eat_punct('}') {
        normal = c.vector()?;
        c.comma();
        distance = c.float()?;
        c.punct('}')?;
    }
    if normal.length() == 0.0 {
        return c.err(pos, "a planar warp needs a normal that is not zero");
    }
    let len = normal.length();
    Ok(PatternWarp::Planar {
        normal: normal / len,
        distance: distance / len,
    })
}

/// `slope { <direction> [, lo, hi] [altitude <a> [, lo, hi]] }` (or the
/// old `slope <direction>`) after `slope`. The two vectors' lengths weigh
/// the slope against the height, as in POV-Ray.
fn slope(c: &mut Cursor) -> Result<Pattern> {
    let braced = c.eat_punct('{');
    let pos = c.pos();
    if braced && c.eat_ident("point_at") {
        return c.err(pos, "the `point_at` slope is not in the supported subset");
    }
    let d = c.vector()?;
    let range = |c: &mut Cursor| -> Result<(f64, f64)> {
        if !c.eat_punct(',') {
            return Ok((0.0, 0.0));
        }
        let lo = c.float()?;
        c.punct(',')?;
        Ok((lo, c.float()?))
    };
    let (mut slope_range, mut altitude, mut altitude_range) = ((0.0, 0.0), DVec3::ZERO, (0.0, 0.0));
    if braced {
        slope_range = range(c)?;
        if c.eat_ident("altitude") {
            altitude = c.vector()?;
            altitude_range = range(c)?;
        }
        c.punct('}')?;
    }
    let (ls, la) = (d.length(), altitude.length());
    if ls == 0.0 && la == 0.0 {
        return c.err(
            pos,
            "a slope needs a direction or an altitude that is not zero",
        );
    }
    Ok(Pattern::Slope {
        direction: d.normalize_or_zero(),
        slope_range,
        altitude: altitude.normalize_or_zero(),
        altitude_range,
        weight: ls / (ls + la),
    })
}

/// POV-Ray's default colour maps of the patterns read here.
pub(crate) fn default_map(pattern: &Pattern) -> Vec<(f64, DVec3)> {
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
pub(crate) const PATTERNS: &str =
    "agate, boxed, bozo, brick, bumps, cells, checker, crackle, cylindrical, dents, function, \
gradient, granite, hexagon, leopard, marble, onion, planar, quilted, radial, ripples, spherical, \
spiral1, spiral2, spotted, waves, wood, wrinkles";

/// A pattern's name and arguments, for the patterns read here.
/// `list` takes the colours (rgbft) written after checker, hexagon and
/// brick.
pub(crate) fn pattern_head(c: &mut Cursor, list: &mut Vec<[f64; 5]>) -> Result<Option<Pattern>> {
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
                list.push(super::texture::rgbft(c)?);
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
            if let Some(p) = pigment_function(c, &toks) {
                return Ok(Some(p));
            }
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
        "slope" => {
            c.next();
            slope(c)?
        }
        "pigment_pattern" => {
            c.next();
            let g = super::texture::as_pigment(super::texture::pigment_body(c)?);
            Pattern::Pigment {
                pigment: Box::new(g),
                channel: Channel::Gray,
            }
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
                "crackle" => Pattern::Crackle(blobtree_trace::Crackle::default()),
                "cells" => Pattern::Cells,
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
    warps: Vec<(DAffine3, PatternWarp)>,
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
                    self.warps.push((before, PatternWarp::Turbulence(t)));
                } else if let Some(w) = ["repeat", "planar"].into_iter().find(|w| c.eat_ident(w)) {
                    let warp = if w == "repeat" {
                        repeat_warp(c, ipos)?
                    } else {
                        planar_warp(c, ipos)?
                    };
                    let before = self.place.take().unwrap_or_default();
                    self.warps.push((before, warp));
                } else {
                    c.warn(
                        ipos,
                        "this `warp` is left out: the pattern is not disturbed",
                    );
                    // The kind's word, held by the look above, goes first.
                    if !c.eat_punct('}') {
                        c.next();
                        c.skip_to_close(open)?;
                    }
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
            "form" | "metric" | "offset" | "solid"
                if matches!(pattern, Some(Pattern::Crackle(_))) =>
            {
                c.next();
                let Some(Pattern::Crackle(k)) = pattern else {
                    unreachable!("matched above");
                };
                match w.as_str() {
                    "form" => k.form = c.vector()?,
                    "metric" => {
                        let m = c.float()?;
                        if m <= 0.0 {
                            return c
                                .err(ipos, format!("a crackle metric must be positive, got {m}"));
                        }
                        k.metric = m;
                    }
                    "offset" => k.offset = c.float()?,
                    _ => k.solid = true,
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

    /// The transforms listed (forward, composed; warps left out).
    pub(crate) fn placement(&self) -> DAffine3 {
        self.warps
            .iter()
            .rev()
            .fold(self.place.unwrap_or_default(), |m, (before, _)| m * *before)
    }

    /// The modifiers applied to a pattern's place.
    pub(crate) fn apply(self, c: &Cursor, p: &mut Placed) {
        // POV-Ray applies its list last to first: the transforms after the
        // last warp first (before what the pigment had), then each warp
        // and the transforms listed before it.
        let place = self.place.unwrap_or_default();
        let mut warps: Vec<PatternWarp> = Vec::new();
        for (before, t) in self.warps.into_iter().rev() {
            warps.push(t);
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
pub(crate) fn turbulence_item(c: &mut Cursor, w: &str, t: &mut TurbulenceWarp) -> Result<()> {
    match w {
        "turbulence" => t.amount = c.vector()?,
        "octaves" => t.sum.octaves = c.float()?.clamp(1.0, 10.0) as u32,
        "omega" => t.sum.omega = c.float()? as f32 as f64,
        _ => t.sum.lambda = c.float()? as f32 as f64,
    }
    Ok(())
}

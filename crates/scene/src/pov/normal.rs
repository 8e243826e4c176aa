//! `normal { }`: a pattern that tilts the shading normal (see
//! [`blobtree_trace::Normal`]), with its amount, `bump_size`, `accuracy`
//! and `slope_map`.

use super::cursor::{Cursor, Result};
use super::lexer::Tok;
use super::pattern::{is_other_pattern, pattern_head, PatternMods};
use super::values::Declared;
use blobtree_trace::{BumpRule, Normal, Pattern, Placed};

/// A normal's body after `normal`: `None` where its pattern is left out
/// (with a warning: the surface is then shaded smooth).
pub(crate) fn normal_body(c: &mut Cursor) -> Result<Option<Box<Normal>>> {
    c.punct('{')?;
    let open = c.pos();
    let mut n: Option<Box<Normal>> = None;
    if let Some(w) = c.word() {
        match c.lookup(&w).cloned() {
            Some(Declared::Normal(d)) => {
                c.next();
                c.used(&w);
                n = d;
            }
            Some(d @ Declared::Unsupported { .. }) => {
                return c.err(open, super::objects::unsupported_use(c, &w, &d))
            }
            _ => {}
        }
    }
    let mut left_out: Option<String> = None;
    if n.is_none() {
        let word = c.word();
        let mut list = Vec::new();
        match pattern_head(c, &mut list)? {
            Some(Pattern::Checker | Pattern::Hexagon | Pattern::Brick { .. }) => {
                left_out = word;
            }
            Some(p) => {
                let rule = if word.as_deref().is_some_and(Normal::has_own_rule) {
                    BumpRule::Own
                } else {
                    BumpRule::Slope
                };
                let mut normal = Normal::new(Placed::new(p), rule);
                // The amount may follow the pattern, after a comma.
                c.comma();
                if let Some(a) = c.optional_float()? {
                    normal.amount = a;
                }
                n = Some(Box::new(normal));
            }
            None => match c.word() {
                Some(w) if is_other_pattern(&w) || is_normal_only(&w) => {
                    c.next();
                    left_out = Some(w);
                }
                Some(w) if c.is_punct('}') || w == "bump_size" => {}
                _ => {}
            },
        }
    }
    if let Some(w) = left_out {
        c.warn(
            open,
            format!("the normal pattern `{w}` is left out: the surface is shaded smooth"),
        );
        c.skip_to_close(open)?;
        return Ok(None);
    }
    let mut mods = PatternMods::default();
    while !c.eat_punct('}') {
        let pos = c.pos();
        let target = n.as_deref_mut().map(|n| &mut n.place.pattern);
        if mods.item(c, target)? {
            continue;
        }
        let Some(w) = c.word() else {
            return c.expected("a normal item or `}`");
        };
        c.next();
        match w.as_str() {
            "bump_size" => {
                let a = c.float()?;
                if let Some(n) = &mut n {
                    n.amount = a;
                }
            }
            "accuracy" => {
                let a = c.float()?;
                if a.is_nan() || a <= 0.0 {
                    return c.err(pos, format!("a normal's accuracy must be > 0, got {a}"));
                }
                if let Some(n) = &mut n {
                    // POV-Ray keeps it in single precision.
                    n.accuracy = a as f32 as f64;
                }
            }
            "slope_map" => {
                let m = slope_map(c)?;
                if let Some(n) = &mut n {
                    n.slope_map = m;
                }
            }
            "normal_map" | "bump_map" => {
                c.warn(
                    pos,
                    format!("`{w}` is left out: the surface is shaded smooth"),
                );
                c.skip_block()?;
                return c.skip_to_close(open).map(|_| None);
            }
            _ => return c.expected("a normal item or `}`"),
        }
    }
    if let Some(n) = &mut n {
        mods.apply(c, &mut n.place);
    }
    Ok(n)
}

/// Patterns POV-Ray has for normals only.
fn is_normal_only(w: &str) -> bool {
    matches!(w, "facets" | "bump_map" | "average")
}

/// `slope_map { [value, <height, slope>] ... }`.
fn slope_map(c: &mut Cursor) -> Result<Vec<(f64, f64, f64)>> {
    c.punct('{')?;
    let mut m = Vec::new();
    while !c.eat_punct('}') {
        let pos = c.pos();
        c.punct('[')?;
        // `[0 <h, s>]`: a number right before the vector is the value
        // alone (the `<` opens the vector, it does not compare).
        let v = match (c.peek().clone(), c.raw_after(0)) {
            (Tok::Number(v), Some(Tok::Punct('<'))) => {
                c.next();
                v
            }
            _ => c.float()?,
        };
        c.comma();
        let hs = c.vector_n(2)?;
        c.punct(']')?;
        if m.len() >= 256 {
            return c.err(pos, "a slope map has at most 256 entries");
        }
        m.push((v, hs[0], hs[1]));
    }
    if m.is_empty() {
        return c.expected("`[` and a slope map entry");
    }
    m.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(m)
}

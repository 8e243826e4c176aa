//! `isosurface { function { ... } contained_by { box | sphere } threshold
//! accuracy max_gradient open }` as a function leaf.
//!
//! The body's tokens are written out in the function leaves' language
//! (POV-Ray's `=` becomes `==`; declared floats become their numbers;
//! declared functions and functions.inc's `f_*` become sub-functions),
//! and each piece of that text remembers the token it came from, so an
//! error the leaf finds points back into the .pov file.
//!
//! POV-Ray needs `max_gradient` to find hits and leaves holes where the
//! function is steeper; blobtree's tracer needs no such figure. It is read,
//! and where the function's gradient, sampled over the container, exceeds
//! it, a warning says that POV-Ray's picture may have holes there.

use super::cursor::{Cursor, Result};
use super::lexer::{Pos, Tok};
use super::state::{modifier, Mods};
use super::values::{Declared, FunctionDef, Val};
use blobtree_field::{Aabb, Function, FunctionPart, Node, Shape, ShapeLeaf, BUILTINS};
use glam::DVec3;
use std::rc::Rc;

/// functions.inc's functions written out, after the formulas in POV-Ray's
/// documentation and its internal functions (x, y, z first, then the
/// parameters P0, P1, ...). The algebraic surfaces scale their polynomial
/// by P0 and clamp it to [-10, 10], as POV-Ray does.
const INCLUDED: [(&str, &str); 16] = [
    // POV-Ray's noise, by its default generator (2) or a chosen one (3,
    // Perlin's improved noise, reads as 2).
    ("f_noise3d", "f_noise3d(x, y, z) = noise3d(x, y, z)"),
    (
        "f_noise_generator",
        "f_noise_generator(x, y, z, P0) = if(P0 == 1, noise3d(x, y, z, 1), noise3d(x, y, z))",
    ),
    (
        "f_sphere",
        "f_sphere(x, y, z, P0) = sqrt(x*x + y*y + z*z) - P0",
    ),
    (
        "f_torus",
        "f_torus(x, y, z, P0, P1) = sqrt((sqrt(x*x + z*z) - P0)^2 + y*y) - P1",
    ),
    ("f_r", "f_r(x, y, z) = sqrt(x*x + y*y + z*z)"),
    ("f_th", "f_th(x, y, z) = atan2(x, z)"),
    (
        "f_rounded_box",
        "f_rounded_box(x, y, z, P0, P1, P2, P3) = sqrt(max(abs(x) - (P1 - P0), 0)^2 + max(abs(y) - (P2 - P0), 0)^2 + max(abs(z) - (P3 - P0), 0)^2) - P0 - 0.000001",
    ),
    (
        "f_superellipsoid",
        "f_superellipsoid(x, y, z, P0, P1) = 1 - ((abs(x)^(2 / P0) + abs(y)^(2 / P0))^(P0 / P1) + abs(z)^(2 / P1))^(P1 * 0.5)",
    ),
    (
        "f_torus2",
        "f_torus2(x, y, z, P0, P1, P2) = min(10, max(-P0 * ((x*x + y*y + z*z)^2 - 2 * (P1*P1 + P2*P2) * x*x + 2 * (P1*P1 - P2*P2) * y*y - 2 * (P1*P1 + P2*P2) * z*z + (P1*P1 - P2*P2)^2), -10))",
    ),
    (
        "f_torus_gumdrop",
        "f_torus_gumdrop(x, y, z, P0) = min(10, max(-P0 * (4 * (x^4 + (y*y + z*z)^2) + 17 * x*x * (y*y + z*z) - 20 * (x*x + y*y + z*z) + 17), -10))",
    ),
    (
        "f_umbrella",
        "f_umbrella(x, y, z, P0) = min(10, max(-P0 * (x*x - y*z*z), -10))",
    ),
    (
        "f_witch_of_agnesi",
        "f_witch_of_agnesi(x, y, z, P0, P1) = min(10, max(-P0 * (P1 * (y - 1) + (x*x + z*z) * y), -10))",
    ),
    (
        "f_steiners_roman",
        "f_steiners_roman(x, y, z, P0) = min(10, max(-P0 * (x*x*y*y + x*x*z*z + y*y*z*z + x*y*z), -10))",
    ),
    (
        "f_strophoid",
        "f_strophoid(x, y, z, P0, P1, P2, P3) = min(10, max(-P0 * ((P2 - x) * (y*y + z*z) - P3*P3 * P1 * x*x - P3*P3 * x*x*x), -10))",
    ),
    (
        "f_spikes",
        "f_spikes(x, y, z, P0, P1, P2, P3, P4) = P2 * (exp(-(x*x*P0 + y*y*P0 + z*z) * P1) + exp(-(x*x*P0 + y*y + z*z*P0) * P1) + exp(-(x*x + y*y*P0 + z*z*P0) * P1) - exp(-(x*x + y*y + z*z) * P3) * P4)",
    ),
    (
        "f_spikes_2d",
        "f_spikes_2d(x, y, z, P0, P1, P2, P3) = y - P0 * cos(P1 * x) * cos(P2 * z) * exp(-P3 * (x*x + z*z))",
    ),
];

/// Text in the leaves' language, with the .pov position of each piece.
#[derive(Default)]
struct Text {
    s: String,
    marks: Vec<(usize, Pos)>,
}

impl Text {
    fn push(&mut self, piece: &str, pos: Pos) {
        if !self.s.is_empty() {
            self.s.push(' ');
        }
        self.marks.push((self.s.len(), pos));
        self.s.push_str(piece);
    }

    /// The .pov position of byte `at`.
    fn pos(&self, at: usize) -> Option<Pos> {
        let i = self.marks.partition_point(|(o, _)| *o <= at);
        self.marks.get(i.saturating_sub(1)).map(|m| m.1)
    }
}

/// The sub-functions a body calls, written out once each.
#[derive(Default)]
struct Defs {
    names: Vec<String>,
    texts: Vec<Text>,
    /// Being written out (a declared function that calls itself).
    active: Vec<String>,
}

/// Writes a function body in the leaves' language; `params` are the
/// names bound in it (x, y, z for the isosurface's own body).
fn translate(c: &Cursor, toks: &[(Tok, Pos)], params: &[String], defs: &mut Defs) -> Result<Text> {
    let mut t = Text::default();
    for (tok, pos) in toks {
        let pos = *pos;
        match tok {
            Tok::Number(v) => t.push(&format!("{v:?}"), pos),
            Tok::Punct(p) => {
                let s = match p {
                    '=' => "==",
                    '≤' => "<=",
                    '≥' => ">=",
                    '≠' => "!=",
                    '(' | ')' | ',' | '+' | '-' | '*' | '/' | '^' | '<' | '>' | '&' | '|' | '!' => {
                        t.push(&p.to_string(), pos);
                        continue;
                    }
                    _ => {
                        return c.err(
                            pos,
                            format!("`{p}` in a function: vectors, `.` components and `? :` are not in the supported subset of function bodies"),
                        )
                    }
                };
                t.push(s, pos);
            }
            Tok::Ident(name) => {
                let name: &str = name;
                if params.iter().any(|p| p == name) || matches!(name, "x" | "y" | "z" | "pi") {
                    t.push(name, pos);
                } else if let Some(v) = match name {
                    "true" | "yes" | "on" => Some(1.0),
                    "false" | "no" | "off" => Some(0.0),
                    _ => None,
                } {
                    t.push(&format!("{v:?}"), pos);
                } else if BUILTINS.iter().any(|(b, _)| *b == name) {
                    t.push(name, pos);
                } else if let Some((_, def)) = INCLUDED.iter().find(|(n, _)| *n == name) {
                    if !defs.names.iter().any(|n| n == name) {
                        defs.names.push(name.to_string());
                        let mut d = Text::default();
                        d.push(def, pos);
                        defs.texts.push(d);
                    }
                    t.push(name, pos);
                } else if name.starts_with("f_") && c.lookup(name).is_none_or(is_internal) {
                    let known: Vec<&str> = INCLUDED.iter().map(|(n, _)| *n).collect();
                    return c.err(
                        pos,
                        format!(
                            "functions.inc's `{name}` is not in the supported subset: expected one of {}",
                            known.join(", ")
                        ),
                    );
                } else {
                    match c.lookup(name) {
                        Some(Declared::Value(Val::Float(v))) => t.push(&format!("{v:?}"), pos),
                        Some(Declared::Function(f)) => {
                            let f = f.clone();
                            declared(c, name, &f, pos, defs)?;
                            t.push(name, pos);
                        }
                        Some(d) => {
                            return c.err(
                                pos,
                                format!(
                                    "`{name}` is a declared {}: a function body uses numbers and functions",
                                    d.kind()
                                ),
                            )
                        }
                        None => {
                            return c.err(pos, format!("`{name}` is not declared: expected x, y, z, a number, a declared float or a function"))
                        }
                    }
                }
            }
            other => return c.err(pos, format!("{} in a function body", other.describe())),
        }
    }
    Ok(t)
}

/// Whether a declared f_* is functions.inc's own (its body is `internal`).
fn is_internal(d: &Declared) -> bool {
    match d {
        Declared::Function(f) => f.toks[f.start..f.end]
            .iter()
            .any(|(t, _)| matches!(t, Tok::Ident(w) if &**w == "internal")),
        _ => false,
    }
}

/// A declared function as a sub-function `name(params) = body`.
fn declared(c: &Cursor, name: &str, f: &Rc<FunctionDef>, pos: Pos, defs: &mut Defs) -> Result<()> {
    if defs.names.iter().any(|n| n == name) {
        return Ok(());
    }
    if f.source.is_some() {
        return c.err(
            pos,
            format!("`{name}` is a pattern or pigment function: it can be called in the scene's expressions, not inside a function body"),
        );
    }
    if defs.active.iter().any(|n| n == name) {
        return c.err(pos, format!("the function `{name}` calls itself"));
    }
    defs.active.push(name.to_string());
    let body = translate(c, &f.toks[f.start..f.end], &f.params, defs)?;
    defs.active.pop();
    let mut d = Text::default();
    d.push(&format!("{name}({}) =", f.params.join(", ")), pos);
    let head = d.s.len() + 1;
    d.s.push(' ');
    for (o, p) in body.marks {
        d.marks.push((o + head, p));
    }
    d.s.push_str(&body.s);
    defs.names.push(name.to_string());
    defs.texts.push(d);
    Ok(())
}

/// A function body (the tokens of its `{ ... }`, opened at `open`) as a
/// compiled function of x, y and z, errors placed in the .pov file. `u`
/// and `v` read as x and y where `uv` (a parametric's bodies, as in
/// POV-Ray).
pub(crate) fn body_function(
    c: &Cursor,
    toks: &[(Tok, Pos)],
    open: Pos,
    uv: bool,
) -> Result<(Function, blobtree_field::FunctionTape)> {
    if toks.is_empty() {
        return c.err(open, "an empty function body");
    }
    let toks: Vec<(Tok, Pos)> = toks
        .iter()
        .map(|(t, p)| match t {
            Tok::Ident(w) if uv && (&**w == "u" || &**w == "v") => {
                (Tok::Ident(if &**w == "u" { "x" } else { "y" }.into()), *p)
            }
            _ => (t.clone(), *p),
        })
        .collect();
    let mut defs = Defs::default();
    let main = translate(c, &toks, &[], &mut defs)?;
    let f = defs
        .texts
        .iter()
        .fold(Function::new(main.s.clone()), |f, d| {
            f.with_function(d.s.clone())
        });
    match f.compile() {
        Ok(t) => {
            let t = (**t).clone();
            Ok((f, t))
        }
        Err(e) => {
            let at = match e.part {
                FunctionPart::Expr => main.pos(e.at),
                FunctionPart::Function(i) => defs.texts[i].pos(e.at),
                FunctionPart::Param(_) => None,
            };
            c.err(at.unwrap_or(open), e.message.clone())
        }
    }
}

/// The tokens of a `{ ... }` block after its `{`, up to its `}`.
pub(crate) fn block(c: &mut Cursor, open: Pos) -> Result<Vec<(Tok, Pos)>> {
    let mut out = Vec::new();
    let mut depth = 0usize;
    loop {
        let (t, p) = c.next();
        match t {
            Tok::Punct('{') => depth += 1,
            Tok::Punct('}') if depth == 0 => return Ok(out),
            Tok::Punct('}') => depth -= 1,
            Tok::Eof => return c.err(open, "this `{` has no `}`"),
            _ => {}
        }
        out.push((t, p));
    }
}

/// An isosurface's body after `{`, up to (not including) its `}`.
pub(crate) fn isosurface(c: &mut Cursor, mods: &mut Mods, pos: Pos) -> Result<Node> {
    let mut body: Option<(Vec<(Tok, Pos)>, Pos)> = None;
    let mut container = Container::Box(Aabb::cube(DVec3::ZERO, 1.0));
    let mut threshold = 0.0;
    let mut max_gradient: (f64, Option<Pos>) = (1.1, None);
    while !c.is_punct('}') {
        let p = c.pos();
        match c.ident() {
            Some("function") => {
                c.next();
                let open = c.pos();
                c.punct('{')?;
                body = Some((block(c, open)?, open));
            }
            Some("contained_by") => {
                c.next();
                container = contained_by(c)?;
            }
            Some("threshold") => {
                c.next();
                threshold = c.float()?;
            }
            Some("max_gradient") => {
                c.next();
                max_gradient = (c.float()?, Some(p));
            }
            Some("accuracy" | "max_trace") => {
                c.next();
                c.float()?;
            }
            Some("evaluate") => {
                c.next();
                for i in 0..3 {
                    if i > 0 {
                        c.comma();
                    }
                    c.float()?;
                }
            }
            Some("all_intersections") => {
                c.next();
            }
            Some("open") => {
                c.next();
                c.warn(p, "`open`: the container's faces are drawn closed");
            }
            _ => {
                if !modifier(c, mods)? {
                    return c.expected("an isosurface item (function, contained_by, threshold, max_gradient, ...) or a modifier");
                }
            }
        }
    }
    let Some((toks, open)) = body else {
        return c.err(pos, "an isosurface needs `function { ... }`");
    };
    if toks.is_empty() {
        return c.err(open, "an empty function body");
    }
    let mut defs = Defs::default();
    let main = translate(c, &toks, &[], &mut defs)?;
    // f − threshold, inside where negative; a sphere container cuts by max.
    let (prefix, suffix, clip) = match container {
        Container::Box(b) => ("(".to_string(), format!(") - {threshold:?}"), b),
        Container::Sphere(o, r) => (
            "max((".to_string(),
            format!(
                ") - {threshold:?}, sqrt((x - {:?})^2 + (y - {:?})^2 + (z - {:?})^2) - {r:?})",
                o.x, o.y, o.z
            ),
            Aabb::cube(o, r),
        ),
    };
    if !(clip.min.is_finite() && clip.max.is_finite() && clip.min.cmplt(clip.max).all()) {
        return c.err(
            pos,
            format!("the container {clip:?} is not a finite box with min < max"),
        );
    }
    let expr = format!("{prefix}{}{suffix}", main.s);
    let f = defs
        .texts
        .iter()
        .fold(Function::new(expr), |f, d| f.with_function(d.s.clone()))
        .with_clip(Some(clip));
    let tape = match f.compile() {
        Ok(t) => t.clone(),
        Err(e) => {
            let at = match e.part {
                FunctionPart::Expr => main.pos(e.at.saturating_sub(prefix.len())),
                FunctionPart::Function(i) => defs.texts[i].pos(e.at),
                FunctionPart::Param(_) => None,
            };
            return c.err(at.unwrap_or(open), e.message.clone());
        }
    };
    // POV-Ray's holes: where the gradient exceeds max_gradient.
    let steepest = steepest(&tape, &clip);
    if steepest > max_gradient.0 {
        let at = max_gradient.1.unwrap_or(pos);
        c.warn(
            at,
            format!(
                "the function's gradient reaches {steepest:.3} inside the container, above max_gradient {}: POV-Ray may leave holes there (blobtree needs no max_gradient)",
                max_gradient.0
            ),
        );
    }
    Ok(Node::Shape(ShapeLeaf {
        shape: Shape::Function(f),
        material: None,
    }))
}

pub(crate) enum Container {
    Box(Aabb),
    Sphere(DVec3, f64),
}

/// `{ box { a, b } }` or `{ sphere { centre, r } }` after `contained_by`.
pub(crate) fn contained_by(c: &mut Cursor) -> Result<Container> {
    c.punct('{')?;
    let container = match c.word().as_deref() {
        Some("box") => {
            c.next();
            c.punct('{')?;
            let a = c.vector()?;
            c.comma();
            let b = c.vector()?;
            Container::Box(Aabb::new(a.min(b), a.max(b)))
        }
        Some("sphere") => {
            c.next();
            c.punct('{')?;
            let center = c.vector()?;
            c.comma();
            Container::Sphere(center, c.float()?)
        }
        _ => return c.expected("`box` or `sphere` in `contained_by`"),
    };
    c.punct('}')?;
    c.punct('}')?;
    Ok(container)
}

/// The largest gradient length at the points of a 24³ lattice over the box
/// (a lower bound of the function's steepest slope there).
fn steepest(tape: &blobtree_field::FunctionTape, b: &Aabb) -> f64 {
    const N: usize = 24;
    let mut m = 0.0f64;
    for k in 0..N * N * N {
        let t = DVec3::new((k % N) as f64, (k / N % N) as f64, (k / N / N) as f64) + 0.5;
        let p = b.min + (b.max - b.min) * t / N as f64;
        let g = tape.value_and_gradient(p).1.length();
        if g.is_finite() {
            m = m.max(g);
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The value of functions.inc's `call` (a call in the leaves' language)
    /// at `p`, through its written-out definition.
    fn at(call: &str, p: DVec3) -> f64 {
        let name = &call[..call.find('(').unwrap()];
        let def = INCLUDED.iter().find(|(n, _)| *n == name).unwrap().1;
        Function::new(call)
            .with_function(def)
            .compile()
            .unwrap()
            .value(p)
    }

    #[test]
    fn every_included_function_compiles() {
        for (name, def) in INCLUDED {
            let arity = def[..def.find('=').unwrap()].matches(',').count() + 1;
            let args: Vec<String> = (0..arity)
                .map(|i| {
                    ["x", "y", "z"]
                        .get(i)
                        .map_or("0.7".to_string(), |s| s.to_string())
                })
                .collect();
            let f = Function::new(format!("{name}({})", args.join(", "))).with_function(def);
            assert!(f.compile().is_ok(), "{name}: {:?}", f.compile().err());
            let v = f.compile().unwrap().value(DVec3::new(0.3, -0.2, 0.5));
            assert!(v.is_finite(), "{name}");
        }
    }

    /// Known values: the rounded box is a distance outside its core box;
    /// torus2 vanishes on its torus; the superellipsoid with 1, 1 is the
    /// unit ball's 1 − r.
    #[test]
    fn included_functions_give_their_known_values() {
        let b = "f_rounded_box(x, y, z, 0.2, 1, 1, 1)";
        assert!((at(b, DVec3::new(2.0, 0.0, 0.0)) - 1.0).abs() < 1e-5);
        assert!((at(b, DVec3::new(1.0, 1.0, 0.0)) - (0.2 * 2f64.sqrt() - 0.2)).abs() < 1e-5);
        assert!(at(b, DVec3::ZERO) < 0.0);
        // x² + y² + z²: (R ± r, 0, 0) with P1 = R = 1, P2 = r = 0.25.
        let t = "f_torus2(x, y, z, 1, 1, 0.25)";
        assert!(at(t, DVec3::new(1.25, 0.0, 0.0)).abs() < 1e-12);
        assert!(at(t, DVec3::new(0.0, 0.0, 0.75)).abs() < 1e-12);
        assert!(at(t, DVec3::new(1.0, 0.0, 0.0)) > 0.0);
        let s = "f_superellipsoid(x, y, z, 1, 1)";
        assert!((at(s, DVec3::new(0.3, 0.4, 0.0)) - 0.5).abs() < 1e-12);
    }
}

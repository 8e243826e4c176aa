//! POV-Ray's `julia_fractal { <c> [quaternion | hypercomplex] [sqr | cube]
//! max_iteration n precision p slice <normal>, distance }` as a julia
//! fractal leaf. `precision` is POV-Ray's marching step; blobtree's tracer
//! bounds the set exactly and needs none, so it is read and left out.

use super::cursor::{Cursor, Result};
use super::lexer::Pos;
use super::state::{modifier, Mods};
use blobtree_field::{Algebra, JuliaFractal, JuliaMap, Node, Shape, ShapeLeaf};

/// POV-Ray's maps that blobtree does not run (hypercomplex only in
/// POV-Ray): a located error.
const OTHER_MAPS: [&str; 15] = [
    "exp", "log", "sin", "asin", "cos", "acos", "tan", "atan", "sinh", "asinh", "cosh", "acosh",
    "tanh", "atanh", "pwr",
];

/// The body after `julia_fractal {`, its modifiers included, up to `}`.
pub(crate) fn julia_fractal(c: &mut Cursor, mods: &mut Mods, pos: Pos) -> Result<Node> {
    let v = c.vector_n(4)?;
    // POV-Ray's default is 20 steps.
    let mut j = JuliaFractal::new([v[0], v[1], v[2], v[3]], 20);
    let mut map_at = None;
    loop {
        if c.is_punct('}') {
            break;
        }
        let here = c.pos();
        if c.eat_ident("quaternion") {
            j.algebra = Algebra::Quaternion;
        } else if c.eat_ident("hypercomplex") {
            j.algebra = Algebra::Hypercomplex;
        } else if c.eat_ident("sqr") {
            j.map = JuliaMap::Sqr;
            map_at = Some(here);
        } else if c.eat_ident("cube") {
            j.map = JuliaMap::Cube;
            map_at = Some(here);
        } else if c.eat_ident("max_iteration") {
            let n = c.float()?;
            if !(1.0..=f64::from(blobtree_field::MAX_FRACTAL_ITERATIONS)).contains(&n.floor()) {
                return c.err(
                    here,
                    format!(
                        "max_iteration must be 1 to {}, got {n}",
                        blobtree_field::MAX_FRACTAL_ITERATIONS
                    ),
                );
            }
            j.iterations = n.floor() as u32;
        } else if c.eat_ident("precision") {
            c.float()?;
        } else if c.eat_ident("slice") {
            let n = c.vector_n(4)?;
            c.punct(',')?;
            j.slice = [n[0], n[1], n[2], n[3]];
            j.distance = c.float()?;
        } else if let Some(w) = c.word().filter(|w| OTHER_MAPS.contains(&w.as_str())) {
            return c.err_here(format!(
                "the julia_fractal map `{w}` is not in the supported subset: expected sqr or cube"
            ));
        } else if !modifier(c, mods)? {
            return c.expected("a julia_fractal item, a modifier or `}`");
        }
    }
    if let Some((field, message)) = j.parameter_error() {
        let at = if field == "map" {
            map_at.unwrap_or(pos)
        } else {
            pos
        };
        return c.err(at, format!("julia_fractal {field}: {message}"));
    }
    Ok(Node::Shape(ShapeLeaf {
        shape: Shape::JuliaFractal(j),
        material: None,
    }))
}

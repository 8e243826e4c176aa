//! `translate`, `rotate`, `scale` and `matrix`: POV-Ray's transforms.

use super::cursor::{Cursor, Result};
use super::lexer::Tok;
use super::values::Declared;
use glam::{DAffine3, DMat3, DVec3};

/// Whether `w` starts a transform.
pub(crate) fn is_transform(w: &str) -> bool {
    matches!(w, "translate" | "rotate" | "scale" | "matrix" | "transform")
}

/// `{ transforms... [inverse] }` after `transform`, or a declared name.
pub(crate) fn transform_block(c: &mut Cursor) -> Result<DAffine3> {
    if let Some(w) = c.word() {
        let pos = c.pos();
        c.next();
        return match c.lookup(&w) {
            Some(Declared::Transform(t)) => Ok(*t),
            Some(other) => c.err(
                pos,
                format!("`{w}` is a declared {}, expected a transform", other.kind()),
            ),
            None => c.err(pos, format!("`{w}` is not declared: expected a transform")),
        };
    }
    c.punct('{')?;
    let mut m = DAffine3::IDENTITY;
    while !c.eat_punct('}') {
        if c.eat_ident("inverse") {
            m = m.inverse();
            continue;
        }
        if let Some(w) = c.word() {
            if let Some(Declared::Transform(t)) = c.lookup(&w) {
                m = *t * m;
                c.next();
                continue;
            }
        }
        if !c.ident().is_some_and(is_transform) {
            return c.expected("a transform, `inverse` or `}`");
        }
        m = transform(c)? * m;
    }
    Ok(m)
}

/// One `translate | rotate | scale | matrix | transform` as an affine map.
pub(crate) fn transform(c: &mut Cursor) -> Result<DAffine3> {
    let (tok, pos) = c.next();
    let Tok::Ident(w) = tok else {
        return c.err(
            pos,
            format!("expected a transform, found {}", tok.describe()),
        );
    };
    Ok(match &*w {
        "transform" => transform_block(c)?,
        "translate" => DAffine3::from_translation(c.vector()?),
        "rotate" => {
            // POV-Ray rotates about x, then y, then z.
            let r = c.vector()? * (std::f64::consts::PI / 180.0);
            DAffine3::from_mat3(
                DMat3::from_rotation_z(r.z)
                    * DMat3::from_rotation_y(r.y)
                    * DMat3::from_rotation_x(r.x),
            )
        }
        "scale" => {
            let s = c.vector()?;
            if s.abs().min_element() == 0.0 {
                return c.err(pos, format!("a scale by zero is singular: got {s}"));
            }
            DAffine3::from_scale(s)
        }
        "matrix" => {
            let m = c.vector_n(12)?;
            // POV-Ray multiplies row vectors: rows 0..2 are the images of
            // x, y, z and row 3 is the translation.
            let row = |i: usize| DVec3::new(m[3 * i], m[3 * i + 1], m[3 * i + 2]);
            let a = DAffine3 {
                matrix3: DMat3::from_cols(row(0), row(1), row(2)),
                translation: row(3),
            };
            if a.matrix3.determinant().abs() < 1e-12 {
                return c.err(pos, "singular matrix: expected an invertible map");
            }
            a
        }
        _ => return c.err(pos, format!("expected a transform, found `{w}`")),
    })
}

//! `translate`, `rotate`, `scale` and `matrix`: POV-Ray's transforms.

use super::cursor::{Cursor, Result};
use super::lexer::Tok;
use glam::{DAffine3, DMat3, DVec3};

/// One `translate | rotate | scale | matrix` as an affine map.
pub(crate) fn transform(c: &mut Cursor) -> Result<DAffine3> {
    let (tok, pos) = c.next();
    let Tok::Ident(w) = tok else {
        return c.expected("a transform");
    };
    Ok(match w.as_str() {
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

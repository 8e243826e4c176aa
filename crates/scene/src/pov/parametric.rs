//! POV-Ray's `parametric { function { x(u, v) }, function { y(u, v) },
//! function { z(u, v) } <u1, v1>, <u2, v2> contained_by { box | sphere }
//! ... }`: the surface the three functions map the (u, v) rectangle onto,
//! cut to its container. It has no inside, so it becomes a thin shell: a
//! grid of [`GRID`]² cells over (u, v) mapped through the functions (a
//! triangle mesh leaf, shaded with the surface's normals from the mapping's
//! partial derivatives) intersected with the container.
//! `max_gradient`, `accuracy` and `precompute` tune POV-Ray's own solver
//! and are read.

use super::cursor::{Cursor, Result};
use super::isosurface::{block, body_function, contained_by, Container};
use super::lexer::Pos;
use super::mesh::Soup;
use blobtree_field::{Aabb, Node, Shape, ShapeLeaf};
use glam::DVec3;

/// Cells along u and along v.
const GRID: usize = 128;

/// The body of `parametric` after its `{`, up to its modifiers (which the
/// caller reads: a parametric's items come first).
pub(crate) fn parametric(c: &mut Cursor, pos: Pos) -> Result<Node> {
    let mut f = Vec::new();
    for k in 0..3 {
        if k > 0 {
            c.comma();
        }
        if !c.eat_ident("function") {
            return c.expected("`function { ... }` (a parametric takes three: x, y and z)");
        }
        let open = c.pos();
        c.punct('{')?;
        let toks = block(c, open)?;
        f.push(body_function(c, &toks, open, true)?.1);
    }
    c.comma();
    let a = c.vector()?;
    c.comma();
    let b = c.vector()?;
    let (u1, v1, u2, v2) = (a[0], a[1], b[0], b[1]);
    if !([u1, v1, u2, v2].iter().all(|x| x.is_finite()) && u1 != u2 && v1 != v2) {
        return c.err(
            pos,
            format!("a parametric needs a finite (u, v) rectangle of some size, got <{u1}, {v1}> to <{u2}, {v2}>"),
        );
    }
    let mut container = Aabb::cube(DVec3::ZERO, 1.0);
    loop {
        match c.ident() {
            Some("contained_by") => {
                c.next();
                let at = c.pos();
                container = match contained_by(c)? {
                    Container::Box(b) => b,
                    Container::Sphere(centre, r) => {
                        c.warn(
                            at,
                            "a parametric's `contained_by { sphere }` cuts by the sphere's box",
                        );
                        Aabb::cube(centre, r.abs())
                    }
                };
            }
            Some("max_gradient" | "accuracy") => {
                c.next();
                c.float()?;
            }
            Some("precompute") => {
                c.next();
                c.float()?;
                // The variables to precompute over: x, y and z, comma-separated.
                while matches!(c.ident(), Some("x" | "y" | "z")) {
                    c.next();
                    c.comma();
                }
            }
            _ => break,
        }
    }
    if !(container.is_finite() && container.min.cmplt(container.max).all()) {
        return c.err(
            pos,
            format!("the container {container:?} is not a finite box with min < max"),
        );
    }
    let at = |u: f64, v: f64| {
        let p = [u, v, 0.0];
        DVec3::new(
            f[0].value(p.into()),
            f[1].value(p.into()),
            f[2].value(p.into()),
        )
    };
    let grid = |i: usize, j: usize| {
        let u = u1 + (u2 - u1) * i as f64 / GRID as f64;
        let v = v1 + (v2 - v1) * j as f64 / GRID as f64;
        (u, v)
    };
    // The surface's normal: ∂P/∂u × ∂P/∂v, by central differences.
    let (du, dv) = (1e-5 * (u2 - u1), 1e-5 * (v2 - v1));
    let normal = |u: f64, v: f64| {
        let pu = (at(u + du, v) - at(u - du, v)) / (2.0 * du);
        let pv = (at(u, v + dv) - at(u, v - dv)) / (2.0 * dv);
        pu.cross(pv).normalize_or_zero()
    };
    let mut pts = vec![DVec3::ZERO; (GRID + 1) * (GRID + 1)];
    let mut nrm = vec![DVec3::ZERO; (GRID + 1) * (GRID + 1)];
    for j in 0..=GRID {
        for i in 0..=GRID {
            let (u, v) = grid(i, j);
            pts[j * (GRID + 1) + i] = at(u, v);
            nrm[j * (GRID + 1) + i] = normal(u, v);
        }
    }
    if let Some(bad) = pts.iter().position(|p| !p.is_finite()) {
        let (u, v) = grid(bad % (GRID + 1), bad / (GRID + 1));
        return c.err(
            pos,
            format!("the parametric's functions are not finite at u = {u}, v = {v}"),
        );
    }
    let mut soup = Soup::default();
    for j in 0..GRID {
        for i in 0..GRID {
            let k = |i: usize, j: usize| j * (GRID + 1) + i;
            for t in [
                [k(i, j), k(i + 1, j), k(i + 1, j + 1)],
                [k(i, j), k(i + 1, j + 1), k(i, j + 1)],
            ] {
                let p = t.map(|q| pts[q]);
                // A cell the mapping folds to a line or a point adds nothing.
                if (p[1] - p[0]).cross(p[2] - p[0]).length_squared() == 0.0 {
                    continue;
                }
                soup.push(p, Some(t.map(|q| nrm[q])));
            }
        }
    }
    let surface = soup.leaf(c, "parametric", false, pos)?;
    Ok(Node::Intersection {
        children: vec![
            surface,
            Node::Shape(ShapeLeaf {
                shape: Shape::Box {
                    min: container.min,
                    max: container.max,
                },
                material: None,
            }),
        ],
    })
}

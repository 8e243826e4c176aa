//! Objects: blobs, the finite shapes, CSG and declared objects, each with
//! its modifiers.

use super::bicubic::bicubic_patch;
use super::blob::blob;
use super::cursor::{Cursor, Result};
use super::isosurface::isosurface;
use super::julia::julia_fractal;
use super::lathe::lathe;
use super::lexer::{Pos, Tok};
use super::mesh::{mesh, mesh2, polygon, triangle};
use super::prism::prism;
use super::sor::sor;
use super::state::{finish_object, modifier, Mods};
use super::text::text;
use super::values::Declared;
use blobtree_field::{BlobTree, Node, Shape, ShapeLeaf, Term, Transform, MAX_DEPTH};

pub(crate) fn is_object(w: &str) -> bool {
    matches!(
        w,
        "blob"
            | "sphere"
            | "box"
            | "cylinder"
            | "cone"
            | "torus"
            | "plane"
            | "superellipsoid"
            | "quadric"
            | "cubic"
            | "quartic"
            | "poly"
            | "disc"
            | "isosurface"
            | "triangle"
            | "smooth_triangle"
            | "polygon"
            | "mesh"
            | "mesh2"
            | "prism"
            | "lathe"
            | "julia_fractal"
            | "bicubic_patch"
            | "sor"
            | "text"
            | "height_field"
            | "sphere_sweep"
            | "parametric"
            | "union"
            | "merge"
            | "intersection"
            | "difference"
            | "object"
    )
}

/// POV-Ray objects outside the subset: a located error where they are
/// used (they change the geometry).
pub(crate) fn is_unsupported_object(w: &str) -> bool {
    matches!(w, "ovus" | "lemon" | "polynomial")
}

/// Thickness given to POV-Ray's surface-only objects (discs, open
/// cylinders), relative to their radius: they become thin solids.
pub(crate) const SHEET: f64 = 1e-4;

/// The error for anything else inside an object.
fn bad_item<T>(c: &mut Cursor, kind: &str) -> Result<T> {
    match c.word() {
        Some(w) => c.err_here(
            format!("`{w}` is not in the supported POV-Ray subset inside `{kind}`: expected a transform, texture, pigment, finish, inverse, bounded_by, clipped_by or `}}`"),
        ),
        _ => c.expected(&format!("a modifier of `{kind}` or `}}`")),
    }
}

/// An object after its keyword at `pos`. Nesting is limited to the tree's
/// own depth limit, refused where it is passed rather than overflowing the
/// stack.
pub(crate) fn object(c: &mut Cursor, kind: &str, pos: Pos) -> Result<Node> {
    if is_unsupported_object(kind) {
        return c.err(
            pos,
            format!("the object `{kind}` is not in the supported POV-Ray subset"),
        );
    }
    if c.s.depth >= MAX_DEPTH {
        return c.err(
            pos,
            format!("objects nested deeper than the limit of {MAX_DEPTH} levels"),
        );
    }
    c.s.depth += 1;
    let node = object_body(c, kind, pos);
    c.s.depth -= 1;
    node
}

fn object_body(c: &mut Cursor, kind: &str, pos: Pos) -> Result<Node> {
    c.punct('{')?;
    let mut mods = Mods::default();
    let mut open = false;
    let node = match kind {
        "blob" => blob(c, &mut mods)?,
        "isosurface" => isosurface(c, &mut mods, pos)?,
        "triangle" | "smooth_triangle" => triangle(c, kind, pos)?,
        "polygon" => polygon(c, pos)?,
        "mesh" => mesh(c, &mut mods, pos)?,
        "mesh2" => mesh2(c, &mut mods, pos)?,
        "prism" => prism(c, pos)?,
        "lathe" => lathe(c, pos)?,
        "julia_fractal" => julia_fractal(c, &mut mods, pos)?,
        "bicubic_patch" => bicubic_patch(c, pos)?,
        "sor" => sor(c, pos)?,
        "text" => text(c, pos)?,
        "height_field" => super::height_field::height_field(c, pos)?,
        "sphere_sweep" => super::sphere_sweep::sphere_sweep(c, pos)?,
        "parametric" => super::parametric::parametric(c, pos)?,
        "union" | "merge" | "intersection" | "difference" => {
            mods.union = kind == "union";
            let mut children = Vec::new();
            loop {
                if c.is_punct('}') {
                    break;
                }
                if modifier(c, &mut mods)? {
                    continue;
                }
                match c.word() {
                    Some(w) if is_object(&w) || is_unsupported_object(&w) => {
                        let p = c.pos();
                        c.next();
                        children.push(object(c, &w, p)?);
                    }
                    _ => return bad_item(c, kind),
                }
            }
            if children.is_empty() {
                return c.err(
                    pos,
                    format!("an empty `{kind}`: expected at least one object"),
                );
            }
            match kind {
                "intersection" => Node::Intersection { children },
                "difference" => Node::Difference { children },
                _ => Node::Union { children },
            }
        }
        "object" => {
            let (tok, npos) = c.next();
            match tok {
                Tok::Ident(w) if is_object(&w) || is_unsupported_object(&w) => object(c, &w, npos)?,
                Tok::Ident(w) => match c.lookup(&w).map(shallow) {
                    Some(Declared::Object(o)) => {
                        c.used(&w);
                        // Shared, not copied: instancing.
                        Node::Transform {
                            transform: Transform::default(),
                            child: o,
                        }
                    }
                    Some(Declared::Array(_)) => match &c.array_element(&w)? {
                        Some(Declared::Object(o)) => Node::Transform {
                            transform: Transform::default(),
                            child: o.clone(),
                        },
                        _ => return c.err(npos, format!("`{w}[..]` is not an object")),
                    },
                    Some(d @ Declared::Unsupported { .. }) => {
                        return c.err(npos, unsupported_use(c, &w, &d))
                    }
                    Some(other) => {
                        return c.err(
                            npos,
                            format!("`{w}` is a declared {}, expected an object", other.kind()),
                        )
                    }
                    None => {
                        return c.err(
                            npos,
                            format!("`{w}` is not declared: expected a declared object"),
                        )
                    }
                },
                t => {
                    return c.err(
                        npos,
                        format!("expected a declared object, found {}", t.describe()),
                    )
                }
            }
        }
        "disc" => disc(c)?,
        _ => {
            let shape = shape(c, kind)?;
            let leaf = Node::Shape(ShapeLeaf {
                shape,
                material: None,
            });
            let check = BlobTree {
                root: leaf.clone(),
                iso: 0.5,
            };
            if let Err(e) = check.validate_at(kind) {
                return c.err(pos, format!("{}: {}", e.path, e.message));
            }
            leaf
        }
    };
    if !matches!(
        kind,
        "blob" | "isosurface" | "mesh" | "mesh2" | "julia_fractal"
    ) {
        while !c.is_punct('}') {
            if matches!(
                kind,
                "torus"
                    | "quartic"
                    | "cubic"
                    | "poly"
                    | "superellipsoid"
                    | "prism"
                    | "lathe"
                    | "sor"
            ) && c.eat_ident("sturm")
            {
                c.optional_bool()?;
                continue;
            }
            if (kind == "cylinder" || kind == "cone") && c.eat_ident("open") {
                open = true;
                continue;
            }
            if !modifier(c, &mut mods)? {
                return bad_item(c, kind);
            }
        }
    }
    c.punct('}')?;
    let node = if open { opened(node) } else { node };
    Ok(finish_object(c, node, mods))
}

/// A copy of `d`, but an array only as an empty stand-in (its elements
/// are read one by one).
fn shallow(d: &Declared) -> Declared {
    match d {
        Declared::Array(_) => Declared::Array(Box::new(super::values::ArrayVal {
            dims: Vec::new(),
            items: Vec::new(),
        })),
        d => d.clone(),
    }
}

/// Why a declared name outside the subset cannot be used.
pub(crate) fn unsupported_use(c: &Cursor, name: &str, d: &Declared) -> String {
    let Declared::Unsupported { what, at, message } = d else {
        return format!("`{name}` is a declared {}", d.kind());
    };
    format!(
        "`{name}` cannot be used: its {what} (declared at {}:{}:{}) is outside the supported subset: {message}",
        c.files.names[at.file], at.line, at.column
    )
}

/// An open cylinder or cone: its side only, as a thin shell.
fn opened(node: Node) -> Node {
    let Node::Shape(ShapeLeaf { shape, material }) = &node else {
        return node;
    };
    let inner = match *shape {
        Shape::Cylinder { base, cap, radius } => {
            let d = (cap - base) * SHEET;
            Shape::Cylinder {
                base: base - d,
                cap: cap + d,
                radius: radius * (1.0 - SHEET),
            }
        }
        Shape::Cone {
            base,
            base_radius,
            cap,
            cap_radius,
        } => {
            let t = (base_radius.max(cap_radius)) * SHEET;
            let d = (cap - base) * SHEET;
            Shape::Cone {
                base: base - d,
                base_radius: (base_radius - t).max(0.0),
                cap: cap + d,
                cap_radius: (cap_radius - t).max(0.0),
            }
        }
        _ => return node,
    };
    Node::Difference {
        children: vec![
            node.clone(),
            Node::Shape(ShapeLeaf {
                shape: inner,
                material: material.clone(),
            }),
        ],
    }
}

/// `disc { center, normal, radius [, hole] }`: a thin cylinder.
fn disc(c: &mut Cursor) -> Result<Node> {
    let pos = c.pos();
    let center = c.vector()?;
    c.comma();
    let normal = c.vector()?;
    c.comma();
    let radius = c.float()?;
    let hole = if c.eat_punct(',') { c.float()? } else { 0.0 };
    if radius.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        || normal.length() == 0.0
        || !(0.0..radius).contains(&hole)
    {
        return c.err(
            pos,
            format!("a disc needs a radius > 0, a non-zero normal and a hole in [0, radius): got radius {radius}, normal {normal}, hole {hole}"),
        );
    }
    let d = normal.normalize() * (radius * SHEET);
    let cyl = |r: f64, k: f64| {
        Node::Shape(ShapeLeaf {
            shape: Shape::Cylinder {
                base: center - d * k,
                cap: center + d * k,
                radius: r,
            },
            material: None,
        })
    };
    Ok(if hole > 0.0 {
        Node::Difference {
            children: vec![cyl(radius, 1.0), cyl(hole, 2.0)],
        }
    } else {
        cyl(radius, 1.0)
    })
}

/// POV-Ray's order of a polynomial's terms: powers of x, then y, then z,
/// each from high to low, the constant last.
fn poly_terms(order: u32, coefficients: &[f64]) -> Vec<Term> {
    let mut powers = Vec::new();
    for i in (0..=order).rev() {
        for j in (0..=order - i).rev() {
            for k in (0..=order - i - j).rev() {
                powers.push((i, j, k));
            }
        }
    }
    powers
        .into_iter()
        .zip(coefficients)
        .filter(|(_, &c)| c != 0.0)
        .map(|((x, y, z), &c)| Term { c, x, y, z })
        .collect()
}

/// The number of terms of a polynomial of `order` in three variables.
fn term_count(order: u32) -> usize {
    let n = order as usize;
    (n + 1) * (n + 2) * (n + 3) / 6
}

fn shape(c: &mut Cursor, kind: &str) -> Result<Shape> {
    Ok(match kind {
        "sphere" => {
            let center = c.vector()?;
            c.comma();
            Shape::Sphere {
                center,
                radius: c.float()?,
            }
        }
        "box" => {
            let a = c.vector()?;
            c.comma();
            let b = c.vector()?;
            let (mut min, mut max) = (a.min(b), a.max(b));
            // POV-Ray draws a box flat on an axis as the sheet it is: a
            // thin solid here, as a disc is.
            let h = SHEET * (max - min).max_element();
            if h > 0.0 {
                for k in 0..3 {
                    if max[k] == min[k] {
                        min[k] -= h;
                        max[k] += h;
                    }
                }
            }
            Shape::Box { min, max }
        }
        "cylinder" => {
            let base = c.vector()?;
            c.comma();
            let cap = c.vector()?;
            c.comma();
            Shape::Cylinder {
                base,
                cap,
                radius: c.float()?,
            }
        }
        "cone" => {
            let base = c.vector()?;
            c.comma();
            let base_radius = c.float()?;
            c.comma();
            let cap = c.vector()?;
            c.comma();
            Shape::Cone {
                base,
                base_radius,
                cap,
                cap_radius: c.float()?,
            }
        }
        "torus" => {
            let major = c.float()?;
            c.comma();
            Shape::Torus {
                major,
                minor: c.float()?,
            }
        }
        "plane" => {
            let normal = c.vector()?;
            c.comma();
            Shape::Plane {
                normal,
                offset: c.float()?,
            }
        }
        "superellipsoid" => {
            let v = c.vector_n(2)?;
            Shape::Superellipsoid { e: v[0], n: v[1] }
        }
        "quadric" => {
            // A x² + B y² + C z² + D xy + E xz + F yz + G x + H y + I z + J.
            let a = c.vector()?;
            c.comma();
            let d = c.vector()?;
            c.comma();
            let g = c.vector()?;
            c.comma();
            let j = c.float()?;
            let terms = [
                (a.x, 2, 0, 0),
                (a.y, 0, 2, 0),
                (a.z, 0, 0, 2),
                (d.x, 1, 1, 0),
                (d.y, 1, 0, 1),
                (d.z, 0, 1, 1),
                (g.x, 1, 0, 0),
                (g.y, 0, 1, 0),
                (g.z, 0, 0, 1),
                (j, 0, 0, 0),
            ]
            .into_iter()
            .filter(|t| t.0 != 0.0)
            .map(|(c, x, y, z)| Term { c, x, y, z })
            .collect();
            Shape::Polynomial { terms, clip: None }
        }
        "cubic" | "quartic" | "poly" => {
            let pos = c.pos();
            let order = match kind {
                "cubic" => 3,
                "quartic" => 4,
                _ => {
                    // `poly { 4 <...> }` with no comma: POV-Ray reads the
                    // order, then the vector; as one expression `4 < 1` would
                    // compare.
                    let lone = match (c.peek().clone(), c.raw_after(0)) {
                        (Tok::Number(v), Some(Tok::Punct('<'))) => Some(v),
                        _ => None,
                    };
                    let o = match lone {
                        Some(v) => {
                            c.next();
                            v
                        }
                        None => c.float()?,
                    };
                    c.comma();
                    if !(2.0..=8.0).contains(&o) || o.fract() != 0.0 {
                        return c.err(
                            pos,
                            format!("a poly of order {o}: the supported orders are 2 to 8"),
                        );
                    }
                    o as u32
                }
            };
            let n = term_count(order);
            let coefficients = c.vector_any()?;
            if coefficients.len() != n {
                return c.err(
                    pos,
                    format!(
                        "a polynomial of order {order} has {n} coefficients, got {}",
                        coefficients.len()
                    ),
                );
            }
            Shape::Polynomial {
                terms: poly_terms(order, &coefficients),
                clip: None,
            }
        }
        _ => unreachable!("not a shape: {kind}"),
    })
}

//! Objects: blobs, the finite shapes, CSG and declared objects, each with
//! its modifiers.

use super::blob::blob;
use super::cursor::{Cursor, Result};
use super::lexer::{Pos, Tok};
use super::state::{finish_object, modifier, Mods, State};
use super::values::Declared;
use blobtree_field::{BlobTree, Node, Shape, ShapeLeaf, Transform, MAX_DEPTH};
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
            | "union"
            | "merge"
            | "intersection"
            | "difference"
            | "object"
    )
}

/// The error for anything else inside an object.
fn bad_item<T>(c: &Cursor, kind: &str) -> Result<T> {
    match c.peek() {
        Tok::Ident(w) => c.err(
            c.pos(),
            format!("`{w}` is not in the supported POV-Ray subset inside `{kind}`: expected a transform, texture, pigment, finish, inverse or `}}`"),
        ),
        _ => c.expected(&format!("a modifier of `{kind}` or `}}`")),
    }
}

/// An object after its keyword at `pos`. Nesting is limited to the tree's
/// own depth limit, refused where it is passed rather than overflowing the
/// stack.
pub(crate) fn object(c: &mut Cursor, s: &mut State, kind: &str, pos: Pos) -> Result<Node> {
    if s.depth >= MAX_DEPTH {
        return c.err(
            pos,
            format!("objects nested deeper than the limit of {MAX_DEPTH} levels"),
        );
    }
    s.depth += 1;
    let node = object_body(c, s, kind, pos);
    s.depth -= 1;
    node
}

fn object_body(c: &mut Cursor, s: &mut State, kind: &str, pos: Pos) -> Result<Node> {
    c.punct('{')?;
    let mut mods = Mods::default();
    let node = match kind {
        "blob" => blob(c, s, &mut mods)?,
        "union" | "merge" | "intersection" | "difference" => {
            let mut children = Vec::new();
            loop {
                if c.is_punct('}') {
                    break;
                }
                if modifier(c, &mut mods)? {
                    continue;
                }
                match c.ident().map(str::to_string) {
                    Some(w) if is_object(&w) => {
                        let p = c.pos();
                        c.next();
                        children.push(object(c, s, &w, p)?);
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
                Tok::Ident(w) if is_object(&w) => object(c, s, &w, npos)?,
                Tok::Ident(w) => match c.names.get(&w) {
                    Some(Declared::Object(o)) => {
                        // Shared, not copied: instancing.
                        Node::Transform {
                            transform: Transform::default(),
                            child: o.clone(),
                        }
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
    if kind != "blob" {
        while !c.is_punct('}') {
            let p = c.pos();
            if kind == "torus" && c.eat_ident("sturm") {
                c.optional_bool()?;
                continue;
            }
            if (kind == "cylinder" || kind == "cone") && c.ident() == Some("open") {
                return c.err(
                    p,
                    format!("an open `{kind}` is not in the supported POV-Ray subset (closed solids only)"),
                );
            }
            if !modifier(c, &mut mods)? {
                return bad_item(c, kind);
            }
        }
    }
    c.punct('}')?;
    Ok(finish_object(s, node, mods))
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
            Shape::Box {
                min: a.min(b),
                max: a.max(b),
            }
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
        _ => unreachable!("not a shape: {kind}"),
    })
}

//! Recursive descent over the SDL subset: statements, objects and their
//! modifiers, camera, lights, textures.

use super::blob::blob;
use super::camera::{camera, global_settings, light, CameraSpec};
use super::expr::{Cursor, Result, Val};
use super::lexer::{Pos, Tok};
use super::texture::{colour, finish_body, pigment_body, texture_body};
use super::{Declared, TexSpec};
use crate::{Scene, DEFAULT_MATERIAL};
use blobtree_field::{BlobTree, Node, Shape, ShapeLeaf, Transform};
use blobtree_trace::{Camera, Light, Material};
use glam::{DAffine3, DMat3, DVec3};
use std::collections::BTreeMap;
use std::sync::Arc;

const STATEMENTS: &str = "camera, light_source, background, global_settings, #declare, #version or an object (blob, sphere, box, cylinder, cone, torus, plane, superellipsoid, union, merge, intersection, difference, object)";

/// Threshold of the first blob: the scene's iso. Later blobs are rescaled.
pub(crate) struct State {
    pub iso: Option<f64>,
    pub materials: Vec<(String, Material)>,
    pub lights: Vec<Light>,
    pub background: DVec3,
    pub camera: Option<(CameraSpec, Pos)>,
    pub objects: Vec<Node>,
}

/// What follows an object's own arguments: transforms, texture, inverse.
#[derive(Default)]
pub(crate) struct Mods {
    pub transform: Option<DAffine3>,
    pub texture: TexSpec,
    pub texture_name: Option<String>,
    pub inverse: bool,
}

pub(crate) fn parse(toks: Vec<(Tok, Pos)>) -> Result<(Scene, Pos)> {
    let mut c = Cursor::new(toks);
    let mut s = State {
        iso: None,
        materials: Vec::new(),
        lights: Vec::new(),
        background: DVec3::ZERO,
        camera: None,
        objects: Vec::new(),
    };
    loop {
        let (tok, pos) = (c.peek().clone(), c.pos());
        match tok {
            Tok::Eof => break,
            Tok::Directive(d) => directive(&mut c, &mut s, &d, pos)?,
            Tok::Ident(w) => {
                c.next();
                match w.as_str() {
                    "camera" => {
                        if s.camera.is_some() {
                            return c.err(pos, "a second camera: expected one");
                        }
                        s.camera = Some((camera(&mut c)?, pos));
                    }
                    "light_source" => {
                        let l = light(&mut c)?;
                        s.lights.push(l);
                    }
                    "background" => {
                        c.punct('{')?;
                        s.background = colour(&mut c)?;
                        c.punct('}')?;
                    }
                    "global_settings" => global_settings(&mut c)?,
                    _ if is_object(&w) => {
                        let n = object(&mut c, &mut s, &w, pos)?;
                        s.objects.push(n);
                    }
                    _ if c.names.contains_key(&w) => {
                        return c.err(
                            pos,
                            format!(
                            "the declared name `{w}` cannot stand alone: use `object {{ {w} }}`"
                        ),
                        )
                    }
                    _ => {
                        return c.err(
                            pos,
                            format!(
                            "`{w}` is not in the supported POV-Ray subset: expected {STATEMENTS}"
                        ),
                        )
                    }
                }
            }
            t => {
                return c.err(
                    pos,
                    format!("expected {STATEMENTS}, found {}", t.describe()),
                )
            }
        }
    }
    let Some((cam, cam_pos)) = s.camera.take() else {
        return c.err(
            c.pos(),
            "the scene has no camera: expected `camera { ... }`",
        );
    };
    let root = match s.objects.len() {
        0 => return c.err(c.pos(), "the scene has no objects"),
        1 => s.objects.pop().expect("one object"),
        _ => Node::Union {
            children: std::mem::take(&mut s.objects),
        },
    };
    let (camera, left_handed) = cam.resolve();
    let mirror = DAffine3::from_scale(DVec3::new(1.0, 1.0, -1.0));
    let (root, camera, lights) = if left_handed {
        let m = |p: DVec3| mirror.transform_point3(p);
        (
            transformed(root, &mirror),
            Camera {
                position: m(camera.position),
                look_at: m(camera.look_at),
                up: m(camera.up),
                fov: camera.fov,
            },
            s.lights
                .iter()
                .map(|l| match l {
                    Light::Point { position, color } => Light::Point {
                        position: m(*position),
                        color: *color,
                    },
                    l => l.clone(),
                })
                .collect(),
        )
    } else {
        (root, camera, s.lights)
    };
    let mut materials: BTreeMap<String, Material> = s.materials.into_iter().collect();
    materials.insert(DEFAULT_MATERIAL.into(), TexSpec::default().material());
    let scene = Scene {
        camera,
        lights,
        materials,
        background: s.background,
        iso: s.iso.unwrap_or(0.5),
        tree: root,
        mesh: Default::default(),
    };
    Ok((scene, cam_pos))
}

fn is_object(w: &str) -> bool {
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

fn directive(c: &mut Cursor, s: &mut State, d: &str, pos: Pos) -> Result<()> {
    c.next();
    match d {
        "version" => {
            c.float()?;
            c.eat_punct(';');
            Ok(())
        }
        "declare" | "local" => {
            let (tok, npos) = c.next();
            let Tok::Ident(name) = tok else {
                return c.err(npos, format!("expected a name after `#{d}`, found {}", tok.describe()));
            };
            if is_keyword(&name) {
                return c.err(npos, format!("`{name}` is a keyword and cannot be declared"));
            }
            c.punct('=')?;
            let vpos = c.pos();
            let value = match c.ident().map(str::to_string) {
                Some(w) if w == "texture" => {
                    c.next();
                    let (t, n) = texture_body(c)?;
                    Declared::Texture(t, n.or(Some(name.clone())))
                }
                Some(w) if w == "pigment" => {
                    c.next();
                    Declared::Pigment(pigment_body(c)?)
                }
                Some(w) if w == "finish" => {
                    c.next();
                    Declared::Finish(finish_body(c)?)
                }
                Some(w) if w == "color" || w == "colour" || w == "rgb" => {
                    Declared::Value(Val::Vector(colour(c)?.to_array().to_vec()))
                }
                Some(w) if is_object(&w) => {
                    c.next();
                    Declared::Object(Arc::new(object(c, s, &w, vpos)?))
                }
                _ => {
                    let v = c.expr()?;
                    c.eat_punct(';');
                    Declared::Value(v)
                }
            };
            c.names.insert(name, value);
            Ok(())
        }
        "include" | "macro" | "while" | "for" | "if" | "ifdef" | "ifndef" | "switch" | "undef"
        | "default" | "fopen" | "read" | "write" | "debug" | "warning" | "error" | "render"
        | "statistics" | "else" | "end" => c.err(
            pos,
            format!("the directive `#{d}` is not in the supported POV-Ray subset (only #version, #declare and #local are)"),
        ),
        _ => c.err(pos, format!("unknown directive `#{d}`")),
    }
}

fn is_keyword(w: &str) -> bool {
    is_object(w)
        || matches!(
            w,
            "x" | "y" | "z" | "pi" | "camera" | "light_source" | "texture" | "pigment" | "finish"
        )
}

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

/// Parses an object modifier if the next token starts one.
pub(crate) fn modifier(c: &mut Cursor, m: &mut Mods) -> Result<bool> {
    match c.ident() {
        Some("translate" | "rotate" | "scale" | "matrix") => {
            let t = transform(c)?;
            m.transform = Some(t * m.transform.unwrap_or(DAffine3::IDENTITY));
        }
        Some("texture") => {
            c.next();
            let (t, n) = texture_body(c)?;
            m.texture = t;
            m.texture_name = n;
        }
        Some("pigment") => {
            c.next();
            m.texture.pigment = Some(pigment_body(c)?);
            m.texture_name = None;
        }
        Some("finish") => {
            c.next();
            let f = finish_body(c)?;
            m.texture.finish.merge(&f);
            m.texture_name = None;
        }
        Some("inverse") => {
            c.next();
            m.inverse = !m.inverse;
        }
        _ => return Ok(false),
    }
    Ok(true)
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

fn object(c: &mut Cursor, s: &mut State, kind: &str, pos: Pos) -> Result<Node> {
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

/// Applies the modifiers: texture to leaves without one, then inverse,
/// then the transform.
fn finish_object(s: &mut State, mut node: Node, mods: Mods) -> Node {
    if !mods.texture.is_empty() {
        let name = material_name(s, &mods.texture, mods.texture_name.as_deref());
        fill_material(&mut node, &name);
    }
    if mods.inverse {
        node = Node::Complement {
            child: Box::new(node),
        };
    }
    // A bare `object { Name }` keeps its identity transform: it shares.
    match mods.transform {
        Some(m) => transformed(node, &m),
        None => node,
    }
}

/// `node` under the map `m` (folded into an existing transform node).
pub(crate) fn transformed(node: Node, m: &DAffine3) -> Node {
    let (inner, child) = match node {
        Node::Transform { transform, child } => (transform.to_affine(), child),
        n => (DAffine3::IDENTITY, Arc::new(n)),
    };
    Node::Transform {
        transform: Transform::from_affine(&(*m * inner)),
        child,
    }
}

/// The name of a texture's material: its declared name, or a shared name
/// for equal anonymous textures.
pub(crate) fn material_name(s: &mut State, t: &TexSpec, declared: Option<&str>) -> String {
    let m = t.material();
    if let Some(n) = declared {
        if let Some((_, existing)) = s.materials.iter().find(|(k, _)| k == n) {
            if *existing == m {
                return n.to_string();
            }
        } else {
            s.materials.push((n.to_string(), m));
            return n.to_string();
        }
    }
    if let Some((k, _)) = s
        .materials
        .iter()
        .find(|(k, e)| *e == m && k.starts_with("texture"))
    {
        return k.clone();
    }
    let name = format!("texture{}", s.materials.len() + 1);
    s.materials.push((name.clone(), m));
    name
}

/// Gives `name` to every leaf that has no material yet.
fn fill_material(n: &mut Node, name: &str) {
    match n {
        Node::Primitive(p) => {
            if p.material.is_none() {
                p.material = Some(name.to_string());
            }
        }
        Node::Shape(l) => {
            if l.material.is_none() {
                l.material = Some(name.to_string());
            }
        }
        Node::Blend { children }
        | Node::Union { children }
        | Node::Intersection { children }
        | Node::Difference { children }
        | Node::SmoothUnion { children, .. } => {
            children.iter_mut().for_each(|c| fill_material(c, name))
        }
        Node::Complement { child } => fill_material(child, name),
        Node::Transform { child, .. } | Node::Warp { child, .. } => {
            fill_material(Arc::make_mut(child), name)
        }
    }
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

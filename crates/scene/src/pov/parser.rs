//! Recursive descent over the SDL subset: statements, objects and their
//! modifiers, camera, lights, textures.

use super::camera::{camera, global_settings, light};
use super::cursor::{Cursor, Result};
use super::lexer::{Pos, Tok};
use super::objects::{is_object, is_unsupported_object, object};
use super::state::transformed;
use super::texture::colour;
use super::values::{Declared, TexSpec, Val};
use crate::{Scene, DEFAULT_MATERIAL};
use blobtree_field::Node;
use blobtree_trace::{Camera, Light, Material};
use glam::{DAffine3, DVec3};
use std::collections::BTreeMap;

const STATEMENTS: &str = "camera, light_source, background, global_settings, a directive or an object (blob, sphere, box, cylinder, cone, torus, plane, superellipsoid, union, merge, intersection, difference, object)";

/// Reads the statements of `c`'s scene. `builtins`: the values of
/// POV-Ray's built-in names (`clock`, `image_width`, ...).
pub(crate) fn parse(c: &mut Cursor, builtins: &[(&str, f64)]) -> Result<(Scene, Pos)> {
    for (name, v) in builtins {
        c.declare_global((*name).to_string(), Declared::Value(Val::Float(*v)));
    }
    let r = statements(c);
    // A directive's failure comes first: what followed it only saw the end.
    if let Some(e) = c.failed.take() {
        return Err(e);
    }
    r?;
    let mut s = std::mem::take(&mut c.s);
    // Without a camera POV-Ray looks from the origin along +z (`camera
    // { }`).
    let (cam, cam_pos) = s
        .camera
        .take()
        .unwrap_or_else(|| (Default::default(), c.pos()));
    // POV-Ray shows each object's surface even from inside it (a room, a
    // sky, a mirror plane whose half-space holds the camera); as a solid
    // such an object would hide everything in it. Seen from inside, it is
    // its open surface: a sheet that hides nothing in it or beyond it (its
    // complement would swallow what lies outside it, such as the scene
    // around a small lens about the camera).
    let eye = cam.resolve().0.position;
    let iso = s.iso.unwrap_or(0.5);
    for o in &mut s.objects {
        // The object moves into a tree for one value and back (a clone of
        // a million blob components would cost more than the value).
        let tree = blobtree_field::BlobTree {
            root: std::mem::replace(o, Node::Union { children: vec![] }),
            iso,
        };
        // One value: the tree walked once, not compiled. An open surface
        // is seen from both sides as it is.
        let inside = !is_open(&tree.root)
            && tree.validate_at("tree").is_ok()
            && blobtree_field::Reference::new(&tree).value(eye) > iso;
        *o = if inside {
            Node::Clip {
                children: vec![tree.root],
            }
        } else {
            tree.root
        };
    }
    let root = match s.objects.len() {
        // POV-Ray draws the background (a scene may only print messages):
        // nothing, as two half-spaces apart.
        0 => {
            let half = |normal: DVec3| {
                Node::Shape(blobtree_field::ShapeLeaf {
                    shape: blobtree_field::Shape::Plane {
                        normal,
                        offset: -1.0,
                    },
                    material: None,
                })
            };
            Node::Intersection {
                children: vec![half(DVec3::Y), half(DVec3::NEG_Y)],
            }
        }
        1 => s.objects.pop().expect("one object"),
        _ => Node::Union {
            children: std::mem::take(&mut s.objects),
        },
    };
    let (camera, left_handed) = cam.resolve();
    let mirror = DAffine3::from_scale(DVec3::new(1.0, 1.0, -1.0));
    let (root, camera, lights) = if left_handed {
        let m = |p: DVec3| mirror.transform_point3(p);
        let mut root = root;
        super::state::place_patterns(&mut s, &mut root, &mirror);
        // The sky is read at directions in POV-Ray's space.
        let inv = mirror.inverse();
        s.sky.iter_mut().for_each(|p| p.move_by(&inv));
        (
            transformed(root, &mirror),
            Camera {
                position: m(camera.position),
                look_at: m(camera.look_at),
                up: m(camera.up),
                ..camera
            },
            s.lights
                .iter()
                .map(|l| {
                    let mut l = l.clone();
                    match &mut l {
                        Light::Point { position, .. } => *position = m(*position),
                        Light::Spot {
                            position, point_at, ..
                        } => {
                            *position = m(*position);
                            *point_at = m(*point_at);
                        }
                        Light::Directional { direction, .. } => {
                            *direction = mirror.transform_vector3(*direction)
                        }
                    }
                    l
                })
                .collect(),
        )
    } else {
        (root, camera, s.lights)
    };
    let mut materials: BTreeMap<String, Material> = s.materials.into_iter().collect();
    materials.insert(
        DEFAULT_MATERIAL.into(),
        TexSpec::default().material(&s.default),
    );
    // `assumed_gamma G`: POV-Ray shades in gamma G (the colours as
    // written) and a pixel's value v is the linear v^G.
    let (lights, background) = (lights, s.background);
    let working_gamma = if s.gamma > 0.0 { s.gamma } else { 1.0 };
    let scene = Scene {
        camera,
        lights,
        materials,
        background,
        iso: s.iso.unwrap_or(0.5),
        tree: root,
        mesh: Default::default(),
        animation: None,
        sky: s.sky,
        working_gamma,
        fog: s.fog,
        max_trace_level: s.max_trace_level,
        // POV-Ray's default: what would change a pixel by less than one
        // step of 255.
        adc_bailout: s.adc_bailout.unwrap_or(1.0 / 255.0),
    };
    Ok((scene, cam_pos))
}

/// Top-level statements up to the end of the scene file.
fn statements(c: &mut Cursor) -> Result<()> {
    loop {
        let pos = c.pos();
        let tok = c.peek().clone();
        match tok {
            Tok::Eof => return Ok(()),
            Tok::Ident(w) => {
                c.next();
                match &*w {
                    "camera" => {
                        if c.s.camera.is_some() {
                            return c.err(pos, "a second camera: expected one");
                        }
                        let cam = camera(c)?;
                        c.s.camera = Some((cam, pos));
                    }
                    "light_source" => {
                        let l = light(c)?;
                        c.s.lights.push(l);
                    }
                    "background" => {
                        c.punct('{')?;
                        c.s.background = colour(c)?;
                        c.punct('}')?;
                    }
                    "global_settings" => global_settings(c)?,
                    // POV-Ray 3.1's `default { ... }`, without the `#`.
                    "default" => super::texture::default_directive(c)?,
                    "sky_sphere" => c.s.sky = super::texture::sky_sphere(c)?,
                    "fog" => {
                        let f = super::fog::fog_body(c, c.s.noise_generator)?;
                        // A fog of no distance does nothing (POV-Ray's rule).
                        if f.distance > 0.0 {
                            c.s.fog.push(f);
                        }
                    }
                    "rainbow" | "media" | "atmosphere" | "photons" | "radiosity" => {
                        c.warn(
                            pos,
                            format!("`{w}` is left out: it changes only how the scene looks"),
                        );
                        c.skip_block()?;
                    }
                    _ if is_object(&w) || is_unsupported_object(&w) => {
                        let n = object(c, &w, pos)?;
                        c.s.objects.push(n);
                    }
                    _ if c.lookup(&w).is_some() => {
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
}

pub(crate) fn is_keyword(w: &str) -> bool {
    is_object(w)
        || matches!(
            w,
            "x" | "y" | "z" | "pi" | "camera" | "light_source" | "texture" | "pigment" | "finish"
        )
}

/// Whether `n` is an open surface (a clipped object, however placed).
fn is_open(n: &Node) -> bool {
    match n {
        Node::Clip { .. } => true,
        Node::Transform { child, .. } => is_open(child),
        _ => false,
    }
}

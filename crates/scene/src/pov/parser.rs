//! Recursive descent over the SDL subset: statements, objects and their
//! modifiers, camera, lights, textures.

use super::camera::{camera, global_settings, light};
use super::cursor::{Cursor, Result};
use super::lexer::{Pos, Tok};
use super::objects::{is_object, object};
use super::state::{transformed, State};
use super::texture::{colour, finish_body, pigment_body, texture_body};
use super::values::{Declared, TexSpec, Val};
use crate::{Scene, DEFAULT_MATERIAL};
use blobtree_field::Node;
use blobtree_trace::{Camera, Light, Material};
use glam::{DAffine3, DVec3};
use std::collections::BTreeMap;
use std::sync::Arc;

const STATEMENTS: &str = "camera, light_source, background, global_settings, #declare, #version or an object (blob, sphere, box, cylinder, cone, torus, plane, superellipsoid, union, merge, intersection, difference, object)";

/// `builtins`: the values of POV-Ray's built-in names (`clock`, ...).
pub(crate) fn parse(toks: Vec<(Tok, Pos)>, builtins: &[(&str, f64)]) -> Result<(Scene, Pos)> {
    let mut c = Cursor::new(toks);
    for (name, v) in builtins {
        c.names
            .insert((*name).to_string(), Declared::Value(Val::Float(*v)));
    }
    let mut s = State {
        iso: None,
        materials: Vec::new(),
        lights: Vec::new(),
        background: DVec3::ZERO,
        camera: None,
        objects: Vec::new(),
        depth: 0,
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
        animation: None,
    };
    Ok((scene, cam_pos))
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

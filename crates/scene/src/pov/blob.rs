//! `blob { ... }`: threshold, sphere / cylinder / legacy components.

use super::cursor::{Cursor, Result};
use super::lexer::Pos;
use super::state::{material_name, modifier, transformed, Mods};
use blobtree_field::{BlobTree, Node, Potential, Primitive, Skeleton};
use glam::{DMat3, DVec3};
use std::sync::Arc;

/// A blob's body after `{`, up to (not including) its `}`.
pub(crate) fn blob(c: &mut Cursor, mods: &mut Mods) -> Result<Node> {
    let mut threshold = 1.0;
    let mut comps: Vec<(Node, Pos)> = Vec::new();
    while !c.is_punct('}') {
        let pos = c.pos();
        match c.ident() {
            Some("threshold") => {
                c.next();
                threshold = c.float()?;
                if threshold <= 0.0 {
                    return c.err(pos, format!("expected a threshold > 0, got {threshold}"));
                }
            }
            Some("sturm" | "hierarchy") => {
                c.next();
                c.optional_bool()?;
            }
            Some("sphere") => {
                c.next();
                c.punct('{')?;
                let center = c.vector()?;
                c.comma();
                comps.push((component(c, Skeleton::Point { center })?, pos));
            }
            Some("cylinder") => {
                c.next();
                c.punct('{')?;
                let a = c.vector()?;
                c.comma();
                let b = c.vector()?;
                c.comma();
                comps.push((component(c, Skeleton::Segment { a, b })?, pos));
            }
            Some("component") => {
                c.next();
                let strength = c.float()?;
                c.comma();
                let radius = c.float()?;
                c.comma();
                let center = c.vector()?;
                let p = Primitive {
                    skeleton: Skeleton::Point { center },
                    potential: Potential::Quartic,
                    radius,
                    strength,
                    material: None,
                };
                comps.push((Node::Primitive(p), pos));
            }
            _ => {
                if !modifier(c, mods)? {
                    return match c.word() {
                        Some(w) => c.err(
                            pos,
                            format!("`{w}` is not in the supported POV-Ray subset inside `blob`: expected threshold, sphere, cylinder, component, sturm, hierarchy, a transform, texture, pigment, finish or `}}`"),
                        ),
                        None => c.expected("a blob item or `}`"),
                    };
                }
            }
        }
    }
    if comps.is_empty() {
        return c.expected("a blob component (sphere or cylinder)");
    }
    // The scene has one iso: rescale strengths to the first blob's threshold.
    let iso = *c.s.iso.get_or_insert(threshold);
    let k = iso / threshold;
    let mut children = Vec::with_capacity(comps.len());
    for (mut n, pos) in comps {
        scale_strength(&mut n, k);
        let check = BlobTree {
            root: n.clone(),
            iso,
        };
        if let Err(e) = check.validate_at("component") {
            return c.err(pos, format!("{}: {}", e.path, e.message));
        }
        children.push(n);
    }
    Ok(Node::Blend { children })
}

fn scale_strength(n: &mut Node, k: f64) {
    match n {
        Node::Primitive(p) => p.strength *= k,
        Node::Transform { child, .. } => scale_strength(Arc::make_mut(child), k),
        _ => {}
    }
}

/// A blob component after its skeleton: `radius, [strength] S` and
/// modifiers, through the closing `}`.
fn component(c: &mut Cursor, skeleton: Skeleton) -> Result<Node> {
    let radius = c.float()?;
    c.comma();
    c.eat_ident("strength");
    let strength = c.float()?;
    let mut mods = Mods::default();
    while !c.eat_punct('}') {
        let pos = c.pos();
        if !modifier(c, &mut mods)? || mods.inverse {
            return c.err(
                pos,
                "this item is not in the supported POV-Ray subset inside a blob component: expected a transform, texture, pigment, finish or `}`",
            );
        }
    }
    let mut p = Primitive {
        skeleton,
        potential: Potential::Quartic,
        radius,
        strength,
        material: None,
    };
    if !mods.texture.is_empty() {
        p.material = Some(material_name(
            &mut c.s,
            &mods.texture,
            mods.texture_name.as_deref(),
        ));
    }
    let Some(m) = mods.transform else {
        return Ok(Node::Primitive(p));
    };
    // A similarity (rotation, uniform scale, move) maps the component to
    // another of the same kind, which keeps the blob exactly traceable.
    let a = m.matrix3;
    let ata = a.transpose() * a;
    let s2 = ata.x_axis.x;
    let similar = (ata - DMat3::from_diagonal(DVec3::splat(s2)))
        .to_cols_array()
        .iter()
        .all(|v| v.abs() <= 1e-12 * s2);
    if similar && s2 > 0.0 {
        p.radius *= s2.sqrt();
        p.skeleton = match p.skeleton {
            Skeleton::Point { center } => Skeleton::Point {
                center: m.transform_point3(center),
            },
            Skeleton::Segment { a, b } => Skeleton::Segment {
                a: m.transform_point3(a),
                b: m.transform_point3(b),
            },
            other => other,
        };
        return Ok(Node::Primitive(p));
    }
    Ok(transformed(Node::Primitive(p), &m))
}

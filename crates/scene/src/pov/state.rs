//! What the parser carries from statement to statement (the scene so far,
//! its materials) and the modifiers every object takes: transforms,
//! textures, `inverse`.

use super::camera::CameraSpec;
use super::cursor::{Cursor, Result};
use super::lexer::Pos;
use super::texture::{finish_body, pigment_body, texture_body};
use super::transform::{is_transform, transform};
use super::values::{InteriorSpec, TexSpec};
use blobtree_field::{Node, Transform};
use blobtree_trace::{Light, Material};
use glam::{DAffine3, DVec3};
use std::sync::Arc;
/// The scene as read so far. `iso` is the threshold of the first blob:
/// the scene's iso (later blobs are rescaled).
#[derive(Default)]
pub(crate) struct State {
    pub iso: Option<f64>,
    pub materials: Vec<(String, Material)>,
    pub lights: Vec<Light>,
    pub background: DVec3,
    pub camera: Option<(CameraSpec, Pos)>,
    pub objects: Vec<Node>,
    /// Objects open around the one being read.
    pub depth: usize,
    /// `#default { texture { ... } }`: what textures start from.
    pub default: TexSpec,
    /// `assumed_gamma` (0 until given, which means 1).
    pub gamma: f64,
    /// `max_trace_level`, when given.
    pub max_trace_level: Option<u32>,
    /// `adc_bailout`, when given.
    pub adc_bailout: Option<f64>,
    /// The `sky_sphere`'s pigments.
    pub sky: Vec<blobtree_trace::Pigment>,
    /// The fogs.
    pub fog: Vec<blobtree_trace::Fog>,
    /// `noise_generator` (POV-Ray's default 2): the noise of patterns
    /// that name none, read after it.
    pub noise_generator: blobtree_field::noise::Generator,
}

/// What follows an object's own arguments: transforms, texture, inverse.
pub(crate) struct Mods {
    pub transform: Option<DAffine3>,
    pub texture: TexSpec,
    pub texture_name: Option<String>,
    pub inverse: bool,
    /// `bounded_by` and `clipped_by` objects, each with whether it is a
    /// clip (else a bound): the object is cut to them (see
    /// [`finish_object`]).
    pub clip: Vec<(Node, bool)>,
    /// The transforms after the texture: a pattern moves with these only.
    pub since_texture: DAffine3,
    /// Whether a `texture { }` was read: a second one is a layer on top.
    pub textured: bool,
    /// `no_shadow`: the object casts no shadow.
    pub no_shadow: bool,
    /// A `union` (not a `merge`): each part keeps its own surface, so a
    /// clip cuts each part's.
    pub union: bool,
}

impl Default for Mods {
    fn default() -> Self {
        Mods {
            transform: None,
            texture: TexSpec::default(),
            texture_name: None,
            inverse: false,
            clip: Vec::new(),
            since_texture: DAffine3::IDENTITY,
            textured: false,
            no_shadow: false,
            union: false,
        }
    }
}

/// Modifiers that change only how an object looks and are left out, with
/// a warning: POV-Ray's `photons`, `radiosity`, ...
fn is_look_block(w: &str) -> bool {
    matches!(w, "photons" | "radiosity" | "interior_texture")
}

/// `interior { [declared] ior fade_distance fade_power fade_colour }`;
/// dispersion, caustics and media are left out with a warning.
pub(crate) fn interior_body(c: &mut Cursor) -> Result<InteriorSpec> {
    c.punct('{')?;
    let mut i = InteriorSpec::default();
    if let Some(w) = c.word() {
        if let Some(super::values::Declared::Interior(d)) = c.lookup(&w).cloned() {
            c.next();
            c.used(&w);
            i = d;
        }
    }
    while !c.eat_punct('}') {
        let pos = c.pos();
        match c.word().as_deref() {
            Some("ior") => {
                c.next();
                let v = c.float()?;
                if v.is_nan() || v <= 0.0 {
                    return c.err(pos, format!("an ior must be > 0, got {v}"));
                }
                i.ior = Some(v);
            }
            Some(w @ ("fade_distance" | "fade_power")) => {
                let w = w.to_string();
                c.next();
                let v = c.float()?;
                if !(v.is_finite() && v >= 0.0) {
                    return c.err(pos, format!("a {w} must be >= 0, got {v}"));
                }
                if w == "fade_distance" {
                    i.fade_distance = Some(v);
                } else {
                    i.fade_power = Some(v);
                }
            }
            Some("fade_color" | "fade_colour") => {
                c.next();
                i.fade_colour = Some(super::texture::colour(c)?);
            }
            Some(w @ ("dispersion" | "dispersion_samples" | "caustics")) => {
                let w = w.to_string();
                c.next();
                c.float()?;
                c.warn(pos, format!("the interior item `{w}` is left out"));
            }
            Some(w) => {
                let w = w.to_string();
                c.warn(pos, format!("the interior item `{w}` is left out"));
                c.next();
                if c.is_punct('{') {
                    c.skip_block()?;
                }
            }
            None => return c.expected("an interior item or `}`"),
        }
    }
    Ok(i)
}

/// `material { [declared] texture { }... interior { } transforms }`: the
/// texture (layered where there are several) with the interior's ior, and
/// its name where it is a declared one unchanged.
pub(crate) fn material_body(c: &mut Cursor) -> Result<(TexSpec, Option<String>)> {
    c.punct('{')?;
    let mut t = TexSpec::default();
    let mut name = None;
    let mut textured = false;
    if let Some(w) = c.word() {
        let found = match c.lookup(&w) {
            Some(super::values::Declared::Array(_)) => {
                // An element of an array of materials.
                c.next();
                let e = c.array_element(&w)?;
                c.unread(super::lexer::Tok::Ident(w.as_str().into()));
                e
            }
            d => d.cloned(),
        };
        match found {
            Some(super::values::Declared::Material(d, n)) => {
                c.next();
                c.used(&w);
                t = d;
                name = n;
                textured = true;
            }
            Some(d @ super::values::Declared::Unsupported { .. }) => {
                return c.err_here(super::objects::unsupported_use(c, &w, &d))
            }
            Some(_) if !is_material_item(&w) => {
                return c.err_here(format!("`{w}` is not a material"));
            }
            _ => {}
        }
    }
    while !c.eat_punct('}') {
        let pos = c.pos();
        match c.word().as_deref() {
            Some("texture") => {
                c.next();
                let (mut layer, n) = texture_body(c)?;
                if textured {
                    layer.over(std::mem::take(&mut t));
                    name = None;
                } else {
                    name = n;
                }
                t = layer;
                textured = true;
            }
            Some("interior") => {
                c.next();
                let i = interior_body(c)?;
                t.interior.merge(&i);
                name = None;
            }
            Some(w) if is_transform(w) => {
                // A material's transform moves its texture's patterns.
                let m = transform(c)?;
                t.move_patterns(&m.inverse());
                name = None;
            }
            Some(w) if is_look_block(w) => {
                let w = w.to_string();
                c.next();
                c.warn(
                    pos,
                    format!("`{w}` is left out: it changes only how the object looks"),
                );
                c.skip_block()?;
            }
            _ => return c.expected("`texture`, `interior` or `}` in a material"),
        }
    }
    Ok((t, name))
}

fn is_material_item(w: &str) -> bool {
    matches!(w, "texture" | "interior") || is_transform(w) || is_look_block(w)
}

/// The name of material `m` among the scene's: an equal one's, or a new
/// one's.
fn intern(s: &mut State, m: Material) -> String {
    if let Some((k, _)) = s.materials.iter().find(|(_, e)| *e == m) {
        return k.clone();
    }
    let k = format!("texture{}", s.materials.len() + 1);
    s.materials.push((k.clone(), m));
    k
}

/// Parses an object modifier if the next token starts one.
pub(crate) fn modifier(c: &mut Cursor, m: &mut Mods) -> Result<bool> {
    let pos = c.pos();
    match c.ident() {
        Some("translate" | "rotate" | "scale" | "matrix" | "transform") => {
            let t = transform(c)?;
            m.transform = Some(t * m.transform.unwrap_or(DAffine3::IDENTITY));
            m.since_texture = t * m.since_texture;
        }
        Some(kind @ ("bounded_by" | "clipped_by")) => {
            let is_clip = kind == "clipped_by";
            c.next();
            c.punct('{')?;
            while !c.eat_punct('}') {
                if c.eat_ident("clipped_by") || c.eat_ident("bounded_by") {
                    // `clipped_by { bounded_by }` and the reverse: the
                    // other already cuts as much.
                    continue;
                }
                let Some(w) = c.word() else {
                    return c.expected("an object or `}`");
                };
                if !(super::objects::is_object(&w) || super::objects::is_unsupported_object(&w)) {
                    return c.expected("an object or `}`");
                }
                let p = c.pos();
                c.next();
                let o = super::objects::object(c, &w, p)?;
                // The clip is where it is written: the transforms before it
                // move the object, not it (they are undone here, as the
                // whole object's transform applies to the cut last).
                let o = match m.transform {
                    Some(t) if t.matrix3.determinant() != 0.0 => transformed(o, &t.inverse()),
                    _ => o,
                };
                m.clip.push((o, is_clip));
            }
        }
        Some("sturm") => {
            // The root solver is ours to choose.
            c.next();
            c.optional_bool()?;
        }
        Some("no_shadow") => {
            c.next();
            m.no_shadow = true;
        }
        Some("no_image" | "no_reflection" | "double_illuminate" | "hollow") => {
            // Visibility flags are not modelled; hollow only matters to
            // media.
            let w = c.word().expect("a word");
            c.next();
            if w == "hollow" {
                c.optional_bool()?;
            } else {
                c.warn(
                    pos,
                    format!("`{w}` is left out: every object shows everywhere"),
                );
            }
        }
        Some("material") => {
            c.next();
            let (t, n) = material_body(c)?;
            m.texture = t;
            m.texture_name = n;
            m.textured = true;
            m.since_texture = DAffine3::IDENTITY;
        }
        Some(w) if is_look_block(w) => {
            let w = w.to_string();
            c.next();
            c.warn(
                pos,
                format!("`{w}` is left out: it changes only how the object looks"),
            );
            if c.is_punct('{') {
                c.skip_block()?;
            }
        }
        Some("texture") => {
            c.next();
            let (mut t, mut n) = texture_body(c)?;
            if m.textured {
                // A texture after another is a layer over it.
                t.over(std::mem::take(&mut m.texture));
                n = None;
            }
            m.textured = true;
            m.texture = t;
            m.texture_name = n;
            m.since_texture = DAffine3::IDENTITY;
        }
        Some("pigment") => {
            c.next();
            m.texture.pigment = Some(pigment_body(c)?);
            m.texture_name = None;
            m.since_texture = DAffine3::IDENTITY;
        }
        Some("finish") => {
            c.next();
            let f = finish_body(c)?;
            m.texture.finish.merge(&f);
            m.texture_name = None;
        }
        Some("normal") => {
            c.next();
            m.texture.normal = super::normal::normal_body(c)?;
            m.texture_name = None;
        }
        Some("interior") => {
            c.next();
            let i = interior_body(c)?;
            if i != InteriorSpec::default() {
                m.texture.interior.merge(&i);
                m.texture_name = None;
            }
        }
        Some("inverse") => {
            c.next();
            m.inverse = !m.inverse;
        }
        _ => return Ok(false),
    }
    Ok(true)
}

/// Applies the modifiers: texture to leaves without one, then the cut
/// by `clipped_by`/`bounded_by`, inverse, then the transform.
pub(crate) fn finish_object(c: &mut Cursor, mut node: Node, mods: Mods) -> Node {
    // Patterns of the parts move with the whole object's transform; this
    // object's own pattern with the transforms after its texture.
    if let Some(t) = &mods.transform {
        place_patterns(&mut c.s, &mut node, t);
    }
    if !mods.texture.is_empty() {
        let mut tex = mods.texture.clone();
        let mut declared = mods.texture_name.as_deref();
        let patterned = matches!(tex.pigment, Some(super::values::PigmentSpec::Pattern(_)))
            || tex.normal.is_some()
            || tex.texture_map.is_some();
        if patterned && mods.since_texture != DAffine3::IDENTITY {
            tex.move_patterns(&mods.since_texture.inverse());
            declared = None;
        }
        let name = material_name(&mut c.s, &tex, declared);
        fill_material(&mut c.s, &mut node, &name);
    }
    if mods.no_shadow {
        shadowless(&mut c.s, &mut node);
    }
    if !mods.clip.is_empty() {
        // A clip is drawn open, as POV-Ray draws it: the object's surface
        // inside the clip, with no caps. So is a bound of an infinite
        // object (POV-Ray's quartics and polys keep the surface inside
        // it). A finite object's bound only speeds POV-Ray up: it is left
        // out (cutting by it would give its faces where they meet the
        // object's, and its texture).
        let open = !super::extent::extent(&node).is_finite();
        let clips: Vec<_> = mods
            .clip
            .into_iter()
            .filter(|(_, is_clip)| *is_clip || open)
            .collect();
        if !clips.is_empty() {
            let clips: Vec<Node> = clips.into_iter().map(|b| b.0).collect();
            let clip = |part: Node| {
                let mut children = vec![part];
                children.extend(clips.iter().cloned());
                Node::Clip { children }
            };
            // POV-Ray's union shows each part's surface inside the clip,
            // the parts' insides too (a merge shows the outside of the
            // whole).
            node = match &mut node {
                Node::Union { children } if mods.union => Node::Union {
                    children: std::mem::take(children).into_iter().map(clip).collect(),
                },
                _ => clip(node),
            };
        }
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
pub(crate) fn transformed(mut node: Node, m: &DAffine3) -> Node {
    let (inner, child) = match &mut node {
        Node::Transform { transform, child } => (transform.to_affine(), child.clone()),
        _ => (DAffine3::IDENTITY, Arc::new(node)),
    };
    Node::Transform {
        transform: Transform::from_affine(&(*m * inner)),
        child,
    }
}

/// The name of a texture's material: its declared name, or a shared name
/// for equal anonymous textures.
pub(crate) fn material_name(s: &mut State, t: &TexSpec, declared: Option<&str>) -> String {
    let m = t.material(&s.default);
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

/// Moves the patterns of `node`'s materials by `t` (the map from the
/// node's space to its parent's): their leaves get materials whose
/// pattern is placed so. Shared subtrees with patterns are copied.
pub(crate) fn place_patterns(s: &mut State, node: &mut Node, t: &DAffine3) {
    if !s.materials.iter().any(|(_, m)| m.has_patterns()) {
        return;
    }
    let inv = t.inverse();
    let mut rename = |s: &mut State, name: &mut Option<String>| {
        let Some(n) = name.as_deref() else { return };
        let Some((_, m)) = s.materials.iter().find(|(k, _)| k == n) else {
            return;
        };
        if !m.has_patterns() {
            return;
        }
        let mut moved = m.clone();
        moved.move_patterns(&inv);
        *name = Some(intern(s, moved));
    };
    walk_materials(s, node, &mut rename);
}

/// Calls `f` on every leaf's material name (shared subtrees are copied).
fn walk_materials(s: &mut State, n: &mut Node, f: &mut dyn FnMut(&mut State, &mut Option<String>)) {
    match n {
        Node::Primitive(p) => f(s, &mut p.material),
        Node::Shape(l) => f(s, &mut l.material),
        Node::Blend { children }
        | Node::Union { children }
        | Node::Intersection { children }
        | Node::Clip { children }
        | Node::Difference { children }
        | Node::SmoothUnion { children, .. } => {
            children.iter_mut().for_each(|c| walk_materials(s, c, f))
        }
        Node::Complement { child } => walk_materials(s, child, f),
        Node::Transform { child, .. } | Node::Warp { child, .. } => {
            walk_materials(s, Arc::make_mut(child), f)
        }
    }
}

/// The name of the default material that casts no shadow: what a leaf of
/// a `no_shadow` object without a texture gets, until a texture around it
/// fills it (with a no-shadow copy of that texture).
const SHADOWLESS_DEFAULT: &str = "default_no_shadow";

/// Gives every leaf of `node` a copy of its material that casts no
/// shadow.
fn shadowless(s: &mut State, node: &mut Node) {
    walk_materials(s, node, &mut make_shadowless);
}

/// The no-shadow copy of the material `name` (of the `#default` texture
/// where `None`), registered if new.
fn make_shadowless(s: &mut State, name: &mut Option<String>) {
    let Some(n) = name.as_deref() else {
        if !s.materials.iter().any(|(k, _)| k == SHADOWLESS_DEFAULT) {
            let mut m = TexSpec::default().material(&s.default);
            m.no_shadow = true;
            s.materials.push((SHADOWLESS_DEFAULT.to_string(), m));
        }
        *name = Some(SHADOWLESS_DEFAULT.to_string());
        return;
    };
    let Some((_, m)) = s.materials.iter().find(|(k, _)| k == n) else {
        return;
    };
    if m.no_shadow {
        return;
    }
    let mut m = m.clone();
    m.no_shadow = true;
    *name = Some(intern(s, m));
}

/// Gives `name` to every leaf that has no material yet (a no-shadow copy
/// to a leaf of a `no_shadow` object).
fn fill_material(s: &mut State, n: &mut Node, name: &str) {
    walk_materials(s, n, &mut |s, m| match m.as_deref() {
        None => *m = Some(name.to_string()),
        Some(SHADOWLESS_DEFAULT) => {
            *m = Some(name.to_string());
            make_shadowless(s, m);
        }
        Some(_) => {}
    });
}

//! The values a scene binds to names and the specs textures build up:
//! below the cursor, which holds the declared names.

use super::lexer::Pos;
use super::source::Tokens;
use blobtree_field::Node;
use glam::{DAffine3, DVec3};
use std::rc::Rc;
use std::sync::Arc;
/// A float, a vector of 2 to 5 components (colours have 5: red, green,
/// blue, filter, transmit), or a string.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Val {
    Float(f64),
    Vector(Vec<f64>),
    Str(String),
}

impl Val {
    pub(crate) fn kind(&self) -> &'static str {
        match self {
            Val::Float(_) => "number",
            Val::Vector(_) => "vector",
            Val::Str(_) => "string",
        }
    }
}

/// A macro: its parameters and the token range of its body.
#[derive(Debug)]
pub(crate) struct MacroDef {
    pub params: Vec<String>,
    pub toks: Tokens,
    pub start: usize,
    pub end: usize,
}

/// A user function (`function(a, b) { ... }`): its parameters (x, y, z
/// by default) and the token range of its body, or the pattern or
/// pigment it reads (`function { pattern { } }`, `function { pigment { }
/// }`), whose body range is then empty.
#[derive(Debug)]
pub(crate) struct FunctionDef {
    pub params: Vec<String>,
    pub toks: Tokens,
    pub start: usize,
    pub end: usize,
    pub source: Option<FunctionSource>,
}

/// What a pattern or pigment function reads at its point.
#[derive(Debug)]
pub(crate) enum FunctionSource {
    /// A number: the pattern's value after its wave (no colour map).
    Pattern(blobtree_trace::Placed),
    /// A colour ⟨r, g, b, filter, transmit⟩.
    Pigment(blobtree_trace::Pigment),
}

impl FunctionSource {
    /// The function's value at `p`.
    pub(crate) fn at(&self, p: glam::DVec3) -> Val {
        match self {
            FunctionSource::Pattern(place) => Val::Float(place.value_at(p)),
            FunctionSource::Pigment(g) => {
                let c = g.rgbft_at(p);
                Val::Vector(vec![
                    c.colour.x, c.colour.y, c.colour.z, c.filter, c.transmit,
                ])
            }
        }
    }
}

/// An array: its dimensions and its elements, row-major, unset until
/// assigned.
#[derive(Clone, Debug)]
pub(crate) struct ArrayVal {
    pub dims: Vec<usize>,
    pub items: Vec<Option<Declared>>,
}

/// A value bound by `#declare`.
#[derive(Clone, Debug)]
pub(crate) enum Declared {
    Value(Val),
    Texture(TexSpec, Option<String>),
    /// A material: its texture (with the interior) and name.
    Material(TexSpec, Option<String>),
    /// An interior.
    Interior(InteriorSpec),
    Pigment(PigmentSpec),
    /// A normal (`None`: its pattern is left out).
    Normal(Option<Box<blobtree_trace::Normal>>),
    /// A `color_map`: `(value, rgbft)` entries.
    ColourMap(Vec<(f64, [f64; 5])>),
    /// A `sky_sphere`'s pigments.
    Sky(Vec<blobtree_trace::Pigment>),
    Finish(FinishSpec),
    Object(Arc<Node>),
    Transform(DAffine3),
    Macro(Rc<MacroDef>),
    Function(Rc<FunctionDef>),
    Array(Box<ArrayVal>),
    /// A declaration outside the renderable subset: kept so that only a
    /// use of it is an error, which then says why and where it was.
    Unsupported {
        what: String,
        at: Pos,
        message: String,
    },
}

impl Declared {
    pub(crate) fn kind(&self) -> &'static str {
        match self {
            Declared::Value(v) => v.kind(),
            Declared::Texture(..) => "texture",
            Declared::Material(..) => "material",
            Declared::Interior(_) => "interior",
            Declared::Pigment(_) => "pigment",
            Declared::Normal(_) => "normal",
            Declared::ColourMap(_) => "colour map",
            Declared::Sky(_) => "sky sphere",
            Declared::Finish(_) => "finish",
            Declared::Object(_) => "object",
            Declared::Transform(_) => "transform",
            Declared::Macro(_) => "macro",
            Declared::Function(_) => "function",
            Declared::Array(_) => "array",
            Declared::Unsupported { .. } => "declaration outside the supported subset",
        }
    }
}

/// A finish, each entry unset until given.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct FinishSpec {
    pub(crate) ambient: Option<f64>,
    pub(crate) diffuse: Option<f64>,
    pub(crate) specular: Option<f64>,
    pub(crate) roughness: Option<f64>,
    pub(crate) phong: Option<f64>,
    pub(crate) phong_size: Option<f64>,
    pub(crate) reflection: Option<f64>,
    pub(crate) brilliance: Option<f64>,
    pub(crate) metallic: Option<f64>,
    /// `reflection { min, max ... }`, where it varies with the angle
    /// (`reflection` then holds the max).
    pub(crate) variable_reflection: Option<Option<blobtree_trace::VariableReflection>>,
    pub(crate) conserve_energy: Option<bool>,
}

impl FinishSpec {
    pub(crate) fn merge(&mut self, o: &FinishSpec) {
        macro_rules! take {
            ($($f:ident),*) => { $( if o.$f.is_some() { self.$f = o.$f; } )* };
        }
        take!(
            ambient,
            diffuse,
            specular,
            roughness,
            phong,
            phong_size,
            reflection,
            brilliance,
            metallic,
            variable_reflection,
            conserve_energy
        );
    }
}

/// An interior: its index of refraction and fading, each unset until
/// given.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct InteriorSpec {
    pub(crate) ior: Option<f64>,
    pub(crate) fade_distance: Option<f64>,
    pub(crate) fade_power: Option<f64>,
    pub(crate) fade_colour: Option<DVec3>,
}

impl InteriorSpec {
    /// `o`'s items over these.
    pub(crate) fn merge(&mut self, o: &InteriorSpec) {
        self.ior = o.ior.or(self.ior);
        self.fade_distance = o.fade_distance.or(self.fade_distance);
        self.fade_power = o.fade_power.or(self.fade_power);
        self.fade_colour = o.fade_colour.or(self.fade_colour);
    }

    /// The fading, where a fade distance is given (POV-Ray's rule; power
    /// 0 and colour black by default).
    pub(crate) fn fade(&self) -> Option<blobtree_trace::Fade> {
        let distance = self.fade_distance.filter(|d| d.abs() > 1e-10)?;
        Some(blobtree_trace::Fade {
            distance,
            power: self.fade_power.unwrap_or(0.0),
            colour: self.fade_colour.unwrap_or(DVec3::ZERO),
        })
    }
}

/// A pigment: a plain colour or a pattern.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum PigmentSpec {
    /// A colour and its filter and transmit.
    Plain(DVec3, [f64; 2]),
    Pattern(Box<blobtree_trace::Pigment>),
}

impl PigmentSpec {
    /// The colour of consumers without positions.
    pub(crate) fn colour(&self) -> DVec3 {
        match self {
            PigmentSpec::Plain(c, _) => *c,
            PigmentSpec::Pattern(p) => p.mean(),
        }
    }
}

/// A texture: a pigment colour and a finish, unset parts default.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct TexSpec {
    pub(crate) pigment: Option<PigmentSpec>,
    /// `interior { }`.
    pub(crate) interior: InteriorSpec,
    pub(crate) normal: Option<Box<blobtree_trace::Normal>>,
    pub(crate) finish: FinishSpec,
    /// A pattern choosing whole textures, which then decide the rest.
    pub(crate) texture_map: Option<Box<blobtree_trace::TextureMap>>,
    /// The layers beneath this texture, nearest first: POV-Ray layers a
    /// texture written after another over it.
    pub(crate) below: Vec<TexSpec>,
}

impl TexSpec {
    pub(crate) fn is_empty(&self) -> bool {
        *self == TexSpec::default()
    }

    /// Moves the pigment's and the normal's patterns by `inv` (the
    /// inverse of a transform applied after them).
    pub(crate) fn move_patterns(&mut self, inv: &glam::DAffine3) {
        if let Some(PigmentSpec::Pattern(p)) = &mut self.pigment {
            p.move_by(inv);
        }
        if let Some(n) = &mut self.normal {
            n.place.to_pattern *= *inv;
        }
        if let Some(t) = &mut self.texture_map {
            t.move_by(inv);
        }
        self.below.iter_mut().for_each(|t| t.move_patterns(inv));
    }

    /// This texture laid over `lower` (and its own layers).
    pub(crate) fn over(&mut self, mut lower: TexSpec) {
        let mut below = std::mem::take(&mut lower.below);
        below.insert(0, lower);
        self.below = below;
    }

    /// Our material for POV-Ray's finish: `specular` is a Blinn highlight
    /// of exponent 1/roughness (default 0.05) as POV-Ray's, `phong` its
    /// Phong highlight of `phong_size` (default 40), reflection adds
    /// (`conserve_energy` matters only to transparency, which is left
    /// out). POV-Ray's defaults: black pigment,
    /// ambient 0.1, diffuse 0.6.
    pub(crate) fn material(&self, default: &TexSpec) -> blobtree_trace::Material {
        let mut m = self.layer(default);
        m.layers = self.below.iter().map(|t| t.layer(default)).collect();
        m
    }

    /// One layer's material, without the layers beneath.
    fn layer(&self, default: &TexSpec) -> blobtree_trace::Material {
        if let Some(t) = &self.texture_map {
            // The first entry stands for consumers without positions.
            let mut m = t.entries[0].1.clone();
            m.pigment = None;
            m.normal = None;
            m.texture_map = Some(t.clone());
            return m;
        }
        let mut f = default.finish.clone();
        f.merge(&self.finish);
        let f = &f;
        let pigment = self.pigment.as_ref().or(default.pigment.as_ref());
        blobtree_trace::Material {
            color: pigment.map_or(DVec3::ZERO, PigmentSpec::colour),
            pigment: match pigment {
                Some(PigmentSpec::Pattern(p)) => Some(p.clone()),
                _ => None,
            },
            normal: self.normal.clone().or_else(|| default.normal.clone()),
            specular: f.specular.unwrap_or(0.0),
            shininess: 1.0 / f.roughness.unwrap_or(0.05),
            phong: f.phong.unwrap_or(0.0),
            phong_size: f.phong_size.unwrap_or(40.0),
            brilliance: f.brilliance.unwrap_or(1.0),
            metallic: f.metallic.unwrap_or(0.0),
            reflection_rule: blobtree_trace::ReflectionRule::Add,
            filter: match pigment {
                Some(PigmentSpec::Plain(_, ft)) => ft[0],
                _ => 0.0,
            },
            transmit: match pigment {
                Some(PigmentSpec::Plain(_, ft)) => ft[1],
                _ => 0.0,
            },
            ior: self.interior.ior.or(default.interior.ior).unwrap_or(1.0),
            fade: self.interior.fade().or_else(|| default.interior.fade()),
            ambient: f.ambient.unwrap_or(0.1),
            diffuse: f.diffuse.unwrap_or(0.6),
            reflection: f.reflection.unwrap_or(0.0),
            texture_map: None,
            no_shadow: false,
            layers: Vec::new(),
            variable_reflection: f.variable_reflection.flatten(),
            conserve_energy: f.conserve_energy.unwrap_or(false),
        }
    }
}

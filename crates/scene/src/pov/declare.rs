//! What a declaration or a macro argument can hold: numbers, vectors,
//! colours and strings, objects, textures, pigments, finishes,
//! transforms, functions and arrays. A declaration outside the renderable
//! subset is kept as such: only using it is an error.

use super::cursor::{Cursor, Result};
use super::lexer::Tok;
use super::objects::{is_object, object};
use super::source::Tokens;
use super::texture::{finish_body, pigment_body, texture_body};
use super::transform::transform_block;
use super::values::{ArrayVal, Declared, FunctionDef, FunctionSource, PigmentSpec, Val};
use std::rc::Rc;
use std::sync::Arc;

/// Elements an array may have.
const MAX_ARRAY: usize = 1 << 20;

/// Keywords of declarable things the importer does not read: skipped as
/// balanced blocks and kept as [`Declared::Unsupported`].
fn is_block_keyword(w: &str) -> bool {
    matches!(
        w,
        "media"
            | "density"
            | "spline"
            | "pigment_map"
            | "normal_map"
            | "texture_map"
            | "slope_map"
            | "density_map"
            | "light_source"
            | "camera"
            | "fog"
            | "rainbow"
            | "photons"
            | "interior_texture"
            | "light_group"
    ) || super::objects::is_unsupported_object(w)
}

impl Cursor {
    /// The value of a declaration or macro argument; `name` is the name
    /// being declared (for a texture's material name).
    pub(crate) fn rvalue(&mut self, name: Option<&str>) -> Result<Declared> {
        let pos = self.pos();
        // A name declared as a number starts an expression: no keyword
        // tables to look through (`#declare I = I + 1;` a loop pass).
        self.peek();
        let number = matches!(
            self.held_token(),
            Some(Tok::Ident(w)) if matches!(self.lookup(w), Some(Declared::Value(Val::Float(_))))
        );
        if number {
            return Ok(Declared::Value(self.held(|c| c.expr())?));
        }
        let Some(w) = self.word() else {
            return Ok(Declared::Value(self.held(|c| c.expr())?));
        };
        let deferred = matches!(
            w.as_str(),
            "texture"
                | "material"
                | "interior"
                | "pigment"
                | "normal"
                | "sky_sphere"
                | "finish"
                | "transform"
                | "function"
                | "color_map"
                | "colour_map"
        ) || is_object(&w)
            || is_block_keyword(&w);
        if !deferred {
            // A declared non-value copies as it is: `#declare A = B;`.
            if let Some(d) = self.lookup(&w) {
                if !matches!(
                    d,
                    Declared::Value(_) | Declared::Array(_) | Declared::Function(_)
                ) {
                    let d = d.clone();
                    self.next();
                    return Ok(d);
                }
                if let Declared::Array(_) = d {
                    // A whole array, or one of its elements.
                    self.next();
                    if !self.is_punct('[') {
                        return Ok(self.lookup(&w).cloned().expect("looked up"));
                    }
                    return match &self.array_element(&w)? {
                        Some(Declared::Value(v)) => {
                            // An element in an expression: `A[i] * 2`.
                            self.pending = Some(v.clone());
                            Ok(Declared::Value(self.held(|c| c.expr())?))
                        }
                        Some(d) => Ok(d.clone()),
                        None => self.err(pos, format!("`{w}[..]` has not been given a value")),
                    };
                }
            }
            if w == "array" {
                self.next();
                return self.held(|c| c.array());
            }
            return Ok(Declared::Value(self.held(|c| c.expr())?));
        }
        let mark = self.mark();
        match self.declarable(&w, name) {
            Ok(d) => Ok(d),
            Err(e) => {
                // Outside the subset: skip it and keep why, if it can be
                // skipped as a block; else the error stands.
                if !self.reset(mark) {
                    return Err(e);
                }
                self.next();
                if !self.is_punct('{') {
                    return Err(e);
                }
                if self.skip_block().is_err() {
                    return Err(e);
                }
                // The other layers of a layered texture go with it.
                while w == "texture" && self.raw_is_word("texture") {
                    self.next();
                    if self.skip_block().is_err() {
                        return Err(e);
                    }
                }
                let file = &self.files.names[e.pos.file];
                Ok(Declared::Unsupported {
                    what: w.clone(),
                    at: pos,
                    message: format!("{} (at {file}:{}:{})", e.message, e.pos.line, e.pos.column),
                })
            }
        }
    }

    fn declarable(&mut self, w: &str, name: Option<&str>) -> Result<Declared> {
        let pos = self.pos();
        self.next();
        Ok(match w {
            "texture" => {
                let (mut t, mut n) = texture_body(self)?;
                // Each texture after the first is a layer over those
                // before.
                while self.raw_is_word("texture") {
                    self.next();
                    let (mut upper, _) = texture_body(self)?;
                    upper.over(t);
                    t = upper;
                    n = None;
                }
                Declared::Texture(t, n.or(name.map(str::to_string)))
            }
            "interior" => Declared::Interior(super::state::interior_body(self)?),
            "material" => {
                let (t, n) = super::state::material_body(self)?;
                Declared::Material(t, n.or(name.map(str::to_string)))
            }
            "pigment" => Declared::Pigment(pigment_body(self)?),
            "normal" => Declared::Normal(super::normal::normal_body(self)?),
            "sky_sphere" => Declared::Sky(super::texture::sky_sphere(self)?),
            "color_map" | "colour_map" => Declared::ColourMap(super::texture::colour_map(self)?),
            "finish" => Declared::Finish(finish_body(self)?),
            "transform" => Declared::Transform(transform_block(self)?),
            "function" => self.function_def()?,
            _ if is_object(w) => Declared::Object(Arc::new(object(self, w, pos)?)),
            _ => return self.err(pos, format!("`{w}` is not in the supported POV-Ray subset")),
        })
    }

    /// `function [(params)] { body }`: the body is kept as tokens and read
    /// when the function is called.
    fn function_def(&mut self) -> Result<Declared> {
        let mut params = Vec::new();
        if self.eat_punct('(') {
            loop {
                let (p, _) = self.raw_name("a parameter name")?;
                params.push(p);
                if self.eat_punct(')') {
                    break;
                }
                self.punct(',')?;
            }
        } else {
            params = vec!["x".into(), "y".into(), "z".into()];
        }
        let open = self.pos();
        self.punct('{')?;
        // (Looked at raw: a peek would move the body's start.)
        let source = ["pattern", "pigment"]
            .into_iter()
            .find(|w| self.raw_is_word(w));
        if let Some(w) = source {
            // A pattern's value or a pigment's colour at the point.
            let at = self.pos();
            self.next();
            let spec = pigment_body(self)?;
            self.punct('}')?;
            let source = match (w, spec) {
                ("pigment", spec) => FunctionSource::Pigment(super::texture::as_pigment(spec)),
                (_, PigmentSpec::Pattern(p)) => FunctionSource::Pattern(p.place),
                (_, PigmentSpec::Plain(..)) => {
                    return self.err(at, "a `pattern` function needs a pattern, not a colour")
                }
            };
            return Ok(Declared::Function(Rc::new(FunctionDef {
                params,
                toks: self.top_frame().toks.clone(),
                start: 0,
                end: 0,
                source: Some(source),
            })));
        }
        let toks: Tokens = self.top_frame().toks.clone();
        let start = self.top_frame().i;
        self.skip_to_close(open)?;
        if !Rc::ptr_eq(&toks, &self.top_frame().toks) {
            return self.err(open, "a function's body must lie in one file or macro");
        }
        let end = self.top_frame().i - 1;
        Ok(Declared::Function(Rc::new(FunctionDef {
            params,
            toks,
            start,
            end,
            source: None,
        })))
    }

    /// `array[n]...[m] [{ items }]`.
    fn array(&mut self) -> Result<Declared> {
        let pos = self.pos();
        let mut dims = Vec::new();
        while self.is_punct('[') {
            self.next();
            let n = self.float()?;
            self.punct(']')?;
            if !(n >= 1.0 && n <= MAX_ARRAY as f64) {
                return self.err(
                    pos,
                    format!("an array dimension of {n}: expected 1 to {MAX_ARRAY}"),
                );
            }
            dims.push(n as usize);
        }
        if dims.is_empty() {
            return self.expected("`[` and the array's size");
        }
        let total = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
        let Some(total) = total.filter(|&t| t <= MAX_ARRAY) else {
            return self.err(pos, format!("an array of more than {MAX_ARRAY} elements"));
        };
        self.make(pos, total, &format!("an array of {total} elements"))?;
        let mut items = vec![None; total];
        if self.is_punct('{') {
            let mut k = 0;
            self.array_items(&dims, &mut items, &mut k)?;
            if k != total {
                return self.err(pos, format!("the array has {total} elements, {k} given"));
            }
        }
        Ok(Declared::Array(Box::new(ArrayVal { dims, items })))
    }

    fn array_items(
        &mut self,
        dims: &[usize],
        items: &mut [Option<Declared>],
        k: &mut usize,
    ) -> Result<()> {
        self.punct('{')?;
        for i in 0..dims[0] {
            if i > 0 {
                self.punct(',')?;
            }
            if dims.len() > 1 {
                self.array_items(&dims[1..], items, k)?;
            } else {
                items[*k] = Some(self.rvalue(None)?);
                *k += 1;
            }
        }
        self.comma();
        self.punct('}')
    }
}

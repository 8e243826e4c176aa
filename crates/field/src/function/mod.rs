//! Function leaves: a user's own expression `f(x, y, z)` as a solid, with
//! its surface at `f = 0` and its inside where `f < 0` (POV-Ray's
//! isosurface and signed-distance conventions alike).
//!
//! The expression is parsed with errors located inside the string, then
//! lowered to a [`tape`] that one generic evaluator runs four ways: values,
//! forward-mode gradients, interval bounds over a box, and interval slopes
//! along a ray's direction. Those bounds are what the tracer and the
//! mesher need: no `max_gradient` has to be guessed. Over a box, the
//! branches of `min`, `max` and `if` that cannot win are dropped from the
//! tape ([`Function::restricted`]), the way fidget simplifies its tapes.
//!
//! ```
//! use blobtree_field::{Function, glam::DVec3};
//!
//! let f = Function::new("hypot(x, z) - r + 0*y").with_param("r", 2.0);
//! let tape = f.compile().unwrap();
//! assert_eq!(tape.value(DVec3::new(3.0, 0.0, 0.0)), 1.0);
//! ```

mod lower;
pub(crate) mod num;
mod parse;
mod steps;
mod tape;

use crate::{Aabb, Interval};
use glam::DVec3;
use num::Jet;
use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

pub use lower::BUILTINS;
pub use parse::MAX_NESTING;
pub use tape::MAX_INSTRUCTIONS;

/// A user's function as a solid: `f(x, y, z) ≤ 0` inside, optionally cut
/// to a box (then closed by it, as POV-Ray's `contained_by`).
///
/// The fields are private because the compiled tape is kept with them:
/// every change goes through a method that drops it.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Function {
    /// The expression in x, y, z, t, the parameters and `pi`: `+ - * / % ^`,
    /// comparisons (1 or 0), `& |  !`, and the functions of [`BUILTINS`].
    expr: String,
    /// Named numbers the expression uses; animation tracks can drive them
    /// (`tree.shape.params.r`).
    #[cfg_attr(feature = "serde", serde(default))]
    params: BTreeMap<String, f64>,
    /// Sub-functions, each `name(a, b) = expression`; one may call those
    /// declared before or after it, but none may recurse.
    #[cfg_attr(feature = "serde", serde(default))]
    functions: Vec<String>,
    /// Keep only the part inside this box.
    #[cfg_attr(feature = "serde", serde(default))]
    clip: Option<Aabb>,
    /// The value of `t`: the scene's time in seconds, set for each frame.
    #[cfg_attr(feature = "serde", serde(default))]
    time: f64,
    #[cfg_attr(feature = "serde", serde(skip))]
    compiled: Compiled,
}

/// The compiled tape, made on first use and shared by clones.
#[derive(Clone, Debug, Default)]
struct Compiled(Arc<OnceLock<Result<Arc<FunctionTape>, FunctionError>>>);

impl PartialEq for Function {
    /// Equal source, equal function (the cache is not compared).
    fn eq(&self, o: &Function) -> bool {
        self.expr == o.expr
            && self.params == o.params
            && self.functions == o.functions
            && self.clip == o.clip
            && self.time == o.time
    }
}

/// Which text an error is in.
#[derive(Clone, Debug, PartialEq)]
pub enum FunctionPart {
    /// The main expression.
    Expr,
    /// Sub-function i.
    Function(usize),
    /// Parameter of that name.
    Param(String),
}

/// A function that cannot be compiled: where and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct FunctionError {
    /// The text it is in.
    pub part: FunctionPart,
    /// Byte offset in that text.
    pub at: usize,
    /// What is wrong and what was expected.
    pub message: String,
}

impl Function {
    /// A function of the expression, with no parameters, sub-functions or
    /// clip box.
    pub fn new(expr: impl Into<String>) -> Function {
        Function {
            expr: expr.into(),
            params: BTreeMap::new(),
            functions: Vec::new(),
            clip: None,
            time: 0.0,
            compiled: Compiled::default(),
        }
    }

    /// The compiled tape, compiling it on first use.
    pub fn compile(&self) -> Result<&Arc<FunctionTape>, &FunctionError> {
        self.compiled
            .0
            .get_or_init(|| self.build().map(Arc::new))
            .as_ref()
    }

    /// With parameter `name` set to `value`.
    pub fn with_param(mut self, name: impl Into<String>, value: f64) -> Function {
        self.params.insert(name.into(), value);
        self.edited()
    }

    /// With a sub-function `name(a, b) = expression` added.
    pub fn with_function(mut self, definition: impl Into<String>) -> Function {
        self.functions.push(definition.into());
        self.edited()
    }

    /// Cut to a box.
    pub fn with_clip(mut self, clip: Option<Aabb>) -> Function {
        self.clip = clip;
        self.edited()
    }

    /// With `t` at `time` seconds.
    pub fn at_time(mut self, time: f64) -> Function {
        self.time = time;
        self.edited()
    }

    /// The expression.
    pub fn expr(&self) -> &str {
        &self.expr
    }

    /// The parameters.
    pub fn params(&self) -> &BTreeMap<String, f64> {
        &self.params
    }

    /// The sub-functions' definitions.
    pub fn functions(&self) -> &[String] {
        &self.functions
    }

    /// The clip box, if any.
    pub fn clip(&self) -> Option<Aabb> {
        self.clip
    }

    /// The value of `t`.
    pub fn time(&self) -> f64 {
        self.time
    }

    fn edited(mut self) -> Function {
        self.compiled = Compiled::default();
        self
    }

    fn build(&self) -> Result<FunctionTape, FunctionError> {
        for (name, v) in &self.params {
            let bad = |message: String| FunctionError {
                part: FunctionPart::Param(name.clone()),
                at: 0,
                message,
            };
            let ident = name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
                && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !ident {
                return Err(bad(format!(
                    "`{name}` is not a name: expected letters, digits and `_`"
                )));
            }
            if ["x", "y", "z", "t", "pi"].contains(&name.as_str()) {
                return Err(bad(format!("`{name}` is taken by the language")));
            }
            if !v.is_finite() {
                return Err(bad(format!("expected a finite number, got {v}")));
            }
        }
        let syntax = |part: FunctionPart| {
            move |e: parse::SyntaxError| FunctionError {
                part: part.clone(),
                at: e.at,
                message: e.message,
            }
        };
        let mut defs = Vec::with_capacity(self.functions.len());
        for (i, text) in self.functions.iter().enumerate() {
            defs.push(parse::definition(text).map_err(syntax(FunctionPart::Function(i)))?);
        }
        let ast = parse::expression(&self.expr).map_err(syntax(FunctionPart::Expr))?;
        let scope = lower::Scope {
            params: &self.params,
            time: self.time,
            defs: &defs,
        };
        let (ssa, out) = lower::lower(&scope, &ast).map_err(|e| FunctionError {
            part: e.def.map_or(FunctionPart::Expr, FunctionPart::Function),
            at: e.error.at,
            message: e.error.message,
        })?;
        Ok(FunctionTape {
            tape: tape::Tape::new(&ssa, out),
        })
    }

    /// The function restricted to a box: the same values there, with the
    /// branches the box decides dropped from its tape.
    pub fn restricted(&self, b: &Aabb) -> Function {
        let Ok(t) = self.compile() else {
            return self.clone();
        };
        match t.tape.simplify(&interval_vars(b)) {
            None => self.clone(),
            Some(tape) => {
                let mut f = self.clone();
                let cell = OnceLock::new();
                let _ = cell.set(Ok(Arc::new(FunctionTape { tape })));
                f.compiled = Compiled(Arc::new(cell));
                f
            }
        }
    }
}

fn interval_vars(b: &Aabb) -> [Jet<Interval, 0>; 3] {
    std::array::from_fn(|i| Jet {
        v: Interval::new(b.min[i], b.max[i]),
        d: [],
    })
}

/// A compiled function: values, gradients and bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct FunctionTape {
    tape: tape::Tape,
}

impl FunctionTape {
    /// Instructions in the tape (after sharing, folding and any
    /// simplification).
    pub fn len(&self) -> usize {
        self.tape.len()
    }

    /// Whether the tape is empty (never: it holds at least its result).
    pub fn is_empty(&self) -> bool {
        self.tape.len() == 0
    }

    /// `f(p)`; NaN (0/0, ∞ − ∞) reads as +∞, outside.
    #[inline]
    pub fn value(&self, p: DVec3) -> f64 {
        let v = self.tape.value(p.to_array());
        if v.is_nan() {
            f64::INFINITY
        } else {
            v
        }
    }

    /// [`FunctionTape::value`] at many points, the tape run over chunks of
    /// them at once.
    pub fn values(&self, pts: &[DVec3], out: &mut [f64]) {
        self.tape.values(pts, out);
        out.iter_mut()
            .filter(|v| v.is_nan())
            .for_each(|v| *v = f64::INFINITY);
    }

    /// `f(p)` and its gradient, by forward-mode derivatives.
    pub fn value_and_gradient(&self, p: DVec3) -> (f64, DVec3) {
        let vars = [0, 1, 2].map(|i| {
            let mut d = [0.0; 3];
            d[i] = 1.0;
            Jet::<f64, 3> { v: p[i], d }
        });
        let r = self.tape.run(&vars).0;
        if r.v.is_nan() {
            return (f64::INFINITY, DVec3::ZERO);
        }
        let g = DVec3::from_array(r.d);
        (r.v, if g.is_finite() { g } else { DVec3::ZERO })
    }

    /// An interval holding `f` over the box.
    pub fn bound(&self, b: &Aabb) -> Interval {
        let (r, lost) = self.tape.run(&interval_vars(b));
        nan_is_outside(r.v, lost)
    }

    /// Intervals holding `f` over the box and its derivative along `dir`
    /// (a direction known to within intervals, as through a warp).
    pub fn bound_slope(&self, b: &Aabb, dir: &[Interval; 3]) -> (Interval, Interval) {
        let vars = std::array::from_fn(|i| Jet::<Interval, 1> {
            v: Interval::new(b.min[i], b.max[i]),
            d: [dir[i]],
        });
        let (r, lost) = self.tape.run(&vars);
        if lost {
            return (nan_is_outside(r.v, true), Interval::ANY);
        }
        (r.v, r.d[0])
    }
}

/// A point of a box where some step was unknowable may give NaN, which
/// [`FunctionTape::value`] reads as +∞: the bound must hold it.
fn nan_is_outside(r: Interval, lost: bool) -> Interval {
    if r.lo.is_nan() || r.hi.is_nan() {
        Interval::ANY
    } else if lost {
        Interval::new(r.lo, f64::INFINITY)
    } else {
        r
    }
}

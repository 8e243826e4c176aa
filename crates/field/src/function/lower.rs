//! From syntax to tape: names resolved (x, y, z, t, parameters, `pi`,
//! sub-function arguments), calls checked against the built-ins and the
//! declared sub-functions, sub-functions inlined (each distinct call
//! once), and integer powers written as products.

use super::parse::{Ast, AstKind, Definition, SyntaxError};
use super::tape::{Bin, Builder, Inst, Un, MAX_INSTRUCTIONS};
use crate::noise::Generator;
use std::collections::{BTreeMap, HashMap};

/// Where names come from while lowering.
pub struct Scope<'a> {
    pub params: &'a BTreeMap<String, f64>,
    pub time: f64,
    pub defs: &'a [Definition],
}

/// A lowering error: which text (the expression, or sub-function i) and
/// where in it.
pub struct LowerError {
    pub def: Option<usize>,
    pub error: SyntaxError,
}

struct Lower<'a> {
    scope: &'a Scope<'a>,
    b: Builder,
    /// Inlined calls: (sub-function, argument results) to its result.
    memo: HashMap<(usize, Vec<u32>), u32>,
    /// Sub-functions being inlined, innermost last.
    active: Vec<usize>,
}

/// The built-in functions and their argument counts (`min`, `max`: 2 or
/// more; `select`: 3 or 4).
pub const BUILTINS: [(&str, usize); 28] = [
    ("sqrt", 1),
    ("exp", 1),
    ("ln", 1),
    ("log", 1),
    ("sin", 1),
    ("cos", 1),
    ("tan", 1),
    ("asin", 1),
    ("acos", 1),
    ("atan", 1),
    ("abs", 1),
    ("floor", 1),
    ("ceil", 1),
    ("int", 1),
    ("sqr", 1),
    ("degrees", 1),
    ("radians", 1),
    ("atan2", 2),
    ("pow", 2),
    ("mod", 2),
    ("div", 2),
    ("hypot", 2),
    ("min", 2),
    ("max", 2),
    ("select", 3),
    ("if", 3),
    ("clamp", 3),
    ("noise3d", 3),
];

/// Lowers the expression; returns the builder's instructions and the result.
pub fn lower(scope: &Scope, expr: &Ast) -> Result<(Vec<Inst>, u32), LowerError> {
    for (i, d) in scope.defs.iter().enumerate() {
        let clash = |what: &str| LowerError {
            def: Some(i),
            error: SyntaxError {
                at: d.name_at,
                message: format!("`{}` is {what}; give the function another name", d.name),
            },
        };
        if BUILTINS.iter().any(|(n, _)| *n == d.name) {
            return Err(clash("a built-in function"));
        }
        if scope.defs[..i].iter().any(|e| e.name == d.name) {
            return Err(clash("declared twice"));
        }
    }
    let mut l = Lower {
        scope,
        b: Builder::default(),
        memo: HashMap::new(),
        active: Vec::new(),
    };
    let out = l.node(expr, &[], None)?;
    Ok((l.b.ssa, out))
}

impl Lower<'_> {
    fn fail(&self, def: Option<usize>, at: usize, message: String) -> LowerError {
        LowerError {
            def,
            error: SyntaxError { at, message },
        }
    }

    fn push(&mut self, inst: Inst, def: Option<usize>, at: usize) -> Result<u32, LowerError> {
        self.b.push(inst).ok_or_else(|| {
            self.fail(
                def,
                at,
                format!("the function needs more than {MAX_INSTRUCTIONS} instructions"),
            )
        })
    }

    fn konst(&mut self, c: f64, def: Option<usize>, at: usize) -> Result<u32, LowerError> {
        self.push(Inst::Const(c), def, at)
    }

    /// Lowers `a` with `args` bound (inside sub-function `def`).
    fn node(
        &mut self,
        a: &Ast,
        args: &[(String, u32)],
        def: Option<usize>,
    ) -> Result<u32, LowerError> {
        let at = a.at;
        match &a.kind {
            AstKind::Num(v) => self.konst(*v, def, at),
            AstKind::Name(n) => {
                if let Some((_, id)) = args.iter().find(|(k, _)| k == n) {
                    return Ok(*id);
                }
                match n.as_str() {
                    "x" => return self.push(Inst::Var(0), def, at),
                    "y" => return self.push(Inst::Var(1), def, at),
                    "z" => return self.push(Inst::Var(2), def, at),
                    "t" => return self.konst(self.scope.time, def, at),
                    _ => {}
                }
                if let Some(v) = self.scope.params.get(n) {
                    return self.konst(*v, def, at);
                }
                if n == "pi" {
                    return self.konst(std::f64::consts::PI, def, at);
                }
                let mut known = vec!["x", "y", "z", "t", "pi"];
                known.extend(args.iter().map(|(k, _)| k.as_str()));
                known.extend(self.scope.params.keys().map(|k| k.as_str()));
                let hint = if BUILTINS.iter().any(|(b, _)| b == n)
                    || self.scope.defs.iter().any(|d| &d.name == n)
                {
                    format!("; `{n}` is a function: call it as `{n}(...)`")
                } else {
                    String::new()
                };
                Err(self.fail(
                    def,
                    at,
                    format!(
                        "unknown name `{n}`: expected one of {}{hint}",
                        known.join(", ")
                    ),
                ))
            }
            AstKind::Unary(op, e) => {
                let e = self.node(e, args, def)?;
                match op {
                    '-' => self.push(Inst::Un(Un::Neg, e), def, at),
                    '!' => self.push(Inst::Un(Un::Not, e), def, at),
                    _ => Ok(e),
                }
            }
            AstKind::Binary(op, l, r) => {
                let (l, r) = (self.node(l, args, def)?, self.node(r, args, def)?);
                let bin = |o| Inst::Bin(o, l, r);
                let inst = match *op {
                    "+" => bin(Bin::Add),
                    "-" => bin(Bin::Sub),
                    "*" => bin(Bin::Mul),
                    "/" => bin(Bin::Div),
                    "%" => bin(Bin::Mod),
                    "^" => return self.power(l, r, def, at),
                    "<" => bin(Bin::Lt),
                    "<=" => bin(Bin::Le),
                    ">" => Inst::Bin(Bin::Lt, r, l),
                    ">=" => Inst::Bin(Bin::Le, r, l),
                    "==" => bin(Bin::Eq),
                    "!=" => bin(Bin::Ne),
                    "&" | "&&" => bin(Bin::And),
                    _ => bin(Bin::Or),
                };
                self.push(inst, def, at)
            }
            AstKind::Call(name, call_args) => self.call(name, call_args, args, def, at),
        }
    }

    /// `a ^ b`: a product for small integer constants, else `exp(b ln a)`.
    fn power(&mut self, a: u32, b: u32, def: Option<usize>, at: usize) -> Result<u32, LowerError> {
        if let Inst::Const(n) = self.b.ssa[b as usize] {
            if n == n.trunc() && n.abs() <= 64.0 {
                return match n as i32 {
                    0 => self.konst(1.0, def, at),
                    1 => Ok(a),
                    2 => self.push(Inst::Un(Un::Square, a), def, at),
                    k => self.push(Inst::Powi(a, k), def, at),
                };
            }
            if n == 0.5 {
                return self.push(Inst::Un(Un::Sqrt, a), def, at);
            }
        }
        self.push(Inst::Bin(Bin::Pow, a, b), def, at)
    }

    fn call(
        &mut self,
        name: &str,
        call_args: &[Ast],
        args: &[(String, u32)],
        def: Option<usize>,
        at: usize,
    ) -> Result<u32, LowerError> {
        let mut v = Vec::with_capacity(call_args.len());
        for a in call_args {
            v.push(self.node(a, args, def)?);
        }
        if let Some(i) = self.scope.defs.iter().position(|d| d.name == name) {
            let d = &self.scope.defs[i];
            if v.len() != d.args.len() {
                return Err(self.fail(
                    def,
                    at,
                    format!(
                        "`{name}` takes {} argument(s) ({}), given {}",
                        d.args.len(),
                        d.args.join(", "),
                        v.len()
                    ),
                ));
            }
            if self.active.contains(&i) {
                return Err(self.fail(
                    def,
                    at,
                    format!("`{name}` calls itself: sub-functions may not recurse"),
                ));
            }
            if let Some(&r) = self.memo.get(&(i, v.clone())) {
                return Ok(r);
            }
            let bound: Vec<(String, u32)> = d.args.iter().cloned().zip(v.iter().copied()).collect();
            self.active.push(i);
            let r = self.node(&d.body, &bound, Some(i))?;
            self.active.pop();
            self.memo.insert((i, v), r);
            return Ok(r);
        }
        let Some(&(_, arity)) = BUILTINS.iter().find(|(n, _)| *n == name) else {
            let mut known: Vec<&str> = BUILTINS.iter().map(|(n, _)| *n).collect();
            known.extend(self.scope.defs.iter().map(|d| d.name.as_str()));
            return Err(self.fail(
                def,
                at,
                format!(
                    "unknown function `{name}`: expected one of {}",
                    known.join(", ")
                ),
            ));
        };
        let variadic = matches!(name, "min" | "max");
        let ok = match name {
            "min" | "max" => v.len() >= 2,
            "select" | "noise3d" => v.len() == 3 || v.len() == 4,
            _ => v.len() == arity,
        };
        if !ok {
            let want = if variadic {
                "2 or more".to_string()
            } else if name == "select" || name == "noise3d" {
                "3 or 4".to_string()
            } else {
                arity.to_string()
            };
            return Err(self.fail(
                def,
                at,
                format!("`{name}` takes {want} argument(s), given {}", v.len()),
            ));
        }
        let un = |o| Inst::Un(o, v[0]);
        let inst = match name {
            "sqrt" => un(Un::Sqrt),
            "exp" => un(Un::Exp),
            "ln" => un(Un::Ln),
            "log" => {
                let l = self.push(un(Un::Ln), def, at)?;
                let k = self.konst(std::f64::consts::LOG10_E, def, at)?;
                Inst::Bin(Bin::Mul, l, k)
            }
            "sin" => un(Un::Sin),
            "cos" => un(Un::Cos),
            "tan" => un(Un::Tan),
            "asin" => un(Un::Asin),
            "acos" => un(Un::Acos),
            "atan" => un(Un::Atan),
            "abs" => un(Un::Abs),
            "floor" => un(Un::Floor),
            "ceil" => un(Un::Ceil),
            "int" => un(Un::Trunc),
            "sqr" => un(Un::Square),
            "degrees" | "radians" => {
                let f = if name == "degrees" {
                    180.0 / std::f64::consts::PI
                } else {
                    std::f64::consts::PI / 180.0
                };
                let k = self.konst(f, def, at)?;
                Inst::Bin(Bin::Mul, v[0], k)
            }
            "atan2" => Inst::Bin(Bin::Atan2, v[0], v[1]),
            "pow" => return self.power(v[0], v[1], def, at),
            "mod" => Inst::Bin(Bin::Mod, v[0], v[1]),
            "div" => {
                let q = self.push(Inst::Bin(Bin::Div, v[0], v[1]), def, at)?;
                Inst::Un(Un::Trunc, q)
            }
            "hypot" => {
                let a = self.push(Inst::Un(Un::Square, v[0]), def, at)?;
                let b = self.push(Inst::Un(Un::Square, v[1]), def, at)?;
                let s = self.push(Inst::Bin(Bin::Add, a, b), def, at)?;
                Inst::Un(Un::Sqrt, s)
            }
            "min" | "max" => {
                let op = if name == "min" { Bin::Min } else { Bin::Max };
                let mut acc = v[0];
                for &x in &v[1..v.len() - 1] {
                    acc = self.push(Inst::Bin(op, acc, x), def, at)?;
                }
                Inst::Bin(op, acc, v[v.len() - 1])
            }
            "if" => Inst::Select(v[0], v[1], v[2]),
            // POV-Ray's noise (its `f_noise3d`), by generator 2 (POV-Ray
            // 3.7's default) unless a fourth argument names 1 or 3.
            "noise3d" => {
                let generator = match v.get(3).map(|&g| &self.b.ssa[g as usize]) {
                    None => Generator::RangeCorrected,
                    Some(Inst::Const(g)) if *g == 2.0 => Generator::RangeCorrected,
                    Some(Inst::Const(g)) if *g == 1.0 => Generator::Original,
                    Some(Inst::Const(g)) if *g == 3.0 => Generator::Perlin,
                    Some(_) => {
                        return Err(self.fail(
                            def,
                            at,
                            "`noise3d`'s fourth argument is POV-Ray's noise generator: \
                             a constant 1, 2 or 3"
                                .to_string(),
                        ))
                    }
                };
                Inst::Noise(v[0], v[1], v[2], generator)
            }
            "clamp" => {
                let lo = self.push(Inst::Bin(Bin::Max, v[0], v[1]), def, at)?;
                Inst::Bin(Bin::Min, lo, v[2])
            }
            // POV-Ray's select(A, B, C[, D]): B where A < 0, C where A = 0
            // (or A ≥ 0 with three arguments), D where A > 0.
            _ => {
                let zero = self.konst(0.0, def, at)?;
                let neg = self.push(Inst::Bin(Bin::Lt, v[0], zero), def, at)?;
                let rest = if v.len() == 4 {
                    let is_zero = self.push(Inst::Bin(Bin::Eq, v[0], zero), def, at)?;
                    self.push(Inst::Select(is_zero, v[2], v[3]), def, at)?
                } else {
                    v[2]
                };
                Inst::Select(neg, v[1], rest)
            }
        };
        self.push(inst, def, at)
    }
}

//! SDL expressions: numbers, vectors `<a, b, c>`, `x`/`y`/`z`, `pi`,
//! declared names (and the animation values `clock`, `frame_number`, ...),
//! `+ - * /`, parentheses, and the float and vector functions of the SDL
//! reference (`sin`, `pow`, `min`, `mod`, `select`, `vlength`, `vcross`, ...).

use super::cursor::{Cursor, Result};
use super::lexer::{Pos, Tok};
use super::values::{Declared, Val};

impl Cursor {
    pub fn expr(&mut self) -> Result<Val> {
        let mut a = self.term()?;
        loop {
            let op = match self.peek() {
                Tok::Punct(c @ ('+' | '-')) => *c,
                _ => return Ok(a),
            };
            let pos = self.pos();
            self.next();
            let b = self.term()?;
            a = self.binary(op, a, b, pos)?;
        }
    }

    fn term(&mut self) -> Result<Val> {
        let mut a = self.factor()?;
        loop {
            let op = match self.peek() {
                Tok::Punct(c @ ('*' | '/')) => *c,
                _ => return Ok(a),
            };
            let pos = self.pos();
            self.next();
            let b = self.factor()?;
            a = self.binary(op, a, b, pos)?;
        }
    }

    fn binary(&self, op: char, a: Val, b: Val, pos: Pos) -> Result<Val> {
        let f = |x: f64, y: f64| match op {
            '+' => x + y,
            '-' => x - y,
            '*' => x * y,
            _ => x / y,
        };
        Ok(match (a, b) {
            (Val::Float(x), Val::Float(y)) => Val::Float(f(x, y)),
            (Val::Float(x), Val::Vector(v)) => Val::Vector(v.iter().map(|&y| f(x, y)).collect()),
            (Val::Vector(v), Val::Float(y)) => Val::Vector(v.iter().map(|&x| f(x, y)).collect()),
            (Val::Vector(u), Val::Vector(v)) => {
                if u.len() != v.len() {
                    return self.err(
                        pos,
                        format!(
                            "cannot combine vectors of {} and {} components",
                            u.len(),
                            v.len()
                        ),
                    );
                }
                Val::Vector(u.iter().zip(&v).map(|(&x, &y)| f(x, y)).collect())
            }
        })
    }
}

/// Nesting of parentheses, signs and vectors an expression may have:
/// refused where it is passed, rather than overflowing the stack.
const MAX_NESTING: usize = 256;

impl Cursor {
    fn factor(&mut self) -> Result<Val> {
        if self.depth >= MAX_NESTING {
            return self.err(
                self.pos(),
                format!("an expression nested deeper than {MAX_NESTING} levels"),
            );
        }
        self.depth += 1;
        let v = self.factor_body();
        self.depth -= 1;
        v
    }

    fn factor_body(&mut self) -> Result<Val> {
        let (tok, pos) = self.next();
        match tok {
            Tok::Number(v) => Ok(Val::Float(v)),
            Tok::Punct('-') => Ok(match self.factor()? {
                Val::Float(v) => Val::Float(-v),
                Val::Vector(v) => Val::Vector(v.iter().map(|c| -c).collect()),
            }),
            Tok::Punct('+') => self.factor(),
            Tok::Punct('(') => {
                let v = self.expr()?;
                self.punct(')')?;
                Ok(v)
            }
            Tok::Punct('<') => {
                let mut v = Vec::new();
                loop {
                    v.push(self.float()?);
                    if self.eat_punct('>') {
                        break;
                    }
                    if !self.eat_punct(',') {
                        return self.expected("`,` or `>` in a vector");
                    }
                }
                // Vectors have 2 to 5 components; a matrix literal has 12.
                if !(2..=5).contains(&v.len()) && v.len() != 12 {
                    return self.err(
                        pos,
                        format!(
                            "a vector has 2 to 5 components (a matrix 12), this one has {}",
                            v.len()
                        ),
                    );
                }
                Ok(Val::Vector(v))
            }
            Tok::Ident(name) => match name.as_str() {
                "x" => Ok(Val::Vector(vec![1.0, 0.0, 0.0])),
                "y" => Ok(Val::Vector(vec![0.0, 1.0, 0.0])),
                "z" => Ok(Val::Vector(vec![0.0, 0.0, 1.0])),
                "pi" => Ok(Val::Float(std::f64::consts::PI)),
                "on" | "true" | "yes" => Ok(Val::Float(1.0)),
                "off" | "false" | "no" => Ok(Val::Float(0.0)),
                _ => match self.names.get(&name) {
                    Some(Declared::Value(v)) => Ok(v.clone()),
                    Some(other) => self.err(
                        pos,
                        format!(
                            "`{name}` is a declared {}, expected a number or vector",
                            other.kind()
                        ),
                    ),
                    None if self.is_punct('(') => self.call(&name, pos),
                    None => self.err(
                        pos,
                        format!("`{name}` is not declared: expected a number or vector"),
                    ),
                },
            },
            t => self.err(
                pos,
                format!("expected a number or vector, found {}", t.describe()),
            ),
        }
    }
}

impl Cursor {
    /// `name(args)`: a built-in float or vector function.
    fn call(&mut self, name: &str, pos: Pos) -> Result<Val> {
        self.punct('(')?;
        let mut args = Vec::new();
        if !self.eat_punct(')') {
            loop {
                args.push(self.expr()?);
                if self.eat_punct(')') {
                    break;
                }
                if !self.eat_punct(',') {
                    return self.expected("`,` or `)` after a function argument");
                }
            }
        }
        let n = args.len();
        let arity = |want: usize| -> Result<()> {
            if n == want {
                Ok(())
            } else {
                self.err(pos, format!("`{name}` takes {want} argument(s), got {n}"))
            }
        };
        let float = |v: &Val| -> Result<f64> {
            match v {
                Val::Float(x) => Ok(*x),
                Val::Vector(_) => self.err(pos, format!("`{name}` expects numbers, got a vector")),
            }
        };
        let vec3 = |v: &Val| -> Result<glam::DVec3> {
            match v {
                Val::Vector(c) if c.len() >= 3 => Ok(glam::DVec3::new(c[0], c[1], c[2])),
                Val::Float(x) => Ok(glam::DVec3::splat(*x)),
                Val::Vector(_) => self.err(pos, format!("`{name}` expects 3-component vectors")),
            }
        };
        let v3 = |v: glam::DVec3| Val::Vector(vec![v.x, v.y, v.z]);
        let f1 = |f: fn(f64) -> f64| -> Result<Val> {
            arity(1)?;
            Ok(Val::Float(f(float(&args[0])?)))
        };
        let f2 = |f: fn(f64, f64) -> f64| -> Result<Val> {
            arity(2)?;
            Ok(Val::Float(f(float(&args[0])?, float(&args[1])?)))
        };
        match name {
            "sin" => f1(f64::sin),
            "cos" => f1(f64::cos),
            "tan" => f1(f64::tan),
            "asin" => f1(f64::asin),
            "acos" => f1(f64::acos),
            "atan" => f1(f64::atan),
            "sinh" => f1(f64::sinh),
            "cosh" => f1(f64::cosh),
            "tanh" => f1(f64::tanh),
            "sqrt" => f1(f64::sqrt),
            "abs" => f1(f64::abs),
            "exp" => f1(f64::exp),
            "log" => f1(f64::log10),
            "ln" => f1(f64::ln),
            "floor" => f1(f64::floor),
            "ceil" => f1(f64::ceil),
            "int" => f1(f64::trunc),
            "radians" => f1(f64::to_radians),
            "degrees" => f1(f64::to_degrees),
            "atan2" => f2(f64::atan2),
            "pow" => f2(f64::powf),
            // POV-Ray's mod keeps the sign of the dividend, like Rust's %.
            "mod" => f2(|a, b| a % b),
            "div" => f2(|a, b| (a / b).trunc()),
            "min" | "max" if n >= 1 => {
                let xs = args.iter().map(float).collect::<Result<Vec<f64>>>()?;
                let pick = if name == "min" { f64::min } else { f64::max };
                Ok(Val::Float(
                    xs.into_iter().reduce(pick).expect("one or more"),
                ))
            }
            "select" if n == 3 || n == 4 => {
                let a = float(&args[0])?;
                // select(A, neg, non-neg) or select(A, neg, zero, pos).
                let i = if a < 0.0 {
                    1
                } else if n == 3 || a == 0.0 {
                    2
                } else {
                    3
                };
                Ok(args[i].clone())
            }
            "vlength" => {
                arity(1)?;
                Ok(Val::Float(vec3(&args[0])?.length()))
            }
            "vnormalize" => {
                arity(1)?;
                Ok(v3(vec3(&args[0])?.normalize_or_zero()))
            }
            "vdot" => {
                arity(2)?;
                Ok(Val::Float(vec3(&args[0])?.dot(vec3(&args[1])?)))
            }
            "vcross" => {
                arity(2)?;
                Ok(v3(vec3(&args[0])?.cross(vec3(&args[1])?)))
            }
            "vrotate" => {
                // Rotations about x, then y, then z, in degrees, as `rotate`.
                arity(2)?;
                let (v, r) = (vec3(&args[0])?, vec3(&args[1])?);
                let q = glam::DQuat::from_rotation_z(r.z.to_radians())
                    * glam::DQuat::from_rotation_y(r.y.to_radians())
                    * glam::DQuat::from_rotation_x(r.x.to_radians());
                Ok(v3(q * v))
            }
            "vaxis_rotate" => {
                arity(3)?;
                let (v, axis, deg) = (vec3(&args[0])?, vec3(&args[1])?, float(&args[2])?);
                let q = glam::DQuat::from_axis_angle(axis.normalize_or_zero(), deg.to_radians());
                Ok(v3(q * v))
            }
            _ => self.err(
                pos,
                format!("the function `{name}` is not in the supported POV-Ray subset"),
            ),
        }
    }
}

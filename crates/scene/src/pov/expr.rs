//! The token cursor and SDL expressions: numbers, vectors `<a, b, c>`,
//! `x`/`y`/`z`, `pi`, declared names, `+ - * /` and parentheses.

use super::lexer::{Pos, Tok};
use super::Declared;
use glam::DVec3;
use std::collections::HashMap;

/// A parse error at a position.
#[derive(Debug)]
pub(crate) struct PovError {
    pub pos: Pos,
    pub message: String,
}

pub(crate) type Result<T> = std::result::Result<T, PovError>;

/// A float or a vector of 2 to 5 components.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Val {
    Float(f64),
    Vector(Vec<f64>),
}

/// The tokens, a cursor, and the declared names.
pub(crate) struct Cursor {
    toks: Vec<(Tok, Pos)>,
    i: usize,
    pub names: HashMap<String, Declared>,
}

impl Cursor {
    pub fn new(toks: Vec<(Tok, Pos)>) -> Self {
        Cursor {
            toks,
            i: 0,
            names: HashMap::new(),
        }
    }

    pub fn peek(&self) -> &Tok {
        &self.toks[self.i].0
    }

    pub fn pos(&self) -> Pos {
        self.toks[self.i].1
    }

    pub fn next(&mut self) -> (Tok, Pos) {
        let t = self.toks[self.i].clone();
        if self.i + 1 < self.toks.len() {
            self.i += 1;
        }
        t
    }

    pub fn err<T>(&self, pos: Pos, message: impl Into<String>) -> Result<T> {
        Err(PovError {
            pos,
            message: message.into(),
        })
    }

    /// An error at the next token: "expected X, found Y".
    pub fn expected<T>(&self, what: &str) -> Result<T> {
        self.err(
            self.pos(),
            format!("expected {what}, found {}", self.peek().describe()),
        )
    }

    pub fn is_punct(&self, c: char) -> bool {
        *self.peek() == Tok::Punct(c)
    }

    pub fn eat_punct(&mut self, c: char) -> bool {
        if self.is_punct(c) {
            self.next();
            true
        } else {
            false
        }
    }

    pub fn punct(&mut self, c: char) -> Result<()> {
        if self.eat_punct(c) {
            Ok(())
        } else {
            self.expected(&format!("`{c}`"))
        }
    }

    /// The next identifier, if it is one.
    pub fn ident(&self) -> Option<&str> {
        match self.peek() {
            Tok::Ident(s) => Some(s),
            _ => None,
        }
    }

    pub fn eat_ident(&mut self, word: &str) -> bool {
        if self.ident() == Some(word) {
            self.next();
            true
        } else {
            false
        }
    }

    /// An optional `,` between arguments.
    pub fn comma(&mut self) {
        self.eat_punct(',');
    }

    pub fn float(&mut self) -> Result<f64> {
        let pos = self.pos();
        match self.expr()? {
            Val::Float(v) if v.is_finite() => Ok(v),
            Val::Float(v) => self.err(pos, format!("expected a finite number, got {v}")),
            Val::Vector(_) => self.err(pos, "expected a number, found a vector"),
        }
    }

    /// A 3-vector; a float `f` means `<f, f, f>`, as in POV-Ray.
    pub fn vector(&mut self) -> Result<DVec3> {
        let pos = self.pos();
        match self.expr()? {
            Val::Float(v) if v.is_finite() => Ok(DVec3::splat(v)),
            Val::Vector(v) if v.len() == 3 && v.iter().all(|c| c.is_finite()) => {
                Ok(DVec3::new(v[0], v[1], v[2]))
            }
            Val::Vector(v) if v.len() == 3 => {
                self.err(pos, format!("expected finite coordinates, got {v:?}"))
            }
            Val::Vector(v) => self.err(
                pos,
                format!(
                    "expected a 3-component vector, found {} components",
                    v.len()
                ),
            ),
            Val::Float(v) => self.err(pos, format!("expected a finite number, got {v}")),
        }
    }

    /// A vector of exactly `n` components.
    pub fn vector_n(&mut self, n: usize) -> Result<Vec<f64>> {
        let pos = self.pos();
        match self.expr()? {
            Val::Vector(v) if v.len() == n && v.iter().all(|c| c.is_finite()) => Ok(v),
            Val::Float(f) if f.is_finite() => Ok(vec![f; n]),
            _ => self.err(pos, format!("expected a {n}-component vector")),
        }
    }

    /// An optional boolean after a flag keyword (`sturm on`).
    pub fn optional_bool(&mut self) -> Result<bool> {
        match self.peek() {
            Tok::Number(_) => Ok(self.float()? != 0.0),
            Tok::Ident(s) if matches!(s.as_str(), "on" | "true" | "yes") => {
                self.next();
                Ok(true)
            }
            Tok::Ident(s) if matches!(s.as_str(), "off" | "false" | "no") => {
                self.next();
                Ok(false)
            }
            _ => Ok(true),
        }
    }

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

    fn factor(&mut self) -> Result<Val> {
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
                    None if self.is_punct('(') => self.err(
                        pos,
                        format!("the function `{name}` is not in the supported POV-Ray subset"),
                    ),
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

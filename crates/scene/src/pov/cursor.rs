//! The token cursor: peeking, expecting, located errors, and the declared
//! names; numbers and vectors read through [`Cursor::expr`].

use super::lexer::{Pos, Tok};
use super::values::{Declared, Val};
use glam::DVec3;
use std::collections::HashMap;

/// A parse error at a position.
#[derive(Debug)]
pub(crate) struct PovError {
    pub pos: Pos,
    pub message: String,
}

pub(crate) type Result<T> = std::result::Result<T, PovError>;

/// The tokens, a cursor, and the declared names.
pub(crate) struct Cursor {
    toks: Vec<(Tok, Pos)>,
    i: usize,
    pub names: HashMap<String, Declared>,
    /// Expression factors open around the one being read.
    pub depth: usize,
}

impl Cursor {
    pub fn new(toks: Vec<(Tok, Pos)>) -> Self {
        Cursor {
            toks,
            i: 0,
            names: HashMap::new(),
            depth: 0,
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
}

//! SDL expressions: numbers, vectors `<a, b, c>`, `x`/`y`/`z`, `pi`,
//! declared names, `+ - * /` and parentheses.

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

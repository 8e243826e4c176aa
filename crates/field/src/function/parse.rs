//! The expression language of function leaves: a tokenizer and a
//! precedence-climbing parser into a small syntax tree. Every node keeps
//! the byte offset where it starts, so that errors found later (an unknown
//! name, a wrong number of arguments) point into the string too.
//!
//! Precedence, loosest first: `|` `||`; `&` `&&`; comparisons
//! `< <= > >= == !=`; `+ -`; `* / %`; unary `- + !`; `^` (right
//! associative, and tighter than unary minus: `-x^2` is `-(x^2)`).

/// A parse error: what was wrong, at a byte offset of the text.
#[derive(Clone, Debug, PartialEq)]
pub struct SyntaxError {
    /// Byte offset into the text.
    pub at: usize,
    /// What was found and what was expected.
    pub message: String,
}

/// Deepest nesting of brackets and operators accepted: keeps the
/// recursive passes far from the stack's limit.
pub const MAX_NESTING: usize = 200;

/// A node of the syntax tree, with its start in the text.
#[derive(Clone, Debug, PartialEq)]
pub struct Ast {
    pub at: usize,
    pub kind: AstKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum AstKind {
    Num(f64),
    Name(String),
    Call(String, Vec<Ast>),
    Unary(char, Box<Ast>),
    /// The operator as written (`+`, `<=`, `&&`, `^`, ...).
    Binary(&'static str, Box<Ast>, Box<Ast>),
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(&'static str),
    End,
}

const OPS: [&str; 20] = [
    "<=", ">=", "==", "!=", "&&", "||", "+", "-", "*", "/", "%", "^", "(", ")", ",", "<", ">", "!",
    "&", "|",
];

fn tokens(text: &str) -> Result<Vec<(usize, Tok)>, SyntaxError> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let s = i;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                    j += 1;
                }
                if j < b.len() && b[j].is_ascii_digit() {
                    i = j;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let v: f64 = text[s..i].parse().map_err(|_| SyntaxError {
                at: s,
                message: format!("`{}` is not a number", &text[s..i]),
            })?;
            out.push((s, Tok::Num(v)));
            continue;
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            let s = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push((s, Tok::Name(text[s..i].to_string())));
            continue;
        }
        match OPS.iter().find(|op| text[i..].starts_with(**op)) {
            Some(op) => {
                out.push((i, Tok::Op(op)));
                i += op.len();
            }
            None => {
                let ch = text[i..].chars().next().unwrap_or('?');
                return Err(SyntaxError {
                    at: i,
                    message: format!(
                        "unexpected `{ch}`: expected a number, a name, an operator or a bracket"
                    ),
                });
            }
        }
    }
    out.push((text.len(), Tok::End));
    Ok(out)
}

struct Parser {
    toks: Vec<(usize, Tok)>,
    pos: usize,
    depth: usize,
}

/// Binary operators by level, loosest first.
const LEVELS: [&[&str]; 5] = [
    &["|", "||"],
    &["&", "&&"],
    &["<", "<=", ">", ">=", "==", "!="],
    &["+", "-"],
    &["*", "/", "%"],
];

impl Parser {
    fn peek(&self) -> &Tok {
        &self.toks[self.pos].1
    }

    fn at(&self) -> usize {
        self.toks[self.pos].0
    }

    fn describe(&self) -> String {
        match self.peek() {
            Tok::Num(v) => format!("the number {v}"),
            Tok::Name(n) => format!("`{n}`"),
            Tok::Op(o) => format!("`{o}`"),
            Tok::End => "the end of the expression".into(),
        }
    }

    fn fail<T>(&self, expected: &str) -> Result<T, SyntaxError> {
        Err(SyntaxError {
            at: self.at(),
            message: format!("expected {expected}, found {}", self.describe()),
        })
    }

    fn eat(&mut self, op: &str) -> bool {
        if matches!(self.peek(), Tok::Op(o) if *o == op) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    fn deeper(&mut self) -> Result<(), SyntaxError> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(SyntaxError {
                at: self.at(),
                message: format!("nesting deeper than the limit of {MAX_NESTING} levels"),
            });
        }
        Ok(())
    }

    fn binary(&mut self, level: usize) -> Result<Ast, SyntaxError> {
        if level == LEVELS.len() {
            return self.unary();
        }
        let mut lhs = self.binary(level + 1)?;
        loop {
            let op = match self.peek() {
                Tok::Op(o) if LEVELS[level].contains(o) => *o,
                _ => return Ok(lhs),
            };
            self.pos += 1;
            self.deeper()?;
            let rhs = self.binary(level + 1)?;
            let at = lhs.at;
            lhs = Ast {
                at,
                kind: AstKind::Binary(op, Box::new(lhs), Box::new(rhs)),
            };
        }
    }

    fn unary(&mut self) -> Result<Ast, SyntaxError> {
        let at = self.at();
        for (op, c) in [("-", '-'), ("+", '+'), ("!", '!')] {
            if self.eat(op) {
                self.deeper()?;
                let e = self.unary()?;
                self.depth -= 1;
                return Ok(Ast {
                    at,
                    kind: AstKind::Unary(c, Box::new(e)),
                });
            }
        }
        self.power()
    }

    fn power(&mut self) -> Result<Ast, SyntaxError> {
        let base = self.atom()?;
        if self.eat("^") {
            self.deeper()?;
            // Right associative; the exponent may carry its own sign.
            let e = self.unary()?;
            self.depth -= 1;
            let at = base.at;
            return Ok(Ast {
                at,
                kind: AstKind::Binary("^", Box::new(base), Box::new(e)),
            });
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Ast, SyntaxError> {
        let at = self.at();
        match self.peek().clone() {
            Tok::Num(v) => {
                self.pos += 1;
                Ok(Ast {
                    at,
                    kind: AstKind::Num(v),
                })
            }
            Tok::Name(n) => {
                self.pos += 1;
                if !self.eat("(") {
                    return Ok(Ast {
                        at,
                        kind: AstKind::Name(n),
                    });
                }
                self.deeper()?;
                let mut args = Vec::new();
                if !self.eat(")") {
                    loop {
                        args.push(self.binary(0)?);
                        if self.eat(")") {
                            break;
                        }
                        if !self.eat(",") {
                            return self.fail("`,` or `)` in the arguments");
                        }
                    }
                }
                self.depth -= 1;
                Ok(Ast {
                    at,
                    kind: AstKind::Call(n, args),
                })
            }
            Tok::Op("(") => {
                self.pos += 1;
                self.deeper()?;
                let e = self.binary(0)?;
                if !self.eat(")") {
                    return self.fail("`)`");
                }
                self.depth -= 1;
                Ok(e)
            }
            _ => self.fail("a number, a name or `(`"),
        }
    }
}

/// Parses a whole expression.
pub fn expression(text: &str) -> Result<Ast, SyntaxError> {
    let mut p = Parser {
        toks: tokens(text)?,
        pos: 0,
        depth: 0,
    };
    let e = p.binary(0)?;
    if *p.peek() != Tok::End {
        return p.fail("an operator or the end of the expression");
    }
    Ok(e)
}

/// A declared sub-function: `name(a, b, c) = body`.
#[derive(Clone, Debug, PartialEq)]
pub struct Definition {
    pub name: String,
    pub name_at: usize,
    pub args: Vec<String>,
    pub body: Ast,
}

/// Parses `name(args) = body`.
pub fn definition(text: &str) -> Result<Definition, SyntaxError> {
    // The head ends at the first `=` after the argument list's `)`.
    let close = text.find(')').map_or(text.len(), |i| i + 1);
    let eq = text[close..].find('=').map_or(text.len(), |i| i + close);
    let toks = tokens(&text[..eq])?;
    let mut p = Parser {
        toks,
        pos: 0,
        depth: 0,
    };
    let name_at = p.at();
    let Tok::Name(name) = p.peek().clone() else {
        return p.fail("a definition `name(a, b) = expression`");
    };
    p.pos += 1;
    if !p.eat("(") {
        return p.fail("`(` and the argument names");
    }
    let mut args = Vec::new();
    if !p.eat(")") {
        loop {
            let Tok::Name(a) = p.peek().clone() else {
                return p.fail("an argument name");
            };
            if args.contains(&a) {
                return Err(SyntaxError {
                    at: p.at(),
                    message: format!("the argument `{a}` is named twice"),
                });
            }
            args.push(a);
            p.pos += 1;
            if p.eat(")") {
                break;
            }
            if !p.eat(",") {
                return p.fail("`,` or `)` after an argument");
            }
        }
    }
    // `=` is not an operator of the language; it only appears here.
    if *p.peek() != Tok::End {
        return p.fail("`=` and the function's body");
    }
    if text[eq..].starts_with('=') && !text[eq..].starts_with("==") {
        let rest = &text[eq + 1..];
        let body = expression(rest).map_err(|e| SyntaxError {
            at: e.at + eq + 1,
            message: e.message,
        })?;
        return Ok(Definition {
            name,
            name_at,
            args,
            body: shift(body, eq + 1),
        });
    }
    Err(SyntaxError {
        at: eq,
        message: "expected `=` and the function's body".into(),
    })
}

fn shift(mut a: Ast, by: usize) -> Ast {
    a.at += by;
    a.kind = match a.kind {
        AstKind::Call(n, args) => {
            AstKind::Call(n, args.into_iter().map(|x| shift(x, by)).collect())
        }
        AstKind::Unary(o, e) => AstKind::Unary(o, Box::new(shift(*e, by))),
        AstKind::Binary(o, l, r) => {
            AstKind::Binary(o, Box::new(shift(*l, by)), Box::new(shift(*r, by)))
        }
        k => k,
    };
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    fn show(a: &Ast) -> String {
        match &a.kind {
            AstKind::Num(v) => format!("{v}"),
            AstKind::Name(n) => n.clone(),
            AstKind::Call(n, args) => {
                let a: Vec<String> = args.iter().map(show).collect();
                format!("{n}({})", a.join(","))
            }
            AstKind::Unary(o, e) => format!("({o}{})", show(e)),
            AstKind::Binary(o, l, r) => format!("({} {o} {})", show(l), show(r)),
        }
    }

    #[test]
    fn precedence_and_associativity() {
        let cases = [
            ("1 + 2 * 3", "(1 + (2 * 3))"),
            ("-x^2", "(-(x ^ 2))"),
            ("2^3^2", "(2 ^ (3 ^ 2))"),
            ("2^-1", "(2 ^ (-1))"),
            ("a - b - c", "((a - b) - c)"),
            ("x < 1 & y >= 2 | !z", "(((x < 1) & (y >= 2)) | (!z))"),
            ("max(x, y, .5e1)", "max(x,y,5)"),
            ("sin(3*x)*cos(3*y)", "(sin((3 * x)) * cos((3 * y)))"),
            ("8 % 3 / 2", "((8 % 3) / 2)"),
        ];
        for (text, want) in cases {
            assert_eq!(show(&expression(text).unwrap()), want, "{text}");
        }
    }

    #[test]
    fn errors_point_at_the_offending_byte() {
        let cases = [
            ("1 + ", 4, "expected a number"),
            ("x * (y + 1", 10, "expected `)`"),
            ("x $ y", 2, "unexpected `$`"),
            ("max(x y)", 6, "`,` or `)`"),
            ("x y", 2, "an operator or the end"),
            ("1..2", 0, "not a number"),
        ];
        for (text, at, msg) in cases {
            let e = expression(text).unwrap_err();
            assert_eq!(e.at, at, "{text}: {e:?}");
            assert!(e.message.contains(msg), "{text}: {e:?}");
        }
        let deep = "(".repeat(1000) + "x" + &")".repeat(1000);
        assert!(expression(&deep).unwrap_err().message.contains("nesting"));
    }

    #[test]
    fn definitions_keep_offsets_into_their_own_text() {
        let d = definition("g(a, b) = a * b + ").unwrap_err();
        assert_eq!(d.at, 18);
        let d = definition("gyroid(p, q) = sin(p) * cos(q)").unwrap();
        assert_eq!(d.name, "gyroid");
        assert_eq!(d.args, ["p", "q"]);
        assert_eq!(d.body.at, 15);
        assert!(definition("g(a, a) = a").is_err());
        assert!(definition("g(a) a").unwrap_err().message.contains("`=`"));
    }
}

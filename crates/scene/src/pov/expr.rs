//! SDL expressions: numbers, vectors `<a, b, c>`, colours, strings,
//! `x`/`y`/`z`/`t`, `pi`, declared names, array elements, `.x`/`.red`
//! components, the operators `?: | & < <= = != >= > + - * / !`, and the
//! float, vector and string functions of the SDL reference, plus calls of
//! declared functions.

use super::cursor::{Cursor, Result};
use super::lexer::{Pos, Tok};
use super::source::FrameKind;
use super::values::{Declared, Val};

/// Nesting of parentheses, signs and vectors an expression may have:
/// refused where it is passed, rather than overflowing the stack.
const MAX_NESTING: usize = 256;

fn truth(b: bool) -> Val {
    Val::Float(f64::from(u8::from(b)))
}

/// `x op y` for the comparison operators (`≤ ≥ ≠` stand for `<= >= !=`).
fn compare(op: char, x: f64, y: f64) -> bool {
    match op {
        '<' => x < y,
        '≤' => x <= y,
        '=' => x == y,
        '≠' => x != y,
        '≥' => x >= y,
        _ => x > y,
    }
}

impl Cursor {
    pub fn expr(&mut self) -> Result<Val> {
        if let Some(v) = self.lone_number() {
            return Ok(v);
        }
        if self.depth >= MAX_NESTING {
            return self.err_here(format!(
                "an expression nested deeper than {MAX_NESTING} levels"
            ));
        }
        self.depth += 1;
        let v = self.ternary();
        self.depth -= 1;
        v
    }

    /// A number (or a name declared as one) that is a whole expression, or
    /// two joined by one operator (`I + 1`, `I < N`, `I * 0.01`): its value,
    /// without the climb through every level of precedence. The token after
    /// it must end the expression (`,` `)` `;` `}` `]`, or the `>` closing a
    /// vector). Most expressions of a scene are such, and a loop reads each
    /// once a pass. Anything else, or anything that would be an error, takes
    /// the full path.
    fn lone_number(&mut self) -> Option<Val> {
        if self.pending.is_some() {
            return None;
        }
        self.peek();
        let x = self.number_at(self.held_token()?)?;
        let op = match self.raw_after(0)? {
            t if self.ends_expression(t) => {
                self.next();
                return Some(Val::Float(x));
            }
            Tok::Punct(c @ ('+' | '-' | '*' | '/' | '<' | '≤' | '=' | '≠' | '≥')) => *c,
            Tok::Punct('>') if self.in_vector == 0 => '>',
            _ => return None,
        };
        let y = self.number_at(self.raw_after(1)?)?;
        if !self.ends_expression(self.raw_after(2)?) {
            return None;
        }
        let v = match op {
            '+' => x + y,
            '-' => x - y,
            '*' => x * y,
            '/' => x / y,
            _ => {
                if self.in_loop_condition {
                    if !(x.is_finite() && y.is_finite()) {
                        // The full path says why.
                        return None;
                    }
                    self.loop_comparisons
                        .push(super::runaway::Comparison { op, x, y });
                }
                f64::from(u8::from(compare(op, x, y)))
            }
        };
        for _ in 0..3 {
            self.next();
        }
        Some(Val::Float(v))
    }

    /// The value of a number token, or of a name declared as a number.
    fn number_at(&self, t: &Tok) -> Option<f64> {
        match t {
            Tok::Number(v) => Some(*v),
            Tok::Ident(name) => match self.lookup(name) {
                Some(Declared::Value(Val::Float(v))) => Some(*v),
                _ => None,
            },
            _ => None,
        }
    }

    /// Whether `t` ends an expression here.
    fn ends_expression(&self, t: &Tok) -> bool {
        match t {
            Tok::Punct(',' | ')' | ';' | '}' | ']') => true,
            Tok::Punct('>') => self.in_vector > 0,
            _ => false,
        }
    }

    fn ternary(&mut self) -> Result<Val> {
        let pos = self.pos();
        let c = self.or()?;
        if !self.eat_punct('?') {
            return Ok(c);
        }
        let c = self.truth_of(c, pos)?;
        let a = self.expr()?;
        self.punct(':')?;
        let b = self.expr()?;
        Ok(if c { a } else { b })
    }

    fn truth_of(&self, v: Val, pos: Pos) -> Result<bool> {
        match v {
            Val::Float(f) => Ok(f != 0.0),
            other => self.err(
                pos,
                format!("expected a number as a condition, found a {}", other.kind()),
            ),
        }
    }

    fn or(&mut self) -> Result<Val> {
        let mut a = self.and()?;
        loop {
            let pos = self.pos();
            if !self.eat_punct('|') {
                return Ok(a);
            }
            let b = self.and()?;
            let (x, y) = (self.truth_of(a, pos)?, self.truth_of(b, pos)?);
            a = truth(x || y);
        }
    }

    fn and(&mut self) -> Result<Val> {
        let mut a = self.comparison()?;
        loop {
            let pos = self.pos();
            if !self.eat_punct('&') {
                return Ok(a);
            }
            let b = self.comparison()?;
            let (x, y) = (self.truth_of(a, pos)?, self.truth_of(b, pos)?);
            a = truth(x && y);
        }
    }

    fn comparison(&mut self) -> Result<Val> {
        let mut a = self.sum()?;
        loop {
            // Only numbers compare: after a vector, `<` starts the next
            // vector (`box { <0 0 0> <1 1 1> }` without its comma).
            if !matches!(a, Val::Float(_)) {
                return Ok(a);
            }
            let in_vector = self.in_vector;
            let op = match self.peek() {
                Tok::Punct(c @ ('<' | '≤' | '=' | '≠' | '≥')) => *c,
                // Inside `< ... >` a `>` closes the vector.
                Tok::Punct('>') if in_vector == 0 => '>',
                _ => return Ok(a),
            };
            let pos = self.pos();
            self.next();
            let b = self.sum()?;
            let (x, y) = match (&a, &b) {
                (Val::Float(x), Val::Float(y)) => (*x, *y),
                _ => {
                    return self.err(
                        pos,
                        format!(
                            "comparisons take numbers, got a {} and a {}",
                            a.kind(),
                            b.kind()
                        ),
                    )
                }
            };
            if self.in_loop_condition {
                self.loop_comparisons
                    .push(super::runaway::Comparison { op, x, y });
            }
            if self.in_loop_condition && !(x.is_finite() && y.is_finite()) {
                let v = if x.is_finite() { y } else { x };
                return self.err(
                    pos,
                    format!(
                        "`#while` compares with a bound that cannot be reached: {}",
                        super::directive::non_finite(v)
                    ),
                );
            }
            a = truth(compare(op, x, y));
        }
    }

    fn sum(&mut self) -> Result<Val> {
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
        let mut a = self.unary()?;
        loop {
            let op = match self.peek() {
                Tok::Punct(c @ ('*' | '/')) => *c,
                _ => return Ok(a),
            };
            let pos = self.pos();
            self.next();
            let b = self.unary()?;
            a = self.binary(op, a, b, pos)?;
        }
    }

    /// `a op b` componentwise; a shorter vector is padded with zeros (a
    /// vector meets a colour), a float applies to every component.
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
            (Val::Vector(mut u), Val::Vector(mut v)) => {
                let n = u.len().max(v.len());
                u.resize(n, 0.0);
                v.resize(n, 0.0);
                Val::Vector(u.iter().zip(&v).map(|(&x, &y)| f(x, y)).collect())
            }
            (a, b) => {
                return self.err(
                    pos,
                    format!("`{op}` cannot combine a {} and a {}", a.kind(), b.kind()),
                )
            }
        })
    }

    fn unary(&mut self) -> Result<Val> {
        if self.depth >= MAX_NESTING {
            return self.err_here(format!(
                "an expression nested deeper than {MAX_NESTING} levels"
            ));
        }
        self.depth += 1;
        let v = self.unary_body();
        self.depth -= 1;
        v
    }

    fn unary_body(&mut self) -> Result<Val> {
        if self.pending.is_some() {
            let v = self.primary()?;
            return self.components(v);
        }
        let pos = self.pos();
        if self.eat_punct('-') {
            return match self.unary()? {
                Val::Float(v) => Ok(Val::Float(-v)),
                Val::Vector(v) => Ok(Val::Vector(v.iter().map(|c| -c).collect())),
                Val::Str(_) => self.err(pos, "cannot negate a string"),
            };
        }
        if self.eat_punct('+') {
            return self.unary();
        }
        if self.eat_punct('!') {
            let v = self.unary()?;
            return Ok(truth(!self.truth_of(v, pos)?));
        }
        let v = self.primary()?;
        self.components(v)
    }

    /// `.x`, `.red`, ... after a value.
    fn components(&mut self, mut v: Val) -> Result<Val> {
        while self.is_punct('.') {
            self.next();
            let (tok, pos) = self.next();
            let Tok::Ident(c) = tok else {
                return self.err(
                    pos,
                    format!(
                        "expected a component name after `.`, found {}",
                        tok.describe()
                    ),
                );
            };
            let i = match &*c {
                "x" | "u" | "red" => 0,
                "y" | "v" | "green" => 1,
                "z" | "blue" => 2,
                "t" | "filter" => 3,
                "transmit" => 4,
                "gray" | "grey" => {
                    let Val::Vector(c) = &v else {
                        return self.err(pos, "`.gray` needs a colour");
                    };
                    let g = |i: usize| c.get(i).copied().unwrap_or(0.0);
                    v = Val::Float(0.297 * g(0) + 0.589 * g(1) + 0.114 * g(2));
                    continue;
                }
                _ => return self.err(pos, format!("unknown component `.{c}`")),
            };
            v = match v {
                Val::Vector(c) if i < c.len() => Val::Float(c[i]),
                Val::Vector(c) => {
                    return self.err(
                        pos,
                        format!("`.{}` of a vector of {} components", tok_name(i), c.len()),
                    )
                }
                other => {
                    return self.err(pos, format!("`.{c}` of a {}", other.kind()));
                }
            };
        }
        Ok(v)
    }

    fn primary(&mut self) -> Result<Val> {
        if let Some(v) = self.pending.take() {
            return Ok(v);
        }
        if let Some(w) = self.word() {
            if is_colour_word(&w) {
                return Ok(Val::Vector(self.colour_value()?.to_vec()));
            }
        }
        let (tok, pos) = self.next();
        match tok {
            Tok::Number(v) => Ok(Val::Float(v)),
            Tok::Str(s) => Ok(Val::Str(s.to_string())),
            Tok::Punct('(') => {
                let outer = std::mem::replace(&mut self.in_vector, 0);
                let v = self.expr();
                self.in_vector = outer;
                let v = v?;
                self.punct(')')?;
                Ok(v)
            }
            Tok::Punct('<') => {
                let mut v = Vec::new();
                self.in_vector += 1;
                let r = (|| loop {
                    v.push(self.float()?);
                    if self.eat_punct('>') {
                        return Ok(());
                    }
                    // POV-Ray reads `<0 20 0>`: the commas are optional.
                    if !self.eat_punct(',') && !starts_operand(self.peek()) {
                        return self.expected("`,` or `>` in a vector");
                    }
                })();
                self.in_vector -= 1;
                r?;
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
            Tok::Ident(name) => self.name_value(&name, pos),
            t => self.err(
                pos,
                format!(
                    "expected a number, vector or string, found {}",
                    t.describe()
                ),
            ),
        }
    }

    fn name_value(&mut self, name: &str, pos: Pos) -> Result<Val> {
        match self.lookup(name) {
            Some(Declared::Value(v)) => return Ok(v.clone()),
            Some(Declared::Array(_)) => {
                return match &self.array_element(name)? {
                    Some(Declared::Value(v)) => Ok(v.clone()),
                    Some(other) => self.err(
                        pos,
                        format!(
                            "`{name}[..]` is a {}, expected a number or vector",
                            other.kind()
                        ),
                    ),
                    None => self.err(pos, format!("`{name}[..]` has not been given a value")),
                };
            }
            Some(Declared::Function(f)) => {
                let f = f.clone();
                return self.call_function(name, &f, pos);
            }
            Some(Declared::Unsupported { what, at, message }) => {
                let file = &self.files.names[at.file];
                return self.err(
                    pos,
                    format!(
                        "`{name}` cannot be used: its {what} (declared at {file}:{}:{}) is outside the supported subset: {message}",
                        at.line, at.column
                    ),
                );
            }
            Some(other) => {
                return self.err(
                    pos,
                    format!(
                        "`{name}` is a declared {}, expected a number or vector",
                        other.kind()
                    ),
                )
            }
            None => {}
        }
        match name {
            "x" => Ok(Val::Vector(vec![1.0, 0.0, 0.0])),
            "y" => Ok(Val::Vector(vec![0.0, 1.0, 0.0])),
            "z" => Ok(Val::Vector(vec![0.0, 0.0, 1.0])),
            "t" => Ok(Val::Vector(vec![0.0, 0.0, 0.0, 1.0])),
            "u" => Ok(Val::Vector(vec![1.0, 0.0])),
            "v" => Ok(Val::Vector(vec![0.0, 1.0])),
            "pi" => Ok(Val::Float(std::f64::consts::PI)),
            "tau" => Ok(Val::Float(std::f64::consts::TAU)),
            "on" | "true" | "yes" => Ok(Val::Float(1.0)),
            "off" | "false" | "no" => Ok(Val::Float(0.0)),
            "version" => Ok(Val::Float(3.7)),
            _ if self.is_punct('(') => self.call(name, pos),
            _ => self.err(
                pos,
                format!("`{name}` is not declared: expected a number, vector or string"),
            ),
        }
    }

    /// The element of array `name` (just read) that the indices after it
    /// name; only the element is copied.
    pub(crate) fn array_element(&mut self, name: &str) -> Result<Option<Declared>> {
        let dims = match self.lookup(name) {
            Some(Declared::Array(a)) => a.dims.clone(),
            _ => return self.err_here(format!("`{name}` is not an array")),
        };
        let i = self.array_index(&dims, name)?;
        match self.lookup(name) {
            Some(Declared::Array(a)) => Ok(a.items[i].clone()),
            _ => self.err_here(format!("`{name}` is not an array")),
        }
    }

    /// `[i]` (once per dimension) after an array's name: the element's
    /// index in row-major order.
    pub(crate) fn array_index(&mut self, dims: &[usize], name: &str) -> Result<usize> {
        let mut index = 0usize;
        for &d in dims {
            let pos = self.pos();
            self.punct('[')?;
            let i = self.float()?;
            self.punct(']')?;
            if !(i >= 0.0 && (i as usize) < d) {
                return self.err(
                    pos,
                    format!("index {i} is outside `{name}`, which has {d} elements here"),
                );
            }
            index = index * d + i as usize;
        }
        Ok(index)
    }

    /// Evaluates a declared function at the arguments that follow.
    fn call_function(
        &mut self,
        name: &str,
        f: &super::values::FunctionDef,
        pos: Pos,
    ) -> Result<Val> {
        let args = self.arguments()?;
        if args.len() != f.params.len() {
            return self.err(
                pos,
                format!(
                    "the function `{name}` takes {} argument(s), got {}",
                    f.params.len(),
                    args.len()
                ),
            );
        }
        if let Some(source) = &f.source {
            let mut p = [0.0; 3];
            for (k, a) in args.iter().enumerate().take(3) {
                match a {
                    Val::Float(v) => p[k] = *v,
                    other => {
                        return self.err(
                            pos,
                            format!(
                                "the function `{name}` takes numbers, got a {}",
                                other.kind()
                            ),
                        )
                    }
                }
            }
            return Ok(source.at(glam::DVec3::from_array(p)));
        }
        let mut locals = super::cursor::Scope::default();
        for (p, a) in f.params.iter().zip(args) {
            match a {
                Val::Float(_) => {
                    locals.insert(p.clone(), Declared::Value(a));
                }
                other => {
                    return self.err(
                        pos,
                        format!(
                            "the function `{name}` takes numbers, got a {}",
                            other.kind()
                        ),
                    )
                }
            }
        }
        // The body is read as its own stream (the `)` before it was the
        // last token read, so no lookahead waits).
        self.enter(
            f.toks.clone(),
            (f.start, f.end),
            FrameKind::Function,
            Some(locals),
            pos,
        )?;
        let v = self.expr();
        let at_end = v.is_ok() && *self.peek() == Tok::End;
        let found = self.peek().describe();
        self.next();
        self.leave_frame()?;
        let v = v?;
        if !at_end {
            return self.err(
                pos,
                format!("the body of the function `{name}` has {found} after its expression"),
            );
        }
        match v {
            Val::Float(_) => Ok(v),
            other => self.err(
                pos,
                format!(
                    "the function `{name}` gives a {}, expected a number",
                    other.kind()
                ),
            ),
        }
    }

    /// `( a, b, ... )`.
    pub(crate) fn arguments(&mut self) -> Result<Vec<Val>> {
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
        Ok(args)
    }
}

/// Whether `t` can start an operand (after a vector component without
/// its comma).
pub(crate) fn starts_operand(t: &Tok) -> bool {
    matches!(t, Tok::Number(_) | Tok::Ident(_) | Tok::Punct('(' | '<'))
}

fn tok_name(i: usize) -> &'static str {
    ["x", "y", "z", "t", "transmit"][i]
}

/// Words that start a colour: `rgb <..>`, `color red 1`, ...
pub(crate) fn is_colour_word(w: &str) -> bool {
    matches!(
        w,
        "color"
            | "colour"
            | "rgb"
            | "rgbf"
            | "rgbt"
            | "rgbft"
            | "srgb"
            | "srgbf"
            | "srgbt"
            | "srgbft"
            | "red"
            | "green"
            | "blue"
            | "filter"
            | "transmit"
            | "gray"
            | "grey"
    )
}

/// sRGB-encoded to linear, as POV-Ray's `srgb` keywords decode.
fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

impl Cursor {
    /// A colour: `color`/`colour` optional, then any of `rgb v`, `rgbf v`,
    /// `rgbt v`, `rgbft v`, the `srgb` forms, `red f`, `green f`,
    /// `blue f`, `filter f`, `transmit f`, or a colour expression.
    /// Returns red, green, blue, filter, transmit.
    pub(crate) fn colour_value(&mut self) -> Result<[f64; 5]> {
        let mut c = [0.0; 5];
        let _ = self.eat_ident("color") || self.eat_ident("colour");
        let mut items = 0;
        let mut whole = false;
        while let Some(w) = self.word() {
            let pos = self.pos();
            let n = match w.as_str() {
                "rgb" | "srgb" => 3,
                "rgbf" | "rgbt" | "srgbf" | "srgbt" => 4,
                "rgbft" | "srgbft" => 5,
                "red" | "green" | "blue" | "filter" | "transmit" | "gray" | "grey" => 1,
                _ => break,
            };
            // A second whole colour starts the next colour (`checker rgb 1
            // rgb 0.2` is two, as POV-Ray reads it); single channels
            // modify the one read.
            if n > 1 && whole {
                break;
            }
            whole |= n > 1;
            self.next();
            items += 1;
            if n == 1 {
                let v = self.float()?;
                match w.as_str() {
                    "red" => c[0] = v,
                    "green" => c[1] = v,
                    "blue" => c[2] = v,
                    "filter" => c[3] = v,
                    "transmit" => c[4] = v,
                    _ => c[..3].fill(v),
                }
                continue;
            }
            let v = match self.expr()? {
                Val::Float(f) => vec![f; n],
                Val::Vector(v) => v,
                Val::Str(_) => {
                    return self.err(pos, format!("`{w}` takes a vector, found a string"))
                }
            };
            if v.len() < n || v.iter().any(|x| !x.is_finite()) {
                return self.err(
                    pos,
                    format!("`{w}` takes {n} finite components, got {}", v.len()),
                );
            }
            let srgb = w.starts_with('s');
            for (i, x) in v.iter().take(n).enumerate() {
                let x = if srgb && i < 3 {
                    srgb_to_linear(*x)
                } else {
                    *x
                };
                let slot = match (w.trim_start_matches('s'), i) {
                    ("rgbt", 3) => 4,
                    (_, i) => i,
                };
                c[slot] = x;
            }
            if n < 5 && w.trim_start_matches('s') == "rgb" {
                c[3] = 0.0;
                c[4] = 0.0;
            }
        }
        if items == 0 {
            // `color Name`, `Name` or `<r, g, b>`: an expression, then items.
            let pos = self.pos();
            let v = match self.sum()? {
                Val::Float(f) => vec![f, f, f, 0.0, 0.0],
                Val::Vector(v) => v,
                Val::Str(_) => return self.err(pos, "expected a colour, found a string"),
            };
            for (i, x) in v.iter().take(5).enumerate() {
                c[i] = *x;
            }
            // Modifiers may follow: `color Red filter 0.5`.
            while let Some(w) = self.word() {
                let slot = match w.as_str() {
                    "red" => 0,
                    "green" => 1,
                    "blue" => 2,
                    "filter" => 3,
                    "transmit" => 4,
                    _ => break,
                };
                self.next();
                c[slot] = self.float()?;
            }
        }
        Ok(c)
    }
}

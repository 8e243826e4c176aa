//! POV-Ray SDL tokens with their line and column.

use std::rc::Rc;

/// Where a token starts: the file (an index into the parse's file list)
/// and the 1-based line and column (in characters).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Pos {
    pub file: usize,
    pub line: usize,
    pub column: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Tok {
    Number(f64),
    /// A keyword or a declared name. Text is shared (`Rc<str>`): the
    /// cursor hands out a copy of every token it reads, and a loop reads
    /// its body's tokens once per pass.
    Ident(Rc<str>),
    /// `#version`, `#declare`, ...: the word after `#`.
    Directive(Rc<str>),
    Str(Rc<str>),
    /// One of `{ } [ ] < > ( ) , ; = + - * / . ? : ! & |`, or `≤ ≥ ≠`
    /// for `<= >= !=`.
    Punct(char),
    /// The end of a function body being evaluated (never in a file).
    End,
    Eof,
}

impl Tok {
    /// How the token reads in an error message.
    pub fn describe(&self) -> String {
        match self {
            Tok::Number(v) => format!("the number {v}"),
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Directive(s) => format!("`#{s}`"),
            Tok::Str(s) => format!("the string \"{s}\""),
            Tok::Punct('≤') => "`<=`".into(),
            Tok::Punct('≥') => "`>=`".into(),
            Tok::Punct('≠') => "`!=`".into(),
            Tok::Punct(c) => format!("`{c}`"),
            Tok::End => "the end of the function".into(),
            Tok::Eof => "the end of the file".into(),
        }
    }
}

/// A lexical error: what and where.
#[derive(Debug)]
pub(crate) struct LexError {
    pub pos: Pos,
    pub message: String,
}

/// Splits SDL text into tokens, dropping `//` and (nested) `/* */`
/// comments; `file` goes into every position.
pub(crate) fn tokenize(text: &str, file: usize) -> Result<Vec<(Tok, Pos)>, LexError> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let (mut i, mut line, mut col) = (0usize, 1usize, 1usize);
    // Advances over one character, tracking the position.
    let step = |i: &mut usize, line: &mut usize, col: &mut usize| {
        if chars[*i] == '\n' {
            *line += 1;
            *col = 1;
        } else {
            *col += 1;
        }
        *i += 1;
    };
    while i < chars.len() {
        let c = chars[i];
        let pos = Pos {
            file,
            line,
            column: col,
        };
        if c.is_whitespace() {
            step(&mut i, &mut line, &mut col);
            continue;
        }
        if c == '/' && chars.get(i + 1) == Some(&'/') {
            while i < chars.len() && chars[i] != '\n' {
                step(&mut i, &mut line, &mut col);
            }
            continue;
        }
        if c == '/' && chars.get(i + 1) == Some(&'*') {
            let mut depth = 0usize;
            loop {
                if i >= chars.len() {
                    return Err(LexError {
                        pos,
                        message: "unterminated `/*` comment: expected `*/`".into(),
                    });
                }
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    step(&mut i, &mut line, &mut col);
                    step(&mut i, &mut line, &mut col);
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    step(&mut i, &mut line, &mut col);
                    step(&mut i, &mut line, &mut col);
                    if depth == 0 {
                        break;
                    }
                } else {
                    step(&mut i, &mut line, &mut col);
                }
            }
            continue;
        }
        if c.is_ascii_digit() || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                step(&mut i, &mut line, &mut col);
            }
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let sign = matches!(chars.get(i + 1), Some('+') | Some('-'));
                let digit_at = if sign { i + 2 } else { i + 1 };
                if chars.get(digit_at).is_some_and(|d| d.is_ascii_digit()) {
                    step(&mut i, &mut line, &mut col);
                    if sign {
                        step(&mut i, &mut line, &mut col);
                    }
                    while i < chars.len() && chars[i].is_ascii_digit() {
                        step(&mut i, &mut line, &mut col);
                    }
                }
            }
            let s: String = chars[start..i].iter().collect();
            let v = s.parse::<f64>().map_err(|_| LexError {
                pos,
                message: format!("`{s}` is not a number"),
            })?;
            out.push((Tok::Number(v), pos));
            continue;
        }
        if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                step(&mut i, &mut line, &mut col);
            }
            out.push((
                Tok::Ident(chars[start..i].iter().collect::<String>().into()),
                pos,
            ));
            continue;
        }
        if c == '#' {
            step(&mut i, &mut line, &mut col);
            // POV-Ray allows blanks between `#` and the directive's name.
            while i < chars.len() && (chars[i] == ' ' || chars[i] == '\t') {
                step(&mut i, &mut line, &mut col);
            }
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                step(&mut i, &mut line, &mut col);
            }
            if start == i {
                return Err(LexError {
                    pos,
                    message: "expected a directive name after `#`".into(),
                });
            }
            out.push((
                Tok::Directive(chars[start..i].iter().collect::<String>().into()),
                pos,
            ));
            continue;
        }
        if c == '"' {
            step(&mut i, &mut line, &mut col);
            let mut s = String::new();
            while i < chars.len() && chars[i] != '"' && chars[i] != '\n' {
                // Escapes as POV-Ray reads them; others keep the backslash.
                if chars[i] == '\\' && i + 1 < chars.len() && chars[i + 1] != '\n' {
                    step(&mut i, &mut line, &mut col);
                    match chars[i] {
                        'n' => s.push('\n'),
                        't' => s.push('\t'),
                        'r' => s.push('\r'),
                        '"' => s.push('"'),
                        '\\' => s.push('\\'),
                        '\'' => s.push('\''),
                        other => {
                            s.push('\\');
                            s.push(other);
                        }
                    }
                } else {
                    s.push(chars[i]);
                }
                step(&mut i, &mut line, &mut col);
            }
            if i >= chars.len() || chars[i] != '"' {
                return Err(LexError {
                    pos,
                    message: "unterminated string: expected `\"`".into(),
                });
            }
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Str(s.into()), pos));
            continue;
        }
        if let Some(op) = match (c, chars.get(i + 1)) {
            ('<', Some('=')) => Some('≤'),
            ('>', Some('=')) => Some('≥'),
            ('!', Some('=')) => Some('≠'),
            _ => None,
        } {
            step(&mut i, &mut line, &mut col);
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Punct(op), pos));
            continue;
        }
        if "{}[]<>(),;=+-*/.?:!&|".contains(c) {
            step(&mut i, &mut line, &mut col);
            out.push((Tok::Punct(c), pos));
            continue;
        }
        return Err(LexError {
            pos,
            message: format!("unexpected character `{c}`"),
        });
    }
    out.push((
        Tok::Eof,
        Pos {
            file,
            line,
            column: col,
        },
    ));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_names_comments_and_positions() {
        let t = tokenize(
            "// c\n  sphere { <1, .5e1>, 2. } /* a /* nested */ b */ #declare X=-3e-2;",
            0,
        )
        .unwrap_or_else(|e| panic!("{}", e.message));
        let toks: Vec<&Tok> = t.iter().map(|(t, _)| t).collect();
        assert_eq!(toks[0], &Tok::Ident("sphere".into()));
        assert_eq!(
            t[0].1,
            Pos {
                file: 0,
                line: 2,
                column: 3
            }
        );
        assert_eq!(toks[4], &Tok::Punct(','));
        assert_eq!(toks[5], &Tok::Number(5.0));
        assert_eq!(toks[8], &Tok::Number(2.0));
        assert_eq!(toks[10], &Tok::Directive("declare".into()));
        assert_eq!(toks[13], &Tok::Punct('-'));
        assert_eq!(toks[14], &Tok::Number(3e-2));
        assert_eq!(toks.last(), Some(&&Tok::Eof));
    }

    #[test]
    fn unterminated_comment_is_located() {
        let e = tokenize("sphere\n  /* open", 4).unwrap_err();
        assert_eq!(
            e.pos,
            Pos {
                file: 4,
                line: 2,
                column: 3
            }
        );
        assert!(e.message.contains("*/"));
    }
}

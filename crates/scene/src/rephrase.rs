//! The parsers' messages in the user's terms: what is wrong in the file and
//! what to write instead, never the parser's API.

use ron::Error as R;

fn within(outer: &Option<String>) -> String {
    outer
        .as_ref()
        .map(|o| format!(" in `{o}`"))
        .unwrap_or_default()
}

/// A RON error's message.
pub(crate) fn ron(code: &R) -> String {
    match code {
        // ron's own advice names its API, which a user cannot act on.
        R::ExceededRecursionLimit => too_deep(),
        R::MissingStructField { field, outer } => format!(
            "missing field `{field}`{}: add `{field}: ...` before the closing `)`",
            within(outer)
        ),
        R::DuplicateStructField { field, outer } => {
            format!("field `{field}` is given twice{}: keep one", within(outer))
        }
        R::NoSuchStructField {
            expected,
            found,
            outer,
        } => format!(
            "unknown field `{found}`{}: expected one of {}",
            within(outer),
            list(expected)
        ),
        R::NoSuchEnumVariant {
            expected,
            found,
            outer,
        } => format!(
            "unknown name `{found}`{}: expected one of {}",
            within(outer),
            list(expected)
        ),
        R::ExpectedComma => {
            "expected `,` or a closing bracket: a comma is missing between two values or fields"
                .into()
        }
        R::ExpectedFloat | R::ExpectedInteger | R::FloatUnderscore => "expected a number".into(),
        R::ExpectedArray => "expected a list in square brackets: `[ ... ]`".into(),
        R::ExpectedArrayEnd => "expected `,` or the closing `]` of the list".into(),
        R::ExpectedMap => "expected a map in braces: `{\"name\": ..., }`".into(),
        R::ExpectedMapEnd => "expected `,` or the closing `}` of the map".into(),
        R::ExpectedMapColon => "expected `:` between a map's key and its value".into(),
        R::ExpectedStructLike | R::ExpectedNamedStructLike(_) => {
            "expected a value in parentheses: `( ... )`".into()
        }
        R::ExpectedStructLikeEnd => "expected `,` or the closing `)`".into(),
        R::ExpectedString | R::ExpectedStringEnd => {
            "expected a string in double quotes: \"...\"".into()
        }
        R::ExpectedBoolean => "expected `true` or `false`".into(),
        R::ExpectedIdentifier => "expected a name".into(),
        R::Eof => "the file ends too early: a value or a closing bracket is missing".into(),
        R::TrailingCharacters => {
            "unexpected text after the end of the scene: an extra closing bracket, or text after it"
                .into()
        }
        R::UnclosedBlockComment => "a `/*` comment is never closed with `*/`".into(),
        R::UnexpectedChar(c) => format!("unexpected character {c:?}"),
        R::InvalidValueForType { expected, found } => {
            format!("expected {}, found {found}", plain(expected))
        }
        R::ExpectedDifferentLength { expected, found } => {
            format!("expected {}, found {found} of them", plain(expected))
        }
        other => {
            let s = other.to_string();
            let mut c = s.chars();
            c.next()
                .map(|f| f.to_lowercase().chain(c).collect())
                .unwrap_or(s)
        }
    }
}

/// A JSON error's message (serde_json's, less its position, which the
/// error carries apart).
pub(crate) fn json(message: &str) -> String {
    if message.starts_with("recursion limit exceeded") {
        return too_deep();
    }
    match message {
        "expected value" => "expected a value: a number, a string, `[...]` or `{...}`".into(),
        "trailing comma" => "a comma before a closing bracket: remove it".into(),
        "expected `,` or `]`" => "expected `,` or the closing `]` of the list".into(),
        "expected `,` or `}`" => "expected `,` or the closing `}` of the object".into(),
        "EOF while parsing a value"
        | "EOF while parsing an object"
        | "EOF while parsing a list" => {
            "the file ends too early: a value or a closing bracket is missing".into()
        }
        "trailing characters" => "unexpected text after the end of the scene".into(),
        m => m.to_string(),
    }
}

/// "a sequence of 3 f64 values" -> "3 numbers".
fn plain(expected: &str) -> String {
    expected
        .replace("a sequence of ", "")
        .replace(" f64 values", " numbers")
        .replace("f64", "a number")
}

fn list(names: &[&str]) -> String {
    match names {
        [] => "nothing here".into(),
        [one] => format!("`{one}`"),
        _ => names
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", "),
    }
}

/// The message for nesting past the parsers' limits.
pub(crate) fn too_deep() -> String {
    format!(
        "nested too deeply: a scene tree may be at most {} levels deep",
        blobtree_field::MAX_DEPTH
    )
}

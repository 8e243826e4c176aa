//! Finds where a value path such as `tree.children[3].radius` sits in the
//! scene text, so that semantic errors point at a line and column too. It
//! understands the shapes RON and JSON share: structs or maps of `key: value`,
//! lists, and enum variants (`Name(...)` in RON, `{"Name": ...}` in JSON).

enum Seg<'a> {
    Field(&'a str),
    Index(usize),
}

fn segments(path: &str) -> Vec<Seg<'_>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if !name.is_empty() {
            out.push(Seg::Field(name));
        }
        while let Some(end) = rest.find(']') {
            if let Ok(i) = rest[1..end].parse() {
                out.push(Seg::Index(i));
            }
            rest = &rest[end + 1..];
        }
    }
    out
}

struct Scan<'a> {
    b: &'a [u8],
}

impl Scan<'_> {
    fn ws(&self, mut i: usize) -> usize {
        let b = self.b;
        while i < b.len() {
            if b[i].is_ascii_whitespace() {
                i += 1;
            } else if b[i..].starts_with(b"//") {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            } else if b[i..].starts_with(b"/*") {
                i += 2;
                while i < b.len() && !b[i..].starts_with(b"*/") {
                    i += 1;
                }
                i = (i + 2).min(b.len());
            } else {
                break;
            }
        }
        i
    }

    fn string_end(&self, mut i: usize) -> usize {
        i += 1;
        while i < self.b.len() && self.b[i] != b'"' {
            i += if self.b[i] == b'\\' { 2 } else { 1 };
        }
        (i + 1).min(self.b.len())
    }

    /// End of a bracketed group starting at `i`.
    fn group_end(&self, mut i: usize) -> usize {
        let mut depth = 0usize;
        while i < self.b.len() {
            match self.b[i] {
                b'"' => {
                    i = self.string_end(i);
                    continue;
                }
                b'/' if matches!(self.b.get(i + 1), Some(b'/') | Some(b'*')) => {
                    i = self.ws(i);
                    continue;
                }
                b'(' | b'[' | b'{' => depth += 1,
                b')' | b']' | b'}' => {
                    depth -= 1;
                    if depth == 0 {
                        return i + 1;
                    }
                }
                _ => {}
            }
            i += 1;
        }
        i
    }

    fn token_end(&self, mut i: usize) -> usize {
        while i < self.b.len()
            && (self.b[i].is_ascii_alphanumeric() || b"_-+.".contains(&self.b[i]))
        {
            i += 1;
        }
        i
    }

    /// End of the value starting at `i`.
    fn value_end(&self, i: usize) -> usize {
        match self.b.get(i) {
            Some(b'"') => self.string_end(i),
            Some(b'(' | b'[' | b'{') => self.group_end(i),
            Some(_) => {
                let e = self.token_end(i);
                let j = self.ws(e);
                if self.b.get(j) == Some(&b'(') && e > i {
                    self.group_end(j)
                } else {
                    e.max(i + 1)
                }
            }
            None => i,
        }
    }

    /// The bracket that opens the value at `i` (skipping a RON variant name).
    fn open(&self, i: usize) -> Option<usize> {
        match self.b.get(i)? {
            b'(' | b'[' | b'{' => Some(i),
            c if c.is_ascii_alphabetic() => {
                let j = self.ws(self.token_end(i));
                (self.b.get(j) == Some(&b'(')).then_some(j)
            }
            _ => None,
        }
    }

    /// Start of each element at depth 1 of the group opened at `o`, with
    /// the key for `key: value` entries.
    fn entries(&self, o: usize) -> Vec<(Option<String>, usize)> {
        let end = self.group_end(o) - 1;
        let mut out = Vec::new();
        let mut i = self.ws(o + 1);
        while i < end {
            let start = i;
            let mut key = None;
            let k_end = if self.b[i] == b'"' {
                self.string_end(i)
            } else {
                self.token_end(i)
            };
            let c = self.ws(k_end);
            let mut v = start;
            if k_end > start && self.b.get(c) == Some(&b':') {
                key = Some(
                    String::from_utf8_lossy(&self.b[start..k_end])
                        .trim_matches('"')
                        .to_string(),
                );
                v = self.ws(c + 1);
            }
            out.push((key, v));
            i = self.ws(self.value_end(v));
            if self.b.get(i) == Some(&b',') {
                i = self.ws(i + 1);
            } else {
                break;
            }
        }
        out
    }

    fn field(&self, v: usize, name: &str) -> Option<usize> {
        let o = self.open(v)?;
        let es = self.entries(o);
        if let Some((_, p)) = es.iter().find(|(k, _)| k.as_deref() == Some(name)) {
            return Some(*p);
        }
        // A JSON enum variant: `{"Name": {...}}`; look inside it.
        match es.as_slice() {
            [(Some(k), p)] if k.starts_with(|c: char| c.is_ascii_uppercase()) => {
                self.field(*p, name)
            }
            _ => None,
        }
    }

    fn index(&self, v: usize, i: usize) -> Option<usize> {
        let o = self.open(v)?;
        if self.b[o] == b'{' {
            // A JSON variant wrapping a list.
            if let [(Some(_), p)] = self.entries(o).as_slice() {
                return self.index(*p, i);
            }
        }
        self.entries(o).get(i).map(|e| e.1)
    }
}

/// 1-based line and column of the value at `path`, or of the deepest part
/// of the path that could be found.
pub(crate) fn locate(text: &str, path: &str) -> (usize, usize) {
    line_column(text, find(text, path))
}

/// Where the value at `path` is a string: the line and column of byte
/// `at` of its decoded text (escapes and raw strings read as RON and JSON
/// read them), so that a mistake inside a function's expression is shown
/// where it is in the file.
pub(crate) fn locate_in_string(text: &str, path: &str, at: usize) -> (usize, usize) {
    let start = find(text, path);
    let b = text.as_bytes();
    let mut i = start;
    // A raw string r"…" or r#"…"#: no escapes.
    let raw = b.get(i) == Some(&b'r');
    if raw {
        while i < b.len() && b[i] != b'"' {
            i += 1;
        }
    }
    if b.get(i) != Some(&b'"') {
        return line_column(text, start);
    }
    i += 1;
    let mut decoded = 0;
    while i < b.len() && decoded < at {
        let c = b[i];
        if c == b'"' && !raw {
            break;
        }
        if c == b'\\' && !raw {
            // \n, \", \\, \u{…} or \uXXXX: one char of the decoded text.
            let (len, out) = escape(&text[i..]);
            i += len;
            decoded += out;
        } else {
            let ch = text[i..].chars().next().map_or(1, char::len_utf8);
            i += ch;
            decoded += ch;
        }
    }
    line_column(text, i)
}

/// Source length and decoded length of the escape at the start of `s`.
fn escape(s: &str) -> (usize, usize) {
    let b = s.as_bytes();
    match b.get(1) {
        Some(b'u') if b.get(2) == Some(&b'{') => {
            let end = s.find('}').map_or(s.len(), |e| e + 1);
            let ch = u32::from_str_radix(&s[3..end.saturating_sub(1).max(3)], 16)
                .ok()
                .and_then(char::from_u32)
                .map_or(1, char::len_utf8);
            (end, ch)
        }
        Some(b'u') => {
            let ch = s
                .get(2..6)
                .and_then(|h| u32::from_str_radix(h, 16).ok())
                .and_then(char::from_u32)
                .map_or(1, char::len_utf8);
            (6.min(s.len()), ch)
        }
        Some(b'x') => (4.min(s.len()), 1),
        _ => (2.min(s.len()), 1),
    }
}

fn find(text: &str, path: &str) -> usize {
    let s = Scan { b: text.as_bytes() };
    let mut at = s.ws(0);
    for seg in segments(path) {
        let next = match seg {
            Seg::Field(f) => s.field(at, f),
            Seg::Index(i) => s.index(at, i),
        };
        match next {
            Some(n) => at = n,
            None => break,
        }
    }
    at
}

fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.len(), |n| before.len() - n - 1)
        + 1;
    (line, col)
}

#[cfg(test)]
mod tests {
    use super::locate;

    #[test]
    fn finds_ron_and_json_paths() {
        let ron = "(\n  tree: Blend(children: [\n    Primitive(radius: 1.0),\n    Primitive(skeleton: Point(center: (0, 0, 0)), radius: -1.0),\n  ]),\n)";
        assert_eq!(locate(ron, "tree.children[1].radius"), (4, 59));
        assert_eq!(locate(ron, "tree.children[1].skeleton.center"), (4, 39));
        let json = "{\"tree\": {\"Blend\": {\"children\": [\n {\"Primitive\": {\"radius\": 1}},\n {\"Primitive\": {\"radius\": -1}}]}}}";
        assert_eq!(locate(json, "tree.children[1].radius"), (3, 27));
        // A path that goes further than the text: the deepest part found.
        assert_eq!(locate(ron, "tree.children[7].radius"), (2, 25));
    }

    #[test]
    fn finds_bytes_inside_strings() {
        use super::locate_in_string as at;
        let ron = "(\n  tree: Shape(shape: Function(expr: \"x + \\\"q\\\" + y\")),\n)";
        // Byte 5 of `x + "q" + y` is the q, after one escaped quote.
        assert_eq!(at(ron, "tree.shape.expr", 5), (2, 44));
        let raw = "(expr: r#\"a\nb + q\"#)";
        assert_eq!(at(raw, "expr", 6), (2, 5));
        let json = "{\"expr\": \"\\u00e9 + q\"}";
        // é is two bytes of the decoded text and six of the source.
        assert_eq!(at(json, "expr", 5), (1, 20));
    }
}

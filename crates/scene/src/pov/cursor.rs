//! The token cursor: one token of lookahead over the frames of
//! [`super::source`], with directives and macro calls handled as the
//! tokens are read (so every parser sees the expanded stream), the scopes
//! of declared names, and located errors.

use super::lexer::{Pos, Tok};
use super::source::{Files, Frame, FrameKind, Tokens};
use super::state::State;
use super::values::{Declared, Val};
use blobtree_field::{Field, Node};
use std::collections::{HashMap, HashSet};
use std::hash::BuildHasherDefault;

use super::control::Fnv;

pub(crate) use super::control::{Control, Scope};

mod read;
mod scopes;

/// A parse error at a position.
#[derive(Debug)]
pub(crate) struct PovError {
    pub pos: Pos,
    pub message: String,
}

pub(crate) type Result<T> = std::result::Result<T, PovError>;

/// A message the scene asked for (`#debug`, `#warning`) or a construct
/// left out of the picture.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Note {
    pub pos: Pos,
    pub message: String,
    /// A warning (else `#debug` output).
    pub warning: bool,
}

/// Nested directives and macro frames before the input is refused as
/// runaway recursion rather than overflowing the stack.
const MAX_DIRECTIVE_NESTING: usize = 64;
const MAX_FRAMES: usize = 1000;

/// Loop iterations (`#while`, `#for`) of one parse before it is refused.
pub(crate) const MAX_ITERATIONS: u64 = 1_000_000;

/// Macro calls of one parse before it is refused: a macro that calls
/// itself twice runs away without a loop and within the nesting limit.
pub(crate) const MAX_MACRO_CALLS: u64 = 1_000_000;

/// Tokens one parse may run, counting every pass of a loop and every
/// macro call, in loops that do not count steadily to their end: the work
/// budget that stops a runaway no rule foresees (a condition that stands
/// still while the body changes other names, a random walk with no drift,
/// a macro that recurses outside loops) in well under a second. A loop
/// that counts steadily to an end within the pass limit is bounded by
/// that limit and is not held to it, whatever its body costs (a loop that
/// builds a million blob components runs 38 M tokens); a loop that places
/// objects by rejection may run 25 M, about 125,000 passes of 200 tokens.
pub(crate) const MAX_TOKENS: u64 = 25_000_000;

/// Bytes of strings and elements of arrays one parse may make in all: a
/// string grown by a byte a pass copies itself every pass, so the limit
/// on one string's length alone lets it take minutes.
pub(crate) const MAX_MADE: u64 = 1 << 28;

/// Where the cursor is, to come back to when a declaration turns out to
/// be outside the subset.
pub(crate) struct Mark {
    frames: usize,
    i: usize,
    controls: usize,
    scopes: usize,
    cur: Option<(Tok, Pos)>,
}

/// The token stream, the declared names, and the scene so far.
pub(crate) struct Cursor {
    pub files: Files,
    frames: Vec<Frame>,
    /// The next token, read on demand.
    cur: Option<(Tok, Pos)>,
    /// Where the last token read was (for errors at the end of input).
    last: Pos,
    /// Declared names: the global scope first, then one per include file
    /// and macro call.
    scopes: Vec<Scope>,
    pub controls: Vec<Control>,
    /// The first error a directive met; later errors are its echoes.
    pub failed: Option<PovError>,
    /// Directives being handled inside one another.
    nesting: usize,
    /// Frames at or below this depth keep their directives waiting.
    hold: Option<usize>,
    /// The depth of the frame the directive being handled came from.
    directive_frame: usize,
    pub iterations: u64,
    /// Tokens read so far.
    pub tokens: u64,
    /// [`Cursor::tokens`] at the last look at the budget, and the tokens
    /// run so far outside bounded loops (see [`MAX_TOKENS`]).
    pub unbounded: std::cell::Cell<(u64, u64)>,
    /// Bytes of strings and array elements made so far (see [`MAX_MADE`]).
    made: std::cell::Cell<u64>,
    /// Macro calls so far.
    pub macro_calls: u64,
    /// The state a loop condition can read, as a hash (see
    /// [`super::runaway::entry`]): the names bound to values and the random
    /// streams. With [`Cursor::changes`], what a `#while` compares from
    /// pass to pass.
    pub state: u64,
    /// Counts the changes the hash leaves out: objects, textures and the
    /// like declared, array elements set, names removed.
    pub changes: u64,
    /// The names ever bound to a macro: an identifier is looked up as a
    /// possible macro call only when it is one of them (one hash, not a
    /// walk of the scopes for every keyword).
    macro_names: HashSet<String, BuildHasherDefault<Fnv>>,
    /// A `#while` condition is being read: a comparison with an infinite
    /// or NaN bound there is refused, as the loop could never end.
    pub in_loop_condition: bool,
    /// The comparisons the loop condition being read has made.
    pub loop_comparisons: Vec<super::runaway::Comparison>,
    /// The caller's stop flag, looked at on every loop pass and macro call.
    pub cancel: Option<super::PovCancel>,
    /// Include directives run so far.
    pub includes: usize,
    pub notes: Vec<Note>,
    /// The states of the `seed()` streams.
    pub random_streams: Vec<u32>,
    /// Warnings met inside a declaration, given when the name is used.
    pub deferred: HashMap<String, Vec<Note>>,
    /// The scene so far.
    pub s: State,
    /// Expression factors open around the one being read.
    pub depth: usize,
    /// Vector literals open around the expression being read: there `>`
    /// closes the vector instead of comparing.
    pub in_vector: usize,
    /// An operand already read, which the expression being read starts
    /// with (an array element read before it was known to be a number).
    pub pending: Option<Val>,
    /// The fields `inside(object, point)` compiled, by the object's
    /// address (the entry holds the object, so the address stays its).
    pub fields: HashMap<usize, (std::sync::Arc<Node>, Field)>,
    /// The tracers `trace(object, ...)` built, keyed as `fields`.
    pub tracers: HashMap<usize, (std::sync::Arc<Node>, std::sync::Arc<blobtree_trace::Tracer>)>,
}

impl Cursor {
    pub fn new(files: Files, toks: Tokens) -> Self {
        let end = toks.len() - 1;
        let last = toks[0].1;
        Cursor {
            files,
            frames: vec![Frame {
                toks,
                i: 0,
                end,
                kind: FrameKind::File,
                controls: 0,
                scope: false,
            }],
            cur: None,
            last,
            scopes: vec![Scope::default()],
            controls: Vec::new(),
            failed: None,
            nesting: 0,
            hold: None,
            directive_frame: 1,
            iterations: 0,
            tokens: 0,
            unbounded: std::cell::Cell::new((0, 0)),
            made: std::cell::Cell::new(0),
            macro_calls: 0,
            state: 0,
            changes: 0,
            macro_names: Default::default(),
            in_loop_condition: false,
            loop_comparisons: Vec::new(),
            cancel: None,
            includes: 0,
            notes: Vec::new(),
            deferred: HashMap::new(),
            random_streams: Vec::new(),
            s: State::default(),
            depth: 0,
            in_vector: 0,
            pending: None,
            fields: HashMap::new(),
            tracers: HashMap::new(),
        }
    }

    /// Reads tokens until one that is not a directive or a macro call.
    /// A directive met while one is held (see [`Cursor::held`]) waits in
    /// the lookahead until the hold ends.
    #[inline]
    fn fill(&mut self) {
        // The usual case, inline: the expression parser peeks at the
        // token it already holds at every level of precedence.
        if matches!(&self.cur, Some((t, _)) if !matches!(t, Tok::Directive(_))) {
            return;
        }
        self.fill_slow();
    }

    /// A token as written that needs no directive run and is no macro
    /// call goes straight to the lookahead; the rest to
    /// [`Cursor::fill_directives`], whose frame is large.
    #[inline(never)]
    fn fill_slow(&mut self) {
        if self.cur.is_none() && self.failed.is_none() {
            if let Some(f) = self.frames.last_mut() {
                if f.i < f.end {
                    let plain = match &f.toks[f.i].0 {
                        Tok::Directive(_) => false,
                        Tok::Ident(name) => {
                            self.macro_names.is_empty() || !self.macro_names.contains(&**name)
                        }
                        _ => true,
                    };
                    if plain {
                        let t = f.toks[f.i].clone();
                        f.i += 1;
                        self.tokens += 1;
                        self.last = t.1;
                        self.cur = Some(t);
                        return;
                    }
                }
            }
        }
        self.fill_directives();
    }

    /// The path of a file a scene names (a font, an image), searched as
    /// include files are; a located error naming `what` and the folders
    /// looked in when it is not there.
    pub fn find_file(&self, name: &str, at: Pos, what: &str) -> Result<std::path::PathBuf> {
        self.files.resolve(name).or_else(|dirs| {
            let looked: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
            self.err(
                at,
                format!(
                    "{what} `{name}` is not found (looked in {})",
                    looked.join(", ")
                ),
            )
        })
    }

    /// Counts `n` bytes of strings or elements of arrays made at `pos`.
    pub fn make(&self, pos: Pos, n: usize, what: &str) -> Result<()> {
        let made = self.made.get().saturating_add(n as u64);
        self.made.set(made);
        if made > MAX_MADE {
            return self.err(
                pos,
                format!("this scene made more than {MAX_MADE} bytes of strings and elements of arrays in all (the last, {what}): refused as runaway"),
            );
        }
        Ok(())
    }

    /// Whether `name` was ever bound to a macro.
    #[inline]
    fn may_be_macro(&self, name: &str) -> bool {
        !self.macro_names.is_empty() && self.macro_names.contains(name)
    }

    #[inline(never)]
    fn fill_directives(&mut self) {
        loop {
            if let Some((Tok::Directive(_), _)) = &self.cur {
                if self.hold.is_some_and(|h| self.frames.len() <= h) {
                    return;
                }
                let Some((Tok::Directive(d), pos)) = self.cur.take() else {
                    unreachable!("matched above")
                };
                // Frames above this one were read after the directive.
                let outer = std::mem::replace(&mut self.directive_frame, self.frames.len());
                let r = self.nested(pos, |c| c.directive(&d, pos));
                self.directive_frame = outer;
                self.record(r);
                continue;
            }
            if self.cur.is_some() {
                return;
            }
            if self.failed.is_some() {
                self.cur = Some((Tok::Eof, self.last));
                return;
            }
            let (tok, pos) = match self.raw() {
                Ok(t) => t,
                Err(e) => {
                    self.failed = Some(e);
                    continue;
                }
            };
            match &tok {
                Tok::Ident(name)
                    if self.may_be_macro(name)
                        && matches!(self.lookup(name), Some(Declared::Macro(_))) =>
                {
                    let name = name.clone();
                    let r = self.nested(pos, |c| c.invoke_macro(&name, pos));
                    self.record(r);
                }
                _ => self.cur = Some((tok, pos)),
            }
        }
    }

    /// Keeps the first failure: what follows it sees the end.
    fn record(&mut self, r: Result<()>) {
        if let Err(e) = r {
            if self.failed.is_none() {
                self.failed = Some(e);
            }
        }
    }

    /// Runs `f` (a directive reading its argument) with the directives of
    /// this frame held: an expression that looks past its end must not
    /// run the next directive before this one is done.
    pub fn held<T>(&mut self, f: impl FnOnce(&mut Self) -> T) -> T {
        let outer = self.hold.replace(self.directive_frame);
        let r = f(self);
        self.hold = outer;
        r
    }

    fn nested(&mut self, pos: Pos, f: impl FnOnce(&mut Self) -> Result<()>) -> Result<()> {
        if self.nesting >= MAX_DIRECTIVE_NESTING {
            return self.err(
                pos,
                format!("directives and macro calls nested more than {MAX_DIRECTIVE_NESTING} deep inside one another (does a `#declare` of a number lack its `;`?)"),
            );
        }
        self.nesting += 1;
        let r = f(self);
        self.nesting -= 1;
        r
    }

    /// The next token of the frames as written: no directive is handled.
    /// Leaving a file or macro closes its scope.
    #[inline]
    pub fn raw(&mut self) -> Result<(Tok, Pos)> {
        // The usual case inline: a token left in the frame.
        if let Some(f) = self.frames.last_mut() {
            if f.i < f.end {
                let t = f.toks[f.i].clone();
                f.i += 1;
                self.tokens += 1;
                self.last = t.1;
                return Ok(t);
            }
        }
        self.raw_slow()
    }

    /// The token read ahead, if any (after [`Cursor::peek`]).
    pub fn held_token(&self) -> Option<&Tok> {
        self.cur.as_ref().map(|(t, _)| t)
    }

    /// The `k`-th token after the one held (0: the next), as written in
    /// the same frame, when it is there (no directive or macro is run to
    /// find it).
    pub fn raw_after(&self, k: usize) -> Option<&Tok> {
        let f = self.frames.last()?;
        (self.cur.is_some() && f.i + k < f.end).then(|| &f.toks[f.i + k].0)
    }

    #[inline(never)]
    fn raw_slow(&mut self) -> Result<(Tok, Pos)> {
        loop {
            let n = self.frames.len();
            let f = self.frames.last_mut().expect("the scene's frame");
            if f.i < f.end {
                let t = f.toks[f.i].clone();
                f.i += 1;
                self.tokens += 1;
                self.last = t.1;
                return Ok(t);
            }
            if matches!(f.kind, FrameKind::Function) {
                return Ok((Tok::End, self.last));
            }
            if n == 1 {
                let eof = f.toks[f.end].clone();
                if let Some(open) = self.controls.last() {
                    return self.err(
                        open.pos(),
                        format!("`{}` has no `#end` before the end of the file", open.name()),
                    );
                }
                return Ok(eof);
            }
            self.leave_frame()?;
        }
    }

    /// Whether the next token as written is `c` (in the same frame),
    /// consuming it if so. For the `;` ending a declaration, which must not
    /// run the directive after it.
    pub fn raw_eat(&mut self, c: char) -> bool {
        if let Some((t, _)) = &self.cur {
            // Already read ahead (an expression looked for an operator).
            if *t == Tok::Punct(c) {
                self.cur = None;
                return true;
            }
            return false;
        }
        let f = self.frames.last_mut().expect("the scene's frame");
        if f.i < f.end && f.toks[f.i].0 == Tok::Punct(c) {
            f.i += 1;
            self.tokens += 1;
            true
        } else {
            false
        }
    }

    /// Whether the next token as written is the word `w` (in the same
    /// frame); nothing is read.
    pub fn raw_is_word(&self, w: &str) -> bool {
        self.raw_is(|t| matches!(t, Tok::Ident(s) if &**s == w))
    }

    /// Whether the next token as written passes `f`; nothing is read.
    pub fn raw_is(&self, f: impl Fn(&Tok) -> bool) -> bool {
        if let Some((t, _)) = &self.cur {
            return f(t);
        }
        let fr = self.frames.last().expect("the scene's frame");
        fr.i < fr.end && f(&fr.toks[fr.i].0)
    }

    /// The next token as written must be a name (a declaration's, a loop
    /// variable's): macro names are not expanded here.
    pub fn raw_name(&mut self, what: &str) -> Result<(String, Pos)> {
        let (tok, pos) = match self.cur.take() {
            Some(t) => t,
            None => self.raw()?,
        };
        match tok {
            Tok::Ident(name) => Ok((name.to_string(), pos)),
            t => self.err(pos, format!("expected {what}, found {}", t.describe())),
        }
    }

    pub fn leave_frame(&mut self) -> Result<()> {
        let f = self.frames.pop().expect("a frame to leave");
        if self.controls.len() > f.controls {
            let open = &self.controls[f.controls];
            let place = match f.kind {
                FrameKind::Macro(..) => "macro",
                _ => "file",
            };
            return self.err(
                open.pos(),
                format!("`{}` has no `#end` in its {place}", open.name()),
            );
        }
        if f.scope {
            self.pop_scopes(self.scopes.len() - 1);
        }
        Ok(())
    }

    /// Starts reading `toks[start..end]`; `scope` opens a scope of
    /// `#local` names holding `locals`.
    pub fn enter(
        &mut self,
        toks: Tokens,
        (start, end): (usize, usize),
        kind: FrameKind,
        locals: Option<Scope>,
        pos: Pos,
    ) -> Result<()> {
        if self.frames.len() >= MAX_FRAMES {
            return self.err(
                pos,
                format!("macros, functions and include files nested more than {MAX_FRAMES} deep (a macro calling itself without end?)"),
            );
        }
        // A token read ahead belongs after the new frame: put it back.
        if let Some((t, _)) = self.cur.take() {
            if !matches!(t, Tok::Eof | Tok::End) {
                self.frames.last_mut().expect("the scene's frame").i -= 1;
            }
        }
        let scope = locals.is_some();
        if let Some(l) = locals {
            let k = self.scopes.len();
            for (name, d) in &l {
                if let Some(h) = super::runaway::entry(k, name, d) {
                    self.state ^= h;
                }
            }
            self.scopes.push(l);
        }
        self.frames.push(Frame {
            toks,
            i: start,
            end,
            kind,
            controls: self.controls.len(),
            scope,
        });
        Ok(())
    }

    /// The number of frames, and the top frame's next token index.
    pub fn here(&self) -> (usize, usize) {
        let f = self.frames.last().expect("the scene's frame");
        (self.frames.len() - 1, f.i)
    }

    /// Moves the top frame (which must be `frame`) to token `at`.
    pub fn jump(&mut self, frame: usize, at: usize, pos: Pos) -> Result<()> {
        if self.frames.len() - 1 != frame {
            return self.err(pos, "a loop must end in the file or macro where it starts");
        }
        self.frames[frame].i = at;
        self.cur = None;
        Ok(())
    }

    pub fn top_frame(&self) -> &Frame {
        self.frames.last().expect("the scene's frame")
    }

    /// The file ids of the files being read, innermost last.
    pub fn open_files(&self) -> Vec<usize> {
        self.frames
            .iter()
            .filter(|f| matches!(f.kind, FrameKind::File))
            .map(|f| f.toks.last().map_or(0, |t| t.1.file))
            .collect()
    }

    pub fn mark(&self) -> Mark {
        Mark {
            frames: self.frames.len(),
            i: self.top_frame().i,
            controls: self.controls.len(),
            scopes: self.scopes.len(),
            cur: self.cur.clone(),
        }
    }

    /// Goes back to `m`, when the frames it was in are still open.
    pub fn reset(&mut self, m: Mark) -> bool {
        if self.frames.len() < m.frames || self.failed.is_some() {
            return false;
        }
        self.frames.truncate(m.frames);
        self.pop_scopes(m.scopes);
        self.controls.truncate(m.controls);
        self.frames.last_mut().expect("the scene's frame").i = m.i;
        self.cur = m.cur;
        true
    }

    pub fn peek(&mut self) -> &Tok {
        self.fill();
        &self.cur.as_ref().expect("filled").0
    }

    pub fn pos(&mut self) -> Pos {
        self.fill();
        self.cur.as_ref().expect("filled").1
    }

    pub fn next(&mut self) -> (Tok, Pos) {
        self.fill();
        let t = self.cur.take().expect("filled");
        if t.0 == Tok::Eof {
            // The end stays the end.
            self.cur = Some(t.clone());
        }
        t
    }

    /// Puts back a token just read (the lookahead must be empty).
    pub fn unread(&mut self, t: Tok) {
        debug_assert!(self.cur.is_none());
        self.cur = Some((t, self.last));
    }

    /// An error at `pos`; inside a macro it says which call led there.
    pub fn err<T>(&self, pos: Pos, message: impl Into<String>) -> Result<T> {
        let mut message = message.into();
        for f in self.frames.iter().rev() {
            if let FrameKind::Macro(name, at) = &f.kind {
                if *at != pos {
                    message.push_str(&format!(
                        " (in the macro `{name}` called at {}:{}:{})",
                        self.files.names[at.file], at.line, at.column
                    ));
                }
                break;
            }
        }
        Err(PovError { pos, message })
    }

    /// An error at the next token.
    pub fn err_here<T>(&mut self, message: impl Into<String>) -> Result<T> {
        let pos = self.pos();
        self.err(pos, message)
    }

    /// An error at the next token: "expected X, found Y".
    pub fn expected<T>(&mut self, what: &str) -> Result<T> {
        let found = self.peek().describe();
        self.err_here(format!("expected {what}, found {found}"))
    }

    /// `name` is used: the warnings its declaration met count now (once).
    pub fn used(&mut self, name: &str) {
        if let Some(n) = self.deferred.remove(name) {
            self.notes.extend(n);
        }
    }

    pub fn warn(&mut self, pos: Pos, message: impl Into<String>) {
        self.notes.push(Note {
            pos,
            message: message.into(),
            warning: true,
        });
    }

    pub fn is_punct(&mut self, c: char) -> bool {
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
    pub fn ident(&mut self) -> Option<&str> {
        match self.peek() {
            Tok::Ident(s) => Some(s),
            _ => None,
        }
    }

    /// The next identifier, owned.
    pub fn word(&mut self) -> Option<String> {
        self.ident().map(str::to_string)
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

    /// Scopes open now.
    pub fn scope_count(&self) -> usize {
        self.scopes.len()
    }

    /// Skips a balanced `{ ... }` as written (the first token must be `{`).
    pub fn skip_block(&mut self) -> Result<()> {
        let open = self.pos();
        self.punct('{')?;
        self.skip_to_close(open)
    }

    /// Skips tokens as written through the `}` that closes the `{` at
    /// `open`, just read.
    pub fn skip_to_close(&mut self, open: Pos) -> Result<()> {
        let mut depth = 1usize;
        loop {
            let (t, _) = self.raw()?;
            match t {
                Tok::Punct('{') => depth += 1,
                Tok::Punct('}') => {
                    depth -= 1;
                    if depth == 0 {
                        return Ok(());
                    }
                }
                Tok::Eof | Tok::End => {
                    return self.err(open, "this `{` has no matching `}`");
                }
                _ => {}
            }
        }
    }
}

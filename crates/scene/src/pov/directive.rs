//! The language directives, handled as the cursor reads them: `#declare`
//! and `#local`, `#undef`, conditionals, loops, `#switch`, `#macro` and
//! macro calls, `#include`, `#default`, and the messages `#debug`,
//! `#warning` and `#error`.

use super::cursor::{Control, Cursor, Result, MAX_ITERATIONS, MAX_MACRO_CALLS, MAX_TOKENS};
use super::lexer::{Pos, Tok};
use super::runaway::Trend;
use super::source::{FrameKind, IncludeError, MAX_INCLUDES, MAX_INCLUDE_DEPTH};
use super::values::{Declared, MacroDef, Val};
use std::rc::Rc;

/// Which directives end a skip at its own nesting level.
#[derive(Clone, Copy, PartialEq)]
enum Stop {
    /// `#else`, `#elseif` or `#end` (a false `#if` branch).
    Branch,
    /// `#case`, `#range`, `#else` or `#end` (a `#switch` looking for its case).
    Case,
    /// `#end` only.
    End,
}

/// Directives that open a block closed by `#end`.
fn opens(d: &str) -> bool {
    matches!(
        d,
        "if" | "ifdef" | "ifndef" | "while" | "for" | "switch" | "macro"
    )
}

impl Cursor {
    /// Handles the directive `#d` at `pos`.
    pub(crate) fn directive(&mut self, d: &str, pos: Pos) -> Result<()> {
        match d {
            "version" => {
                self.held(|c| c.float())?;
                self.raw_eat(';');
                Ok(())
            }
            "declare" | "local" => self.declaration(d == "local"),
            "undef" => {
                let (name, _) = self.raw_name("a name after `#undef`")?;
                self.undef(&name);
                Ok(())
            }
            "if" => {
                let v = self.condition()?;
                self.branch(v, pos)
            }
            "ifdef" | "ifndef" => {
                self.punct('(')?;
                let defined = self.defined()?;
                self.punct(')')?;
                self.branch(defined == (d == "ifdef"), pos)
            }
            "else" | "elseif" => match self.controls.last() {
                Some(Control::If(_)) => {
                    self.controls.pop();
                    self.skip(Stop::End, pos).map(|_| ())
                }
                // Inside the case taken, `#else` falls through.
                Some(Control::Switch(_)) if d == "else" => Ok(()),
                _ => self.err(pos, format!("`#{d}` without an open `#if`")),
            },
            "end" => self.end(pos),
            "while" => {
                let (frame, at) = self.here();
                if self.loop_condition()? {
                    let mut trend = Trend::default();
                    trend.pass(&self.loop_comparisons);
                    let trend = std::rc::Rc::new(std::cell::Cell::new(trend));
                    let state = (self.state, self.changes);
                    let scopes = self.scope_count();
                    self.controls.push(Control::While {
                        pos,
                        frame,
                        at,
                        trend,
                        state,
                        scopes,
                    });
                    Ok(())
                } else {
                    self.skip(Stop::End, pos).map(|_| ())
                }
            }
            "for" => self.for_loop(pos),
            "switch" => self.switch(pos),
            "case" | "range" => match self.controls.last() {
                // Falling through from the case taken: read and ignore.
                Some(Control::Switch(_)) => {
                    self.case_matches(d, 0.0)?;
                    Ok(())
                }
                _ => self.err(pos, format!("`#{d}` outside a `#switch`")),
            },
            "break" => self.break_out(pos),
            "macro" => self.macro_def(pos),
            "include" => self.include(pos),
            "default" => super::texture::default_directive(self),
            "debug" | "warning" | "render" | "statistics" => {
                let text = self.held(|c| c.string())?;
                let text = text.trim_end_matches('\n').to_string();
                self.notes.push(super::cursor::Note {
                    pos,
                    message: text,
                    warning: d == "warning",
                });
                Ok(())
            }
            "error" => {
                let text = self.held(|c| c.string())?;
                self.err(pos, format!("#error: {}", text.trim_end()))
            }
            "fopen" | "fclose" | "read" | "write" => self.err(
                pos,
                format!(
                    "the file directive `#{d}` is not supported: scenes cannot read or write files"
                ),
            ),
            _ => self.err(pos, format!("unknown directive `#{d}`")),
        }
    }

    /// A `#while` condition: `condition` with comparisons against
    /// an infinite or NaN bound refused (see `comparison`).
    /// Its comparisons are left in `loop_comparisons` (a loop read inside
    /// the condition, in a macro it calls, keeps its own).
    fn loop_condition(&mut self) -> Result<bool> {
        let outer = std::mem::replace(&mut self.in_loop_condition, true);
        let outer_comparisons = std::mem::take(&mut self.loop_comparisons);
        let r = self.condition();
        self.in_loop_condition = outer;
        if outer {
            // This loop ran inside another's condition: that one's
            // comparisons are the ones to keep.
            self.loop_comparisons = outer_comparisons;
        }
        r
    }

    /// `( float )` as a truth value.
    fn condition(&mut self) -> Result<bool> {
        self.punct('(')?;
        let v = self.float_or_bool()?;
        self.punct(')')?;
        Ok(v != 0.0)
    }

    fn float_or_bool(&mut self) -> Result<f64> {
        let pos = self.pos();
        match self.expr()? {
            Val::Float(v) => Ok(v),
            other => self.err(pos, format!("expected a number, found a {}", other.kind())),
        }
    }

    /// Whether the name (or array element) that follows is declared.
    pub(crate) fn defined(&mut self) -> Result<bool> {
        let (name, _) = self.raw_name("a name")?;
        if self.is_punct('[') {
            let Some(Declared::Array(_)) = self.lookup(&name) else {
                // Read the index anyway.
                self.next();
                self.float()?;
                self.punct(']')?;
                return Ok(false);
            };
            return Ok(self.array_element(&name)?.is_some());
        }
        Ok(self.lookup(&name).is_some())
    }

    /// Enters an `#if` branch when `taken`, else skips to the branch that
    /// is.
    fn branch(&mut self, mut taken: bool, pos: Pos) -> Result<()> {
        loop {
            if taken {
                self.controls.push(Control::If(pos));
                return Ok(());
            }
            let (stop, at) = self.skip(Stop::Branch, pos)?;
            match stop.as_str() {
                "else" => taken = true,
                "elseif" => {
                    let _ = at;
                    taken = self.condition()?;
                }
                _ => return Ok(()),
            }
        }
    }

    /// Skips tokens as written up to the directive that `stop` names at
    /// this nesting level, which is read; returns its name and position.
    fn skip(&mut self, stop: Stop, opened: Pos) -> Result<(String, Pos)> {
        let mut depth = 0usize;
        let frame = self.here().0;
        loop {
            if self.here().0 != frame || self.top_frame().i >= self.top_frame().end {
                return self.err(
                    opened,
                    "this directive has no matching `#end` in its file or macro",
                );
            }
            let (t, p) = self.raw()?;
            let Tok::Directive(d) = t else { continue };
            if opens(&d) {
                depth += 1;
            } else if &*d == "end" {
                if depth == 0 {
                    return Ok((d.to_string(), p));
                }
                depth -= 1;
            } else if depth == 0 {
                let hit = match stop {
                    Stop::Branch => &*d == "else" || &*d == "elseif",
                    Stop::Case => matches!(&*d, "case" | "range" | "else"),
                    Stop::End => false,
                };
                if hit {
                    return Ok((d.to_string(), p));
                }
            }
        }
    }

    fn end(&mut self, pos: Pos) -> Result<()> {
        let Some(top) = self.controls.last().cloned() else {
            return self.err(
                pos,
                "`#end` without an open `#if`, `#while`, `#for`, `#switch` or `#macro`",
            );
        };
        if self.controls.len() <= self.top_frame().controls {
            return self.err(
                pos,
                format!(
                    "`#end` here closes `{}` of another file or macro",
                    top.name()
                ),
            );
        }
        match top {
            Control::If(_) | Control::Switch(_) => {
                self.controls.pop();
                Ok(())
            }
            Control::While {
                pos: start,
                frame,
                at,
                trend,
                state,
                ..
            } => {
                self.count_iteration(pos)?;
                self.jump(frame, at, pos)?;
                if !self.loop_condition()? {
                    self.controls.pop();
                    self.skip(Stop::End, pos)?;
                    return Ok(());
                }
                if (self.state, self.changes) == state {
                    return self.err(
                        start,
                        "this `#while` would run for ever: its pass ended with every name holding what it held when the pass before ended (the same values, array elements and random numbers), so every pass does the same: refused as runaway",
                    );
                }
                let mut t = trend.get();
                let projected = t.pass(&self.loop_comparisons);
                t.bounded = projected.is_some_and(|p| !p.average && p.passes.is_finite());
                trend.set(t);
                if let Some(p) = projected {
                    self.check_projected(start, p, "`#while`")?;
                }
                let now = (self.state, self.changes);
                if let Some(Control::While { state: c, .. }) = self.controls.last_mut() {
                    *c = now;
                }
                Ok(())
            }
            Control::For {
                frame,
                at,
                ref var,
                end,
                step,
                ..
            } => {
                self.count_iteration(pos)?;
                let v = match self.lookup(var) {
                    Some(Declared::Value(Val::Float(v))) => *v + step,
                    _ => {
                        return self.err(
                            pos,
                            format!(
                                "the `#for` variable `{var}` must stay a number during the loop"
                            ),
                        )
                    }
                };
                if done(v, end, step) {
                    self.controls.pop();
                    return Ok(());
                }
                let var = var.clone();
                self.set_loop_var(var, v);
                self.jump(frame, at, pos)
            }
        }
    }

    /// Fails when the caller cancelled the parse, or when it has run
    /// through its budget of tokens: looked at on every loop pass and
    /// macro call, the only ways to run a token twice.
    pub(crate) fn check_work(&self, pos: Pos) -> Result<()> {
        // The tokens since the last look count against the budget unless
        // every open loop is bounded.
        let (mark, spent) = self.unbounded.get();
        let spent = if self.loops_bounded() {
            spent
        } else {
            spent + (self.tokens - mark)
        };
        self.unbounded.set((self.tokens, spent));
        if spent > MAX_TOKENS {
            return self.err(
                pos,
                format!("this scene ran more than {MAX_TOKENS} tokens, counting every loop pass and macro call, in loops that do not count steadily to their end: refused as runaway"),
            );
        }
        if self
            .cancel
            .as_ref()
            .is_some_and(super::PovCancel::is_cancelled)
        {
            return self.err(pos, "the parse was cancelled");
        }
        Ok(())
    }

    /// Whether a loop is open and every open loop is bounded by the pass
    /// limit: a `#for` (counted before its first pass), or a `#while` whose
    /// last pass projected a steady end within it. Such loops end, or meet
    /// the pass limit, whatever their bodies cost; the token budget is for
    /// the others (and for macros that recurse outside loops).
    fn loops_bounded(&self) -> bool {
        let mut loops = self
            .controls
            .iter()
            .filter(|c| matches!(c, Control::While { .. } | Control::For { .. }))
            .peekable();
        loops.peek().is_some()
            && loops.all(|c| match c {
                Control::While { trend, .. } => trend.get().bounded,
                _ => true,
            })
    }

    fn count_iteration(&mut self, pos: Pos) -> Result<()> {
        self.check_work(pos)?;
        self.iterations += 1;
        if self.iterations > MAX_ITERATIONS {
            return self.err(
                pos,
                format!(
                    "loops ran more than {MAX_ITERATIONS} times in this scene: refused as runaway"
                ),
            );
        }
        Ok(())
    }

    fn set_loop_var(&mut self, var: String, v: f64) {
        let local = self.lookup(&var).is_none();
        self.declare(var, Declared::Value(Val::Float(v)), local);
    }

    /// `#for (Var, Start, End [, Step])`.
    fn for_loop(&mut self, pos: Pos) -> Result<()> {
        self.punct('(')?;
        let (var, _) = self.raw_name("the loop variable's name")?;
        self.punct(',')?;
        let start = self.float()?;
        self.punct(',')?;
        let end = self.float()?;
        let step = if self.eat_punct(',') {
            self.float()?
        } else {
            1.0
        };
        if step == 0.0 {
            return self.err(pos, "a `#for` step of 0 never ends");
        }
        self.punct(')')?;
        if done(start, end, step) {
            return self.skip(Stop::End, pos).map(|_| ());
        }
        let passes = ((end - start) / step).floor() + 1.0;
        let p = super::runaway::Projection {
            passes,
            step: step.abs(),
            average: false,
        };
        self.check_projected(pos, p, "`#for`")?;
        self.set_loop_var(var.clone(), start);
        let (frame, at) = self.here();
        self.controls.push(Control::For {
            pos,
            frame,
            at,
            var,
            end,
            step,
        });
        Ok(())
    }

    fn switch(&mut self, pos: Pos) -> Result<()> {
        self.punct('(')?;
        let value = self.float_or_bool()?;
        self.punct(')')?;
        loop {
            let (stop, _) = self.skip(Stop::Case, pos)?;
            match stop.as_str() {
                "case" | "range" => {
                    if self.case_matches(&stop, value)? {
                        break;
                    }
                }
                "else" => break,
                _ => return Ok(()),
            }
        }
        self.controls.push(Control::Switch(pos));
        Ok(())
    }

    /// Reads `#case (v)` or `#range (a, b)` and tests `value` against it.
    fn case_matches(&mut self, d: &str, value: f64) -> Result<bool> {
        self.punct('(')?;
        let a = self.float_or_bool()?;
        let hit = if d == "range" {
            self.punct(',')?;
            let b = self.float_or_bool()?;
            value >= a && value <= b
        } else {
            (value - a).abs() < 1e-10
        };
        self.punct(')')?;
        Ok(hit)
    }

    /// `#break`: leaves the innermost `#switch` or loop.
    fn break_out(&mut self, pos: Pos) -> Result<()> {
        loop {
            if self.controls.len() <= self.top_frame().controls {
                return self.err(pos, "`#break` outside a `#switch`, `#while` or `#for`");
            }
            let top = self.controls.pop().expect("checked");
            self.skip(Stop::End, pos)?;
            if !matches!(top, Control::If(_)) {
                return Ok(());
            }
        }
    }

    /// `#macro Name(params) body #end`.
    fn macro_def(&mut self, pos: Pos) -> Result<()> {
        let (name, npos) = self.raw_name("the macro's name")?;
        if !self.raw_eat('(') {
            return self.err(npos, format!("expected `(` after `#macro {name}`"));
        }
        let mut params = Vec::new();
        if !self.raw_eat(')') {
            loop {
                let (p, _) = self.raw_name("a parameter name")?;
                params.push(p);
                if self.raw_eat(')') {
                    break;
                }
                if !self.raw_eat(',') {
                    return self.err(npos, "expected `,` or `)` in the macro's parameters");
                }
            }
        }
        let start = self.top_frame().i;
        self.skip(Stop::End, pos)?;
        let end = self.top_frame().i - 1;
        let toks = self.top_frame().toks.clone();
        let def = MacroDef {
            params,
            toks,
            start,
            end,
        };
        self.declare_global(name, Declared::Macro(Rc::new(def)));
        Ok(())
    }

    /// `Name(args)`: binds the arguments and reads the macro's body.
    pub(crate) fn invoke_macro(&mut self, name: &str, pos: Pos) -> Result<()> {
        let Some(Declared::Macro(def)) = self.lookup(name).cloned() else {
            unreachable!("checked by the caller")
        };
        self.punct('(')?;
        let mut args = Vec::new();
        if !self.eat_punct(')') {
            loop {
                args.push(self.rvalue(None)?);
                if self.eat_punct(')') {
                    break;
                }
                // POV-Ray's commas are optional: an object argument may be
                // followed straight by the next (`Align(Obj -y, 0)`).
                self.eat_punct(',');
            }
        }
        if args.len() != def.params.len() {
            return self.err(
                pos,
                format!(
                    "the macro `{name}` takes {} argument(s), got {}",
                    def.params.len(),
                    args.len()
                ),
            );
        }
        self.check_work(pos)?;
        self.macro_calls += 1;
        if self.macro_calls > MAX_MACRO_CALLS {
            return self.err(
                pos,
                format!("macros were called more than {MAX_MACRO_CALLS} times in this scene: refused as runaway"),
            );
        }
        let locals: super::cursor::Scope = def.params.iter().cloned().zip(args).collect();
        self.enter(
            def.toks.clone(),
            (def.start, def.end),
            FrameKind::Macro(name.to_string(), pos),
            Some(locals),
            pos,
        )
    }

    fn include(&mut self, pos: Pos) -> Result<()> {
        // A plain name is read as written: looking past it could leave the
        // file before the include is entered.
        let name = if self.raw_is(|t| matches!(t, Tok::Str(_))) {
            match self.raw()? {
                (Tok::Str(s), _) => s.to_string(),
                _ => unreachable!("checked"),
            }
        } else {
            self.held(|c| c.string())?
        };
        self.includes += 1;
        if self.includes > MAX_INCLUDES {
            return self.err(
                pos,
                format!("more than {MAX_INCLUDES} include files read: refused as runaway"),
            );
        }
        let open = self.open_files();
        if open.len() >= MAX_INCLUDE_DEPTH {
            return self.err(
                pos,
                format!("include files nested more than {MAX_INCLUDE_DEPTH} deep"),
            );
        }
        let (id, toks) = match self.files.include(&name) {
            Ok(t) => t,
            Err(IncludeError::Missing(dirs)) => {
                let searched: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
                return self.err(
                    pos,
                    format!(
                        "cannot find the include file \"{name}\": searched {} (add a folder with --include-path)",
                        searched.join(", ")
                    ),
                );
            }
            Err(IncludeError::Unreadable(p, why)) => {
                return self.err(pos, format!("cannot read \"{}\": {why}", p.display()))
            }
            Err(IncludeError::Lex(at, why)) => return self.err(at, why),
        };
        if open.contains(&id) {
            let chain: Vec<String> = open
                .iter()
                .chain(std::iter::once(&id))
                .map(|&f| self.files.names[f].clone())
                .collect();
            return self.err(pos, format!("include cycle: {}", chain.join(" includes ")));
        }
        let end = toks.len() - 1;
        self.enter(
            toks,
            (0, end),
            FrameKind::File,
            Some(super::cursor::Scope::default()),
            pos,
        )
    }

    /// `#declare Name = value` or `#local`, with an optional `;`; also
    /// `Name[i]...` for an array element.
    fn declaration(&mut self, local: bool) -> Result<()> {
        let (mut name, mut npos) = self.raw_name("a name to declare")?;
        if name == "deprecated" && !self.raw_is(|t| *t == Tok::Punct('=')) {
            // `#declare deprecated [once] "note" Name = ...` (POV-Ray 3.7).
            if self.raw_is_word("once") {
                self.raw()?;
            }
            match self.raw()? {
                (Tok::Str(_), _) => {}
                (t, p) => {
                    return self.err(
                        p,
                        format!("expected the deprecation note, found {}", t.describe()),
                    )
                }
            }
            (name, npos) = self.raw_name("a name to declare")?;
        }
        if super::parser::is_keyword(&name) {
            return self.err(
                npos,
                format!("`{name}` is a keyword and cannot be declared"),
            );
        }
        if self.is_punct('[') {
            let Some(Declared::Array(a)) = self.lookup(&name) else {
                return self.err(npos, format!("`{name}` is not an array"));
            };
            let dims = a.dims.clone();
            let i = self.array_index(&dims, &name)?;
            self.punct('=')?;
            let v = self.rvalue(Some(&name))?;
            self.raw_eat(';');
            if let Some(Declared::Array(a)) = self.lookup_mut(&name) {
                a.items[i] = Some(v);
            }
            return Ok(());
        }
        self.punct('=')?;
        // Warnings of a declaration count only where it is used: include
        // files declare far more than a scene uses.
        let before = self.notes.len();
        let v = self.rvalue(Some(&name))?;
        self.raw_eat(';');
        if self.notes.len() == before {
            // Nothing said: the usual case, a loop's counter.
            if !self.deferred.is_empty() {
                self.deferred.remove(&name);
            }
        } else {
            let warnings: Vec<_> = self.notes.drain(before..).collect();
            let (warnings, debug): (Vec<_>, Vec<_>) = warnings.into_iter().partition(|n| n.warning);
            self.notes.extend(debug);
            if warnings.is_empty() {
                self.deferred.remove(&name);
            } else {
                self.deferred.insert(name.clone(), warnings);
            }
        }
        self.declare(name, v, local);
        Ok(())
    }
}

/// Whether a loop at `v` has passed `end` going by `step`.
fn done(v: f64, end: f64, step: f64) -> bool {
    if step > 0.0 {
        v > end + 1e-10
    } else {
        v < end - 1e-10
    }
}

/// What a non-finite bound is, for the runaway errors: a number past
/// ±1.8e308 (such as `1e999`) reads as infinite.
pub(crate) fn non_finite(v: f64) -> String {
    if v.is_nan() {
        "this bound is not a number (NaN)".into()
    } else {
        format!(
            "this bound is {}infinite (a number past ±1.8e308, such as 1e999, reads as infinite)",
            if v < 0.0 { "minus " } else { "" }
        )
    }
}

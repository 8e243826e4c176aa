//! Where tokens come from: the scene file, the files it includes, macro
//! bodies and function bodies, as a stack of frames over shared token
//! lists; and the search for `#include` files.

use super::lexer::{tokenize, Pos, Tok};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// A file's tokens, shared by every frame that reads them.
pub(crate) type Tokens = Rc<[(Tok, Pos)]>;

/// Folders POV-Ray 3.7's standard include files are installed in, searched
/// after the scene's folder and the `--include-path` folders.
pub const SYSTEM_INCLUDE_DIRS: [&str; 4] = [
    "/usr/share/povray-3.7/include",
    "/usr/local/share/povray-3.7/include",
    "/usr/share/povray/include",
    "/usr/local/share/povray/include",
];

/// POV-Ray 3.7's standard include files (without `.inc`) that the importer
/// reads in full, all in one scene: what its tests and benchmark include.
pub const STANDARD_INCLUDES: [&str; 16] = [
    "colors",
    "shapes",
    "shapes2",
    "shapesq",
    "textures",
    "finish",
    "metals",
    "golds",
    "glass",
    "stones",
    "woods",
    "functions",
    "math",
    "transforms",
    "consts",
    "strings",
];

/// Includes open at once before the nesting is refused as runaway.
pub(crate) const MAX_INCLUDE_DEPTH: usize = 64;

/// Include directives one parse may run.
pub(crate) const MAX_INCLUDES: usize = 100_000;

/// What a frame reads.
#[derive(Clone, Debug)]
pub(crate) enum FrameKind {
    /// A file: the scene (the bottom frame) or an included one.
    File,
    /// A macro's body, invoked at `Pos`.
    Macro(String, Pos),
    /// A function's body being evaluated: its end reads as [`Tok::End`]
    /// and the frame stays until the caller removes it.
    Function,
}

/// A range of tokens being read.
pub(crate) struct Frame {
    pub toks: Tokens,
    /// The next token to read.
    pub i: usize,
    /// One past the last token of the range.
    pub end: usize,
    pub kind: FrameKind,
    /// Open directives (`#if`, `#while`, ...) when the frame began: those it
    /// opens must close inside it.
    pub controls: usize,
    /// The frame has its own scope of `#local` names.
    pub scope: bool,
}

/// The files of one parse: names for error messages, tokens lexed once.
pub(crate) struct Files {
    /// Display names, indexed by `Pos::file`.
    pub names: Vec<String>,
    /// Canonical path → file id and tokens.
    cache: HashMap<PathBuf, (usize, Tokens)>,
    /// Canonical paths, indexed like `names` (the scene text has none).
    pub paths: Vec<Option<PathBuf>>,
    /// The scene's own folder, then the user's folders, then the system's.
    pub search: Vec<PathBuf>,
}

/// Why an include could not be read.
pub(crate) enum IncludeError {
    Missing(Vec<PathBuf>),
    Unreadable(PathBuf, String),
    /// The file's lexing failed: where and why.
    Lex(Pos, String),
}

impl Files {
    /// The scene's own file is file 0, named `name`; `scene_path` (when the
    /// text came from a file) puts its folder first in the search.
    pub fn new(name: &str, scene_path: Option<&Path>, user_dirs: &[PathBuf]) -> Files {
        let scene_dir = scene_path.map(|p| match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        });
        let mut search: Vec<PathBuf> = scene_dir.into_iter().collect();
        search.extend(user_dirs.iter().cloned());
        search.extend(SYSTEM_INCLUDE_DIRS.iter().map(PathBuf::from));
        Files {
            names: vec![name.to_string()],
            cache: HashMap::new(),
            paths: vec![scene_path.map(|p| p.canonicalize().unwrap_or(p.to_path_buf()))],
            search,
        }
    }

    /// The path `name` resolves to: as given if absolute, else the first
    /// folder of the search path holding it.
    pub fn resolve(&self, name: &str) -> Result<PathBuf, Vec<PathBuf>> {
        let p = Path::new(name);
        if p.is_absolute() {
            return if p.is_file() {
                Ok(p.to_path_buf())
            } else {
                Err(vec![p.to_path_buf()])
            };
        }
        self.search
            .iter()
            .map(|d| d.join(name))
            .find(|f| f.is_file())
            .ok_or_else(|| self.search.clone())
    }

    /// The tokens of include file `name`, lexed on first use.
    pub fn include(&mut self, name: &str) -> Result<(usize, Tokens), IncludeError> {
        let path = self.resolve(name).map_err(IncludeError::Missing)?;
        let key = path.canonicalize().unwrap_or(path.clone());
        if let Some(id) = self.paths.iter().position(|p| p.as_ref() == Some(&key)) {
            if id == 0 {
                // The scene including itself: lexed again under its own id.
                let text = std::fs::read_to_string(&path)
                    .map_err(|e| IncludeError::Unreadable(path.clone(), e.to_string()))?;
                let toks: Tokens = tokenize(&text, 0)
                    .map_err(|e| IncludeError::Lex(e.pos, e.message))?
                    .into();
                self.cache.insert(key, (0, toks.clone()));
                return Ok((0, toks));
            }
        }
        if let Some((id, t)) = self.cache.get(&key) {
            return Ok((*id, t.clone()));
        }
        let text = std::fs::read_to_string(&path)
            .map_err(|e| IncludeError::Unreadable(path.clone(), e.to_string()))?;
        let id = self.names.len();
        self.names.push(path.display().to_string());
        self.paths.push(Some(key.clone()));
        let toks: Tokens = tokenize(&text, id)
            .map_err(|e| IncludeError::Lex(e.pos, e.message))?
            .into();
        self.cache.insert(key, (id, toks.clone()));
        Ok((id, toks))
    }
}

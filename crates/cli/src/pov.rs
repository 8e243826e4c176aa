//! Reading POV-Ray files from the command line: the `--include-path`
//! folders, the image size the scene sees, and its messages on stderr.

use blobtree_scene::{PovClock, PovImport, PovOptions, Scene};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The command line's `--include-path` folders, in order.
static INCLUDE_PATHS: OnceLock<Vec<PathBuf>> = OnceLock::new();
/// The size `image_width` and `image_height` give (the render's size).
static IMAGE_SIZE: OnceLock<(u32, u32)> = OnceLock::new();

pub(crate) fn set_include_paths(dirs: Vec<PathBuf>) {
    let _ = INCLUDE_PATHS.set(dirs);
}

pub(crate) fn set_image_size(size: (u32, u32)) {
    let _ = IMAGE_SIZE.set(size);
}

/// Whether `path` names a POV-Ray file.
pub(crate) fn is_pov(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("pov"))
}

/// Parses `text` (read from `file`) at `clock`; `messages` prints the
/// scene's `#debug` output and warnings to stderr.
pub(crate) fn parse(
    text: &str,
    file: &str,
    clock: &PovClock,
    messages: bool,
) -> Result<Scene, blobtree_scene::SceneError> {
    let options = PovOptions {
        clock: *clock,
        include_paths: INCLUDE_PATHS.get().cloned().unwrap_or_default(),
        path: Some(PathBuf::from(file)),
        image_size: IMAGE_SIZE.get().copied().unwrap_or((640, 480)),
        cancel: None,
    };
    let PovImport {
        scene, messages: m, ..
    } = blobtree_scene::parse_pov_with(text, file, &options)?;
    if messages {
        print_messages(&m);
    }
    Ok(scene)
}

/// Warnings as `file:line:column: warning: ...`; repeats of one message
/// are counted, not repeated.
fn print_messages(m: &[blobtree_scene::PovMessage]) {
    let mut seen: Vec<(&str, usize)> = Vec::new();
    for msg in m {
        if !msg.warning {
            eprintln!("{}", msg.message);
            continue;
        }
        match seen.iter_mut().find(|(s, _)| *s == msg.message) {
            Some((_, n)) => *n += 1,
            None => {
                eprintln!("{msg}");
                seen.push((&msg.message, 1));
            }
        }
    }
    for (s, n) in seen.iter().filter(|(_, n)| *n > 1) {
        eprintln!("warning: {} more times: {s}", n - 1);
    }
}

/// Reads and parses a .pov file as a still (POV-Ray's clock 0).
pub(crate) fn load(path: &Path) -> anyhow::Result<Scene> {
    let file = path.display().to_string();
    let text = read(path)?;
    Ok(parse(&text, &file, &PovClock::default(), true)?)
}

/// The file's text; a read error or non-text names the file.
pub(crate) fn read(path: &Path) -> anyhow::Result<String> {
    // `load` gives the usual errors (and the byte offset of non-text).
    let bytes = std::fs::read(path).map_err(|source| blobtree_scene::SceneError::Io {
        file: path.display().to_string(),
        source,
    })?;
    match String::from_utf8(bytes) {
        Ok(t) => Ok(t),
        Err(_) => Err(blobtree_scene::load(path)
            .err()
            .map(anyhow::Error::from)
            .unwrap_or_else(|| anyhow::anyhow!("{}: not UTF-8 text", path.display()))),
    }
}

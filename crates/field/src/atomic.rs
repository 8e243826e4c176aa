//! Atomic file output, shared by every writer of the workspace (images,
//! meshes): the only file access of the kernel crates, kept in one place.
//! A write killed at any moment leaves the old file or the new one, never a
//! part; the temporary file a kill leaves behind is removed by the next
//! write of the same path.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes through a temporary file beside `path`, then renames it over
/// `path`: an interrupted run never leaves a partial file there, only the
/// old file or the complete new one.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let tmp = temp_path(path);
    remove_stale(path);
    let r = std::fs::File::create(&tmp)
        .and_then(|f| {
            let mut w = std::io::BufWriter::with_capacity(1 << 16, f);
            write(&mut w)?;
            w.into_inner().map_err(|e| e.into_error())
        })
        .and_then(|_| std::fs::rename(&tmp, path));
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r
}

/// Removes temporary files of earlier writes of `path` that were killed
/// before they could rename or remove them (any process id but ours).
fn remove_stale(path: &Path) {
    let (Some(dir), Some(name)) = (path.parent(), path.file_name()) else {
        return;
    };
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let prefix = format!(".{}.tmp-", name.to_string_lossy());
    let ours = temp_path(path);
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        let pid = n.strip_prefix(&prefix);
        if pid.is_some_and(|p| p.bytes().all(|b| b.is_ascii_digit())) && e.path() != ours {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// The temporary name [`write_atomic`] uses for `path`: hidden, beside it,
/// and unique to this process.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_whole_or_not_at_all() {
        let dir = std::env::temp_dir().join(format!("blobtree-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("out.bin");
        write_atomic(&p, |w| w.write_all(b"old")).unwrap();
        // A writer that fails half way leaves the old file and no temp file.
        let e = write_atomic(&p, |w| {
            w.write_all(b"ne")?;
            Err(std::io::Error::other("interrupted"))
        });
        assert!(e.is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert!(!temp_path(&p).exists());
        // A temporary file a killed run left is removed by the next write.
        let stale = dir.join(".out.bin.tmp-1");
        std::fs::write(&stale, b"ne").unwrap();
        write_atomic(&p, |w| w.write_all(b"new")).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
        assert!(!stale.exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

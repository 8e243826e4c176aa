//! Saves of the scene and its includes. The folders holding them are
//! watched, not the files: an editor that saves by writing a new file and
//! renaming it over the old one (vim, VS Code) or by removing and creating
//! it (Emacs backups) replaces the file a file watch would follow, while
//! the folder sees every step. Events are gathered until the folder is
//! quiet for [`QUIET`], so one save is one reload.

use notify::{EventKind, RecursiveMode, Watcher};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::sync::Mutex;
use std::time::Duration;

/// How long the folders must be quiet before a save counts as done.
pub const QUIET: Duration = Duration::from_millis(15);

/// Watches the folders of a set of files. One thread waits for saves while
/// another sets the files after each reading.
pub(crate) struct Watch {
    watcher: Mutex<notify::RecommendedWatcher>,
    events: Mutex<Receiver<notify::Result<notify::Event>>>,
    /// The files (absolute, their folders' links resolved), and the folders.
    files: Mutex<(BTreeSet<PathBuf>, BTreeSet<PathBuf>)>,
}

impl Watch {
    pub fn new() -> notify::Result<Watch> {
        let (tx, events) = std::sync::mpsc::channel();
        let watcher = notify::recommended_watcher(move |e| {
            // The receiver is gone only when the preview stops.
            let _ = tx.send(e);
        })?;
        Ok(Watch {
            watcher: Mutex::new(watcher),
            events: Mutex::new(events),
            files: Mutex::new((BTreeSet::new(), BTreeSet::new())),
        })
    }

    /// Watches `files` (and nothing else): their folders are watched,
    /// and a folder no longer needed is let go.
    pub fn set(&self, files: &[PathBuf]) {
        let mut names = BTreeSet::new();
        let mut folders = BTreeSet::new();
        for f in files {
            let abs = absolute(f);
            if let Some(dir) = abs.parent() {
                folders.insert(dir.to_path_buf());
            }
            names.insert(abs);
        }
        let mut watcher = self.watcher.lock().expect("watcher lock");
        let mut now = self.files.lock().expect("watch lock");
        let mut watched = BTreeSet::new();
        for gone in now.1.difference(&folders) {
            let _ = watcher.unwatch(gone);
        }
        for dir in folders {
            // A folder that cannot be watched (removed meanwhile) is
            // tried again on the next set.
            if now.1.contains(&dir) || watcher.watch(&dir, RecursiveMode::NonRecursive).is_ok() {
                watched.insert(dir);
            }
        }
        *now = (names, watched);
    }

    /// Blocks until one of the files changes and the folders are then quiet
    /// for [`QUIET`]; `None` when the watcher has stopped.
    pub fn next_save(&self) -> Option<()> {
        let events = self.events.lock().expect("events lock");
        loop {
            let event = events.recv().ok()?;
            if self.touches(&event) {
                break;
            }
        }
        loop {
            match events.recv_timeout(QUIET) {
                Ok(_) => continue,
                Err(RecvTimeoutError::Timeout) => return Some(()),
                Err(RecvTimeoutError::Disconnected) => return None,
            }
        }
    }

    /// Whether the event changes a watched file: reads and opens do not
    /// (the preview's own reads of the file must not trigger a reload).
    fn touches(&self, event: &notify::Result<notify::Event>) -> bool {
        let Ok(e) = event else {
            // An overflowed queue may have lost a save: read again.
            return true;
        };
        let writes = match e.kind {
            EventKind::Access(notify::event::AccessKind::Close(
                notify::event::AccessMode::Write,
            )) => true,
            EventKind::Access(_) => false,
            _ => true,
        };
        let files = &self.files.lock().expect("watch lock").0;
        writes && e.paths.iter().any(|p| files.contains(&absolute(p)))
    }
}

/// `p` as an absolute path with its folder's links resolved (the file
/// itself may be missing between a remove and a create).
fn absolute(p: &Path) -> PathBuf {
    let p = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    match (p.parent(), p.file_name()) {
        (Some(dir), Some(name)) => dir
            .canonicalize()
            .map(|d| d.join(name))
            .unwrap_or(p.clone()),
        _ => p,
    }
}

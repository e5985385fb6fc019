//! The dialog's folder listing, on a worker thread: the frame never touches the file system
//! (a folder of a million entries, or a network mount that hangs, must not stall the window).

use std::path::{Component, Path, PathBuf};
use std::sync::mpsc;

/// Entries listed at most (a folder of a million files must not take the memory or the frame).
pub(super) const MAX_ENTRIES: usize = 20_000;

/// One entry of a folder: only folders and regular files are listed.
#[derive(Debug, Clone)]
pub(super) struct Entry {
    pub name: String,
    pub dir: bool,
}

/// What the worker thread found.
pub(super) struct Listed {
    /// The folder's entries (folders first, then by name), and whether some were left out.
    pub entries: Result<(Vec<Entry>, bool), String>,
    /// The recent paths that no longer exist.
    pub missing: Vec<PathBuf>,
}

/// Lists `dir` and checks which `recent` paths are gone, on a worker thread that asks for a
/// frame when it is done (a hung mount blocks that thread only; the dialog stays usable).
pub(super) fn spawn(ctx: &egui::Context, dir: PathBuf, recent: Vec<PathBuf>) -> Result<mpsc::Receiver<Listed>, String> {
    let (tx, rx) = mpsc::channel();
    let ctx = ctx.clone();
    std::thread::Builder::new()
        .name("shadelab folder listing".into())
        .spawn(move || {
            let entries = list(&dir);
            let missing = recent.into_iter().filter(|p| !p.exists()).collect();
            // The dialog may be closed by now: nothing to tell then.
            let _ = tx.send(Listed { entries, missing });
            ctx.request_repaint();
        })
        .map_err(|e| format!("the folder cannot be listed: {e}"))?;
    Ok(rx)
}

/// The folder of `p` ("." for a bare name).
pub(super) fn parent(p: &Path) -> PathBuf {
    match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => PathBuf::from("."),
    }
}

/// `p` made absolute with `.` and `..` resolved by name (no file system access: a hung mount
/// must not stall the frame).
pub(super) fn absolute(p: &Path) -> PathBuf {
    let p = std::path::absolute(p).unwrap_or_else(|_| p.to_owned());
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out
}

/// Lists `dir` (on the worker thread).
fn list(dir: &Path) -> Result<(Vec<Entry>, bool), String> {
    let read = std::fs::read_dir(dir).map_err(|e| format!("{} cannot be listed: {e}", dir.display()))?;
    let (mut entries, mut truncated) = (Vec::new(), false);
    for entry in read.flatten() {
        if entries.len() == MAX_ENTRIES {
            truncated = true;
            break;
        }
        // The entry's type needs no stat on Linux; a link is followed to see what it names.
        let dir = match entry.file_type() {
            Ok(t) if t.is_symlink() => match std::fs::metadata(entry.path()) {
                Ok(m) if m.is_dir() || m.is_file() => m.is_dir(),
                _ => continue,
            },
            Ok(t) if t.is_dir() || t.is_file() => t.is_dir(),
            _ => continue,
        };
        entries.push(Entry { name: entry.file_name().to_string_lossy().into_owned(), dir });
    }
    entries.sort_by(|a, b| b.dir.cmp(&a.dir).then_with(|| a.name.to_lowercase().cmp(&b.name.to_lowercase())));
    Ok((entries, truncated))
}

//! Every file shadelab reads or writes goes through here.
//!
//! Reads: opened non-blocking on Unix (a FIFO or a device cannot hang the open; elsewhere the
//! path's type is checked before the open), refused unless the *opened* handle is a regular
//! file (no check-then-open race), and capped with [`Read::take`] so a huge or endless file
//! cannot exhaust memory. Writes: into a temporary
//! file in the target's folder, flushed and synced, then renamed over the target, so a full
//! disk or a failing encoder leaves the old file intact and no partial file behind.

use std::fs::File;
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Params files and the params text chunk of an exported PNG.
pub const PARAMS_LIMIT: u64 = 1 << 20;
/// Texture image files (PNG or JPEG) before decoding.
pub const TEXTURE_LIMIT: u64 = 256 << 20;
/// Model files (OBJ, glTF, GLB) and each of a glTF's external buffers.
pub const MODEL_LIMIT: u64 = 64 << 20;

/// What kind of file a read is for: its limit and its name in messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Params,
    Png,
    Gif,
    Texture,
    Shader,
    Lecture,
    Model,
}

impl Kind {
    /// The largest file of this kind that is read, in bytes.
    pub fn limit(self) -> u64 {
        match self {
            Kind::Params | Kind::Shader | Kind::Lecture => PARAMS_LIMIT,
            Kind::Png | Kind::Gif | Kind::Texture => TEXTURE_LIMIT,
            Kind::Model => MODEL_LIMIT,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Kind::Params => "params file",
            Kind::Png => "PNG file",
            Kind::Gif => "GIF file",
            Kind::Texture => "texture",
            Kind::Shader => "shader file",
            Kind::Lecture => "lecture file",
            Kind::Model => "model file",
        }
    }
}

/// A read or write that failed, with the path and what is allowed. The io error is part of
/// the message, not a `source`, so that a chain printer (anyhow's `{:#}`) does not repeat it.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    #[error("cannot read {kind} {path}: {error}", kind = .kind.name(), path = .path.display())]
    Read { kind: Kind, path: PathBuf, error: io::Error },
    #[error(
        "{kind} {path} is {what}, not a regular file; only regular files are read",
        kind = .kind.name(), path = .path.display()
    )]
    NotRegular { kind: Kind, path: PathBuf, what: &'static str },
    #[error(
        "{kind} {path} is larger than {limit}; a {kind} is at most {limit}",
        kind = .kind.name(), path = .path.display(), limit = human_bytes(*.limit)
    )]
    TooLarge { kind: Kind, path: PathBuf, limit: u64 },
    #[error("cannot write {path}: {error}", path = .path.display())]
    Write { path: PathBuf, error: io::Error },
    #[error("cannot write {path}: {reason}", path = .path.display())]
    BadOutput { path: PathBuf, reason: String },
}

/// "1 MiB", "256 MiB", "512 bytes".
pub fn human_bytes(n: u64) -> String {
    if n >= 1 << 20 && n.is_multiple_of(1 << 20) {
        format!("{} MiB", n >> 20)
    } else if n >= 1 << 10 && n.is_multiple_of(1 << 10) {
        format!("{} KiB", n >> 10)
    } else {
        format!("{n} bytes")
    }
}

fn file_type_name(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() { "a directory" } else { "not a regular file" }
}

/// Opens `path` for reading without blocking and checks that it is a regular file.
fn open_regular(path: &Path, kind: Kind) -> Result<(File, std::fs::Metadata), FileError> {
    let read_err = |error| FileError::Read { kind, path: path.to_owned(), error };
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // A FIFO would block the open until a writer appears; O_NONBLOCK returns at once and
        // the type check below refuses it. On a regular file the flag changes nothing.
        options.custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    #[cfg(not(unix))]
    {
        // No open blocks here (Windows: a named pipe without a free instance fails at once),
        // but opening a pipe or a device connects to it: refuse what the path names first.
        // The opened handle's type is still checked below, so a swap in between is refused too.
        let meta = std::fs::metadata(path).map_err(read_err)?;
        if !meta.is_file() {
            return Err(FileError::NotRegular { kind, path: path.to_owned(), what: file_type_name(&meta) });
        }
    }
    let file = options.open(path).map_err(read_err)?;
    let meta = file.metadata().map_err(read_err)?;
    if !meta.is_file() {
        return Err(FileError::NotRegular { kind, path: path.to_owned(), what: file_type_name(&meta) });
    }
    Ok((file, meta))
}

/// Checks that `path` opens as a regular file without reading it.
pub fn check_readable(path: &Path, kind: Kind) -> Result<(), FileError> {
    open_regular(path, kind).map(drop)
}

/// Reads a whole regular file of at most `kind.limit()` bytes.
pub fn read(path: &Path, kind: Kind) -> Result<Vec<u8>, FileError> {
    read_limited(path, kind, kind.limit())
}

/// Reads a whole regular file of at most `limit` bytes (the cap is enforced on the bytes
/// read, not on the size the file system reports).
pub fn read_limited(path: &Path, kind: Kind, limit: u64) -> Result<Vec<u8>, FileError> {
    let (file, meta) = open_regular(path, kind)?;
    // The reported size refuses a large file at once; `take` still bounds one that grows
    // or reports less than it holds.
    if meta.len() > limit {
        return Err(FileError::TooLarge { kind, path: path.to_owned(), limit });
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes).map_err(|error| FileError::Read {
        kind,
        path: path.to_owned(),
        error,
    })?;
    if bytes.len() as u64 > limit {
        return Err(FileError::TooLarge { kind, path: path.to_owned(), limit });
    }
    Ok(bytes)
}

/// The first `limit` bytes of a regular file (all of it if shorter): the header of an image
/// whose metadata comes before its frames (a sweep's APNG or GIF may be far larger than
/// the metadata reader needs or any cap allows).
pub fn read_head(path: &Path, kind: Kind, limit: u64) -> Result<Vec<u8>, FileError> {
    let (file, _) = open_regular(path, kind)?;
    let mut bytes = Vec::new();
    file.take(limit).read_to_end(&mut bytes).map_err(|error| FileError::Read { kind, path: path.to_owned(), error })?;
    Ok(bytes)
}

/// Reads a UTF-8 text file of at most `kind.limit()` bytes.
pub fn read_text(path: &Path, kind: Kind) -> Result<String, FileError> {
    let bytes = read(path, kind)?;
    String::from_utf8(bytes).map_err(|e| FileError::Read {
        kind,
        path: path.to_owned(),
        error: io::Error::new(io::ErrorKind::InvalidData, format!("not UTF-8 text ({e})")),
    })
}

/// Checks before any work that `path` can be written as a file: its folder exists and is a
/// folder, and `path` itself is not a folder or anything other than a regular file.
pub fn check_output(path: &Path) -> Result<(), FileError> {
    let bad = |reason: String| Err(FileError::BadOutput { path: path.to_owned(), reason });
    if path.as_os_str().is_empty() || path.file_name().is_none() {
        return bad("the path names no file".into());
    }
    let parent = parent_dir(path);
    match std::fs::metadata(&parent) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            // A component may be a regular file ("a/file.txt/out.png").
            let mut p = parent.as_path();
            while let Some(up) = p.parent() {
                if up.is_file() {
                    return bad(format!("{} is a file, not a folder", up.display()));
                }
                p = up;
            }
            if parent.is_file() {
                return bad(format!("{} is a file, not a folder", parent.display()));
            }
            return bad(format!("the folder {} does not exist", parent.display()));
        }
        Err(e) if e.kind() == io::ErrorKind::NotADirectory => {
            return bad("a part of the folder path is a file, not a folder".into());
        }
        Err(e) => return bad(format!("the folder {} cannot be used: {e}", parent.display())),
        Ok(m) if !m.is_dir() => return bad(format!("{} is a file, not a folder", parent.display())),
        Ok(_) => {}
    }
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_dir() => bad("it is a folder".into()),
        Ok(m) if !m.is_file() && !m.file_type().is_symlink() => bad(format!("it is {}", file_type_name(&m))),
        _ => Ok(()),
    }
}

fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
        _ => PathBuf::from("."),
    }
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes a file atomically: `write` fills a temporary file in the same folder, which is
/// flushed, synced and renamed over `path`. On any failure the temporary file is removed and
/// an existing `path` is untouched.
pub fn write_atomic(path: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), FileError> {
    check_output(path)?;
    let werr = |error| FileError::Write { path: path.to_owned(), error };
    let dir = parent_dir(path);
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let (temp, file) = loop {
        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let temp = dir.join(format!(".{name}.{}-{n}.tmp", std::process::id()));
        match std::fs::OpenOptions::new().write(true).create_new(true).open(&temp) {
            Ok(f) => break (temp, f),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(werr(e)),
        }
    };
    let result = (|| {
        let mut out = io::BufWriter::new(file);
        write(&mut out)?;
        let file = out.into_inner().map_err(io::IntoInnerError::into_error)?;
        // Keep the permissions of the file being replaced.
        if let Ok(meta) = std::fs::metadata(path) {
            let _ = file.set_permissions(meta.permissions());
        }
        file.sync_all()?;
        drop(file);
        std::fs::rename(&temp, path)
    })();
    match result {
        Ok(()) => {
            // Make the rename itself durable; a failure here loses nothing already written.
            if let Ok(d) = File::open(&dir) {
                let _ = d.sync_all();
            }
            Ok(())
        }
        Err(e) => {
            let _ = std::fs::remove_file(&temp);
            Err(werr(e))
        }
    }
}

/// Writes `bytes` to `path` atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    write_atomic(path, |w| w.write_all(bytes))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn human_sizes() {
        assert_eq!(human_bytes(1 << 20), "1 MiB");
        assert_eq!(human_bytes(256 << 20), "256 MiB");
        assert_eq!(human_bytes(4096), "4 KiB");
        assert_eq!(human_bytes(1000), "1000 bytes");
    }
}

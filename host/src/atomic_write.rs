//! Atomic output files: every file `obscura` writes (corners.json, camera files, rendered PNGs,
//! truth.json) goes through [`write_atomic`], so an interrupted run never leaves a half-written
//! file, and an existing file is never replaced unless the caller asks for it
//! ([`Overwrite::Replace`], the commands' `--force`).
//!
//! How: the bytes go to a new temporary file in the *same directory* (`.NAME.tmp-PID-N`, created
//! exclusively), are flushed to disk (`fsync`), and the temporary file is then moved onto the
//! destination in one step — `rename` (replaces) or `hard_link` + unlink (fails if the
//! destination exists, so even a file created by another process meanwhile is not clobbered).
//! Both are atomic within one file system, which the same directory guarantees. On any error
//! the temporary file is removed.
//!
//! ```
//! use obscura::atomic_write::{Overwrite, WriteError, write_atomic};
//! let dir = tempfile::tempdir().unwrap();
//! let path = dir.path().join("camera.json");
//! write_atomic(&path, b"first", Overwrite::Refuse).unwrap();
//! let again = write_atomic(&path, b"second", Overwrite::Refuse);
//! assert!(matches!(again, Err(WriteError::Exists { .. })));
//! assert_eq!(std::fs::read(&path).unwrap(), b"first");
//! write_atomic(&path, b"second", Overwrite::Replace).unwrap();
//! assert_eq!(std::fs::read(&path).unwrap(), b"second");
//! assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1); // no temporary left behind
//! ```

use std::fs::{File, OpenOptions};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Whether an existing destination may be replaced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Overwrite {
    /// An existing file is an error ([`WriteError::Exists`]); the default of every command.
    Refuse,
    /// An existing file is replaced (atomically): `--force`.
    Replace,
}

impl Overwrite {
    /// [`Overwrite::Replace`] when `force` is set.
    #[must_use]
    pub const fn from_force(force: bool) -> Self {
        if force { Self::Replace } else { Self::Refuse }
    }
}

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// The destination exists and [`Overwrite::Refuse`] was asked.
    #[error("{path}: already exists (use --force to overwrite it)")]
    Exists {
        /// The destination.
        path: PathBuf,
    },
    /// The operating system refused (directory missing, permission, disk full).
    #[error("cannot write {path}: {source}")]
    Io {
        /// The destination.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
}

/// Distinguishes temporary files of one process (several threads write PNGs at once).
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Refuses early when `path` exists and `overwrite` is [`Overwrite::Refuse`], so a command can
/// check all its outputs before doing any work.
///
/// # Errors
/// [`WriteError::Exists`].
pub fn check_writable(path: &Path, overwrite: Overwrite) -> Result<(), WriteError> {
    if overwrite == Overwrite::Refuse && path.symlink_metadata().is_ok() {
        return Err(WriteError::Exists {
            path: path.to_path_buf(),
        });
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically (module docs).
///
/// # Errors
/// [`WriteError::Exists`] if `path` exists and `overwrite` is [`Overwrite::Refuse`];
/// [`WriteError::Io`] if the directory is not writable or the disk is full.
pub fn write_atomic(path: &Path, bytes: &[u8], overwrite: Overwrite) -> Result<(), WriteError> {
    check_writable(path, overwrite)?;
    let io = |source| WriteError::Io {
        path: path.to_path_buf(),
        source,
    };
    let (temp_path, mut temp) = create_temp(path).map_err(io)?;
    let result = temp
        .write_all(bytes)
        .and_then(|()| temp.sync_all())
        .map_err(io)
        .and_then(|()| {
            drop(temp);
            publish(&temp_path, path, overwrite)
        });
    if result.is_err() {
        let _ = std::fs::remove_file(&temp_path);
    }
    result?;
    sync_parent(path);
    Ok(())
}

/// Creates `.NAME.tmp-PID-N` next to `path`, exclusively.
fn create_temp(path: &Path) -> std::io::Result<(PathBuf, File)> {
    let name = path
        .file_name()
        .map_or_else(|| "output".to_owned(), |n| n.to_string_lossy().into_owned());
    let dir = parent_dir(path);
    loop {
        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let temp = dir.join(format!(".{name}.tmp-{}-{n}", std::process::id()));
        match OpenOptions::new().write(true).create_new(true).open(&temp) {
            Ok(f) => return Ok((temp, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e),
        }
    }
}

/// Moves the finished temporary file onto the destination.
fn publish(temp: &Path, path: &Path, overwrite: Overwrite) -> Result<(), WriteError> {
    let io = |source| WriteError::Io {
        path: path.to_path_buf(),
        source,
    };
    match overwrite {
        Overwrite::Replace => std::fs::rename(temp, path).map_err(io),
        Overwrite::Refuse => match std::fs::hard_link(temp, path) {
            Ok(()) => {
                let _ = std::fs::remove_file(temp);
                Ok(())
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Err(WriteError::Exists {
                path: path.to_path_buf(),
            }),
            // A file system without hard links: the existence check above is all there is.
            Err(_) => std::fs::rename(temp, path).map_err(io),
        },
    }
}

/// The directory of `path` (`.` for a bare file name).
fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Flushes the directory entry (best effort: not every platform can open a directory).
fn sync_parent(path: &Path) {
    if let Ok(d) = File::open(parent_dir(path)) {
        let _ = d.sync_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_directory_is_an_io_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no/such/dir/out.json");
        let e = write_atomic(&path, b"x", Overwrite::Replace).unwrap_err();
        assert!(matches!(e, WriteError::Io { .. }));
        assert!(e.to_string().contains("out.json"), "{e}");
    }

    #[test]
    fn concurrent_writers_of_distinct_files_leave_no_temporaries() {
        let dir = tempfile::tempdir().unwrap();
        std::thread::scope(|s| {
            for k in 0..8 {
                let p = dir.path().join(format!("f{k}.bin"));
                s.spawn(move || write_atomic(&p, &[k as u8; 1000], Overwrite::Refuse).unwrap());
            }
        });
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 8, "{names:?}");
        assert!(names.iter().all(|n| !n.starts_with('.')), "{names:?}");
    }
}

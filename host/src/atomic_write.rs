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

use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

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

/// What to undo for one file if the run is interrupted or its output set fails.
#[derive(Debug)]
enum Undo {
    /// A temporary file (or one this run published): delete it.
    Remove(PathBuf),
    /// A staging directory of files written by another module: delete it with its contents.
    RemoveDir(PathBuf),
    /// A destination replaced by this run: put the previous file (kept as `backup`) back.
    Restore {
        /// The saved previous file.
        backup: PathBuf,
        /// The destination.
        path: PathBuf,
    },
}

impl Undo {
    fn run(&self) {
        match self {
            Self::Remove(p) => {
                let _ = std::fs::remove_file(p);
            }
            Self::RemoveDir(p) => {
                let _ = std::fs::remove_dir_all(p);
            }
            Self::Restore { backup, path } => {
                let _ = std::fs::rename(backup, path);
            }
        }
    }
}

/// The undo actions of every file in flight, by id. Every file-system step that changes what
/// must be undone (creating a temporary, publishing) happens while this lock is held, so the
/// signal handler, which takes the lock and never releases it, always sees the truth.
static IN_FLIGHT: Mutex<Option<HashMap<u64, Undo>>> = Mutex::new(None);

fn in_flight() -> MutexGuard<'static, Option<HashMap<u64, Undo>>> {
    IN_FLIGHT.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Runs `op` under the lock and records its undo (if it succeeded) under a new id.
fn register<T>(op: impl FnOnce() -> std::io::Result<(T, Undo)>) -> std::io::Result<(T, u64)> {
    let mut guard = in_flight();
    let (value, undo) = op()?;
    let id = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    guard.get_or_insert_with(HashMap::new).insert(id, undo);
    Ok((value, id))
}

/// Forgets `id` (its file was published for good or already removed).
fn forget(id: u64) {
    if let Some(map) = in_flight().as_mut() {
        map.remove(&id);
    }
}

/// Undoes `id` now (error paths) and forgets it.
fn undo(id: u64) {
    let taken = in_flight().as_mut().and_then(|m| m.remove(&id));
    if let Some(u) = taken {
        u.run();
    }
}

/// Signals after which the temporary files are removed: Ctrl-C, `kill`, a closed terminal.
const CLEANUP_SIGNALS: [i32; 3] = [
    signal_hook::consts::SIGINT,
    signal_hook::consts::SIGTERM,
    signal_hook::consts::SIGHUP,
];

/// Exit status after a signal: 128 + the signal number (the shell's convention).
const SIGNAL_EXIT_BASE: i32 = 128;

/// Installs the interrupt handler (called once by `main`): on Ctrl-C, `SIGTERM` or `SIGHUP` a
/// thread removes every temporary file in flight, rolls back a multi-file output that was being
/// published, and exits with 128 + the signal number. Without it (a library user) the
/// temporary files of an interrupted process stay behind, named `.NAME.tmp-PID-N`.
///
/// # Errors
/// The operating system's error if the handler cannot be installed.
pub fn install_interrupt_cleanup() -> std::io::Result<()> {
    let mut signals = signal_hook::iterator::Signals::new(CLEANUP_SIGNALS)?;
    std::thread::Builder::new()
        .name("interrupt-cleanup".into())
        .spawn(move || {
            if let Some(sig) = signals.forever().next() {
                let mut guard = in_flight();
                if let Some(map) = guard.take() {
                    // Replaced files are put back before their backups' names are removed.
                    let mut undos: Vec<&Undo> = map.values().collect();
                    undos.sort_by_key(|u| !matches!(u, Undo::Restore { .. }));
                    for u in undos {
                        u.run();
                    }
                }
                // The lock stays held: no writer creates or publishes anything after this.
                std::process::exit(SIGNAL_EXIT_BASE + sig);
            }
        })?;
    Ok(())
}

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

/// Two outputs of one command that name the same file (after resolving the directory: `a.json`
/// and `./a.json` are one file), as the two option names, for a usage error before anything
/// runs. `outputs` pairs each option name with its path.
///
/// ```
/// use obscura::atomic_write::same_output;
/// let a = std::path::Path::new("cam.json");
/// let b = std::path::Path::new("./cam.json");
/// let c = std::path::Path::new("cam.yaml");
/// assert_eq!(same_output(&[("--out", a), ("--opencv-yaml", c)]), None);
/// assert_eq!(same_output(&[("--out", a), ("--opencv-yaml", b)]), Some(("--out", "--opencv-yaml")));
/// ```
#[must_use]
pub fn same_output<'a>(outputs: &[(&'a str, &Path)]) -> Option<(&'a str, &'a str)> {
    let key = |p: &Path| {
        let dir = parent_dir(p);
        let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
        dir.join(p.file_name().unwrap_or_default())
    };
    for (i, (a, pa)) in outputs.iter().enumerate() {
        for (b, pb) in &outputs[i + 1..] {
            if key(pa) == key(pb) {
                return Some((a, b));
            }
        }
    }
    None
}

/// Writes `bytes` to `path` atomically (module docs): an [`OutputSet`] of one file.
///
/// # Errors
/// [`WriteError::Exists`] if `path` exists and `overwrite` is [`Overwrite::Refuse`];
/// [`WriteError::Io`] if the directory is not writable or the disk is full.
pub fn write_atomic(path: &Path, bytes: &[u8], overwrite: Overwrite) -> Result<(), WriteError> {
    let set = OutputSet::new(overwrite);
    set.stage(path, bytes)?;
    set.commit()
}

/// A file written to its temporary and waiting to be published.
#[derive(Debug)]
struct Staged {
    /// The temporary file's undo id.
    id: u64,
    temp: PathBuf,
    dest: PathBuf,
}

/// The outputs of one command, all or nothing: each is written to its temporary file
/// ([`stage`](Self::stage), from any thread), and [`commit`](Self::commit) publishes them all
/// only once every one is on disk. A failure while staging, or dropping the set without
/// committing, removes every temporary; a failure while publishing (rare: the data is already
/// on disk) removes the files this set published and puts back the files it replaced, so the
/// directory is as before the run. An interrupt does the same ([`install_interrupt_cleanup`]).
///
/// ```
/// use obscura::atomic_write::{OutputSet, Overwrite};
/// let dir = tempfile::tempdir().unwrap();
/// let set = OutputSet::new(Overwrite::Refuse);
/// set.stage(&dir.path().join("a.json"), b"a").unwrap();
/// set.stage(&dir.path().join("b.json"), b"b").unwrap();
/// drop(set); // not committed: nothing is left
/// assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
/// let set = OutputSet::new(Overwrite::Refuse);
/// set.stage(&dir.path().join("a.json"), b"a").unwrap();
/// set.commit().unwrap();
/// assert_eq!(std::fs::read(dir.path().join("a.json")).unwrap(), b"a");
/// ```
#[derive(Debug)]
pub struct OutputSet {
    overwrite: Overwrite,
    staged: Mutex<Vec<Staged>>,
}

impl OutputSet {
    /// An empty set whose files replace existing ones only with [`Overwrite::Replace`].
    #[must_use]
    pub const fn new(overwrite: Overwrite) -> Self {
        Self {
            overwrite,
            staged: Mutex::new(Vec::new()),
        }
    }

    fn staged(&self) -> MutexGuard<'_, Vec<Staged>> {
        self.staged.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Writes `bytes` to a temporary file next to `path` (flushed to disk) for [`commit`](Self::commit).
    ///
    /// # Errors
    /// [`WriteError::Exists`] as [`check_writable`]; [`WriteError::Io`] (the temporary is
    /// removed).
    pub fn stage(&self, path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
        check_writable(path, self.overwrite)?;
        let io = |source| WriteError::Io {
            path: path.to_path_buf(),
            source,
        };
        let ((temp_path, mut temp), id) = register(|| {
            let (p, f) = create_temp(path)?;
            let undo = Undo::Remove(p.clone());
            Ok(((p, f), undo))
        })
        .map_err(io)?;
        if let Err(e) = temp.write_all(bytes).and_then(|()| temp.sync_all()) {
            drop(temp);
            undo(id);
            return Err(io(e));
        }
        self.staged().push(Staged {
            id,
            temp: temp_path,
            dest: path.to_path_buf(),
        });
        Ok(())
    }

    /// Takes a file that another module has written completely (in a directory on the same file
    /// system as `dest`, e.g. a [`StagingDir`]) as the content of `dest`.
    ///
    /// # Errors
    /// [`WriteError::Exists`] as [`check_writable`].
    pub fn adopt(&self, written: &Path, dest: &Path) -> Result<(), WriteError> {
        check_writable(dest, self.overwrite)?;
        let ((), id) =
            register(|| Ok(((), Undo::Remove(written.to_path_buf())))).map_err(|source| {
                WriteError::Io {
                    path: dest.to_path_buf(),
                    source,
                }
            })?;
        self.staged().push(Staged {
            id,
            temp: written.to_path_buf(),
            dest: dest.to_path_buf(),
        });
        Ok(())
    }

    /// Publishes every staged file (module docs); on failure the directory is left as it was.
    ///
    /// # Errors
    /// [`WriteError::Exists`] if a destination appeared meanwhile ([`Overwrite::Refuse`]),
    /// [`WriteError::Io`] if a rename fails.
    pub fn commit(self) -> Result<(), WriteError> {
        let staged = std::mem::take(&mut *self.staged());
        let mut published: Vec<u64> = Vec::new();
        let mut backups: Vec<u64> = Vec::new();
        let mut result = Ok(());
        for s in &staged {
            match publish(s, self.overwrite) {
                Ok((undo_id, backup_id)) => {
                    published.push(undo_id);
                    backups.extend(backup_id);
                }
                Err(e) => {
                    result = Err(e);
                    break;
                }
            }
        }
        if result.is_err() {
            for id in published.into_iter().rev() {
                undo(id);
            }
            for s in &staged {
                undo(s.id);
            }
            for id in backups {
                undo(id);
            }
            return result;
        }
        for s in &staged {
            forget(s.id);
            sync_parent(&s.dest);
        }
        for id in published {
            forget(id);
        }
        for id in backups {
            // The previous files are no longer needed: delete them.
            let taken = in_flight().as_mut().and_then(|m| m.remove(&id));
            if let Some(Undo::Remove(p)) = taken {
                let _ = std::fs::remove_file(p);
            }
        }
        Ok(())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        for s in std::mem::take(&mut *self.staged()) {
            undo(s.id);
        }
    }
}

/// A directory for files that other modules write by path (the report's plots): created as
/// `.NAME.staging-PID-N` inside `parent`, removed on drop and on an interrupt; its files are
/// published with [`OutputSet::adopt`].
#[derive(Debug)]
pub struct StagingDir {
    path: PathBuf,
    id: u64,
}

impl StagingDir {
    /// Creates the directory inside `parent` (which must exist).
    ///
    /// # Errors
    /// [`WriteError::Io`] naming `parent`.
    pub fn new(parent: &Path, name: &str) -> Result<Self, WriteError> {
        let (path, id) = register(|| {
            let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
            let p = parent.join(format!(".{name}.staging-{}-{n}", std::process::id()));
            std::fs::create_dir(&p)?;
            Ok((p.clone(), Undo::RemoveDir(p)))
        })
        .map_err(|source| WriteError::Io {
            path: parent.to_path_buf(),
            source,
        })?;
        Ok(Self { path, id })
    }

    /// The directory.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for StagingDir {
    fn drop(&mut self) {
        undo(self.id);
    }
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

/// Moves one finished temporary file onto its destination; returns the undo id of the
/// published file and, for a replaced file, the id of its backup (deleted after the commit).
fn publish(s: &Staged, overwrite: Overwrite) -> Result<(u64, Option<u64>), WriteError> {
    let io = |source| WriteError::Io {
        path: s.dest.clone(),
        source,
    };
    match overwrite {
        Overwrite::Replace => {
            // The previous file, if any, is kept as a backup until the whole set is published.
            let backup = match std::fs::symlink_metadata(&s.dest) {
                Ok(_) => {
                    let (b, id) = register(|| {
                        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
                        let name = s.dest.file_name().unwrap_or_default().to_string_lossy();
                        let b = parent_dir(&s.dest)
                            .join(format!(".{name}.old-{}-{n}", std::process::id()));
                        std::fs::hard_link(&s.dest, &b)?;
                        Ok((b.clone(), Undo::Remove(b)))
                    })
                    .map_err(io)?;
                    Some((b, id))
                }
                Err(_) => None,
            };
            let renamed = register(|| {
                std::fs::rename(&s.temp, &s.dest)?;
                let undo = match &backup {
                    Some((b, _)) => Undo::Restore {
                        backup: b.clone(),
                        path: s.dest.clone(),
                    },
                    None => Undo::Remove(s.dest.clone()),
                };
                Ok(((), undo))
            });
            match renamed {
                Ok(((), id)) => {
                    forget(s.id);
                    Ok((id, backup.map(|(_, id)| id)))
                }
                Err(e) => {
                    if let Some((_, id)) = backup {
                        undo(id);
                    }
                    Err(io(e))
                }
            }
        }
        Overwrite::Refuse => {
            let linked = register(|| match std::fs::hard_link(&s.temp, &s.dest) {
                Ok(()) => Ok(((), Undo::Remove(s.dest.clone()))),
                // A file system without hard links: the existence check is all there is.
                Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => {
                    std::fs::rename(&s.temp, &s.dest)?;
                    Ok(((), Undo::Remove(s.dest.clone())))
                }
                Err(e) => Err(e),
            });
            match linked {
                Ok(((), id)) => {
                    undo(s.id); // the temporary's name
                    Ok((id, None))
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    Err(WriteError::Exists {
                        path: s.dest.clone(),
                    })
                }
                Err(e) => Err(io(e)),
            }
        }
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

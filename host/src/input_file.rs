//! Opening an input file safely: every file `obscura` reads (images, corners.json, scenes,
//! truth.json, camera files, corners.vnl) goes through [`read_bytes`] or [`read_text`], so a
//! hostile path cannot hang the tool or exhaust memory.
//!
//! * **Regular files only.** The path is resolved (symlinks followed) and anything that is not
//!   a regular file — a directory, a FIFO, a character or block device such as `/dev/zero`, a
//!   socket — is refused *before* it is opened for reading. The file is then opened with
//!   `O_NONBLOCK` (opening a FIFO that replaced the file meanwhile returns at once instead of
//!   waiting for a writer) and checked again on the open descriptor (`fstat`), so a swap between
//!   the two checks is caught too.
//! * **A byte cap before parsing.** A file larger than the caller's limit is refused from its
//!   size, and the read itself stops one byte past the limit (a file that grows while it is
//!   read is still bounded): at most `limit + 1` bytes are ever held.
//!
//! The caps of each kind of file are the constants below and the readers' own
//! ([`crate::imageio::MAX_FILE_BYTES`], [`crate::formats::camera_file::MAX_CAMERA_FILE_BYTES`],
//! [`crate::formats::corners_vnl::MAX_VNL_BYTES`]); the README's "Limits" lists them all.
//!
//! ```
//! use obscura::input_file::{InputFileError, read_bytes};
//! let dir = tempfile::tempdir().unwrap();
//! let p = dir.path().join("a.bin");
//! std::fs::write(&p, [7u8; 10]).unwrap();
//! assert_eq!(read_bytes(&p, 10).unwrap(), [7u8; 10]);
//! assert!(matches!(read_bytes(&p, 9), Err(InputFileError::TooLarge { .. })));
//! assert!(matches!(read_bytes("/dev/zero".as_ref(), 10), Err(InputFileError::NotRegular { .. })));
//! assert!(matches!(read_bytes(dir.path(), 10), Err(InputFileError::NotRegular { .. })));
//! ```

use std::fs::{File, Metadata, OpenOptions};
use std::io::Read as _;
use std::os::unix::fs::{FileTypeExt as _, OpenOptionsExt as _};
use std::path::{Path, PathBuf};

/// Largest scene file (bytes): 4 MiB. A scene of the largest size the scene limits allow
/// ([`crate::scene::limits::MAX_VIEWS`] listed poses of ≈ 100 bytes each) is ≈ 100 kB; the cap
/// keeps the TOML parser's document (≈ 50 bytes of memory per byte of a file of tiny tables)
/// below ≈ 200 MB, so limits checked after parsing cannot be preceded by gigabytes of parse.
pub const MAX_SCENE_BYTES: u64 = 4 << 20;

/// Largest `corners.json` (bytes): 256 MiB. [`crate::cli::inputs::MAX_IMAGES`] entries of a
/// 9×6 board written by `detect` take ≈ 110 MB; the typed parse holds about twice the text.
pub const MAX_CORNERS_JSON_BYTES: u64 = 256 << 20;

/// Largest `truth.json` (bytes): 256 MiB, above the ≈ 100 MB of a scene at
/// [`crate::scene::limits::MAX_TOTAL_CORNERS`].
pub const MAX_TRUTH_JSON_BYTES: u64 = 256 << 20;

/// Why an input file was not read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InputFileError {
    /// The operating system refused (missing file, permission, read error).
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The path (after following symlinks) is not a regular file.
    #[error("{path}: {}", not_regular_message(kind))]
    NotRegular {
        /// The file.
        path: PathBuf,
        /// What it is instead ("a FIFO", "a character device", …).
        kind: &'static str,
    },
    /// The file holds more than the limit.
    #[error("{path}: {}", too_large_message(*limit))]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit in bytes.
        limit: u64,
    },
    /// The file is not UTF-8 text ([`read_text`]).
    #[error("{path}: not UTF-8 text: {message}")]
    NotText {
        /// The file.
        path: PathBuf,
        /// Where the first invalid byte is.
        message: String,
    },
}

fn not_regular_message(kind: &str) -> String {
    format!("not a regular file ({kind}); only regular files are read")
}

fn too_large_message(limit: u64) -> String {
    format!("file is larger than the limit of {limit} bytes")
}

impl InputFileError {
    /// The problem without the path, for readers whose errors name the file themselves.
    #[must_use]
    pub fn problem(&self) -> String {
        match self {
            Self::Io { source, .. } => source.to_string(),
            Self::NotRegular { kind, .. } => not_regular_message(kind),
            Self::TooLarge { limit, .. } => too_large_message(*limit),
            Self::NotText { message, .. } => format!("not UTF-8 text: {message}"),
        }
    }

    /// As an `std::io::Error` (for readers whose error types carry one), with the path-less
    /// [`problem`](Self::problem) as its message and the original kind for an I/O failure.
    #[must_use]
    pub fn into_io(self) -> std::io::Error {
        match self {
            Self::Io { source, .. } => source,
            other => std::io::Error::new(std::io::ErrorKind::InvalidData, other.problem()),
        }
    }
}

/// What a non-regular file is, for the message.
fn kind_of(meta: &Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_file() {
        None
    } else if t.is_dir() {
        Some("a directory")
    } else if t.is_fifo() {
        Some("a FIFO")
    } else if t.is_char_device() {
        Some("a character device")
    } else if t.is_block_device() {
        Some("a block device")
    } else if t.is_socket() {
        Some("a socket")
    } else {
        Some("not a file")
    }
}

/// `O_NONBLOCK` of Linux (all architectures Obscura's host tool builds for): an open of a FIFO
/// returns at once instead of waiting for a writer. It does not change reads of regular files.
const O_NONBLOCK: i32 = 0o4000;

/// Opens `path` for reading if it resolves to a regular file of at most `limit` bytes (module
/// docs); returns the file and its size.
///
/// # Errors
/// [`InputFileError::Io`], [`InputFileError::NotRegular`], [`InputFileError::TooLarge`].
pub fn open_regular(path: &Path, limit: u64) -> Result<(File, u64), InputFileError> {
    let io = |source| InputFileError::Io {
        path: path.to_path_buf(),
        source,
    };
    let check = |meta: &Metadata| -> Result<u64, InputFileError> {
        if let Some(kind) = kind_of(meta) {
            return Err(InputFileError::NotRegular {
                path: path.to_path_buf(),
                kind,
            });
        }
        if meta.len() > limit {
            return Err(InputFileError::TooLarge {
                path: path.to_path_buf(),
                limit,
            });
        }
        Ok(meta.len())
    };
    check(&std::fs::metadata(path).map_err(io)?)?;
    let file = OpenOptions::new()
        .read(true)
        .custom_flags(O_NONBLOCK)
        .open(path)
        .map_err(io)?;
    let len = check(&file.metadata().map_err(io)?)?;
    Ok((file, len))
}

/// Reads a regular file of at most `limit` bytes whole (module docs).
///
/// # Errors
/// As [`open_regular`]; [`InputFileError::TooLarge`] also when the file grew past `limit`
/// while it was read.
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, InputFileError> {
    let (file, len) = open_regular(path, limit)?;
    let mut bytes = Vec::with_capacity(usize::try_from(len).unwrap_or(0));
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|source| InputFileError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    if bytes.len() as u64 > limit {
        return Err(InputFileError::TooLarge {
            path: path.to_path_buf(),
            limit,
        });
    }
    Ok(bytes)
}

/// Reads a regular UTF-8 text file of at most `limit` bytes (as [`read_bytes`]).
///
/// # Errors
/// As [`read_bytes`]; [`InputFileError::NotText`] for bytes that are not UTF-8.
pub fn read_text(path: &Path, limit: u64) -> Result<String, InputFileError> {
    String::from_utf8(read_bytes(path, limit)?).map_err(|e| InputFileError::NotText {
        path: path.to_path_buf(),
        message: e.utf8_error().to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_symlink_to_a_device_is_refused_and_one_to_a_file_is_read() {
        let dir = tempfile::tempdir().unwrap();
        let zero = dir.path().join("zero.jpg");
        std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
        let e = read_bytes(&zero, 1 << 20).unwrap_err();
        assert!(e.to_string().contains("character device"), "{e}");
        let real = dir.path().join("real.txt");
        std::fs::write(&real, "text").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        assert_eq!(read_text(&link, 4).unwrap(), "text");
    }

    #[test]
    fn a_fifo_is_refused_without_blocking() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("f.jpg");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .expect("mkfifo (coreutils) runs");
        assert!(made.success());
        let e = read_bytes(&fifo, 1 << 20).unwrap_err();
        assert!(
            matches!(e, InputFileError::NotRegular { kind: "a FIFO", .. }),
            "{e}"
        );
    }

    #[test]
    fn invalid_utf8_is_not_text_and_the_problem_omits_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bad.toml");
        std::fs::write(&p, [b'a', 0xFF]).unwrap();
        let e = read_text(&p, 100).unwrap_err();
        assert!(e.problem().starts_with("not UTF-8 text"), "{}", e.problem());
        assert!(!e.problem().contains("bad.toml"));
    }
}

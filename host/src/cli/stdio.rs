//! Standard output and standard error without panics.
//!
//! * [`note`] writes a diagnostic line (progress, skipped images, warnings) to standard error
//!   and ignores a failure: when stderr is a closed pipe or a full disk the line is lost, the
//!   command goes on and exits with the code of its result (`eprintln!` would panic, exit 101).
//! * [`write_stdout`] writes a command's result (corners.json without `--out`, the calibration
//!   text) and flushes it, returning the error: a result that cannot be written is a failure
//!   (exit 1), never a silent success.
//! * [`guard_standard_streams`], called first by `main`, notices a standard output that was
//!   closed at start (`obscura detect … >&-`): Rust's runtime replaces a closed standard stream
//!   by `/dev/null` opened read-write before `main` runs, so writes would silently succeed and
//!   the result be lost. A shell's `>/dev/null` opens it write-only, so `/dev/null` open
//!   read-write on descriptor 1 (Linux's `/proc/self/fdinfo`) means "closed";
//!   [`write_stdout`] then fails ("standard output is closed").

use std::io::Write as _;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether descriptor 1 was closed when the process started.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// The access-mode bits of the open flags (`O_ACCMODE`) and their read-write value (`O_RDWR`).
const O_ACCMODE: u32 = 0o3;
/// `O_RDWR`.
const O_RDWR: u32 = 0o2;

/// Records whether standard output was closed at start (module docs).
pub fn guard_standard_streams() {
    let is_null =
        std::fs::read_link("/proc/self/fd/1").is_ok_and(|t| t == std::path::Path::new("/dev/null"));
    let read_write = std::fs::read_to_string("/proc/self/fdinfo/1").is_ok_and(|info| {
        info.lines()
            .find_map(|l| l.strip_prefix("flags:"))
            .and_then(|f| u32::from_str_radix(f.trim(), 8).ok())
            .is_some_and(|flags| flags & O_ACCMODE == O_RDWR)
    });
    STDOUT_CLOSED.store(is_null && read_write, Ordering::Relaxed);
}

/// Writes one line to standard error, ignoring failures (module docs).
pub fn note(line: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{line}");
}

/// Writes a result to standard output and flushes it.
///
/// # Errors
/// The write or flush error; `BrokenPipe` when standard output was closed at start.
pub fn write_stdout(text: &str) -> std::io::Result<()> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Err(std::io::Error::new(
            std::io::ErrorKind::BrokenPipe,
            "standard output is closed",
        ));
    }
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()
}

/// Whether standard output was closed at start (so a command that writes its result there can
/// refuse before doing any work).
#[must_use]
pub fn stdout_closed() -> bool {
    STDOUT_CLOSED.load(Ordering::Relaxed)
}

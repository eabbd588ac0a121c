//! `--jobs N`, the worker-thread count of `detect`, `calibrate` and `render`: an integer from 1
//! to [`MAX_JOBS`], by default the number of CPUs (at most [`MAX_JOBS`] too).
//!
//! Why a cap: a worker beyond the CPU count adds no speed, only a thread (its stack and its
//! detector's or renderer's buffers); `--jobs 100000` used to spend minutes starting threads and
//! then abort when the kernel refused more stacks. [`MAX_JOBS`] = 256 is above the core count of
//! any machine the tool targets; more is a usage error (exit 2) before anything runs. The
//! memory of the images in flight is bounded separately, whatever N is, by the
//! [decode budget](crate::imageio::budget).

/// Most worker threads `--jobs` accepts.
pub const MAX_JOBS: usize = 256;

/// Parses `--jobs N` (an integer from 1 to [`MAX_JOBS`]).
///
/// # Errors
/// A message for clap when `text` is not such an integer.
///
/// ```
/// use obscura::cli::jobs::{MAX_JOBS, parse_jobs};
/// assert_eq!(parse_jobs("4"), Ok(4));
/// assert!(parse_jobs("0").is_err());
/// assert!(parse_jobs("100000").unwrap_err().contains(&MAX_JOBS.to_string()));
/// assert!(parse_jobs("many").is_err());
/// ```
pub fn parse_jobs(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=MAX_JOBS).contains(&n) => Ok(n),
        Ok(n) => Err(format!(
            "{n} worker threads: from 1 to {MAX_JOBS} (more than the CPUs adds no speed)"
        )),
        Err(_) => Err(format!(
            "{text:?} is not a whole number of threads (1 to {MAX_JOBS})"
        )),
    }
}

/// The thread count of a run: `jobs`, or the number of CPUs, within 1..=[`MAX_JOBS`].
#[must_use]
pub fn resolve_jobs(jobs: Option<usize>) -> usize {
    jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, MAX_JOBS)
}

//! Wall-time measurement inside the binary: a job is run `repeats` times and the median is
//! reported (robust against the other jobs of a shared 2-core machine).

use std::hint::black_box;
use std::time::Instant;

use crate::stats::median;

/// Median wall time in seconds of `repeats` runs of `job` (at least one run), after one
/// untimed warm-up run when `repeats > 1`.
pub fn median_seconds<T>(repeats: usize, mut job: impl FnMut() -> T) -> f64 {
    let repeats = repeats.max(1);
    if repeats > 1 {
        black_box(job());
    }
    let mut samples: Vec<f64> = (0..repeats)
        .map(|_| {
            let start = Instant::now();
            black_box(job());
            start.elapsed().as_secs_f64()
        })
        .collect();
    median(&mut samples)
}

/// Nanoseconds per item of a job that handles `items` items, timed as [`median_seconds`].
pub fn ns_per_item<T>(repeats: usize, items: usize, job: impl FnMut() -> T) -> f64 {
    median_seconds(repeats, job) * 1e9 / items.max(1) as f64
}

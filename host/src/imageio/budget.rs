//! The decode-memory budget: one process-wide pool of bytes that every image being loaded (and,
//! in `detect` and `calibrate`, searched) reserves from, so that the memory of the images in
//! flight is bounded by [`DECODE_BUDGET_BYTES`] whatever the number of worker threads — four
//! large images on four cores wait for each other instead of quadrupling the peak.
//!
//! A worker asks for its image's estimated peak ([`image_cost`]) and blocks until that many
//! bytes are free; an image whose estimate alone exceeds the budget is charged the whole budget
//! (it runs alone). A worker holds at most one [`MemoryPermit`] at a time, so there is no
//! deadlock: every waiter waits only for permits that are released without waiting.
//!
//! ```
//! use obscura::imageio::budget::{DECODE_BUDGET_BYTES, reserve};
//! let a = reserve(DECODE_BUDGET_BYTES / 2);
//! assert_eq!(a.bytes(), DECODE_BUDGET_BYTES / 2);
//! let whole = std::thread::spawn(|| reserve(u64::MAX).bytes()); // waits for `a`
//! drop(a);
//! assert_eq!(whole.join().unwrap(), DECODE_BUDGET_BYTES);
//! ```

use std::sync::{Condvar, Mutex, PoisonError};

/// Bytes the images in flight may hold together: 512 MiB. One 8-bit grey image at the pixel
/// limit ([`super::MAX_PIXELS`]) costs ≈ 450 MB by [`image_cost`] in `detect` (a 16-bit RGBA
/// one more than the budget: it runs alone); the images in flight then stay within ≈ 1 GB
/// whatever `--jobs` is.
pub const DECODE_BUDGET_BYTES: u64 = 512 << 20;

/// Working memory of the search per image pixel, beyond the grey image (bytes): the
/// half-resolution pyramid levels, smoothing and response planes of the detector are each at
/// most a quarter of the image in `f32` (≈ 1 byte per pixel each), two of them at once.
pub const SEARCH_BYTES_PER_PIXEL: u64 = 2;

/// Bytes per pixel of the grey `f32` image every decode produces.
const GREY_BYTES_PER_PIXEL: u64 = 4;

/// The estimated peak of loading one image: the file's bytes, the decoder's buffer
/// (`decoded_bytes`, width × height × bytes per pixel of the file's layout), the grey `f32`
/// image, and `extra_per_pixel` bytes per pixel for what the caller does with it.
#[must_use]
pub fn image_cost(file_bytes: u64, decoded_bytes: u64, pixels: u64, extra_per_pixel: u64) -> u64 {
    file_bytes
        .saturating_add(decoded_bytes)
        .saturating_add(pixels.saturating_mul(GREY_BYTES_PER_PIXEL.saturating_add(extra_per_pixel)))
}

/// Bytes currently reserved, and the signal that some were released.
struct Budget {
    used: Mutex<u64>,
    released: Condvar,
}

static BUDGET: Budget = Budget {
    used: Mutex::new(0),
    released: Condvar::new(),
};

/// A reservation from the budget, returned when dropped.
#[derive(Debug)]
#[must_use = "the bytes are reserved only while the permit lives"]
pub struct MemoryPermit {
    bytes: u64,
}

impl MemoryPermit {
    /// Bytes reserved (the request, at most [`DECODE_BUDGET_BYTES`]).
    #[must_use]
    pub const fn bytes(&self) -> u64 {
        self.bytes
    }
}

/// Reserves `bytes` (at most the whole budget), waiting until they are free.
pub fn reserve(bytes: u64) -> MemoryPermit {
    let bytes = bytes.min(DECODE_BUDGET_BYTES);
    let mut used = BUDGET.used.lock().unwrap_or_else(PoisonError::into_inner);
    while *used + bytes > DECODE_BUDGET_BYTES {
        used = BUDGET
            .released
            .wait(used)
            .unwrap_or_else(PoisonError::into_inner);
    }
    *used += bytes;
    MemoryPermit { bytes }
}

impl Drop for MemoryPermit {
    fn drop(&mut self) {
        let mut used = BUDGET.used.lock().unwrap_or_else(PoisonError::into_inner);
        *used = used.saturating_sub(self.bytes);
        BUDGET.released.notify_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};

    #[test]
    fn concurrent_reservations_never_exceed_the_budget() {
        let in_flight = AtomicU64::new(0);
        let peak = AtomicU64::new(0);
        std::thread::scope(|s| {
            for _ in 0..8 {
                s.spawn(|| {
                    for _ in 0..20 {
                        let p = reserve(DECODE_BUDGET_BYTES / 3);
                        let now = in_flight.fetch_add(p.bytes(), Ordering::SeqCst) + p.bytes();
                        peak.fetch_max(now, Ordering::SeqCst);
                        std::thread::yield_now();
                        in_flight.fetch_sub(p.bytes(), Ordering::SeqCst);
                    }
                });
            }
        });
        let peak = peak.load(Ordering::SeqCst);
        assert!(peak <= DECODE_BUDGET_BYTES, "{peak}");
    }

    #[test]
    fn the_cost_counts_file_buffer_grey_and_extra() {
        assert_eq!(image_cost(10, 300, 100, 2), 10 + 300 + 600);
        assert_eq!(image_cost(u64::MAX, 1, 1, 1), u64::MAX);
    }
}

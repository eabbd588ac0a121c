//! Thin-lens defocus: a disc blur whose radius varies with the depth seen at each pixel.
//!
//! Each pixel's blur radius is the core's [`ThinLens::blur_radius_px`] of the depth of the
//! board (or the background) at its centre, clamped to [`MAX_BLUR_RADIUS_PX`]. The output is a
//! *gather*: the mean of the (piecewise constant) input over the disc of that radius around the
//! pixel's centre. This equals the physical scatter of each point's circle of confusion where the
//! radius varies slowly across a disc — true on a board, whose depth changes smoothly.
//!
//! The disc integral is computed exactly along rows and by a midpoint rule across them: the
//! disc is cut into the row bands [y − ½, y + ½]; each band is integrated with
//! [`SUBROWS_SMALL`] or [`SUBROWS_LARGE`] sub-rows, and on a sub-row at offset Y the disc spans
//! the interval ±√(r² − Y²), whose integral over the piecewise constant row is the difference
//! of the row's prefix sums at its two (fractional) ends. The cost is O(r) per pixel. Near the
//! image border the disc is cut to the image and the mean taken over the part inside, so the
//! border does not darken. Pixels below [`DEFOCUS_MIN_RADIUS_PX`] are copied unchanged, and so
//! are pixels whose disc lies in a region of one value (the inside of a large square, the
//! background): a blur cannot change a constant, and two summed-area tables of "differs from
//! the right / lower neighbour" find such pixels in O(1).
//!
//! [`ThinLens::blur_radius_px`]: obscura_core::ThinLens::blur_radius_px

use rayon::prelude::*;

use super::plan::{DEFOCUS_MIN_RADIUS_PX, MAX_BLUR_RADIUS_PX};
use crate::scene::LensSpec;

/// Sub-rows per row band for radii below [`SMALL_RADIUS_PX`] (where the band is a large part
/// of the disc and the anisotropy of a coarse rule would show).
pub const SUBROWS_SMALL: usize = 4;
/// Sub-rows per row band for medium radii.
pub const SUBROWS_MEDIUM: usize = 2;
/// Sub-rows per row band for large radii (the band is then a thin slice of the disc).
pub const SUBROWS_LARGE: usize = 1;
/// The radius (pixels) from which [`SUBROWS_MEDIUM`] suffices.
pub const SMALL_RADIUS_PX: f64 = 3.0;
/// The radius (pixels) from which [`SUBROWS_LARGE`] suffices.
pub const LARGE_RADIUS_PX: f64 = 8.0;

/// Summed-area tables of the pixels that differ from their right neighbour and from their lower
/// neighbour (in any channel): a window holds one value iff both counts over it are zero.
struct Changes {
    width: usize,
    right: Vec<u32>,
    down: Vec<u32>,
}

impl Changes {
    fn new(image: &[f32], width: usize, height: usize, stride: usize) -> Self {
        let px =
            |x: usize, y: usize| image.get((y * width + x) * stride..(y * width + x + 1) * stride);
        let table = |differs: &(dyn Fn(usize, usize) -> bool + Sync)| {
            // Row prefix counts in parallel, then the running sum down the columns.
            let mut sat = vec![0u32; (width + 1) * (height + 1)];
            sat.par_chunks_mut(width + 1)
                .skip(1)
                .enumerate()
                .for_each(|(y, row)| {
                    let mut acc = 0u32;
                    for (x, slot) in row.iter_mut().skip(1).enumerate() {
                        acc += u32::from(differs(x, y));
                        *slot = acc;
                    }
                });
            for y in 1..height {
                let (above, below) = sat.split_at_mut((y + 1) * (width + 1));
                let prev = above.get(y * (width + 1)..).unwrap_or(&[]);
                for (b, a) in below.iter_mut().take(width + 1).zip(prev) {
                    *b += *a;
                }
            }
            sat
        };
        let right = table(&|x, y| x + 1 < width && px(x, y) != px(x + 1, y));
        let down = table(&|x, y| y + 1 < height && px(x, y) != px(x, y + 1));
        Self { width, right, down }
    }

    /// Sum of a table over [x0, x1) × [y0, y1).
    fn sum(&self, t: &[u32], x0: usize, x1: usize, y0: usize, y1: usize) -> u32 {
        let at = |x: usize, y: usize| t.get(y * (self.width + 1) + x).copied().unwrap_or(0);
        (at(x1, y1) + at(x0, y0)).wrapping_sub(at(x0, y1) + at(x1, y0))
    }

    /// `true` if every pixel of [x0, x1] × [y0, y1] (inclusive) has the same value.
    fn constant(&self, x0: usize, x1: usize, y0: usize, y1: usize) -> bool {
        self.sum(&self.right, x0, x1, y0, y1 + 1) == 0
            && self.sum(&self.down, x0, x1 + 1, y0, y1) == 0
    }
}

/// The blur radius map (pixels) of a depth map.
#[must_use]
pub fn radius_map(lens: &LensSpec, depth: &[f32]) -> Vec<f32> {
    depth
        .par_iter()
        .map(|&z| {
            let z = f64::from(z);
            let r = if z > 0.0 {
                lens.thin_lens
                    .blur_radius_px(z, lens.focus_distance, lens.pixel_pitch)
                    .unwrap_or(MAX_BLUR_RADIUS_PX)
            } else {
                MAX_BLUR_RADIUS_PX
            };
            r.min(MAX_BLUR_RADIUS_PX) as f32
        })
        .collect()
}

/// Row prefix sums of one channel of an interleaved image: entry (y, k) is the sum of the first
/// k samples of row y, in f64 (exact to ≈ 1e-13 of the row sum).
fn prefix_sums(image: &[f32], width: usize, stride: usize, channel: usize) -> Vec<f64> {
    let mut out = vec![0.0; (width + 1) * (image.len() / (width * stride).max(1))];
    out.par_chunks_mut(width + 1)
        .zip(image.par_chunks(width * stride))
        .for_each(|(p, row)| {
            let mut acc = 0.0;
            for (slot, px) in p.iter_mut().skip(1).zip(row.chunks_exact(stride)) {
                acc += f64::from(px.get(channel).copied().unwrap_or(0.0));
                *slot = acc;
            }
        });
    out
}

/// A row's continuous cumulative integral at position t ∈ [−½, w − ½] (pixel centres at
/// integers): C(t) = P[k] + (t + ½ − k)·row[k] for k = ⌊t + ½⌋.
#[inline]
fn cumulative(prefix: &[f64], row: &[f32], stride: usize, channel: usize, t: f64) -> f64 {
    let s = t + 0.5;
    let k = s.floor().max(0.0) as usize;
    let base = prefix
        .get(k)
        .copied()
        .unwrap_or_else(|| prefix.last().copied().unwrap_or(0.0));
    let px = row
        .get(k * stride + channel)
        .copied()
        .map_or(0.0, f64::from);
    base + (s - k as f64) * px
}

/// Blurs `image` (interleaved, `stride` channels, `width × height`) with the per-pixel radii
/// `radius` and returns the blurred image.
#[must_use]
pub fn blur(image: &[f32], width: usize, height: usize, stride: usize, radius: &[f32]) -> Vec<f32> {
    let prefixes: Vec<Vec<f64>> = (0..stride)
        .map(|ch| prefix_sums(image, width, stride, ch))
        .collect();
    let changes = Changes::new(image, width, height, stride);
    let mut out = vec![0.0f32; image.len()];
    let (w, h) = (width as f64, height as f64);
    out.par_chunks_mut(width * stride)
        .enumerate()
        .for_each(|(y, out_row)| {
            let yf = y as f64;
            let radii = radius.get(y * width..(y + 1) * width).unwrap_or(&[]);
            let in_row = image
                .get(y * width * stride..(y + 1) * width * stride)
                .unwrap_or(&[]);
            for (x, (px, &r)) in out_row.chunks_exact_mut(stride).zip(radii).enumerate() {
                let r = f64::from(r);
                let src = in_row.get(x * stride..(x + 1) * stride).unwrap_or(&[]);
                if !(r >= DEFOCUS_MIN_RADIUS_PX) {
                    px.copy_from_slice(src);
                    continue;
                }
                let xf = x as f64;
                let yy0 = (yf - r).round().max(0.0) as usize;
                let yy1 = ((yf + r).round() as usize).min(height.saturating_sub(1));
                let xx0 = (xf - r).round().max(0.0) as usize;
                let xx1 = ((xf + r).round() as usize).min(width.saturating_sub(1));
                if changes.constant(xx0, xx1, yy0, yy1) {
                    px.copy_from_slice(src);
                    continue;
                }
                let sub = if r < SMALL_RADIUS_PX {
                    SUBROWS_SMALL
                } else if r < LARGE_RADIUS_PX {
                    SUBROWS_MEDIUM
                } else {
                    SUBROWS_LARGE
                };
                let r2 = r * r;
                let mut sums = [0.0f64; 3];
                let mut norm = 0.0;
                for yy in yy0..=yy1 {
                    let band_lo = (yy as f64 - 0.5).max(yf - r).max(-0.5) - yf;
                    let band_hi = (yy as f64 + 0.5).min(yf + r).min(h - 0.5) - yf;
                    if !(band_hi > band_lo) {
                        continue;
                    }
                    let dy = (band_hi - band_lo) / sub as f64;
                    let row = image
                        .get(yy * width * stride..(yy + 1) * width * stride)
                        .unwrap_or(&[]);
                    for k in 0..sub {
                        let yk = band_lo + (k as f64 + 0.5) * dy;
                        let half = (r2 - yk * yk).max(0.0).sqrt();
                        let a = (xf - half).max(-0.5);
                        let b = (xf + half).min(w - 0.5);
                        if !(b > a) {
                            continue;
                        }
                        norm += dy * (b - a);
                        for (ch, s) in sums.iter_mut().enumerate().take(stride) {
                            let p = prefixes.get(ch).map_or(&[][..], |p| {
                                p.get(yy * (width + 1)..(yy + 1) * (width + 1))
                                    .unwrap_or(&[])
                            });
                            *s += dy
                                * (cumulative(p, row, stride, ch, b)
                                    - cumulative(p, row, stride, ch, a));
                        }
                    }
                }
                for (ch, dst) in px.iter_mut().enumerate() {
                    *dst = if norm > 0.0 {
                        (sums.get(ch).copied().unwrap_or(0.0) / norm) as f32
                    } else {
                        src.get(ch).copied().unwrap_or(0.0)
                    };
                }
            }
        });
    out
}

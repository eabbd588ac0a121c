//! Lens correction of whole frames on the chip: remap a distorted image into an undistorted
//! (or otherwise re-projected) one, from caller-provided buffers, without allocation.
//!
//! # What a remap is
//! For every *output* pixel (x, y) a [`SourceMapping`] gives the position (u, v) in the
//! *source* (distorted) image whose value it takes; the value there is interpolated
//! bilinearly ([`sample`]). For the undistortion of a camera K·D into a pinhole K′
//! ([`Undistort`]): (u, v) = K·D(K′⁻¹·(x, y, 1)), the lens evaluated forward, so no iteration
//! is needed per pixel.
//!
//! # Two paths, one sampler
//! - **Exact** ([`remap_exact`]): evaluates the mapping at every output pixel, in the scalar
//!   type of the caller (f32 on the chip). Costs a distortion evaluation per pixel.
//! - **Compact map** ([`CompactMap`], [`remap_with_map`]): the source positions stored only at
//!   the nodes of a grid of step S = 2^k output pixels (built once, on the host or at boot, by
//!   [`build_compact_map`]) and interpolated bilinearly per output pixel in integer
//!   arithmetic. Costs a few integer operations per pixel and `8·⌈W/S+1⌉·⌈H/S+1⌉` bytes;
//!   its error against the exact mapping is what [`compact_map_error`] measures.
//!
//! Both produce source positions in the same fixed-point format ([`fixed`]: 1/256 px) and
//! sample them with the same integer code, so an image remapped on the chip is bit for bit the
//! one the host computes with the same map and algorithm.
//!
//! # Conventions
//! Pixel (0, 0) is the centre of the top-left pixel (the crate's convention); a source position
//! is inside the image when all four bilinear taps are; a tap outside the source image takes
//! the `fill` value (OpenCV's `BORDER_CONSTANT`), and an output pixel without a source position
//! (outside the lens's valid region, behind the camera) is `fill`.

pub mod compact_map;
pub mod fixed;
pub mod image;
pub mod mapping;
pub mod sample;

#[cfg(feature = "libm")]
pub use compact_map::compact_map_error;
pub use compact_map::{
    CompactMap, MapError, MapErrorStats, SourceNode, build_compact_map, node_grid,
};
pub use image::{Image, ImageMut};
pub use mapping::{SourceMapping, Undistort};
pub use sample::{Rgb565, Sample};

use core::ops::Range;

use crate::error::Result;
use crate::math::Real;

/// What a remap did: how many output pixels got a value from the source and how many were
/// filled (no source position, or all of it outside the source image).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RemapStats {
    /// Output pixels interpolated from the source (at least one tap inside).
    pub sampled: u32,
    /// Output pixels set to `fill`.
    pub filled: u32,
}

/// Remaps `src` into the rows `rows` of `dst` (clamped to it; `0..dst.height()` for the whole
/// frame) by evaluating `mapping` at every output pixel (the exact path). Rows outside the
/// range are left as they are, so a frame can be done in strips (bounded latency, or one strip
/// per core).
///
/// Each source position is rounded to [`fixed::SUBPIXEL`] before sampling, as the compact
/// map's are, so the two paths differ only by the map's interpolation error.
///
/// # Errors
/// Never for valid views (the buffer checks happen in [`Image::try_new`]); the `Result` is
/// kept for mappings that fail as a whole in the future.
pub fn remap_exact<S: Real, P: Sample, M: SourceMapping<S>>(
    mapping: &M,
    src: &Image<'_, P>,
    dst: &mut ImageMut<'_, P>,
    fill: P,
    rows: Range<u32>,
) -> Result<RemapStats> {
    let mut stats = RemapStats::default();
    let (w, h) = (dst.width(), dst.height());
    for y in rows.start..rows.end.min(h) {
        let ys = S::from_f64(f64::from(y));
        for x in 0..w {
            let q = mapping
                .source_pixel(S::from_f64(f64::from(x)), ys)
                .ok()
                .and_then(|p| fixed::from_real(p.x).zip(fixed::from_real(p.y)));
            let value = q.and_then(|(u, v)| sample::bilinear(src, u, v, fill));
            stats.count(value.is_some());
            dst.set(x, y, value.unwrap_or(fill));
        }
    }
    Ok(stats)
}

/// Remaps `src` into the rows `rows` of `dst` through the compact `map` (its output size must
/// be `dst`'s); rows as in [`remap_exact`].
///
/// # Errors
/// [`crate::Error::LengthMismatch`] if the map was built for another output size.
pub fn remap_with_map<P: Sample>(
    map: &CompactMap<'_>,
    src: &Image<'_, P>,
    dst: &mut ImageMut<'_, P>,
    fill: P,
    rows: Range<u32>,
) -> Result<RemapStats> {
    if map.width() != dst.width() || map.height() != dst.height() {
        return Err(crate::Error::LengthMismatch);
    }
    let mut stats = RemapStats::default();
    map.for_each_source(rows, |x, y, q| {
        let value = q.and_then(|(u, v)| sample::bilinear(src, u, v, fill));
        stats.count(value.is_some());
        dst.set(x, y, value.unwrap_or(fill));
    });
    Ok(stats)
}

impl RemapStats {
    fn count(&mut self, sampled: bool) {
        if sampled {
            self.sampled += 1;
        } else {
            self.filled += 1;
        }
    }
}

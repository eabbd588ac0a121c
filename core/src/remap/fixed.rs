//! Source positions in fixed point: a pixel coordinate u is stored as the integer
//! round(u · [`SUBPIXEL`]), i.e. 8 fractional bits (1/256 px, a rounding error ≤ 0.002 px,
//! well below what bilinear interpolation of 8-bit values can resolve).
//!
//! Range: positions within ±[`MAX_ABS_PX`] px, which keeps every intermediate of the compact
//! map's interpolation (a position times a step of at most 2⁶) inside i32.

use crate::math::Real;

/// Fractional bits of a fixed-point position.
pub const SUBPIXEL_BITS: u32 = 8;
/// Fixed-point units per pixel (2⁸).
pub const SUBPIXEL: i32 = 1 << SUBPIXEL_BITS;
/// Largest |position| stored (px): 2¹⁶, far beyond any sensor, so that a position times
/// 2⁶ (the largest map step) times 2⁸ stays below 2³¹.
pub const MAX_ABS_PX: f64 = 65_536.0;

/// The fixed-point form of the coordinate `u` (px), or `None` if it is not finite or beyond
/// ±[`MAX_ABS_PX`].
#[inline]
#[must_use]
pub fn from_real<S: Real>(u: S) -> Option<i32> {
    let scaled = (u * S::from_f64(f64::from(SUBPIXEL))).round().to_f64();
    let limit = MAX_ABS_PX * f64::from(SUBPIXEL);
    // NaN fails the comparison; the cast is exact for |scaled| ≤ 2²⁴.
    #[allow(clippy::cast_possible_truncation)]
    (scaled.abs() <= limit).then_some(scaled as i32)
}

/// The coordinate (px) of a fixed-point value.
#[inline]
#[must_use]
pub fn to_px(q: i32) -> f64 {
    f64::from(q) / f64::from(SUBPIXEL)
}

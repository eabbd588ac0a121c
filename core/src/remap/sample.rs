//! Bilinear sampling at a fixed-point position, in integer arithmetic.
//!
//! At (u, v) = (i + a/256, j + b/256) the value is
//! `((p₀₀(256−a) + p₁₀a)(256−b) + (p₀₁(256−a) + p₁₁a)b + 2¹⁵) >> 16`, per channel: exact
//! integer weights summing to 2¹⁶, rounded to nearest. A tap outside the source takes `fill`.

use super::fixed::{SUBPIXEL, SUBPIXEL_BITS};
use super::image::Image;

/// A pixel type the remap can interpolate.
pub trait Sample: Copy {
    /// Bilinear blend of the four taps `[p00, p10, p01, p11]` with weights `a`, `b` ∈
    /// [0, 256) (the fractional parts of u and v, in 1/256).
    fn blend(taps: [Self; 4], a: u32, b: u32) -> Self;
}

/// One channel: the formula of the module docs (max intermediate 2¹⁶·(2¹⁶−1) < 2³²).
#[inline]
fn blend_channel(c: [u32; 4], a: u32, b: u32) -> u32 {
    let one = SUBPIXEL as u32;
    let top = c[0] * (one - a) + c[1] * a;
    let bottom = c[2] * (one - a) + c[3] * a;
    (top * (one - b) + bottom * b + (1 << (2 * SUBPIXEL_BITS - 1))) >> (2 * SUBPIXEL_BITS)
}

impl Sample for u8 {
    #[inline]
    fn blend(taps: [u8; 4], a: u32, b: u32) -> u8 {
        // The blend of four values ≤ 255 is ≤ 255.
        #[allow(clippy::cast_possible_truncation)]
        let v = blend_channel(taps.map(u32::from), a, b) as u8;
        v
    }
}

impl Sample for u16 {
    /// 16-bit grey: the same formula; the largest intermediate, (2¹⁶−1)·2¹⁶ + 2¹⁵, fits u32.
    #[inline]
    fn blend(taps: [u16; 4], a: u32, b: u32) -> u16 {
        #[allow(clippy::cast_possible_truncation)]
        let v = blend_channel(taps.map(u32::from), a, b) as u16;
        v
    }
}

/// Multi-channel pixels (RGB, RGBA, 8 or 16 bits per channel): each channel on its own.
impl<T: Sample, const C: usize> Sample for [T; C] {
    #[inline]
    fn blend(taps: [[T; C]; 4], a: u32, b: u32) -> [T; C] {
        core::array::from_fn(|c| T::blend(taps.map(|t| t[c]), a, b))
    }
}

/// A 16-bit RGB565 pixel (red in bits 15–11, green 10–5, blue 4–0), as camera interfaces and
/// small displays deliver it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Rgb565(pub u16);

impl Sample for Rgb565 {
    /// Each channel blended on its own bits (5, 6, 5), so a grey edge stays grey.
    #[inline]
    fn blend(taps: [Rgb565; 4], a: u32, b: u32) -> Rgb565 {
        let ch = |shift: u32, mask: u32| {
            blend_channel(taps.map(|p| (u32::from(p.0) >> shift) & mask), a, b) << shift
        };
        // Each channel's blend stays within its mask, so the sum fits in 16 bits.
        #[allow(clippy::cast_possible_truncation)]
        let v = (ch(11, 0x1f) | ch(5, 0x3f) | ch(0, 0x1f)) as u16;
        Rgb565(v)
    }
}

/// The value of `src` at the fixed-point position (u, v), or `None` if all four taps are
/// outside the source.
#[inline]
pub fn bilinear<P: Sample>(src: &Image<'_, P>, u: i32, v: i32, fill: P) -> Option<P> {
    let (i, j) = (u >> SUBPIXEL_BITS, v >> SUBPIXEL_BITS); // floor, also for negatives
    let mask = SUBPIXEL - 1;
    // The masks keep 0 ≤ a, b < 256.
    #[allow(clippy::cast_sign_loss)]
    let (a, b) = ((u & mask) as u32, (v & mask) as u32);
    if let Some(block) = src.block(i, j) {
        return Some(P::blend(block, a, b));
    }
    let taps = [
        src.get(i, j),
        src.get(i + 1, j),
        src.get(i, j + 1),
        src.get(i + 1, j + 1),
    ];
    if taps.iter().all(Option::is_none) {
        return None;
    }
    Some(P::blend(taps.map(|t| t.unwrap_or(fill)), a, b))
}

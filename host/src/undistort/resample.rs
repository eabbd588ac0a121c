//! Resampling an image through an output-to-source mapping, for 8- and 16-bit grey, grey with
//! alpha, RGB and RGBA images, in parallel over strips of rows.
//!
//! Interpolation of the source at the mapped position (fill value 0 for taps outside the
//! source, OpenCV's `BORDER_CONSTANT`):
//! - **nearest**: the pixel whose centre is nearest (ties round half away from zero);
//! - **bilinear**: `obscura_core::remap`'s integer sampler at 1/256 px — the same code, and so
//!   the same output, as the chip's remap;
//! - **bicubic**: cubic convolution (Keys) with a = −0.75 over 4×4 taps, as OpenCV's
//!   `INTER_CUBIC`, in f64, rounded and clamped to the channel's range.

use image::DynamicImage;
use obscura_core::camera::batch::PointStatus;
use obscura_core::linalg::{Point2, Point3};
use obscura_core::remap::{Image, Sample, fixed, sample};
use rayon::prelude::*;

use super::mapping::OutputToSource;

/// Output rows per parallel task: small enough to balance two to a few dozen cores, large
/// enough that the per-task overhead is negligible against the lens evaluations of a strip.
const STRIP_ROWS: usize = 16;

/// Keys' cubic convolution parameter of OpenCV's `INTER_CUBIC`.
const CUBIC_A: f64 = -0.75;

/// How the source is interpolated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Nearest pixel.
    Nearest,
    /// Bilinear (the core's integer sampler).
    Bilinear,
    /// Bicubic (Keys, a = −0.75).
    Bicubic,
}

/// Why an image cannot be resampled.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ResampleError {
    /// A pixel format other than 8/16-bit grey, grey+alpha, RGB or RGBA.
    #[error("unsupported pixel format {0} (8- or 16-bit grey, grey+alpha, RGB or RGBA are)")]
    Unsupported(String),
}

/// A channel value: u8 or u16.
trait Channel: Sample + Copy + Default + Send + Sync + Into<f64> {
    /// The channel's largest value.
    const LARGEST: f64;
    /// `v` rounded and clamped to the channel's range.
    fn from_f64(v: f64) -> Self;
}

impl Channel for u8 {
    const LARGEST: f64 = 255.0;
    fn from_f64(v: f64) -> Self {
        // Clamped to [0, 255] first: the cast is exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let c = v.round().clamp(0.0, Self::LARGEST) as u8;
        c
    }
}

impl Channel for u16 {
    const LARGEST: f64 = 65535.0;
    fn from_f64(v: f64) -> Self {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let c = v.round().clamp(0.0, Self::LARGEST) as u16;
        c
    }
}

/// Keys' cubic kernel weights for the 4 taps at offsets −1, 0, 1, 2 from ⌊u⌋, t = u − ⌊u⌋.
fn cubic_weights(t: f64) -> [f64; 4] {
    let a = CUBIC_A;
    let near = |x: f64| ((a + 2.0) * x - (a + 3.0)) * x * x + 1.0; // |x| ≤ 1
    let far = |x: f64| ((a * x - 5.0 * a) * x + 8.0 * a) * x - 4.0 * a; // 1 < |x| < 2
    [far(1.0 + t), near(t), near(1.0 - t), far(2.0 - t)]
}

/// The value at `(u, v)` by `interpolation` other than bilinear, or `None` if every tap is
/// outside the source.
fn sample_f64<T: Channel, const C: usize>(
    src: &[[T; C]],
    (w, h): (usize, usize),
    u: f64,
    v: f64,
    interpolation: Interpolation,
) -> Option<[T; C]> {
    let at = |x: i64, y: i64| -> Option<[T; C]> {
        let (x, y) = (usize::try_from(x).ok()?, usize::try_from(y).ok()?);
        (x < w && y < h).then(|| src[y * w + x])
    };
    if !(u.is_finite() && v.is_finite()) {
        return None;
    }
    match interpolation {
        Interpolation::Nearest =>
        {
            #[allow(clippy::cast_possible_truncation)]
            at(u.round() as i64, v.round() as i64)
        }
        _ => {
            let (fu, fv) = (u.floor(), v.floor());
            #[allow(clippy::cast_possible_truncation)]
            let (i, j) = (fu as i64, fv as i64);
            let (wu, wv) = (cubic_weights(u - fu), cubic_weights(v - fv));
            let mut acc = [0.0; C];
            let mut any = false;
            for (dy, wy) in (-1..=2).zip(wv) {
                for (dx, wx) in (-1..=2).zip(wu) {
                    if let Some(p) = at(i + dx, j + dy) {
                        any = true;
                        for (a, c) in acc.iter_mut().zip(p) {
                            *a += wx * wy * c.into();
                        }
                    }
                }
            }
            any.then(|| acc.map(T::from_f64))
        }
    }
}

/// Resamples one plane of `[T; C]` pixels (`sw × sh`) into the mapping's output size.
fn resample_plane<T: Channel, const C: usize>(
    src: &[[T; C]],
    (sw, sh): (usize, usize),
    mapping: &OutputToSource,
    interpolation: Interpolation,
) -> Vec<[T; C]>
where
    [T; C]: Sample + Send + Sync,
{
    let (w, h) = (mapping.target.width, mapping.target.height);
    let mut out = vec![[T::default(); C]; w * h];
    let fill = [T::default(); C];
    // Sizes are checked by the callers (≤ 2¹⁵ per side), so the u32 views always exist.
    let (Ok(swu), Ok(shu)) = (u32::try_from(sw), u32::try_from(sh)) else {
        return out;
    };
    let Ok(image) = Image::try_new(src, swu, shu, swu) else {
        return out;
    };
    out.par_chunks_mut(w * STRIP_ROWS)
        .enumerate()
        .for_each(|(k, strip)| {
            let strip_mapping = OutputToSource {
                row_offset: (k * STRIP_ROWS) as f64,
                ..*mapping
            };
            let mut rays = vec![Point3::origin(); w];
            let mut positions = vec![Point2::origin(); w];
            let mut status = vec![PointStatus::Valid; w];
            for (y, row) in strip.chunks_mut(w).enumerate() {
                strip_mapping.source_row(y, &mut rays, &mut positions, &mut status);
                for ((px, p), st) in row.iter_mut().zip(&positions).zip(&status) {
                    if *st != PointStatus::Valid {
                        *px = fill;
                        continue;
                    }
                    *px = match interpolation {
                        Interpolation::Bilinear => fixed::from_real(p.x)
                            .zip(fixed::from_real(p.y))
                            .and_then(|(u, v)| sample::bilinear(&image, u, v, fill)),
                        _ => sample_f64(src, (sw, sh), p.x, p.y, interpolation),
                    }
                    .unwrap_or(fill);
                }
            }
        });
    out
}

/// Chunks a flat channel buffer into pixels.
fn pixels<T: Copy + Default, const C: usize>(flat: &[T]) -> Vec<[T; C]> {
    flat.chunks_exact(C)
        .map(|c| std::array::from_fn(|i| c[i]))
        .collect()
}

/// Flattens pixels into a channel buffer.
fn flat<T: Copy, const C: usize>(px: Vec<[T; C]>) -> Vec<T> {
    px.into_iter().flatten().collect()
}

/// `image` resampled through `mapping` (output size: the mapping's target), in the same pixel
/// format.
///
/// # Errors
/// [`ResampleError::Unsupported`] for float or other pixel formats.
pub fn resample(
    image: &DynamicImage,
    mapping: &OutputToSource,
    interpolation: Interpolation,
) -> Result<DynamicImage, ResampleError> {
    let size = (image.width() as usize, image.height() as usize);
    let (w, h) = (mapping.target.width as u32, mapping.target.height as u32);
    macro_rules! plane {
        ($buf:expr, $c:literal, $ty:ty, $variant:ident, $imgty:ident) => {{
            let src = pixels::<_, $c>($buf.as_raw());
            let out = flat(resample_plane(&src, size, mapping, interpolation));
            image::ImageBuffer::<image::$imgty<$ty>, Vec<$ty>>::from_raw(w, h, out)
                .map(DynamicImage::$variant)
                .ok_or_else(|| ResampleError::Unsupported("(buffer size)".into()))
        }};
    }
    match image {
        DynamicImage::ImageLuma8(b) => plane!(b, 1, u8, ImageLuma8, Luma),
        DynamicImage::ImageLuma16(b) => plane!(b, 1, u16, ImageLuma16, Luma),
        DynamicImage::ImageLumaA8(b) => plane!(b, 2, u8, ImageLumaA8, LumaA),
        DynamicImage::ImageLumaA16(b) => plane!(b, 2, u16, ImageLumaA16, LumaA),
        DynamicImage::ImageRgb8(b) => plane!(b, 3, u8, ImageRgb8, Rgb),
        DynamicImage::ImageRgb16(b) => plane!(b, 3, u16, ImageRgb16, Rgb),
        DynamicImage::ImageRgba8(b) => plane!(b, 4, u8, ImageRgba8, Rgba),
        DynamicImage::ImageRgba16(b) => plane!(b, 4, u16, ImageRgba16, Rgba),
        other => Err(ResampleError::Unsupported(format!("{:?}", other.color()))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_weights_sum_to_one_and_interpolate_at_the_taps() {
        for t in [0.0, 0.1, 0.25, 0.5, 0.9] {
            let w = cubic_weights(t);
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{t}: {w:?}");
        }
        assert_eq!(cubic_weights(0.0), [0.0, 1.0, 0.0, 0.0]);
    }
}

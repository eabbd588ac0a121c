//! Writing grey [`ImageF32`]s as PNG.

use std::io::Cursor;
use std::path::Path;

use image::{ExtendedColorType, ImageEncoder, codecs::png::PngEncoder};

use super::{ImageF32, ImageIoError};

/// Bits per sample of a written PNG.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PngDepth {
    /// 8-bit grey: code value `round(255 · clamp(v, 0, 1))`.
    Eight,
    /// 16-bit grey: code value `round(65535 · clamp(v, 0, 1))`.
    Sixteen,
}

/// Encodes a grey image as PNG bytes. Samples are clamped to [0, 1] (NaN becomes 0) and rounded
/// to the nearest code value.
///
/// # Errors
/// [`ImageIoError::Encode`] if the encoder refuses the image (e.g. a dimension beyond `u32`).
///
/// ```
/// use obscura::imageio::{ImageF32, PngDepth, decode_grey, encode_png};
/// let img = ImageF32::from_fn(3, 3, |x, y| ((x + y) % 2) as f32);
/// let back = decode_grey(&encode_png(&img, PngDepth::Eight).unwrap()).unwrap();
/// assert_eq!(back.image, img);
/// ```
pub fn encode_png(img: &ImageF32, depth: PngDepth) -> Result<Vec<u8>, ImageIoError> {
    encode_named(img, depth, Path::new(""))
}

/// Writes a grey image to a PNG file (see [`encode_png`]).
///
/// # Errors
/// [`ImageIoError::Encode`] as [`encode_png`]; [`ImageIoError::Io`] if the file cannot be
/// written.
///
/// ```no_run
/// use obscura::imageio::{ImageF32, PngDepth, save_png};
/// save_png("out.png".as_ref(), &ImageF32::filled(8, 8, 0.5), PngDepth::Sixteen)?;
/// # Ok::<(), obscura::imageio::ImageIoError>(())
/// ```
pub fn save_png(path: &Path, img: &ImageF32, depth: PngDepth) -> Result<(), ImageIoError> {
    let bytes = encode_named(img, depth, path)?;
    std::fs::write(path, bytes).map_err(|source| ImageIoError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// `round(scale · clamp(v, 0, 1))`, NaN → 0.
#[inline]
fn quantise(v: f32, scale: f32) -> f32 {
    let c = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    (c * scale).round()
}

fn encode_named(img: &ImageF32, depth: PngDepth, path: &Path) -> Result<Vec<u8>, ImageIoError> {
    let encode_err = |message: String| ImageIoError::Encode {
        path: path.to_path_buf(),
        message,
    };
    let (Ok(w), Ok(h)) = (u32::try_from(img.width()), u32::try_from(img.height())) else {
        return Err(encode_err("dimension does not fit in 32 bits".to_owned()));
    };
    let mut out = Vec::new();
    let encoder = PngEncoder::new(Cursor::new(&mut out));
    let result = match depth {
        PngDepth::Eight => {
            let buf: Vec<u8> = img
                .data()
                .iter()
                .map(|&v| quantise(v, 255.0) as u8)
                .collect();
            encoder.write_image(&buf, w, h, ExtendedColorType::L8)
        }
        PngDepth::Sixteen => {
            // PNG stores 16-bit samples big-endian; the encoder takes native-endian bytes.
            let buf: Vec<u8> = img
                .data()
                .iter()
                .flat_map(|&v| (quantise(v, 65535.0) as u16).to_ne_bytes())
                .collect();
            encoder.write_image(&buf, w, h, ExtendedColorType::L16)
        }
    };
    result.map_err(|e| encode_err(e.to_string()))?;
    Ok(out)
}

//! Decoding PNG and JPEG files into grey [`ImageF32`]s.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use image::DynamicImage;

use super::{ImageF32, ImageIoError, MAX_PIXELS};

/// BT.601 luma weight of red (OpenCV's `RGB2GRAY`).
const LUMA_R: f32 = 0.299;
/// BT.601 luma weight of green.
const LUMA_G: f32 = 0.587;
/// BT.601 luma weight of blue.
const LUMA_B: f32 = 0.114;

/// A decoded image and what the file held.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedImage {
    /// The grey image, full scale = 1.0.
    pub image: ImageF32,
    /// Bits per sample in the file as decoded (8 or 16; 32 for floating-point files).
    pub bit_depth: u8,
    /// Colour channels in the file, alpha included (1 grey, 2 grey + alpha, 3 RGB, 4 RGBA).
    pub channels: u8,
}

/// Reads and decodes an image file (PNG or JPEG; 8/16-bit; grey, grey + alpha, RGB, RGBA) into
/// a grey image with full scale 1.0 (see the [module docs](super)).
///
/// # Errors
/// [`ImageIoError::Io`] if the file cannot be read, [`ImageIoError::Decode`] if it is not a
/// decodable image (empty, truncated, unknown format), [`ImageIoError::TooLarge`] past
/// [`MAX_PIXELS`].
///
/// ```no_run
/// let loaded = obscura::imageio::load_grey("calib-data/photos/opencv-right/right01.jpg".as_ref())?;
/// assert_eq!((loaded.image.width(), loaded.image.height()), (640, 480));
/// # Ok::<(), obscura::imageio::ImageIoError>(())
/// ```
pub fn load_grey(path: &Path) -> Result<LoadedImage, ImageIoError> {
    let bytes = std::fs::read(path).map_err(|source| ImageIoError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    decode_named(&bytes, path)
}

/// Decodes an in-memory PNG or JPEG (as [`load_grey`]).
///
/// # Errors
/// As [`load_grey`], with an empty path in the error.
///
/// ```
/// use obscura::imageio::{ImageF32, PngDepth, decode_grey, encode_png};
/// let img = ImageF32::from_fn(4, 2, |x, _| x as f32 / 3.0);
/// let png = encode_png(&img, PngDepth::Sixteen).unwrap();
/// let back = decode_grey(&png).unwrap();
/// assert_eq!(back.bit_depth, 16);
/// assert!((back.image.get(3, 1).unwrap() - 1.0).abs() < 1e-6);
/// assert!(decode_grey(b"not an image").is_err());
/// ```
pub fn decode_grey(bytes: &[u8]) -> Result<LoadedImage, ImageIoError> {
    decode_named(bytes, Path::new(""))
}

fn decode_named(bytes: &[u8], path: &Path) -> Result<LoadedImage, ImageIoError> {
    let decode_err = |message: String| ImageIoError::Decode {
        path: path.to_path_buf(),
        message,
    };
    if bytes.is_empty() {
        return Err(decode_err("empty file".to_owned()));
    }
    let reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| decode_err(e.to_string()))?;
    if reader.format().is_none() {
        return Err(decode_err("unknown image format".to_owned()));
    }
    let dynamic = reader.decode().map_err(|e| decode_err(e.to_string()))?;
    let (w, h) = (dynamic.width(), dynamic.height());
    if u64::from(w) * u64::from(h) > MAX_PIXELS {
        return Err(ImageIoError::TooLarge {
            path: PathBuf::from(path),
            width: w,
            height: h,
            limit: MAX_PIXELS,
        });
    }
    Ok(grey_from_dynamic(&dynamic))
}

/// Grey conversion of every pixel layout the decoder produces.
fn grey_from_dynamic(img: &DynamicImage) -> LoadedImage {
    let (w, h) = (img.width() as usize, img.height() as usize);
    const INV8: f32 = 1.0 / 255.0;
    const INV16: f32 = 1.0 / 65535.0;
    let luma = |r: f32, g: f32, b: f32| LUMA_R * r + LUMA_G * g + LUMA_B * b;
    let (data, bit_depth, channels): (Vec<f32>, u8, u8) = match img {
        DynamicImage::ImageLuma8(b) => (
            b.as_raw().iter().map(|&v| f32::from(v) * INV8).collect(),
            8,
            1,
        ),
        DynamicImage::ImageLumaA8(b) => (
            b.as_raw()
                .chunks_exact(2)
                .map(|p| f32::from(p[0]) * INV8)
                .collect(),
            8,
            2,
        ),
        DynamicImage::ImageRgb8(b) => (
            b.as_raw()
                .chunks_exact(3)
                .map(|p| luma(f32::from(p[0]), f32::from(p[1]), f32::from(p[2])) * INV8)
                .collect(),
            8,
            3,
        ),
        DynamicImage::ImageRgba8(b) => (
            b.as_raw()
                .chunks_exact(4)
                .map(|p| luma(f32::from(p[0]), f32::from(p[1]), f32::from(p[2])) * INV8)
                .collect(),
            8,
            4,
        ),
        DynamicImage::ImageLuma16(b) => (
            b.as_raw().iter().map(|&v| f32::from(v) * INV16).collect(),
            16,
            1,
        ),
        DynamicImage::ImageLumaA16(b) => (
            b.as_raw()
                .chunks_exact(2)
                .map(|p| f32::from(p[0]) * INV16)
                .collect(),
            16,
            2,
        ),
        DynamicImage::ImageRgb16(b) => (
            b.as_raw()
                .chunks_exact(3)
                .map(|p| luma(f32::from(p[0]), f32::from(p[1]), f32::from(p[2])) * INV16)
                .collect(),
            16,
            3,
        ),
        DynamicImage::ImageRgba16(b) => (
            b.as_raw()
                .chunks_exact(4)
                .map(|p| luma(f32::from(p[0]), f32::from(p[1]), f32::from(p[2])) * INV16)
                .collect(),
            16,
            4,
        ),
        DynamicImage::ImageRgb32F(b) => (
            b.as_raw()
                .chunks_exact(3)
                .map(|p| luma(p[0], p[1], p[2]))
                .collect(),
            32,
            3,
        ),
        DynamicImage::ImageRgba32F(b) => (
            b.as_raw()
                .chunks_exact(4)
                .map(|p| luma(p[0], p[1], p[2]))
                .collect(),
            32,
            4,
        ),
        // A layout added by a later version of the decoder: let it convert (Rec. 709 weights).
        other => (
            other.to_luma32f().into_raw(),
            32,
            other.color().channel_count(),
        ),
    };
    let image = ImageF32::new(w, h, data).unwrap_or_default();
    LoadedImage {
        image,
        bit_depth,
        channels,
    }
}

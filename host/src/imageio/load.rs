//! Decoding PNG, JPEG, PNM, TIFF and BMP files into grey [`ImageF32`]s (the formats of the
//! [module docs](super#formats-read)).

use std::io::{BufReader, Cursor, Read as _, Seek as _, SeekFrom};
use std::path::{Path, PathBuf};

use image::{DynamicImage, ImageDecoder as _};

use super::budget::{MemoryPermit, image_cost, reserve};
use super::{ImageF32, ImageIoError, MAX_PIXELS};
use crate::input_file::{InputFileError, open_regular};

/// BT.601 luma weight of red (OpenCV's `RGB2GRAY`).
const LUMA_R: f32 = 0.299;
/// BT.601 luma weight of green.
const LUMA_G: f32 = 0.587;
/// BT.601 luma weight of blue.
const LUMA_B: f32 = 0.114;

/// Most bytes the decoder may allocate for one image: [`MAX_PIXELS`] of 4 channels of 16 bits
/// (8 bytes per pixel) would be 2 GiB; the decoder refuses more than this.
const MAX_DECODE_BYTES: u64 = MAX_PIXELS * 8;

/// Largest image file read (bytes): 1 GiB. No compressed file of [`MAX_PIXELS`] needs more, nor
/// an uncompressed 8-bit grey one (PGM, TIFF, BMP: 256 MiB of samples); a bigger file is
/// refused before it is read into memory.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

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

/// Reads and decodes an image file (PNG, JPEG, PNM, TIFF or BMP — recognised by content, not by
/// name; 8/16-bit; grey, grey + alpha, RGB, RGBA) into a grey image with full scale 1.0 (see the
/// [module docs](super#formats-read)).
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
    load_grey_reserving(path, 0).map(|(image, _permit)| image)
}

/// [`load_grey`] within the [decode budget](super::budget): reserves the image's estimated
/// peak ([`image_cost`](super::budget::image_cost) of the file, the decoder's buffer, the grey
/// image and `extra_per_pixel` bytes per pixel for the caller's work) before the file is read,
/// and returns the permit with the image, so the caller holds it while it works on the image.
/// Only regular files of at most [`MAX_FILE_BYTES`] are read (devices, FIFOs and directories
/// are refused before they are opened for reading: [`crate::input_file`]).
///
/// # Errors
/// As [`load_grey`].
pub fn load_grey_reserving(
    path: &Path,
    extra_per_pixel: u64,
) -> Result<(LoadedImage, MemoryPermit), ImageIoError> {
    let io = |source| ImageIoError::Io {
        path: path.to_path_buf(),
        source,
    };
    let (file, len) = open_regular(path, MAX_FILE_BYTES).map_err(|e| match e {
        InputFileError::Io { source, .. } => io(source),
        other => ImageIoError::Decode {
            path: path.to_path_buf(),
            message: other.problem(),
        },
    })?;
    // The cost from the header alone (a few bytes read); a header the decoder cannot read is
    // charged the file only, and decoding below reports why.
    let header = image::ImageReader::new(BufReader::new(&file))
        .with_guessed_format()
        .ok()
        .and_then(|r| r.into_decoder().ok())
        .map(|d| {
            let (w, h) = d.dimensions();
            (u64::from(w) * u64::from(h), d.total_bytes())
        });
    let cost = match header {
        // Too large: refused by the decode below without allocating.
        Some((pixels, _)) if pixels > MAX_PIXELS => len,
        Some((pixels, decoded)) => image_cost(len, decoded, pixels, extra_per_pixel),
        None => len,
    };
    let permit = reserve(cost);
    let mut bytes = Vec::new();
    let mut reader = &file;
    reader.seek(SeekFrom::Start(0)).map_err(io)?;
    reader
        .take(MAX_FILE_BYTES.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ImageIoError::Decode {
            path: path.to_path_buf(),
            message: format!("file is larger than the limit of {MAX_FILE_BYTES} bytes"),
        });
    }
    let image = decode_named(&bytes, path)?;
    Ok((image, permit))
}

/// Decodes an in-memory image file (as [`load_grey`]).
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
/// // A 16-bit binary PGM written by hand: 2×1 pixels, big-endian samples 0 and 65535.
/// let pgm = [&b"P5 2 1 65535\n"[..], &[0, 0, 0xFF, 0xFF]].concat();
/// let grey = decode_grey(&pgm).unwrap();
/// assert_eq!((grey.bit_depth, grey.image.get(0, 0), grey.image.get(1, 0)), (16, Some(0.0), Some(1.0)));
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
    let reader = || {
        image::ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| decode_err(e.to_string()))
    };
    let format = reader()?.format();
    match format {
        None => return Err(decode_err("unknown image format".to_owned())),
        Some(image::ImageFormat::Jpeg) if !jpeg_is_complete(bytes) => {
            // The JPEG decoder fills a truncated file with grey and reports no error; a
            // half-grey photo would then pass for a partial board.
            return Err(decode_err(
                "truncated JPEG (no end-of-image marker after the image data)".to_owned(),
            ));
        }
        Some(_) => {}
    }
    // The size in the header, checked before the decoder allocates anything: an absurd header
    // (a 100 000 × 100 000 PNG of a few bytes) is refused here.
    let (w, h) = reader()?
        .into_dimensions()
        .map_err(|e| decode_err(e.to_string()))?;
    if u64::from(w) * u64::from(h) > MAX_PIXELS {
        return Err(ImageIoError::TooLarge {
            path: PathBuf::from(path),
            width: w,
            height: h,
            limit: MAX_PIXELS,
        });
    }
    let mut limited = reader()?;
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(MAX_DECODE_BYTES);
    limited.limits(limits);
    let dynamic = limited.decode().map_err(|e| decode_err(e.to_string()))?;
    Ok(grey_from_dynamic(&dynamic))
}

/// Whether a JPEG holds its end-of-image marker (`FF D9`) after its last start-of-scan marker
/// (`FF DA`). Entropy-coded data never contains `FF D9` (a data byte `FF` is followed by a
/// stuffed `00`), so a file cut anywhere in or before its last scan fails this test; data a
/// camera appends after the marker does not matter.
///
/// ```
/// let jpeg = std::fs::read("../calib-data/photos/opencv-right/right01.jpg").unwrap();
/// assert!(obscura::imageio::decode_grey(&jpeg).is_ok());
/// let cut = obscura::imageio::decode_grey(&jpeg[..jpeg.len() - 100]).unwrap_err();
/// assert!(cut.to_string().contains("truncated JPEG"), "{cut}");
/// ```
fn jpeg_is_complete(bytes: &[u8]) -> bool {
    let last_scan = bytes.windows(2).rposition(|w| w == [0xFF, 0xDA]);
    last_scan.is_some_and(|s| bytes[s..].windows(2).any(|w| w == [0xFF, 0xD9]))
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

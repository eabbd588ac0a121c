//! Grey floating-point images: the in-memory type, loading (PNG, JPEG; 8/16-bit; grey or colour)
//! and writing (PNG, 8 or 16 bits).
//!
//! Every image Obscura works on is an [`ImageF32`]: one grey channel, row-major, `f32` samples.
//! Loaded images are scaled to **full scale = 1.0** (an 8-bit code value `v` becomes `v / 255`, a
//! 16-bit one `v / 65535`), so thresholds do not depend on the bit depth of the file. Colour is
//! reduced to grey with the ITU-R BT.601 luma weights `0.299 R + 0.587 G + 0.114 B` applied to
//! the code values (what OpenCV's `cvtColor(…, COLOR_RGB2GRAY)` computes); an alpha channel is
//! ignored.
//!
//! Pixel convention: sample `(x, y)` is the value at the *centre* of the pixel in column `x`,
//! row `y`; pixel `(0, 0)` is centred on the coordinate `(0.0, 0.0)` (OpenCV's and mrcal's
//! convention).

mod image_f32;
mod load;
mod save;

pub use image_f32::{ImageF32, ImageShapeError};
pub use load::{LoadedImage, decode_grey, load_grey};
pub use save::{PngDepth, encode_png, save_png};

use std::path::PathBuf;

/// Why an image could not be loaded or saved.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ImageIoError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The bytes are not an image the decoder understands (wrong format, truncated, corrupt).
    #[error("{path}: cannot decode image: {message}")]
    Decode {
        /// The file (empty for in-memory data).
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// The image is larger than [`MAX_PIXELS`].
    #[error("{path}: image of {width}x{height} pixels is larger than the limit of {limit} pixels")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// The limit, [`MAX_PIXELS`].
        limit: u64,
    },
    /// The encoder refused the image.
    #[error("{path}: cannot encode image: {message}")]
    Encode {
        /// The file (empty for in-memory data).
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
}

/// The largest image (in pixels) that is loaded: 2²⁸ ≈ 268 Mpx, i.e. 1 GiB as `f32`. Larger
/// images are refused before decoding rather than exhausting memory.
pub const MAX_PIXELS: u64 = 1 << 28;

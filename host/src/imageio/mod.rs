//! Grey floating-point images: the in-memory type, loading (PNG, JPEG, PNM, TIFF, BMP; 8/16-bit;
//! grey or colour) and writing (PNG, 8 or 16 bits).
//!
//! # Formats read
//! The format is recognised from the file's first bytes (its *magic number*), never from its
//! name, so a `.dat` file that holds a PNG is read and a `.png` that holds text is refused:
//!
//! | format | variants | bit depths |
//! |---|---|---|
//! | PNG | grey, grey + alpha, RGB, RGBA, palette | 8, 16 |
//! | JPEG | grey, YCbCr (baseline and progressive) | 8 |
//! | PNM | PBM (`P1`, `P4`), PGM (`P2`, `P5`), PPM (`P3`, `P6`), PAM (`P7`) | 1 (PBM), 8, 16 (`maxval` up to 65535) |
//! | TIFF | grey, RGB, RGBA, CMYK; uncompressed, LZW, Deflate, PackBits, JPEG, CCITT | 8, 16 (32-bit float RGB) |
//! | BMP | grey (palette), RGB, RGBA | 1–8 (palette), 16, 24, 32 |
//!
//! A PNM sample is scaled by its file's `maxval` (a 12-bit PGM with `maxval` 4095 reaches 1.0
//! at 4095); a PBM's black (bit 1) is 0.0 and white 1.0. TIFF and BMP files of other layouts
//! (float grey, YCbCr TIFF, 64-bit samples) are refused with the decoder's message.
//!
//! The two samples in `calib-data/imageio/` (made by its `make_samples.py`), a 16-bit PGM and
//! the same board as a 1-bit PBM:
//! ```
//! use obscura::detect::{BoardSize, Detector};
//! use obscura::imageio::load_grey;
//! let pgm = load_grey("../calib-data/imageio/board-16bit.pgm".as_ref())?;
//! let pbm = load_grey("../calib-data/imageio/board.pbm".as_ref())?;
//! assert_eq!((pgm.bit_depth, pgm.channels, pgm.image.width(), pgm.image.height()), (16, 1, 112, 84));
//! assert!(pbm.image.data().iter().all(|&v| v == 0.0 || v == 1.0));
//! let board = BoardSize::new(4, 3)?;
//! for img in [&pgm.image, &pbm.image] {
//!     assert!(Detector::default().detect(img, board).is_ok_and(|b| b.is_full()));
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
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

pub mod budget;
mod image_f32;
mod load;
mod save;

pub use image_f32::{ImageF32, ImageShapeError};
pub use load::{LoadedImage, MAX_FILE_BYTES, decode_grey, load_grey, load_grey_reserving};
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

/// The largest image (in pixels) that is loaded: 2²⁶ ≈ 67 Mpx (8192 × 8192), 256 MiB as `f32`.
/// Larger images are refused from their header, before decoding, so that one image (decoded
/// buffer, grey plane, search planes) fits the [decode budget](budget::DECODE_BUDGET_BYTES) of
/// about 1 GB even as 16-bit RGBA; the largest calibration sensors in common use (≈ 50 Mpx)
/// are below it.
pub const MAX_PIXELS: u64 = 1 << 26;

//! [`RenderedView`]: a rendered image as code values, and its PNG encoding.

use std::io::Cursor;
use std::path::Path;

use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};

use crate::imageio::{ImageF32, ImageIoError};
use crate::scene::BitDepth;

/// BT.601 luma weights (as [`crate::imageio`] uses to read colour images as grey).
const LUMA: [f32; 3] = [0.299, 0.587, 0.114];

/// One rendered view: code values, interleaved by channel, row-major.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RenderedView {
    /// Width (pixels).
    pub width: usize,
    /// Height (pixels).
    pub height: usize,
    /// Channels per pixel (1 or 3).
    pub channels: usize,
    /// Sample depth.
    pub bit_depth: BitDepth,
    /// `width × height × channels` code values in [0, 2ᵇ − 1].
    pub samples: Vec<u16>,
}

impl RenderedView {
    /// Channel `ch` as a plane of code values.
    #[must_use]
    pub fn channel(&self, ch: usize) -> Vec<u16> {
        self.samples
            .chunks_exact(self.channels.max(1))
            .map(|p| p.get(ch).copied().unwrap_or(0))
            .collect()
    }

    /// The image as grey with full scale 1.0 (BT.601 luma for RGB), as
    /// [`crate::imageio::load_grey`] would read its PNG.
    #[must_use]
    pub fn to_grey(&self) -> ImageF32 {
        let inv = 1.0 / f32::from(self.bit_depth.max_code());
        let data: Vec<f32> = self
            .samples
            .chunks_exact(self.channels.max(1))
            .map(|p| {
                if self.channels == 3 {
                    p.iter()
                        .zip(LUMA)
                        .map(|(&v, w)| f32::from(v) * w)
                        .sum::<f32>()
                        * inv
                } else {
                    f32::from(p.first().copied().unwrap_or(0)) * inv
                }
            })
            .collect();
        ImageF32::new(self.width, self.height, data).unwrap_or_default()
    }

    /// PNG bytes (grey or RGB, 8 or 16 bits; fast deflate).
    ///
    /// # Errors
    /// [`ImageIoError::Encode`] if the encoder refuses the image.
    pub fn encode_png(&self) -> Result<Vec<u8>, ImageIoError> {
        let err = |message: String| ImageIoError::Encode {
            path: Path::new("").to_path_buf(),
            message,
        };
        let (Ok(w), Ok(h)) = (u32::try_from(self.width), u32::try_from(self.height)) else {
            return Err(err("dimension does not fit in 32 bits".to_owned()));
        };
        let mut out = Vec::new();
        let encoder = PngEncoder::new_with_quality(
            Cursor::new(&mut out),
            CompressionType::Fast,
            FilterType::Adaptive,
        );
        let result = match (self.bit_depth, self.channels) {
            (BitDepth::Eight, c) => {
                let buf: Vec<u8> = self.samples.iter().map(|&v| v.min(255) as u8).collect();
                let t = if c == 3 {
                    ExtendedColorType::Rgb8
                } else {
                    ExtendedColorType::L8
                };
                encoder.write_image(&buf, w, h, t)
            }
            (BitDepth::Sixteen, c) => {
                let buf: Vec<u8> = self.samples.iter().flat_map(|v| v.to_ne_bytes()).collect();
                let t = if c == 3 {
                    ExtendedColorType::Rgb16
                } else {
                    ExtendedColorType::L16
                };
                encoder.write_image(&buf, w, h, t)
            }
        };
        result.map_err(|e| err(e.to_string()))?;
        Ok(out)
    }

    /// Writes the PNG to `path`.
    ///
    /// # Errors
    /// As [`RenderedView::encode_png`], and [`ImageIoError::Io`] if the file cannot be written.
    pub fn save_png(&self, path: &Path) -> Result<(), ImageIoError> {
        let bytes = self.encode_png().map_err(|e| match e {
            ImageIoError::Encode { message, .. } => ImageIoError::Encode {
                path: path.to_path_buf(),
                message,
            },
            other => other,
        })?;
        std::fs::write(path, bytes).map_err(|source| ImageIoError::Io {
            path: path.to_path_buf(),
            source,
        })
    }
}

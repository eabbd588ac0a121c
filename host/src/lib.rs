//! `obscura`: the Obscura command-line tool's library — image I/O, checkerboard detection and
//! the `corners.json` format.
//!
//! # Conventions
//! * Pixel (0, 0) is the centre of the top-left pixel (OpenCV and mrcal); x right, y down.
//! * Grey images are [`imageio::ImageF32`] with full scale 1.0.
//! * A W×H board has W inner corners per row and H rows; corners are row-major, corner
//!   (row i, col j) is the board point (j·s, i·s, 0) (mrcal's convention). See
//!   [`detect`] for the ordering rules.
//! * Errors: `thiserror` enums per module; nothing in the library panics on bad input.

pub mod calibrate;
pub mod cli;
pub mod corners_json;
pub mod detect;
pub mod imageio;
pub mod render;
pub mod scene;
pub mod truth_json;

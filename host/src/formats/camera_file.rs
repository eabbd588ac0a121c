//! What the camera-file readers share ([`crate::formats::opencv_yaml`], [`super::cameramodel`]): each
//! returns the same [`CameraFile`] as Obscura's own JSON ([`crate::formats::camera_json`]). Every reader
//! is strict and total: any byte string gives a camera or a [`CameraReadError`] naming the
//! file, the line (where the format has lines) or field, and the problem — never a panic
//! (fuzzed by `host/fuzz`, property-tested in `host/tests/parsers_props.rs`).

use std::fmt;
use std::path::{Path, PathBuf};

use obscura_core::camera::distortion::LensModel;

use crate::formats::camera_json::CameraFile;

/// Largest camera file read (bytes). A mrcal model with its `optimization_inputs` is a few
/// MB; anything beyond this is refused before it is read.
pub const MAX_CAMERA_FILE_BYTES: u64 = 64 << 20;

/// A camera file that cannot be read: `file[:line]: field: problem`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct CameraReadError {
    /// The file.
    pub file: PathBuf,
    /// 1-based line, where the problem has one.
    pub line: Option<usize>,
    /// The field (key), empty for problems of the whole file.
    pub field: String,
    /// What is wrong.
    pub problem: String,
}

impl fmt::Display for CameraReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        super::write_located(f, &self.file, self.line, &self.field, &self.problem)
    }
}

impl CameraReadError {
    pub(crate) fn new(
        file: &Path,
        line: Option<usize>,
        field: &str,
        problem: impl Into<String>,
    ) -> Self {
        Self {
            file: file.to_path_buf(),
            line,
            field: field.to_owned(),
            problem: problem.into(),
        }
    }
}

/// Reads a file as UTF-8 text, refusing files over [`MAX_CAMERA_FILE_BYTES`].
pub(crate) fn read_text(path: &Path) -> Result<String, CameraReadError> {
    crate::input_file::read_text(path, MAX_CAMERA_FILE_BYTES)
        .map_err(|e| CameraReadError::new(path, None, "", e.problem()))
}

/// The checks every reader shares: a supported model with the right number of coefficients,
/// positive finite focal lengths, a finite principal point and skew, an image size ≥ 1.
pub(crate) fn validated(
    file: &Path,
    model: LensModel,
    image_size: [usize; 2],
    pinhole: [f64; 5],
    distortion: Vec<f64>,
    rms_px: Option<f64>,
) -> Result<CameraFile, CameraReadError> {
    let bad = |field: &str, problem: String| Err(CameraReadError::new(file, None, field, problem));
    if crate::calibrate::lens::parse_model(model.name()).is_err() {
        return bad(
            "model",
            format!("lens model {} is not supported by obscura", model.name()),
        );
    }
    if image_size[0] == 0 || image_size[1] == 0 {
        return bad(
            "image size",
            format!("{}x{} must be at least 1x1", image_size[0], image_size[1]),
        );
    }
    for (name, v) in ["fx", "fy", "cx", "cy", "skew"].iter().zip(pinhole) {
        if !v.is_finite() {
            return bad(name, format!("{v} is not a finite number"));
        }
    }
    if !(pinhole[0] > 0.0 && pinhole[1] > 0.0) {
        return bad(
            "fx, fy",
            format!(
                "focal lengths must be positive, got {} and {}",
                pinhole[0], pinhole[1]
            ),
        );
    }
    if distortion.len() != model.n_distortion() {
        return bad(
            "distortion",
            format!(
                "{} coefficients for model {}, which has {}",
                distortion.len(),
                model.name(),
                model.n_distortion()
            ),
        );
    }
    if let Some((i, v)) = distortion.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return bad(
            &format!("distortion[{i}]"),
            format!("{v} is not a finite number"),
        );
    }
    if let Some(r) = rms_px
        && !(r.is_finite() && r >= 0.0)
    {
        return bad("rms", format!("{r} is not a finite non-negative number"));
    }
    Ok(CameraFile {
        model,
        image_size,
        pinhole,
        distortion,
        stddev: None,
        rms_px,
    })
}

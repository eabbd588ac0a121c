//! [`XcheckError`]: what can go wrong in a cross-check, naming the file, tool or camera.

use std::path::PathBuf;

use crate::calibrate::CalibrateError;

/// Why a cross-check failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum XcheckError {
    /// Obscura's calibration failed.
    #[error("obscura calibrate: {0}")]
    Calibrate(#[from] CalibrateError),
    /// A camera the core rejects (non-finite or degenerate parameters).
    #[error("{which}: not a valid camera: {reason}")]
    Camera {
        /// Which camera (`obscura`, `opencv`, `mrcal like-for-like`, …).
        which: String,
        /// The core's error.
        reason: String,
    },
    /// An external tool is missing or failed.
    #[error("{tool}: {message}")]
    Tool {
        /// The tool (`mrcal-calibrate-cameras`, …).
        tool: String,
        /// What happened, with how to install it where that applies.
        message: String,
    },
    /// A file written by a tool could not be understood.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: PathBuf,
        /// The problem.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// An OpenCV call failed.
    #[error("OpenCV {call}: {message}")]
    OpenCv {
        /// The function.
        call: String,
        /// OpenCV's message.
        message: String,
    },
    /// A request that cannot be carried out as asked (a model a reference does not have, …).
    #[error("{0}")]
    Unsupported(String),
    /// A camera file (mrcal's `.cameramodel` output) that cannot be read.
    #[error(transparent)]
    CameraFile(#[from] crate::formats::camera_file::CameraReadError),
}

impl XcheckError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io { path, source }
    }
}

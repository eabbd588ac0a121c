//! The lens models the calibrator fits, through the core's distortion types: a small trait
//! that builds a model from its coefficient array (the core's constructors are inherent
//! functions), and the names of each model's coefficients in OpenCV order.
//!
//! | `--model`  | core type          | coefficients                         |
//! |------------|--------------------|--------------------------------------|
//! | `opencv4`  | `OpenCv4<f64>`     | k1 k2 p1 p2                          |
//! | `opencv5`  | `OpenCv5<f64>`     | k1 k2 p1 p2 k3                       |
//! | `opencv8`  | `OpenCv8<f64>`     | k1 k2 p1 p2 k3 k4 k5 k6              |
//! | `opencv12` | `OpenCv12<f64>`    | k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4  |
//! | `kb4`      | `KannalaBrandt4`   | k1 k2 k3 k4 (`cv::fisheye`)          |

use obscura_core::camera::distortion::{Distortion, KannalaBrandt4, LensModel, OpenCvDistortion};

use super::error::CalibrateError;

/// A distortion model the calibrator can fit: built from its `N` coefficients.
pub trait CalibrationLens<const N: usize>: Distortion<f64, N> + Copy {
    /// The model with coefficients `k` (model order).
    ///
    /// # Errors
    /// As the core constructor (non-finite coefficients, a region that cannot be computed).
    fn from_coefficients(k: [f64; N]) -> obscura_core::Result<Self>;
}

macro_rules! opencv_lens {
    ($($n:literal),*) => {$(
        impl CalibrationLens<$n> for OpenCvDistortion<f64, $n> {
            #[inline]
            fn from_coefficients(k: [f64; $n]) -> obscura_core::Result<Self> {
                Self::try_new(k)
            }
        }
    )*};
}
opencv_lens!(4, 5, 8, 12);

impl CalibrationLens<4> for KannalaBrandt4<f64> {
    #[inline]
    fn from_coefficients(k: [f64; 4]) -> obscura_core::Result<Self> {
        Self::try_new(k)
    }
}

/// OpenCV's coefficient names, in OpenCV order.
const OPENCV_NAMES: [&str; 12] = [
    "k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1", "s2", "s3", "s4",
];
/// `cv::fisheye`'s coefficient names.
const KB_NAMES: [&str; 4] = ["k1", "k2", "k3", "k4"];

/// The models `calibrate` fits.
pub const SUPPORTED_MODELS: [LensModel; 5] = [
    LensModel::OpenCv4,
    LensModel::OpenCv5,
    LensModel::OpenCv8,
    LensModel::OpenCv12,
    LensModel::KannalaBrandt4,
];

/// The names of the model's distortion coefficients, in the model's (OpenCV) order.
///
/// ```
/// use obscura::calibrate::lens::coefficient_names;
/// use obscura_core::camera::distortion::LensModel;
/// assert_eq!(coefficient_names(LensModel::OpenCv5), ["k1", "k2", "p1", "p2", "k3"]);
/// assert_eq!(coefficient_names(LensModel::KannalaBrandt4), ["k1", "k2", "k3", "k4"]);
/// ```
#[must_use]
pub fn coefficient_names(model: LensModel) -> &'static [&'static str] {
    match model {
        LensModel::KannalaBrandt4 => &KB_NAMES,
        m => OPENCV_NAMES
            .get(..m.n_distortion())
            .unwrap_or(&OPENCV_NAMES[..0]),
    }
}

/// Whether the model is an OpenCV radial-tangential model (has p1, p2).
#[must_use]
pub fn is_opencv(model: LensModel) -> bool {
    matches!(
        model,
        LensModel::OpenCv4 | LensModel::OpenCv5 | LensModel::OpenCv8 | LensModel::OpenCv12
    )
}

/// The short name used on the command line: `kb4` for the Kannala-Brandt model, the core's
/// name otherwise.
#[must_use]
pub fn cli_name(model: LensModel) -> &'static str {
    match model {
        LensModel::KannalaBrandt4 => "kb4",
        m => m.name(),
    }
}

/// Parses a model name: `opencv4|opencv5|opencv8|opencv12|kb4`, the core's names
/// (`kannala_brandt4`) and mrcal's (`LENSMODEL_OPENCV5`).
///
/// # Errors
/// [`CalibrateError::InvalidOption`] for an unknown name or a model the calibrator does not fit.
///
/// ```
/// use obscura::calibrate::lens::parse_model;
/// use obscura_core::camera::distortion::LensModel;
/// assert_eq!(parse_model("kb4").unwrap(), LensModel::KannalaBrandt4);
/// assert_eq!(parse_model("LENSMODEL_OPENCV8").unwrap(), LensModel::OpenCv8);
/// assert!(parse_model("pinhole").is_err());
/// ```
pub fn parse_model(name: &str) -> Result<LensModel, CalibrateError> {
    let model = if name == "kb4" {
        Ok(LensModel::KannalaBrandt4)
    } else {
        LensModel::from_name(name)
    };
    match model {
        Ok(m) if SUPPORTED_MODELS.contains(&m) => Ok(m),
        _ => Err(CalibrateError::InvalidOption(format!(
            "unknown lens model {name:?} (expected one of opencv4, opencv5, opencv8, opencv12, \
             kb4)"
        ))),
    }
}

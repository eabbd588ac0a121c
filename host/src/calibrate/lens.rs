//! The lens models the calibrator fits, through the core's distortion types: a small trait
//! that builds a model from its coefficient array (the core's constructors are inherent
//! functions), and the parser of `--model`. Names, aliases and coefficient names come from the
//! core's one table ([`LensModel`]: `opencv4`, `opencv5`, `opencv8`, `opencv12`,
//! `kannala_brandt4`, alias `kb4`); nothing here lists them again.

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

/// The models `calibrate` fits: every model of the core's table
/// ([`LensModel::ALL`](obscura_core::camera::distortion::LensModel::ALL)) that has distortion
/// coefficients (all but the pinhole).
#[must_use]
pub fn is_supported(model: LensModel) -> bool {
    model.n_distortion() > 0
}

/// Parses a model name through the core's table ([`LensModel::from_name`]): the canonical
/// names (`opencv4`, …, `kannala_brandt4`), their aliases (`kb4`) and mrcal's names
/// (`LENSMODEL_OPENCV5`).
///
/// # Errors
/// [`CalibrateError::InvalidOption`] for an unknown name or a model the calibrator does not fit.
///
/// ```
/// use obscura::calibrate::lens::parse_model;
/// use obscura_core::camera::distortion::LensModel;
/// assert_eq!(parse_model("kb4").unwrap(), LensModel::KannalaBrandt4);
/// assert_eq!(parse_model("kannala_brandt4").unwrap(), LensModel::KannalaBrandt4);
/// assert_eq!(parse_model("LENSMODEL_OPENCV8").unwrap(), LensModel::OpenCv8);
/// assert!(parse_model("pinhole").is_err());
/// ```
pub fn parse_model(name: &str) -> Result<LensModel, CalibrateError> {
    match LensModel::from_name(name) {
        Ok(m) if is_supported(m) => Ok(m),
        _ => Err(CalibrateError::InvalidOption(format!(
            "unknown lens model {name:?} (expected one of {})",
            supported_names()
        ))),
    }
}

/// "opencv4, opencv5, …, kannala_brandt4 (or kb4)": the names `parse_model` accepts, for
/// messages and help texts.
#[must_use]
pub fn supported_names() -> String {
    let names: Vec<String> = LensModel::ALL
        .into_iter()
        .filter(|&m| is_supported(m))
        .map(|m| match m.aliases() {
            [] => m.name().to_owned(),
            aliases => format!("{} (or {})", m.name(), aliases.join(", ")),
        })
        .collect();
    names.join(", ")
}

//! [`CalibrateError`]: why a calibration has no answer. Every variant names the problem in
//! terms a user can act on (which views, which parameters, what to change in the data).

use obscura_core::camera::distortion::LensModel;

/// Why `calibrate` could not produce a camera.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrateError {
    /// Too few views with a usable board.
    #[error(
        "too few usable views: found {found}, need at least {needed} (views with a complete, \
         non-degenerate board)"
    )]
    TooFewViews {
        /// Views that could be used.
        found: usize,
        /// Views required.
        needed: usize,
    },
    /// More unknowns than equations: the model cannot be fitted to so few corners.
    #[error(
        "the model has more unknowns than the data supports: {unknowns} parameters \
         ({intrinsics} intrinsics + 6 per view) but only {equations} equations (2 per corner); \
         use more views or corners, or fix parameters"
    )]
    TooManyUnknowns {
        /// Free parameters (intrinsics and poses).
        unknowns: usize,
        /// Free intrinsic parameters.
        intrinsics: usize,
        /// Scalar equations (2 per corner used).
        equations: usize,
    },
    /// The views do not determine the intrinsics (ZHANG-1/2): boards parallel to each other.
    #[error("degenerate views: {detail}")]
    DegenerateViews {
        /// What is degenerate and what to do about it.
        detail: String,
    },
    /// A core intrinsic (focal length, principal point) is not observable from the data.
    #[error("unobservable intrinsics: {detail}")]
    Unobservable {
        /// Which parameters, and why.
        detail: String,
    },
    /// An option does not apply to the model or is out of range.
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// The model is not supported by the calibrator (or by an output format).
    #[error("unsupported lens model {model}: {reason}")]
    UnsupportedModel {
        /// The model.
        model: LensModel,
        /// Why.
        reason: String,
    },
    /// The observations are inconsistent (sizes, non-finite values, out-of-range corners).
    #[error("invalid observations: {0}")]
    InvalidObservations(String),
    /// The starting point from Zhang's method does not project every corner.
    #[error(
        "the initial estimate cannot project corner {corner} of view {view} ({image}): {reason}"
    )]
    InitialProjection {
        /// View index.
        view: usize,
        /// The view's image.
        image: String,
        /// Corner index on the board.
        corner: usize,
        /// The core's reason.
        reason: obscura_core::Error,
    },
    /// A numerical failure that the checks did not anticipate (a result would not be finite).
    #[error("numerical failure: {0}")]
    Numerical(String),
}

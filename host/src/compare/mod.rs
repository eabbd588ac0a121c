//! Comparing two cameras — a calibration against the true camera of a scene (`obscura demo`,
//! the report's model sweep) or against another solver's calibration (`obscura xcheck`) — in
//! one way, so that "recovered vs true camera" means the same numbers everywhere:
//!
//! * parameter by parameter: [`ParameterComparison`] (value, reference, difference, optional σ
//!   and difference/σ), built by [`compare_parameters`];
//! * pixel by pixel over the whole image: [`projection_difference`] on the
//!   [`ComparisonGrid`] (every pixel centre of a 64-column lattice, image corners included),
//!   with the frame alignment an explicit [`Alignment`] (as is, or after the best rotation).

mod grid;
mod parameters;
pub mod pose_fit;
mod projection;

pub use grid::{ComparisonGrid, GRID_COLS};
pub(crate) use parameters::raw_parameters;
pub use parameters::{ModelMismatch, ParameterComparison, compare_parameters};
pub use projection::{
    Alignment, FitRegion, MIN_FIT_PIXELS, ProjectionDifference, ProjectionField,
    projection_difference, projection_field,
};

use obscura_core::{AnyDistortion, Pinhole};

use crate::calibrate::Calibration;
use crate::scene::SceneCamera;

/// The camera a calibration recovered, as a [`SceneCamera`] (its pinhole and distortion).
///
/// # Errors
/// The core's error when the parameters do not make a valid camera (e.g. fx ≤ 0).
pub fn calibrated_camera(cal: &Calibration) -> obscura_core::Result<SceneCamera> {
    let pinhole = Pinhole::try_new(cal.fx(), cal.fy(), cal.cx(), cal.cy(), cal.skew())?;
    let distortion = AnyDistortion::try_new(cal.model, cal.distortion())?;
    Ok(SceneCamera::new(pinhole, distortion))
}

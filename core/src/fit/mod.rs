//! Estimation of 2D transforms from point correspondences, minimal and least squares, in
//! fixed-size arithmetic.
//!
//! Every estimator takes two slices of the same length, `src` and `dst`, and returns the
//! transform T of its class that best maps `src[i]` onto `dst[i]`, with [`Residuals`] measured
//! in the destination frame (‖T(srcᵢ) − dstᵢ‖). Nothing allocates: sums stream over the slices
//! (compensated), least squares streams rows into a Givens QR of fixed size
//! ([`crate::linalg::qr::GivensQr`]), so the same code runs for 4 points on a microcontroller
//! and for 10⁶ on a host.
//!
//! | estimator          | class             | method                                     | min |
//! |--------------------|-------------------|--------------------------------------------|-----|
//! | [`translation2`]   | [`Translation2`]  | mean of dstᵢ − srcᵢ                        | 1   |
//! | [`rigid2`]         | [`Rigid2`]        | 2D Procrustes, θ = atan2(Σ a×b, Σ a·b)     | 2   |
//! | [`similarity2`]    | [`Similarity2`]   | Umeyama in 2D (complex least squares)      | 2   |
//! | [`affine2`]        | [`Affine2`]       | least squares by QR on centred, scaled data | 3   |
//! | [`homography2`]    | [`Homography2`]   | normalised DLT: QR, then Jacobi SVD of R   | 4   |
//!
//! The minimal case of each class goes through the same function (it is then exactly
//! determined, and the residuals are rounding noise); [`similarity2_from_2`],
//! [`affine2_from_3`] and [`homography2_from_4`] are fixed-array entry points for it.
//!
//! ## Errors
//!
//! - [`crate::Error::LengthMismatch`]: `src.len() != dst.len()` (checked first).
//! - [`crate::Error::TooFewPoints`]: fewer correspondences than the class's minimum.
//! - [`crate::Error::NotFinite`]: a coordinate is NaN or ±∞, or the result overflows.
//! - [`crate::Error::Degenerate`]: the points do not determine a transform of the class —
//!   coincident point sets (rigid, similarity; either side), collinear sets (affine; a
//!   collinear `dst` makes the best affine map singular), collinear or repeated points for the
//!   homography. The thresholds are in [`thresholds`], each with its reason and its precision
//!   scaling.
//!
//! ## Precision
//!
//! Coordinates are centred on their centroids and scaled by their spread before any product is
//! formed, so sets far from the origin (a 60 px patch at pixel (3900, 2950)) lose nothing beyond
//! the quantisation of the inputs themselves (ulp(3900) = 2.4e-4 px in f32, hard-cases F32-4).
//!
//! ```
//! use obscura_core::fit::similarity2;
//! use obscura_core::linalg::Point2;
//! let src = [Point2::new(0.0_f64, 0.0), Point2::new(1.0, 0.0), Point2::new(0.0, 1.0)];
//! let dst = [Point2::new(1.0, 1.0), Point2::new(1.0, 3.0), Point2::new(-1.0, 1.0)];
//! let fit = similarity2(&src, &dst).unwrap();
//! assert!((fit.transform.scale() - 2.0).abs() < 1e-15);
//! assert!((fit.transform.rotation().angle() - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
//! assert!(fit.residuals.max < 1e-15);
//! ```

mod affine;
mod dlt;
mod points;
mod procrustes;
mod residuals;
pub mod thresholds;
mod translation;

pub use affine::{affine2, affine2_from_3};
pub use dlt::{homography2, homography2_from_4};
pub use procrustes::{rigid2, similarity2, similarity2_from_2};
pub use residuals::{Residuals, residuals};
pub use translation::translation2;

use crate::math::Real;
#[allow(unused_imports)] // for the docs
use crate::transform2::{Affine2, Homography2, Rigid2, Similarity2, Translation2};

/// A fitted transform with its residuals in the destination frame.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Fit2<S: Real, T> {
    /// The estimate, mapping `src` onto `dst`.
    pub transform: T,
    /// ‖T(srcᵢ) − dstᵢ‖ over all correspondences.
    pub residuals: Residuals<S>,
}

/// A homography from the normalised DLT, with its residuals and the conditioning of the
/// normalised linear system A·h = 0 (σ₁ ≥ … ≥ σ₉ the singular values of A).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct HomographyFit<S: Real> {
    /// The estimate, mapping `src` onto `dst`.
    pub transform: Homography2<S>,
    /// ‖H(srcᵢ) − dstᵢ‖ over all correspondences.
    pub residuals: Residuals<S>,
    /// σ₈/σ₁: how well the null vector is determined (1/cond of the 8-dimensional problem;
    /// hard-cases HOMOG-1 asks σ₁/σ₈ ≤ 100 for a well-spread board). Below
    /// [`thresholds::DLT_MIN_INVERSE_CONDITION`] the fit is rejected as degenerate.
    pub inverse_condition: S,
    /// σ₉/σ₁: how far the data are from an exact homography (rounding level for noise-free
    /// data, ≈ noise/spread otherwise).
    pub residual_ratio: S,
}

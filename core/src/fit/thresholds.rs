//! The degeneracy thresholds of the estimators, with their reasons.
//!
//! Each is a dimensionless ratio stated for f64 (from hard-cases HOMOG-2 where it gives one)
//! and raised to the precision floor [`crate::linalg::RCOND_FACTOR`]·ε where that is larger:
//! a ratio below ≈ 1e3·ε is rounding noise of the computation that produced it, whatever the
//! configuration, so it cannot certify a non-degenerate set (f32: 1.2e-4; f64: 2.2e-13).

use crate::linalg::RCOND_FACTOR;
use crate::math::{Real, c};

/// A point set whose largest deviation from its centroid is at most
/// `COINCIDENT_FACTOR·ε·max|coordinate|` is coincident: centring alone perturbs every
/// coordinate by ≈ ε·max|coordinate|, so such a spread has fewer than ≈ 3 correct digits and
/// no rotation or scale can be read from it.
pub const COINCIDENT_FACTOR: f64 = RCOND_FACTOR;

/// Minimal homography (4 correspondences): three of the four points with
/// |det[pᵢ pⱼ pₖ]| ≤ `MINIMAL_COLLINEAR·scale²` are collinear (hard-cases HOMOG-2), where
/// det[pᵢ pⱼ pₖ] = (pⱼ − pᵢ) × (pₖ − pᵢ) is twice the triangle's area and scale is the mean
/// distance of the four points from their centroid. Tested in Hartley-normalised coordinates
/// (scale = √2), on both point sets.
pub const MINIMAL_COLLINEAR: f64 = 1e-9;

/// Least-squares DLT: σ₈/σ₁ of the normalised system at or below this means a 2-D null space
/// (hard-cases HOMOG-2 measured 3e-13 for a near-collinear set and 8e-18 for a collinear one,
/// against ≈ 0.3 for a well-spread board), so the homography is arbitrary.
pub const DLT_MIN_INVERSE_CONDITION: f64 = 1e-10;

/// The normalised homography (between the Hartley-normalised point sets) with
/// |det(Hₙ/max|hᵢⱼ|)| at or below this is singular (hard-cases HOMOG-2 measured 1.3e-18 for
/// the near-collinear set). Tested on Hₙ, where a regular map has a determinant of order 1,
/// not on the de-normalised H, whose determinant depends on the units of both planes (the
/// HOMOG-1 board in mm imaged at pixel 3900 has det(H/max|hᵢⱼ|) ≈ 1e-12 and is regular).
pub const DLT_MIN_NORMALIZED_DET: f64 = 1e-12;

/// `bound` raised to the precision floor RCOND_FACTOR·ε of `S`.
///
/// ```
/// use obscura_core::fit::thresholds::{precision_floor, DLT_MIN_INVERSE_CONDITION};
/// assert_eq!(precision_floor::<f64>(DLT_MIN_INVERSE_CONDITION), 1e-10);
/// assert!((precision_floor::<f32>(DLT_MIN_INVERSE_CONDITION) - 1.1920929e-4).abs() < 1e-10);
/// ```
#[inline]
#[must_use]
pub fn precision_floor<S: Real>(bound: f64) -> S {
    c::<S>(bound).max(c::<S>(RCOND_FACTOR) * S::EPSILON)
}

//! The crate's error type: one small `Copy` enum, no allocation.

use core::fmt;

/// Why an operation of `obscura-core` has no answer for its input.
///
/// Every fallible function documents which variants it returns. The enum is
/// `#[non_exhaustive]`: match with a wildcard arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Error {
    /// An input that must be finite is NaN or ±∞, or the result would overflow.
    NotFinite,
    /// A point at infinity (w = 0) has no inhomogeneous coordinates, or a line or plane at
    /// infinity has no normalised form.
    AtInfinity,
    /// A direction or normal of zero length (e.g. a homogeneous vector that is all zeros).
    ZeroVector,
    /// The inputs coincide or are otherwise degenerate: two equal points have no joining line,
    /// two coincident lines have no single meet, collinear points span no plane.
    Degenerate,
    /// The matrix is singular (decided scale-invariantly).
    Singular,
    /// The problem is too ill-conditioned for the precision of the scalar type.
    IllConditioned,
    /// The matrix is not a rotation: a reflection (det < 0), or not orthonormal within the
    /// stated tolerance.
    NotARotation,
    /// The transform is not of the narrower kind requested, within the given tolerance.
    NotRepresentable,
    /// Fewer inputs than the operation needs (e.g. three correspondences for a homography).
    TooFewPoints,
    /// The input slices disagree in length.
    LengthMismatch,
    /// A parameter is out of its documented range (a non-positive focal length, a field of
    /// view ≥ π, a scale of zero).
    InvalidParameter,
    /// The point is behind the camera or on its plane (Z ≤ 0) for a model that cannot see it.
    BehindCamera,
    /// The point is outside the region where the lens model is valid (beyond the radius where
    /// the distortion folds, at a pole of a rational model, beyond the fisheye's maximum angle).
    OutsideValidRegion,
    /// An iteration stopped at its cap without meeting its tolerance.
    NotConverged,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::NotFinite => "input or result is not finite",
            Self::AtInfinity => "element at infinity has no finite representation",
            Self::ZeroVector => "zero-length vector where a direction is required",
            Self::Degenerate => "degenerate configuration (coincident, collinear or repeated)",
            Self::Singular => "matrix is singular",
            Self::IllConditioned => "problem too ill-conditioned for the precision",
            Self::NotARotation => "matrix is not a rotation",
            Self::NotRepresentable => "transform is not of the requested kind",
            Self::TooFewPoints => "too few points for the operation",
            Self::LengthMismatch => "input slices differ in length",
            Self::InvalidParameter => "parameter out of its valid range",
            Self::BehindCamera => "point is behind the camera",
            Self::OutsideValidRegion => "point is outside the valid region of the lens model",
            Self::NotConverged => "iteration did not converge",
        })
    }
}

impl core::error::Error for Error {}

/// Result with the crate's [`Error`].
pub type Result<T> = core::result::Result<T, Error>;

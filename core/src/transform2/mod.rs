//! The 2D transform hierarchy: [`Translation2`], [`Rigid2`], [`Similarity2`], [`Affine2`],
//! [`Homography2`].
//!
//! Every class implements [`Transform2`]. `a * b` composes (apply `b` first) and yields the more
//! general class of the two (`Rigid2 * Similarity2 → Similarity2`,
//! `Affine2 * Homography2 → Homography2`); `From` widens losslessly; `try_narrow` narrows with
//! a tolerance.

mod affine2;
mod homography2;
mod rigid2;
mod similarity2;
mod translation2;

pub use affine2::Affine2;
pub use homography2::Homography2;
pub use rigid2::Rigid2;
pub use similarity2::Similarity2;
pub use translation2::Translation2;

use crate::error::Result;
use crate::homog::{Homog2, Line2};
use crate::linalg::{Matrix3, Point2};
use crate::math::Real;
use crate::transform_class::{Invariants, TransformClass};

/// The contract shared by every 2D transform class.
pub trait Transform2<S: Real>: Copy + core::fmt::Debug + Sized {
    /// The class of the hierarchy this type represents.
    const CLASS: TransformClass;
    /// Degrees of freedom (2, 3, 4, 6, 8).
    const DOF: usize = Self::CLASS.dof_2d();
    /// What every instance preserves.
    const PRESERVES: Invariants = Self::CLASS.invariants();

    /// The identity transform.
    fn identity() -> Self;
    /// The 3×3 matrix acting on homogeneous column vectors (for a homography, normalised to
    /// unit Frobenius norm; the others have last row (0, 0, 1)).
    fn matrix(&self) -> Matrix3<S>;
    /// `self ∘ rhs`: apply `rhs` first.
    #[must_use]
    fn compose(&self, rhs: &Self) -> Self;
    /// The inverse transform.
    ///
    /// # Errors
    /// [`crate::Error::Singular`] or [`crate::Error::IllConditioned`] for a transform that has
    /// no (accurate) inverse; never for translations and rigid transforms.
    fn try_inverse(&self) -> Result<Self>;
    /// Maps a homogeneous point (always defined; may produce a point at infinity).
    fn apply_homog(&self, p: &Homog2<S>) -> Homog2<S>;
    /// Maps a Euclidean point.
    ///
    /// # Errors
    /// [`crate::Error::AtInfinity`] when a homography sends the point to infinity.
    fn try_apply_point(&self, p: &Point2<S>) -> Result<Point2<S>>;
    /// Maps a line by H⁻ᵀ (computed from the cofactor matrix, without a division).
    fn apply_line(&self, l: &Line2<S>) -> Line2<S>;
}

//! The 3D transform hierarchy: [`Translation3`], [`Rigid3`], [`Similarity3`], [`Affine3`],
//! [`Projective3`].
//!
//! Every class implements [`Transform3`]. `a * b` composes (apply `b` first) and yields the more
//! general class of the two (`Rigid3 * Similarity3 → Similarity3`,
//! `Affine3 * Projective3 → Projective3`); `From` widens losslessly; `try_narrow` narrows with
//! a tolerance.

mod affine3;
mod projective3;
mod rigid3;
mod similarity3;
mod translation3;

pub use affine3::Affine3;
pub use projective3::Projective3;
pub use rigid3::Rigid3;
pub use similarity3::Similarity3;
pub use translation3::Translation3;

use crate::error::Result;
use crate::homog::{Homog3, Plane3};
use crate::linalg::{Matrix4, Point3};
use crate::math::Real;
use crate::transform_class::{Invariants, TransformClass};

/// The contract shared by every 3D transform class.
pub trait Transform3<S: Real>: Copy + core::fmt::Debug + Sized {
    /// The class of the hierarchy this type represents.
    const CLASS: TransformClass;
    /// Degrees of freedom (3, 6, 7, 12, 15).
    const DOF: usize = Self::CLASS.dof_3d();
    /// What every instance preserves.
    const PRESERVES: Invariants = Self::CLASS.invariants();

    /// The identity transform.
    fn identity() -> Self;
    /// The 4×4 matrix acting on homogeneous column vectors (for a projective transform, normalised to
    /// unit Frobenius norm; the others have last row (0, 0, 0, 1)).
    fn matrix(&self) -> Matrix4<S>;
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
    fn apply_homog(&self, p: &Homog3<S>) -> Homog3<S>;
    /// Maps a Euclidean point.
    ///
    /// # Errors
    /// [`crate::Error::AtInfinity`] when a projective transform sends the point to infinity.
    fn try_apply_point(&self, p: &Point3<S>) -> Result<Point3<S>>;
    /// Maps a plane by H⁻ᵀ (computed from the cofactor matrix, without a division).
    fn apply_plane(&self, p: &Plane3<S>) -> Plane3<S>;
}

//! The 3D transform hierarchy: [`Translation3`], [`Rigid3`], [`Similarity3`], [`Affine3`],
//! [`Projective3`].
//!
//! Every class implements [`Transform3`]. `a * b` composes (apply `b` first) and yields the more
//! general class of the two (`Rigid3 * Similarity3 → Similarity3`,
//! `Affine3 * Projective3 → Projective3`); `From` widens losslessly; `try_narrow` narrows with
//! a tolerance.
//!
//! | file              | contents                                                       |
//! |-------------------|----------------------------------------------------------------|
//! | `translation3.rs` … `projective3.rs` | one class each: constructors, inherent infallible operations, the [`Transform3`] impl |
//! | `ops.rs`          | `Mul` for all 25 ordered pairs (and on points)                  |
//! | `widen.rs`        | the 10 lossless `From` widenings                               |
//! | `narrow.rs`       | [`TryNarrow`] (the trait shared with 2D): checked narrowing     |
//!
//! ```
//! use obscura_core::{Rigid3, Rotation3, Similarity3, Translation3, Transform3};
//! use obscura_core::linalg::{Point3, Vector3};
//! let world_from_body = Rigid3::new(Rotation3::exp(&Vector3::new(0.0, 0.0, 0.5)), Vector3::new(1.0, 0.0, 0.0));
//! let body_from_model = Similarity3::try_new(2.0, Rotation3::identity(), Vector3::zeros())?;
//! let world_from_model: Similarity3<f64> = world_from_body * body_from_model;
//! let p = Point3::new(1.0, 0.0, 0.0);
//! let direct = world_from_body.transform_point(&body_from_model.transform_point(&p));
//! assert!((world_from_model.transform_point(&p) - direct).amax() < 1e-15);
//! # Ok::<(), obscura_core::Error>(())
//! ```

mod affine3;
mod common;
#[cfg(feature = "defmt")]
mod defmt_impls;
mod narrow;
mod ops;
mod projective3;
mod rigid3;
mod similarity3;
mod translation3;
mod widen;

pub use crate::transform2::TryNarrow;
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
///
/// Coordinates are assumed well inside the range of the scalar type (|x| ≲ MAX/8): products
/// and sums of huge values overflow as IEEE arithmetic does.
///
/// ```
/// use obscura_core::{Affine3, Homog3, Plane3, Transform3};
/// use obscura_core::linalg::{Matrix3, Point3, Vector3};
/// let a = Affine3::try_new(Matrix3::new(2.0f64, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0), Vector3::new(0.0, 1.0, 0.0))?;
/// // Inverse round trip.
/// let p = Point3::new(0.5, -1.0, 2.0);
/// let back = a.try_inverse()?.try_apply_point(&a.try_apply_point(&p)?)?;
/// assert!((back - p).amax() < 1e-15);
/// // The plane z = 2 (0, 0, 1, −2) contains p; its image contains the image of p.
/// let plane = a.apply_plane(&Plane3::new(0.0, 0.0, 1.0, -2.0));
/// let image = a.apply_homog(&Homog3::from_point(&p));
/// assert!(plane.coords.dot(&image.coords).abs() < 1e-15);
/// assert_eq!(<Affine3<f64> as Transform3<f64>>::DOF, 12);
/// # Ok::<(), obscura_core::Error>(())
/// ```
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
    /// no (accurate) inverse; never for translations. Rigid transforms report
    /// [`crate::Error::NotFinite`] when the inverse translation overflows; similarities report
    /// [`crate::Error::InvalidParameter`] or [`crate::Error::NotFinite`] when the inverse scale
    /// or translation is out of range.
    fn try_inverse(&self) -> Result<Self>;
    /// Maps a homogeneous point (always defined; may produce a point at infinity).
    fn apply_homog(&self, p: &Homog3<S>) -> Homog3<S>;
    /// Maps a Euclidean point.
    ///
    /// # Errors
    /// [`crate::Error::AtInfinity`] when a projective transform sends the point to infinity;
    /// [`crate::Error::NotFinite`] for a non-finite input or result.
    fn try_apply_point(&self, p: &Point3<S>) -> Result<Point3<S>>;
    /// Maps a plane by H⁻ᵀ (computed from the cofactor matrix, without a division).
    ///
    /// The result is a *positive* multiple of H⁻ᵀπ, so besides incidence (π·x̃ = 0 ⇔
    /// π'·Hx̃ = 0) the side of the plane is kept: π'·(Hx̃) = λ·(π·x̃) with λ > 0.
    fn apply_plane(&self, p: &Plane3<S>) -> Plane3<S>;

    /// The class of this value's type, [`Transform3::CLASS`].
    #[inline]
    fn class(&self) -> TransformClass {
        Self::CLASS
    }
}

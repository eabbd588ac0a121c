//! The 2D transform hierarchy: [`Translation2`], [`Rigid2`], [`Similarity2`], [`Affine2`],
//! [`Homography2`].
//!
//! Every class implements [`Transform2`]. `a * b` composes (apply `b` first) and yields the more
//! general class of the two (`Rigid2 * Similarity2 → Similarity2`,
//! `Affine2 * Homography2 → Homography2`); `From` widens losslessly; `try_narrow` narrows with
//! a tolerance.
//!
//! | class            | map                    | DOF | checked constructor                  |
//! |------------------|------------------------|-----|--------------------------------------|
//! | [`Translation2`] | x ↦ x + t              | 2   | (public field)                       |
//! | [`Rigid2`]       | x ↦ Rx + t             | 3   | (public fields)                      |
//! | [`Similarity2`]  | x ↦ sRx + t, s > 0     | 4   | [`Similarity2::try_new`]             |
//! | [`Affine2`]      | x ↦ Ax + t, A regular  | 6   | [`Affine2::try_new`]                 |
//! | [`Homography2`]  | x̃ ↦ Hx̃, H regular      | 8   | [`Homography2::try_from_matrix`]     |
//!
//! Files by concern: one per class (type, constructors, the [`Transform2`] implementation),
//! [`widen`] (lossless `From` conversions), [`narrow`] ([`TryNarrow`]), [`ops`] (the 25 `Mul`
//! implementations).
//!
//! ## Validity and composition
//!
//! The checked constructors establish each class's invariants (finite entries; s and 1/s finite;
//! a well-conditioned linear part; a non-singular homography). The infallible
//! [`Transform2::compose`] and `Mul` multiply in floating point and do not re-check: a product
//! of near-singular factors can be numerically singular, and a product of huge scales can
//! overflow. [`Transform2::try_compose`] re-validates the product exactly as the checked
//! constructor would, and [`Transform2::try_inverse`] always re-checks what it needs.

mod affine2;
mod homography2;
pub mod narrow;
pub mod ops;
mod rigid2;
mod similarity2;
mod translation2;
pub mod widen;

pub use affine2::Affine2;
pub use homography2::Homography2;
pub use narrow::TryNarrow;
pub use rigid2::Rigid2;
pub use similarity2::Similarity2;
pub use translation2::Translation2;

use crate::error::{Error, Result};
use crate::homog::{Homog2, Line2};
use crate::linalg::{Matrix3, Point2, all_finite};
use crate::math::Real;
use crate::transform_class::{Invariants, TransformClass};

/// The contract shared by every 2D transform class.
///
/// Generic code works with any class:
///
/// ```
/// use obscura_core::{Homography2, Rigid2, Rotation2, Transform2};
/// use obscura_core::linalg::{Point2, Vector2};
/// fn round_trip<T: Transform2<f64>>(t: &T, p: Point2<f64>) -> f64 {
///     let q = t.try_apply_point(&p).unwrap();
///     (t.try_inverse().unwrap().try_apply_point(&q).unwrap() - p).norm()
/// }
/// let r = Rigid2::new(Rotation2::from_angle(0.3), Vector2::new(1.0, 2.0));
/// assert!(round_trip(&r, Point2::new(4.0, 5.0)) < 1e-14);
/// assert!(round_trip(&Homography2::from(r), Point2::new(4.0, 5.0)) < 1e-14);
/// assert_eq!(<Homography2<f64> as Transform2<f64>>::DOF, 8);
/// ```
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
    /// no (accurate) inverse; never for translations. Rigid transforms and similarities report
    /// [`crate::Error::NotFinite`] when the inverse translation (or scale) overflows.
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

    /// `self ∘ rhs`, validated as the class's checked constructor validates its input.
    ///
    /// The default checks that every entry of the product's matrix is finite; classes with
    /// stronger invariants (a positive scale with a finite reciprocal, a well-conditioned
    /// linear part, a non-singular homography) check those too.
    ///
    /// # Errors
    /// [`crate::Error::NotFinite`] if the product overflows; the errors of the class's checked
    /// constructor otherwise.
    fn try_compose(&self, rhs: &Self) -> Result<Self> {
        let product = self.compose(rhs);
        if all_finite(&product.matrix()) {
            Ok(product)
        } else {
            Err(Error::NotFinite)
        }
    }
}

/// The cofactor matrix cof(M) = adj(M)ᵀ = det(M)·M⁻ᵀ: maps lines like M⁻ᵀ, up to scale,
/// without a division (defined for singular M too).
#[inline]
#[must_use]
pub(crate) fn cofactor3<S: Real>(m: &Matrix3<S>) -> Matrix3<S> {
    crate::linalg::adjugate3(m).transpose()
}

/// (x/w, y/w) of the image x̃' = H·x̃ of a homogeneous point, w = h₃·x̃, or why it has none.
///
/// `w_scale` = ‖h₃‖₁·‖x̃‖∞ is the scale at which w is known. The operands carry rounding errors
/// of their own, of the order of ε times the largest entry (a fitted matrix is a null vector
/// known to ≈ ε‖H‖, not each entry to ε of itself; a point is a rounded input), so w is only
/// known to about ε·`w_scale` however accurately the dot product is formed. A |w| at most
/// 64ε·`w_scale` (`homog::kernels::AT_INFINITY_FACTOR`, where the factor is measured) is
/// rounding noise, and the point is reported at infinity rather than as coordinates of ~1/ε that
/// carry no information: e.g. a homography fitted to data whose exact h₃₃ is 0 has h₃₃ ≈ 1e-16
/// and gives w ≈ 1e-16 on its vanishing line (hard-cases HOMOG-3). The cost: a point within
/// 64ε·‖x̃‖∞ of the vanishing line (for the unit-norm matrix) is reported at infinity even when
/// the operands are exact.
///
/// # Errors
/// [`Error::NotFinite`] for a non-finite coordinate or an overflowing quotient,
/// [`Error::AtInfinity`] for w = 0 or w at the rounding level of its operands.
#[inline]
pub(crate) fn dehomogenize<S: Real>(x: S, y: S, w: S, w_scale: S) -> Result<Point2<S>> {
    if !x.is_finite() || !y.is_finite() || !w.is_finite() || w_scale.is_nan() {
        return Err(Error::NotFinite);
    }
    if crate::homog::kernels::at_infinity_after_rounding(w, w_scale) {
        return Err(Error::AtInfinity);
    }
    let p = Point2::new(x / w, y / w);
    if p.x.is_finite() && p.y.is_finite() {
        Ok(p)
    } else {
        Err(Error::NotFinite)
    }
}

/// A finite Euclidean point, or [`Error::NotFinite`] (an overflowing affine map).
#[inline]
pub(crate) fn finite_point<S: Real>(p: Point2<S>) -> Result<Point2<S>> {
    if p.x.is_finite() && p.y.is_finite() {
        Ok(p)
    } else {
        Err(Error::NotFinite)
    }
}

/// The homogeneous matrix [[A, t], [0, 0, 1]] of an affine map.
#[inline]
#[must_use]
pub(crate) fn affine_matrix<S: Real>(
    a: &crate::linalg::Matrix2<S>,
    t: &crate::linalg::Vector2<S>,
) -> Matrix3<S> {
    Matrix3::new(
        a[(0, 0)],
        a[(0, 1)],
        t.x,
        a[(1, 0)],
        a[(1, 1)],
        t.y,
        S::ZERO,
        S::ZERO,
        S::ONE,
    )
}

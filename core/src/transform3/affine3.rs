//! [`Affine3`]: x ↦ Ax + t with A invertible.

use crate::error::{Error, Result};
use crate::homog::{Homog3, Plane3};
use crate::linalg::{
    Matrix3, Matrix4, Point3, Vector3, adjugate3, all_finite, det3, max_abs, try_inverse_with_rcond,
};
use crate::math::Real;
use crate::transform_class::TransformClass;
use crate::transform3::Transform3;
use crate::transform3::common::{affine_homog, affine_matrix, finite_point};

/// An affine map of 3-space, x ↦ Ax + t with A invertible (12 DOF).
///
/// [`Affine3::try_new`] accepts A only if its reciprocal condition number is at least
/// [`crate::linalg::RCOND_FACTOR`]·ε (its inverse then carries ≥ 3 correct digits). A
/// composition of two such maps can be worse conditioned; [`Transform3::try_inverse`] checks
/// again and reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine3<S: Real> {
    linear: Matrix3<S>,
    translation: Vector3<S>,
}

impl<S: Real> Default for Affine3<S> {
    /// The identity.
    fn default() -> Self {
        Self::identity()
    }
}

impl<S: Real> Affine3<S> {
    /// x ↦ A·x + t.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite entry; [`Error::Singular`] if A is singular
    /// (scale-invariant test); [`Error::IllConditioned`] if rcond₁(A) < 1e3·ε (hard-cases
    /// XFORM-2).
    ///
    /// ```
    /// use obscura_core::{Affine3, Error};
    /// use obscura_core::linalg::{Matrix3, Vector3};
    /// let a = Affine3::try_new(Matrix3::new(2.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 3.0), Vector3::zeros())?;
    /// assert_eq!(a.linear()[(0, 1)], 1.0);
    /// let singular = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0);
    /// assert_eq!(Affine3::try_new(singular, Vector3::zeros()), Err(Error::Singular));
    /// let eps = 2f64.powi(-50);
    /// let ill = Matrix3::new(1.0, 1.0, 0.0, 1.0, 1.0 + eps, 0.0, 0.0, 0.0, 1.0);
    /// assert_eq!(Affine3::try_new(ill, Vector3::zeros()), Err(Error::IllConditioned));
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn try_new(linear: Matrix3<S>, translation: Vector3<S>) -> Result<Self> {
        if !all_finite(&linear) || !all_finite(&translation) {
            return Err(Error::NotFinite);
        }
        try_inverse_with_rcond(&linear)?;
        Ok(Self::new_unchecked(linear, translation))
    }

    /// Precondition: A invertible and everything finite (used where it is known to be).
    #[inline]
    pub(crate) const fn new_unchecked(linear: Matrix3<S>, translation: Vector3<S>) -> Self {
        Self {
            linear,
            translation,
        }
    }

    /// The identity.
    ///
    /// ```
    /// use obscura_core::Affine3;
    /// use obscura_core::linalg::Matrix3;
    /// assert_eq!(*Affine3::<f64>::identity().linear(), Matrix3::identity());
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self::new_unchecked(Matrix3::identity(), Vector3::zeros())
    }

    /// The linear part A.
    #[inline]
    #[must_use]
    pub const fn linear(&self) -> &Matrix3<S> {
        &self.linear
    }

    /// The translation t.
    #[inline]
    #[must_use]
    pub const fn translation(&self) -> &Vector3<S> {
        &self.translation
    }

    /// `self ∘ rhs`: (A₁A₂, A₁t₂ + t₁).
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self::new_unchecked(
            self.linear * rhs.linear,
            self.linear * rhs.translation + self.translation,
        )
    }

    /// A·p + t.
    #[inline]
    #[must_use]
    pub fn transform_point(&self, p: &Point3<S>) -> Point3<S> {
        Point3::from(self.linear * p.coords + self.translation)
    }

    /// A·v.
    #[inline]
    #[must_use]
    pub fn transform_vector(&self, v: &Vector3<S>) -> Vector3<S> {
        self.linear * v
    }

    /// The inverse together with rcond₁(A), the reciprocal 1-norm condition number of the
    /// linear part (1 for a rotation; small values mean the inverse amplifies errors by
    /// ≈ 1/rcond).
    ///
    /// # Errors
    /// As [`Transform3::try_inverse`].
    ///
    /// ```
    /// use obscura_core::Affine3;
    /// use obscura_core::linalg::{Matrix3, Vector3};
    /// let a = Affine3::try_new(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 4.0)), Vector3::zeros())?;
    /// let (_, rcond) = a.try_inverse_with_rcond()?;
    /// assert_eq!(rcond, 0.25);
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn try_inverse_with_rcond(&self) -> Result<(Self, S)> {
        let (inv, rcond) = try_inverse_with_rcond(&self.linear)?;
        let t = -(inv * self.translation);
        if !all_finite(&t) {
            return Err(Error::NotFinite);
        }
        Ok((Self::new_unchecked(inv, t), rcond))
    }
}

impl<S: Real> Transform3<S> for Affine3<S> {
    const CLASS: TransformClass = TransformClass::Affine;

    #[inline]
    fn identity() -> Self {
        Self::identity()
    }

    #[inline]
    fn matrix(&self) -> Matrix4<S> {
        affine_matrix(&self.linear, &self.translation)
    }

    #[inline]
    fn compose(&self, rhs: &Self) -> Self {
        Self::compose(self, rhs)
    }

    /// (A⁻¹, −A⁻¹t), with A⁻¹ from the adjugate of a max-abs-scaled copy.
    ///
    /// # Errors
    /// [`Error::Singular`], [`Error::IllConditioned`] (rcond₁(A) < 1e3·ε) or
    /// [`Error::NotFinite`] (overflow), from [`crate::linalg::try_inverse_with_rcond`].
    fn try_inverse(&self) -> Result<Self> {
        self.try_inverse_with_rcond().map(|(inv, _)| inv)
    }

    #[inline]
    fn apply_homog(&self, p: &Homog3<S>) -> Homog3<S> {
        affine_homog(&self.linear, &self.translation, p)
    }

    /// Ap + t; [`Error::NotFinite`] on overflow or non-finite input.
    #[inline]
    fn try_apply_point(&self, p: &Point3<S>) -> Result<Point3<S>> {
        finite_point(self.transform_point(p))
    }

    /// A positive multiple of H⁻ᵀπ without a division by det A: with a = max|Aᵢⱼ|, Ã = A/a and
    /// σ = sign det Ã, (n, d) ↦ (n', a·|det Ã|·d − t·n') with n' = σ·adj(Ã)ᵀn. Then
    /// π'·(Hx̃) = a·|det Ã|·(π·x̃): incidence and orientation are kept, and the scaling keeps the
    /// cofactors of tiny or huge A representable.
    fn apply_plane(&self, p: &Plane3<S>) -> Plane3<S> {
        let c = &p.coords;
        let a = max_abs(&self.linear);
        let scaled = if a > S::ZERO && a.is_finite() {
            self.linear.map(|x| x / a)
        } else {
            self.linear
        };
        let det = det3(&scaled);
        let sigma = if det < S::ZERO { -S::ONE } else { S::ONE };
        let n = adjugate3(&scaled).tr_mul(&Vector3::new(c.x, c.y, c.z)) * sigma;
        Plane3::new(
            n.x,
            n.y,
            n.z,
            a * det.abs() * c.w - self.translation.dot(&n),
        )
    }
}

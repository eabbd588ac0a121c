//! [`Similarity3`]: x ↦ sRx + t with s > 0.

use crate::error::{Error, Result};
use crate::homog::{Homog3, Plane3};
use crate::linalg::{Matrix3, Matrix4, Point3, Vector3, all_finite};
use crate::math::Real;
use crate::rotation::Rotation3;
use crate::transform_class::TransformClass;
use crate::transform3::Transform3;
use crate::transform3::common::{affine_homog, affine_matrix, finite_point};

/// A similarity of 3-space, x ↦ sRx + t with s > 0 (7 DOF).
///
/// Invariant (checked by [`Similarity3::try_new`]): s is finite, positive and has a finite
/// reciprocal, R is a rotation, t is finite. Composition multiplies scales; a product of
/// extreme scales can leave the range of the scalar type (s₁s₂ under- or overflowing), which
/// [`Transform3::try_inverse`] then reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Similarity3<S: Real> {
    scale: S,
    rotation: Rotation3<S>,
    translation: Vector3<S>,
}

impl<S: Real> Default for Similarity3<S> {
    /// The identity.
    fn default() -> Self {
        Self::identity()
    }
}

/// `true` when s can be the scale of a similarity: finite, > 0, with a finite reciprocal.
#[inline]
fn valid_scale<S: Real>(s: S) -> bool {
    s > S::ZERO && s.is_finite() && s.recip().is_finite()
}

impl<S: Real> Similarity3<S> {
    /// x ↦ s·R·x + t.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if s ≤ 0, s is not finite, or 1/s is not finite (a
    /// subnormal s such as 1e-40 in f32, hard-cases XFORM-2); [`Error::NotFinite`] for a
    /// non-finite translation.
    ///
    /// ```
    /// use obscura_core::{Rotation3, Similarity3};
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let s = Similarity3::try_new(2.0, Rotation3::identity(), Vector3::new(0.0, 0.0, 1.0))?;
    /// assert_eq!(s.transform_point(&Point3::new(1.0, 0.0, 0.0)), Point3::new(2.0, 0.0, 1.0));
    /// assert!(Similarity3::try_new(0.0, Rotation3::identity(), Vector3::zeros()).is_err());
    /// assert!(Similarity3::try_new(1e-30f32, Rotation3::identity(), Vector3::zeros()).is_ok());
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn try_new(scale: S, rotation: Rotation3<S>, translation: Vector3<S>) -> Result<Self> {
        if !valid_scale(scale) {
            return Err(Error::InvalidParameter);
        }
        if !all_finite(&translation) {
            return Err(Error::NotFinite);
        }
        Ok(Self::new_unchecked(scale, rotation, translation))
    }

    /// Precondition: the invariant of the type holds (used where it is known to).
    #[inline]
    pub(crate) const fn new_unchecked(
        scale: S,
        rotation: Rotation3<S>,
        translation: Vector3<S>,
    ) -> Self {
        Self {
            scale,
            rotation,
            translation,
        }
    }

    /// The identity (s = 1, R = I, t = 0).
    ///
    /// ```
    /// use obscura_core::Similarity3;
    /// assert_eq!(Similarity3::<f32>::identity().scale(), 1.0);
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self::new_unchecked(S::ONE, Rotation3::identity(), Vector3::zeros())
    }

    /// The scale s > 0.
    #[inline]
    #[must_use]
    pub const fn scale(&self) -> S {
        self.scale
    }

    /// The rotation R.
    #[inline]
    #[must_use]
    pub const fn rotation(&self) -> &Rotation3<S> {
        &self.rotation
    }

    /// The translation t.
    #[inline]
    #[must_use]
    pub const fn translation(&self) -> &Vector3<S> {
        &self.translation
    }

    /// The linear part s·R.
    #[inline]
    #[must_use]
    pub fn linear(&self) -> Matrix3<S> {
        self.rotation.matrix() * self.scale
    }

    /// `self ∘ rhs`: (s₁s₂, R₁R₂, s₁R₁t₂ + t₁).
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self::new_unchecked(
            self.scale * rhs.scale,
            self.rotation.compose(&rhs.rotation),
            self.rotation.rotate(&rhs.translation) * self.scale + self.translation,
        )
    }

    /// s·R·p + t.
    #[inline]
    #[must_use]
    pub fn transform_point(&self, p: &Point3<S>) -> Point3<S> {
        Point3::from(self.transform_vector(&p.coords) + self.translation)
    }

    /// s·R·v.
    #[inline]
    #[must_use]
    pub fn transform_vector(&self, v: &Vector3<S>) -> Vector3<S> {
        self.rotation.rotate(v) * self.scale
    }

    /// The same similarity with the rotation renormalised (see the policy of [`Rotation3`]).
    #[inline]
    #[must_use]
    pub fn renormalize(&self) -> Self {
        Self::new_unchecked(self.scale, self.rotation.renormalize(), self.translation)
    }
}

impl<S: Real> Transform3<S> for Similarity3<S> {
    const CLASS: TransformClass = TransformClass::Similarity;

    #[inline]
    fn identity() -> Self {
        Self::identity()
    }

    #[inline]
    fn matrix(&self) -> Matrix4<S> {
        affine_matrix(&self.linear(), &self.translation)
    }

    #[inline]
    fn compose(&self, rhs: &Self) -> Self {
        Self::compose(self, rhs)
    }

    /// (1/s, Rᵀ, −(1/s)Rᵀt).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the scale (after compositions of extreme scales) has no
    /// finite reciprocal, [`Error::NotFinite`] if the inverse translation overflows.
    fn try_inverse(&self) -> Result<Self> {
        if !valid_scale(self.scale) {
            return Err(Error::InvalidParameter);
        }
        let inv_scale = self.scale.recip();
        let r_inv = self.rotation.inverse();
        Self::try_new(
            inv_scale,
            r_inv,
            -(r_inv.rotate(&self.translation) * inv_scale),
        )
    }

    #[inline]
    fn apply_homog(&self, p: &Homog3<S>) -> Homog3<S> {
        affine_homog(&self.linear(), &self.translation, p)
    }

    /// sRp + t; [`Error::NotFinite`] on overflow or non-finite input.
    #[inline]
    fn try_apply_point(&self, p: &Point3<S>) -> Result<Point3<S>> {
        finite_point(self.transform_point(p))
    }

    /// s·H⁻ᵀ = [R 0; −tᵀR s]: (n, d) ↦ (Rn, s·d − t·Rn), so π'·(Hx̃) = s·(π·x̃) with s > 0
    /// (orientation kept, no division).
    #[inline]
    fn apply_plane(&self, p: &Plane3<S>) -> Plane3<S> {
        let c = &p.coords;
        let n = self.rotation.rotate(&Vector3::new(c.x, c.y, c.z));
        Plane3::new(n.x, n.y, n.z, self.scale * c.w - self.translation.dot(&n))
    }
}

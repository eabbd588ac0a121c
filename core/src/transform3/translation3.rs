//! [`Translation3`]: x ↦ x + t.

use crate::error::Result;
use crate::homog::{Homog3, Plane3};
use crate::linalg::{Matrix3, Matrix4, Point3, Vector3};
use crate::math::Real;
use crate::transform_class::TransformClass;
use crate::transform3::Transform3;
use crate::transform3::common::{affine_homog, affine_matrix, finite_point};

/// A translation of 3-space, x ↦ x + t (3 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Translation3<S: Real> {
    /// t.
    pub vector: Vector3<S>,
}

impl<S: Real> Default for Translation3<S> {
    /// The identity.
    fn default() -> Self {
        Self::identity()
    }
}

impl<S: Real> Translation3<S> {
    /// The translation by (x, y, z).
    ///
    /// ```
    /// use obscura_core::Translation3;
    /// use obscura_core::linalg::Point3;
    /// let t = Translation3::new(1.0, 2.0, 3.0);
    /// assert_eq!(t.transform_point(&Point3::origin()), Point3::new(1.0, 2.0, 3.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn new(x: S, y: S, z: S) -> Self {
        Self::from_vector(Vector3::new(x, y, z))
    }

    /// The translation by `vector`.
    ///
    /// ```
    /// use obscura_core::Translation3;
    /// use obscura_core::linalg::{Vector3, Point3};
    /// let t = Translation3::from_vector(Vector3::new(0.0, 0.0, -1.5f32));
    /// assert_eq!(t.transform_point(&Point3::new(1.0, 1.0, 1.0)), Point3::new(1.0, 1.0, -0.5));
    /// ```
    #[inline]
    #[must_use]
    pub const fn from_vector(vector: Vector3<S>) -> Self {
        Self { vector }
    }

    /// The identity (t = 0).
    ///
    /// ```
    /// use obscura_core::Translation3;
    /// assert_eq!(Translation3::<f64>::identity().vector.norm(), 0.0);
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self::from_vector(Vector3::zeros())
    }

    /// The inverse, x ↦ x − t (exact).
    ///
    /// ```
    /// use obscura_core::Translation3;
    /// let t = Translation3::new(1.0, -2.0, 0.5);
    /// assert_eq!(t.inverse().vector, -t.vector);
    /// ```
    #[inline]
    #[must_use]
    pub fn inverse(&self) -> Self {
        Self::from_vector(-self.vector)
    }

    /// `self ∘ rhs`: the translation by t_self + t_rhs.
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self::from_vector(self.vector + rhs.vector)
    }

    /// p + t.
    #[inline]
    #[must_use]
    pub fn transform_point(&self, p: &Point3<S>) -> Point3<S> {
        p + self.vector
    }

    /// A free vector is not moved by a translation: returns `v`.
    #[inline]
    #[must_use]
    pub fn transform_vector(&self, v: &Vector3<S>) -> Vector3<S> {
        *v
    }
}

impl<S: Real> Transform3<S> for Translation3<S> {
    const CLASS: TransformClass = TransformClass::Translation;

    #[inline]
    fn identity() -> Self {
        Self::identity()
    }

    #[inline]
    fn matrix(&self) -> Matrix4<S> {
        affine_matrix(&Matrix3::identity(), &self.vector)
    }

    #[inline]
    fn compose(&self, rhs: &Self) -> Self {
        Self::compose(self, rhs)
    }

    /// Always `Ok`.
    #[inline]
    fn try_inverse(&self) -> Result<Self> {
        Ok(self.inverse())
    }

    #[inline]
    fn apply_homog(&self, p: &Homog3<S>) -> Homog3<S> {
        affine_homog(&Matrix3::identity(), &self.vector, p)
    }

    /// p + t; [`crate::Error::NotFinite`] on overflow or non-finite input.
    #[inline]
    fn try_apply_point(&self, p: &Point3<S>) -> Result<Point3<S>> {
        finite_point(self.transform_point(p))
    }

    /// H⁻ᵀ = [I 0; −tᵀ 1]: (n, d) ↦ (n, d − t·n).
    #[inline]
    fn apply_plane(&self, p: &Plane3<S>) -> Plane3<S> {
        let c = &p.coords;
        let n = Vector3::new(c.x, c.y, c.z);
        Plane3::new(n.x, n.y, n.z, c.w - self.vector.dot(&n))
    }
}

//! [`Affine2`]: x ↦ Ax + t with A invertible.

use crate::error::{Error, Result};
use crate::homog::{Homog2, Line2};
use crate::linalg::{Matrix2, Matrix3, Point2, Vector2, all_finite, try_inverse_with_rcond};
use crate::math::Real;
use crate::transform_class::TransformClass;
use crate::transform2::{Transform2, affine_matrix, finite_point};

/// An affine map of the plane, x ↦ Ax + t with A invertible (6 DOF).
///
/// Invariant (checked by [`Affine2::try_new`]): A and t are finite and A is invertible with a
/// reciprocal condition number rcond₁(A) ≥ [`crate::linalg::RCOND_FACTOR`]·ε, the test of
/// [`crate::linalg::try_inverse_with_rcond`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine2<S: Real> {
    linear: Matrix2<S>,
    translation: Vector2<S>,
}

#[cfg(feature = "defmt")]
impl<S: Real> defmt::Format for Affine2<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Affine2 {{ linear (column-major): {}, translation: {} }}",
            self.linear.as_slice(),
            self.translation.as_slice()
        );
    }
}

impl<S: Real> Default for Affine2<S> {
    #[inline]
    fn default() -> Self {
        Self::identity()
    }
}

impl<S: Real> Affine2<S> {
    /// x ↦ Ax + t.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite entry; [`Error::Singular`] if A is singular;
    /// [`Error::IllConditioned`] if rcond₁(A) < [`crate::linalg::RCOND_FACTOR`]·ε (hard-cases
    /// XFORM-2: an inverse would have fewer than ≈ 3 correct digits).
    ///
    /// ```
    /// use obscura_core::{Affine2, Error};
    /// use obscura_core::linalg::{Matrix2, Vector2};
    /// let a = Affine2::try_new(Matrix2::new(2.0_f64, 1.0, 0.0, 1.0), Vector2::new(1.0, 0.0));
    /// assert!(a.is_ok());
    /// let singular = Matrix2::new(1.0_f64, 2.0, 2.0, 4.0);
    /// assert_eq!(Affine2::try_new(singular, Vector2::zeros()), Err(Error::Singular));
    /// let ill = Matrix2::new(1.0_f64, 1.0, 1.0, 1.0 + 2f64.powi(-50));
    /// assert_eq!(Affine2::try_new(ill, Vector2::zeros()), Err(Error::IllConditioned));
    /// ```
    pub fn try_new(linear: Matrix2<S>, translation: Vector2<S>) -> Result<Self> {
        if !(all_finite(&linear) && translation.x.is_finite() && translation.y.is_finite()) {
            return Err(Error::NotFinite);
        }
        try_inverse_with_rcond(&linear)?;
        Ok(Self::new_unchecked(linear, translation))
    }

    /// The parts without checks. Crate-internal; the caller guarantees the invariant (or
    /// documents that a floating-point product may not keep it).
    #[inline]
    pub(crate) fn new_unchecked(linear: Matrix2<S>, translation: Vector2<S>) -> Self {
        Self {
            linear,
            translation,
        }
    }

    /// The identity (A = I, t = 0).
    ///
    /// ```
    /// use obscura_core::Affine2;
    /// use obscura_core::linalg::Matrix2;
    /// assert_eq!(Affine2::<f64>::identity().linear(), Matrix2::identity());
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self::new_unchecked(Matrix2::identity(), Vector2::zeros())
    }

    /// A.
    #[inline]
    #[must_use]
    pub fn linear(&self) -> Matrix2<S> {
        self.linear
    }

    /// t.
    #[inline]
    #[must_use]
    pub fn translation(&self) -> Vector2<S> {
        self.translation
    }

    /// `self ∘ rhs`: (A₁A₂, A₁t₂ + t₁). Not re-checked (a product of ill-conditioned factors
    /// can be singular in floating point); [`Transform2::try_compose`] checks.
    ///
    /// ```
    /// use obscura_core::Affine2;
    /// use obscura_core::linalg::{Matrix2, Vector2};
    /// let a = Affine2::try_new(Matrix2::new(1.0_f64, 1.0, 0.0, 1.0), Vector2::new(1.0, 0.0)).unwrap();
    /// let b = Affine2::try_new(Matrix2::new(2.0, 0.0, 0.0, 3.0), Vector2::new(0.0, 1.0)).unwrap();
    /// let ab = a.compose(&b);
    /// assert_eq!(ab.linear(), Matrix2::new(2.0, 3.0, 0.0, 3.0));
    /// assert_eq!(ab.translation(), Vector2::new(2.0, 1.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self::new_unchecked(
            self.linear * rhs.linear,
            self.linear * rhs.translation + self.translation,
        )
    }

    /// Ap + t.
    ///
    /// ```
    /// use obscura_core::Affine2;
    /// use obscura_core::linalg::{Matrix2, Point2, Vector2};
    /// let a = Affine2::try_new(Matrix2::new(1.0_f32, 0.5, 0.0, 1.0), Vector2::new(0.0, 2.0)).unwrap();
    /// assert_eq!(a.transform_point(&Point2::new(2.0, 2.0)), Point2::new(3.0, 4.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn transform_point(&self, p: &Point2<S>) -> Point2<S> {
        Point2::from(self.linear * p.coords + self.translation)
    }

    /// Av.
    ///
    /// ```
    /// use obscura_core::Affine2;
    /// use obscura_core::linalg::{Matrix2, Vector2};
    /// let a = Affine2::try_new(Matrix2::new(2.0_f32, 0.0, 0.0, 0.5), Vector2::new(7.0, 7.0)).unwrap();
    /// assert_eq!(a.transform_vector(&Vector2::new(1.0, 2.0)), Vector2::new(2.0, 1.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn transform_vector(&self, v: &Vector2<S>) -> Vector2<S> {
        self.linear * v
    }

    /// det A, with Kahan's compensated 2×2 determinant (a few ulp however much the products
    /// cancel).
    ///
    /// ```
    /// use obscura_core::Affine2;
    /// use obscura_core::linalg::{Matrix2, Vector2};
    /// let a = Affine2::try_new(Matrix2::new(1.0_f64, 2.0, 3.0, 4.0), Vector2::zeros()).unwrap();
    /// assert_eq!(a.determinant(), -2.0);
    /// ```
    #[inline]
    #[must_use]
    pub fn determinant(&self) -> S {
        let m = &self.linear;
        crate::math::compensated::diff_of_products(m[(0, 0)], m[(1, 1)], m[(0, 1)], m[(1, 0)])
    }
}

impl<S: Real> Transform2<S> for Affine2<S> {
    const CLASS: TransformClass = TransformClass::Affine;

    #[inline]
    fn identity() -> Self {
        Self::identity()
    }

    /// [[A, t], [0, 0, 1]].
    fn matrix(&self) -> Matrix3<S> {
        affine_matrix(&self.linear, &self.translation)
    }

    #[inline]
    fn compose(&self, rhs: &Self) -> Self {
        self.compose(rhs)
    }

    /// (A⁻¹, −A⁻¹t), with A⁻¹ from [`crate::linalg::try_inverse_with_rcond`].
    ///
    /// # Errors
    /// [`Error::Singular`], [`Error::IllConditioned`] as [`Affine2::try_new`];
    /// [`Error::NotFinite`] if −A⁻¹t overflows.
    ///
    /// ```
    /// use obscura_core::{Affine2, Transform2};
    /// use obscura_core::linalg::{Matrix2, Vector2};
    /// let a = Affine2::try_new(Matrix2::new(2.0_f64, 1.0, 1.0, 1.0), Vector2::new(3.0, -1.0)).unwrap();
    /// let inv = a.try_inverse().unwrap();
    /// assert!((inv.linear() - Matrix2::new(1.0, -1.0, -1.0, 2.0)).abs().max() < 1e-15);
    /// assert!((inv.translation() - Vector2::new(-4.0, 5.0)).abs().max() < 1e-14);
    /// ```
    fn try_inverse(&self) -> Result<Self> {
        if !(all_finite(&self.linear) && all_finite(&self.translation)) {
            return Err(Error::NotFinite);
        }
        let (inv, _) = try_inverse_with_rcond(&self.linear)?;
        let t = -(inv * self.translation);
        if !all_finite(&t) {
            return Err(Error::NotFinite);
        }
        Ok(Self::new_unchecked(inv, t))
    }

    /// (A(x, y) + t·w, w).
    fn apply_homog(&self, p: &Homog2<S>) -> Homog2<S> {
        let c = &p.coords;
        let v = self.linear * Vector2::new(c.x, c.y);
        Homog2::new(
            v.x + self.translation.x * c.z,
            v.y + self.translation.y * c.z,
            c.z,
        )
    }

    /// Ap + t; [`Error::NotFinite`] on overflow.
    fn try_apply_point(&self, p: &Point2<S>) -> Result<Point2<S>> {
        finite_point(self.transform_point(p))
    }

    /// (n, c) ↦ (cof(A)n, det(A)·c − t·cof(A)n), the cofactor matrix of [[A, t], [0, 1]]:
    /// [[cof A, 0], [−tᵀcof A, det A]] with cof A = [[a₁₁, −a₁₀], [−a₀₁, a₀₀]]. No division.
    fn apply_line(&self, l: &Line2<S>) -> Line2<S> {
        let c = &l.coords;
        let a = &self.linear;
        let n = Vector2::new(
            a[(1, 1)] * c.x - a[(1, 0)] * c.y,
            a[(0, 0)] * c.y - a[(0, 1)] * c.x,
        );
        Line2::new(
            n.x,
            n.y,
            self.determinant() * c.z - n.dot(&self.translation),
        )
    }

    /// The product, validated as [`Affine2::try_new`] validates.
    fn try_compose(&self, rhs: &Self) -> Result<Self> {
        let p = self.compose(rhs);
        Self::try_new(p.linear, p.translation)
    }
}

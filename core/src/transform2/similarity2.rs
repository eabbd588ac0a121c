//! [`Similarity2`]: x ↦ sRx + t with s > 0.

use crate::error::{Error, Result};
use crate::homog::{Homog2, Line2};
use crate::linalg::{Matrix3, Point2, Vector2};
use crate::math::Real;
use crate::rotation::Rotation2;
use crate::transform_class::TransformClass;
use crate::transform2::{Transform2, affine_matrix, finite_point};

/// A similarity of the plane, x ↦ sRx + t with s > 0 (4 DOF).
///
/// Invariant (checked by [`Similarity2::try_new`]): s is finite and positive with a finite
/// reciprocal (so the inverse scale 1/s exists), and t is finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Similarity2<S: Real> {
    scale: S,
    rotation: Rotation2<S>,
    translation: Vector2<S>,
}

#[cfg(feature = "defmt")]
impl<S: Real> defmt::Format for Similarity2<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Similarity2 {{ scale: {}, rotation: {}, translation: {} }}",
            self.scale,
            self.rotation,
            self.translation.as_slice()
        );
    }
}

impl<S: Real> Default for Similarity2<S> {
    #[inline]
    fn default() -> Self {
        Self::identity()
    }
}

/// The scale checks of [`Similarity2::try_new`].
#[inline]
fn check_scale<S: Real>(scale: S) -> Result<()> {
    if !scale.is_finite() {
        return Err(Error::NotFinite);
    }
    // s = 0, s < 0, and tiny s whose reciprocal overflows (subnormal s, hard-cases XFORM-2).
    if !(scale > S::ZERO) || !scale.recip().is_finite() {
        return Err(Error::InvalidParameter);
    }
    Ok(())
}

impl<S: Real> Similarity2<S> {
    /// x ↦ sRx + t.
    ///
    /// # Errors
    /// [`Error::NotFinite`] if `scale` or `translation` is not finite;
    /// [`Error::InvalidParameter`] if s ≤ 0 or 1/s overflows (a subnormal scale).
    ///
    /// ```
    /// use obscura_core::{Error, Rotation2, Similarity2};
    /// use obscura_core::linalg::{Point2, Vector2};
    /// let s = Similarity2::try_new(2.0_f64, Rotation2::identity(), Vector2::new(1.0, 1.0)).unwrap();
    /// assert_eq!(s.transform_point(&Point2::new(1.0, 2.0)), Point2::new(3.0, 5.0));
    /// let zero = Similarity2::try_new(0.0_f32, Rotation2::identity(), Vector2::zeros());
    /// assert_eq!(zero, Err(Error::InvalidParameter));
    /// // 1e-30 is a normal f32 with a finite reciprocal; 1e-40 is subnormal.
    /// assert!(Similarity2::try_new(1e-30_f32, Rotation2::identity(), Vector2::zeros()).is_ok());
    /// assert!(Similarity2::try_new(1e-40_f32, Rotation2::identity(), Vector2::zeros()).is_err());
    /// ```
    pub fn try_new(scale: S, rotation: Rotation2<S>, translation: Vector2<S>) -> Result<Self> {
        check_scale(scale)?;
        if !(translation.x.is_finite() && translation.y.is_finite()) {
            return Err(Error::NotFinite);
        }
        if !(rotation.cos().is_finite() && rotation.sin().is_finite()) {
            return Err(Error::NotFinite);
        }
        Ok(Self::new_unchecked(scale, rotation, translation))
    }

    /// The parts without checks. Crate-internal; the caller guarantees the invariant.
    #[inline]
    pub(crate) fn new_unchecked(scale: S, rotation: Rotation2<S>, translation: Vector2<S>) -> Self {
        Self {
            scale,
            rotation,
            translation,
        }
    }

    /// The identity (s = 1, R = I, t = 0).
    ///
    /// ```
    /// use obscura_core::Similarity2;
    /// let i = Similarity2::<f32>::identity();
    /// assert_eq!((i.scale(), i.rotation().angle(), i.translation().x), (1.0, 0.0, 0.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self::new_unchecked(S::ONE, Rotation2::identity(), Vector2::zeros())
    }

    /// s.
    #[inline]
    #[must_use]
    pub fn scale(&self) -> S {
        self.scale
    }

    /// R.
    #[inline]
    #[must_use]
    pub fn rotation(&self) -> Rotation2<S> {
        self.rotation
    }

    /// t.
    #[inline]
    #[must_use]
    pub fn translation(&self) -> Vector2<S> {
        self.translation
    }

    /// `self ∘ rhs`: (s₁s₂, R₁R₂, s₁R₁t₂ + t₁). Not re-checked: if s₁s₂ leaves the range where
    /// s and 1/s are finite (|log₂ s| beyond ≈ 127 in f32), use [`Transform2::try_compose`].
    ///
    /// ```
    /// use obscura_core::{Rotation2, Similarity2};
    /// use obscura_core::linalg::Vector2;
    /// let a = Similarity2::try_new(2.0_f64, Rotation2::from_angle(0.5), Vector2::new(1.0, 0.0)).unwrap();
    /// let b = Similarity2::try_new(1.5, Rotation2::from_angle(-0.25), Vector2::new(0.0, 1.0)).unwrap();
    /// let ab = a.compose(&b);
    /// assert!((ab.scale() - 3.0).abs() < 1e-15 && (ab.rotation().angle() - 0.25).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self::new_unchecked(
            self.scale * rhs.scale,
            self.rotation.compose(&rhs.rotation),
            self.rotation.rotate(&rhs.translation) * self.scale + self.translation,
        )
    }

    /// sRp + t.
    ///
    /// ```
    /// use obscura_core::{Rotation2, Similarity2};
    /// use obscura_core::linalg::{Point2, Vector2};
    /// let r = Rotation2::from_angle(core::f64::consts::FRAC_PI_2);
    /// let s = Similarity2::try_new(3.0, r, Vector2::new(0.0, 1.0)).unwrap();
    /// let p = s.transform_point(&Point2::new(1.0, 0.0));
    /// assert!(p.x.abs() < 1e-15 && (p.y - 4.0).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn transform_point(&self, p: &Point2<S>) -> Point2<S> {
        Point2::from(self.rotation.rotate(&p.coords) * self.scale + self.translation)
    }

    /// sRv.
    ///
    /// ```
    /// use obscura_core::{Rotation2, Similarity2};
    /// use obscura_core::linalg::Vector2;
    /// let s = Similarity2::try_new(2.0_f64, Rotation2::identity(), Vector2::new(5.0, 5.0)).unwrap();
    /// assert_eq!(s.transform_vector(&Vector2::new(1.0, 2.0)), Vector2::new(2.0, 4.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn transform_vector(&self, v: &Vector2<S>) -> Vector2<S> {
        self.rotation.rotate(v) * self.scale
    }
}

impl<S: Real> Transform2<S> for Similarity2<S> {
    const CLASS: TransformClass = TransformClass::Similarity;

    #[inline]
    fn identity() -> Self {
        Self::identity()
    }

    /// [[sR, t], [0, 0, 1]].
    fn matrix(&self) -> Matrix3<S> {
        affine_matrix(&(self.rotation.matrix() * self.scale), &self.translation)
    }

    #[inline]
    fn compose(&self, rhs: &Self) -> Self {
        self.compose(rhs)
    }

    /// (1/s, Rᵀ, −Rᵀt/s).
    ///
    /// # Errors
    /// [`Error::NotFinite`] if −Rᵀt/s overflows (a tiny scale with a large translation) or the
    /// scale is not valid (a product formed by [`Transform2::compose`] without checks).
    ///
    /// ```
    /// use obscura_core::{Rotation2, Similarity2, Transform2};
    /// use obscura_core::linalg::{Point2, Vector2};
    /// let s = Similarity2::try_new(4.0_f64, Rotation2::from_angle(1.0), Vector2::new(2.0, -3.0)).unwrap();
    /// let p = Point2::new(0.5, 0.75);
    /// let back = s.try_inverse().unwrap().transform_point(&s.transform_point(&p));
    /// assert!((back - p).norm() < 1e-15);
    /// ```
    fn try_inverse(&self) -> Result<Self> {
        check_scale(self.scale).map_err(|_| Error::NotFinite)?;
        let inv_scale = self.scale.recip();
        let r = self.rotation.inverse();
        let t = -(r.rotate(&self.translation) * inv_scale);
        if !(t.x.is_finite() && t.y.is_finite() && check_scale(inv_scale).is_ok()) {
            return Err(Error::NotFinite);
        }
        Ok(Self::new_unchecked(inv_scale, r, t))
    }

    /// (sR(x, y) + t·w, w).
    fn apply_homog(&self, p: &Homog2<S>) -> Homog2<S> {
        let c = &p.coords;
        let v = self.rotation.rotate(&Vector2::new(c.x, c.y)) * self.scale;
        Homog2::new(
            v.x + self.translation.x * c.z,
            v.y + self.translation.y * c.z,
            c.z,
        )
    }

    /// sRp + t; [`Error::NotFinite`] on overflow.
    fn try_apply_point(&self, p: &Point2<S>) -> Result<Point2<S>> {
        finite_point(self.transform_point(p))
    }

    /// (n, c) ↦ (Rn, s·c − (Rn)·t): the cofactor matrix of [[sR, t], [0, 1]] divided by s
    /// (the same line; no division is performed).
    fn apply_line(&self, l: &Line2<S>) -> Line2<S> {
        let c = &l.coords;
        let n = self.rotation.rotate(&Vector2::new(c.x, c.y));
        Line2::new(n.x, n.y, self.scale * c.z - n.dot(&self.translation))
    }

    /// The product, validated as [`Similarity2::try_new`] validates.
    fn try_compose(&self, rhs: &Self) -> Result<Self> {
        let p = self.compose(rhs);
        Self::try_new(p.scale, p.rotation, p.translation).map_err(|_| Error::NotFinite)
    }
}

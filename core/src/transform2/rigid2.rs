//! [`Rigid2`]: x ↦ Rx + t.

use crate::error::Result;
use crate::homog::{Homog2, Line2};
use crate::linalg::{Matrix3, Point2, Vector2};
use crate::math::Real;
use crate::rotation::Rotation2;
use crate::transform_class::TransformClass;
use crate::transform2::{Transform2, affine_matrix, finite_point};

/// A rigid (proper Euclidean) transform of the plane, x ↦ Rx + t (3 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid2<S: Real> {
    /// R.
    pub rotation: Rotation2<S>,
    /// t.
    pub translation: Vector2<S>,
}

#[cfg(feature = "defmt")]
impl<S: Real> defmt::Format for Rigid2<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Rigid2 {{ rotation: {}, translation: {} }}",
            self.rotation,
            self.translation.as_slice()
        );
    }
}

impl<S: Real> Default for Rigid2<S> {
    #[inline]
    fn default() -> Self {
        Self::identity()
    }
}

impl<S: Real> Rigid2<S> {
    /// x ↦ Rx + t.
    ///
    /// ```
    /// use obscura_core::{Rigid2, Rotation2};
    /// use obscura_core::linalg::{Point2, Vector2};
    /// let t = Rigid2::new(Rotation2::from_angle(core::f64::consts::FRAC_PI_2), Vector2::new(1.0, 0.0));
    /// let p = t.transform_point(&Point2::new(1.0, 0.0));
    /// assert!((p.x - 1.0).abs() < 1e-15 && (p.y - 1.0).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn new(rotation: Rotation2<S>, translation: Vector2<S>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// The identity (R = I, t = 0).
    ///
    /// ```
    /// use obscura_core::Rigid2;
    /// assert_eq!(Rigid2::<f64>::identity().rotation.angle(), 0.0);
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self::new(Rotation2::identity(), Vector2::zeros())
    }

    /// x ↦ Rᵀx − Rᵀt: the rotation of the inverse is exactly the conjugate of R (bitwise Rᵀ,
    /// hard-cases XFORM-1), the translation is one rotation of t. ±∞ only if |t| is within a
    /// factor √2 of the overflow threshold.
    ///
    /// ```
    /// use obscura_core::{Rigid2, Rotation2};
    /// use obscura_core::linalg::{Point2, Vector2};
    /// let t = Rigid2::new(Rotation2::from_angle(0.3_f32), Vector2::new(1e6, 2e6));
    /// let p = Point2::new(1e6 + 0.5, 2e6 + 0.25);
    /// let back = t.inverse().transform_point(&t.transform_point(&p));
    /// assert!((back - p).abs().max() <= 2.0 * 0.125);
    /// assert_eq!(t.inverse().rotation.matrix(), t.rotation.matrix().transpose());
    /// ```
    #[inline]
    #[must_use]
    pub fn inverse(&self) -> Self {
        let r = self.rotation.inverse();
        Self {
            rotation: r,
            translation: -r.rotate(&self.translation),
        }
    }

    /// `self ∘ rhs`: (R₁R₂, R₁t₂ + t₁).
    ///
    /// ```
    /// use obscura_core::{Rigid2, Rotation2};
    /// use obscura_core::linalg::{Point2, Vector2};
    /// let a = Rigid2::new(Rotation2::from_angle(0.5_f64), Vector2::new(1.0, 0.0));
    /// let b = Rigid2::new(Rotation2::from_angle(0.25), Vector2::new(0.0, 2.0));
    /// let p = Point2::new(0.3, -0.7);
    /// let ab = a.compose(&b).transform_point(&p);
    /// assert!((ab - a.transform_point(&b.transform_point(&p))).norm() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self {
            rotation: self.rotation.compose(&rhs.rotation),
            translation: self.rotation.rotate(&rhs.translation) + self.translation,
        }
    }

    /// Rp + t.
    #[inline]
    #[must_use]
    pub fn transform_point(&self, p: &Point2<S>) -> Point2<S> {
        Point2::from(self.rotation.rotate(&p.coords) + self.translation)
    }

    /// Rv (free vectors ignore the translation).
    ///
    /// ```
    /// use obscura_core::{Rigid2, Rotation2};
    /// use obscura_core::linalg::Vector2;
    /// let t = Rigid2::new(Rotation2::from_angle(core::f64::consts::PI), Vector2::new(9.0, 9.0));
    /// let v = t.transform_vector(&Vector2::new(1.0, 0.0));
    /// assert!((v.x + 1.0).abs() < 1e-15 && v.y.abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn transform_vector(&self, v: &Vector2<S>) -> Vector2<S> {
        self.rotation.rotate(v)
    }
}

impl<S: Real> Transform2<S> for Rigid2<S> {
    const CLASS: TransformClass = TransformClass::Rigid;

    #[inline]
    fn identity() -> Self {
        Self::identity()
    }

    /// [[R, t], [0, 0, 1]].
    fn matrix(&self) -> Matrix3<S> {
        affine_matrix(&self.rotation.matrix(), &self.translation)
    }

    #[inline]
    fn compose(&self, rhs: &Self) -> Self {
        self.compose(rhs)
    }

    /// [`Rigid2::inverse`], checked: [`crate::Error::NotFinite`] when the inverse translation
    /// −Rᵀt is not finite (|t| within a factor √2 of the overflow threshold, or a non-finite t
    /// in the public field), never any other error.
    #[inline]
    fn try_inverse(&self) -> Result<Self> {
        let inv = self.inverse();
        if inv.translation.x.is_finite() && inv.translation.y.is_finite() {
            Ok(inv)
        } else {
            Err(crate::Error::NotFinite)
        }
    }

    /// (R(x, y) + t·w, w).
    fn apply_homog(&self, p: &Homog2<S>) -> Homog2<S> {
        let c = &p.coords;
        let v = self.rotation.rotate(&Vector2::new(c.x, c.y));
        Homog2::new(
            v.x + self.translation.x * c.z,
            v.y + self.translation.y * c.z,
            c.z,
        )
    }

    /// Rp + t; [`crate::Error::NotFinite`] on overflow.
    fn try_apply_point(&self, p: &Point2<S>) -> Result<Point2<S>> {
        finite_point(self.transform_point(p))
    }

    /// (n, c) ↦ (Rn, c − (Rn)·t): the cofactor matrix of [[R, t], [0, 1]] is [[R, 0], [−tᵀR, 1]].
    fn apply_line(&self, l: &Line2<S>) -> Line2<S> {
        let c = &l.coords;
        let n = self.rotation.rotate(&Vector2::new(c.x, c.y));
        Line2::new(n.x, n.y, c.z - n.dot(&self.translation))
    }
}

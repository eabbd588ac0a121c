//! [`Translation2`]: x ↦ x + t.

use crate::error::Result;
use crate::homog::{Homog2, Line2};
use crate::linalg::{Matrix3, Point2, Vector2};
use crate::math::Real;
use crate::transform_class::TransformClass;
use crate::transform2::{Transform2, finite_point};

/// A translation of the plane, x ↦ x + t (2 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Translation2<S: Real> {
    /// t.
    pub vector: Vector2<S>,
}

#[cfg(feature = "defmt")]
impl<S: Real> defmt::Format for Translation2<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(f, "Translation2 {{ vector: {} }}", self.vector.as_slice());
    }
}

impl<S: Real> Default for Translation2<S> {
    #[inline]
    fn default() -> Self {
        Self::identity()
    }
}

impl<S: Real> Translation2<S> {
    /// The translation by (x, y).
    ///
    /// ```
    /// use obscura_core::Translation2;
    /// use obscura_core::linalg::Point2;
    /// let t = Translation2::new(1.0_f64, -2.0);
    /// assert_eq!(t.transform_point(&Point2::new(3.0, 4.0)), Point2::new(4.0, 2.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn new(x: S, y: S) -> Self {
        Self {
            vector: Vector2::new(x, y),
        }
    }

    /// The translation by `vector`.
    ///
    /// ```
    /// use obscura_core::Translation2;
    /// use obscura_core::linalg::Vector2;
    /// let t = Translation2::from_vector(Vector2::new(0.5_f32, 0.25));
    /// assert_eq!(t.vector.x, 0.5);
    /// ```
    #[inline]
    #[must_use]
    pub fn from_vector(vector: Vector2<S>) -> Self {
        Self { vector }
    }

    /// The identity translation (t = 0).
    ///
    /// ```
    /// use obscura_core::Translation2;
    /// assert_eq!(Translation2::<f32>::identity().vector.x, 0.0);
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self::new(S::ZERO, S::ZERO)
    }

    /// x ↦ x − t, exact.
    ///
    /// ```
    /// use obscura_core::Translation2;
    /// let t = Translation2::new(1.5_f64, 2.0);
    /// assert_eq!(t.inverse().compose(&t), Translation2::identity());
    /// ```
    #[inline]
    #[must_use]
    pub fn inverse(&self) -> Self {
        Self {
            vector: -self.vector,
        }
    }

    /// t₁ + t₂.
    ///
    /// ```
    /// use obscura_core::Translation2;
    /// let t = Translation2::new(1.0_f64, 2.0).compose(&Translation2::new(0.5, -1.0));
    /// assert_eq!((t.vector.x, t.vector.y), (1.5, 1.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self {
            vector: self.vector + rhs.vector,
        }
    }

    /// p + t (one rounding per coordinate; ±∞ only if the sum exceeds the range).
    #[inline]
    #[must_use]
    pub fn transform_point(&self, p: &Point2<S>) -> Point2<S> {
        p + self.vector
    }

    /// Free vectors are unchanged by a translation.
    ///
    /// ```
    /// use obscura_core::Translation2;
    /// use obscura_core::linalg::Vector2;
    /// let v = Vector2::new(1.0_f64, 1.0);
    /// assert_eq!(Translation2::new(5.0, 5.0).transform_vector(&v), v);
    /// ```
    #[inline]
    #[must_use]
    pub fn transform_vector(&self, v: &Vector2<S>) -> Vector2<S> {
        *v
    }
}

impl<S: Real> Transform2<S> for Translation2<S> {
    const CLASS: TransformClass = TransformClass::Translation;

    #[inline]
    fn identity() -> Self {
        Self::identity()
    }

    /// [[1, 0, tx], [0, 1, ty], [0, 0, 1]].
    fn matrix(&self) -> Matrix3<S> {
        let (o, z) = (S::ONE, S::ZERO);
        Matrix3::new(o, z, self.vector.x, z, o, self.vector.y, z, z, o)
    }

    #[inline]
    fn compose(&self, rhs: &Self) -> Self {
        self.compose(rhs)
    }

    /// Never fails: −t.
    #[inline]
    fn try_inverse(&self) -> Result<Self> {
        Ok(self.inverse())
    }

    /// (x + tx·w, y + ty·w, w).
    fn apply_homog(&self, p: &Homog2<S>) -> Homog2<S> {
        let c = &p.coords;
        Homog2::new(c.x + self.vector.x * c.z, c.y + self.vector.y * c.z, c.z)
    }

    /// p + t; [`crate::Error::NotFinite`] if the sum overflows.
    fn try_apply_point(&self, p: &Point2<S>) -> Result<Point2<S>> {
        finite_point(self.transform_point(p))
    }

    /// (a, b, c) ↦ (a, b, c − a·tx − b·ty): a point on the line, moved by t, lies on the image.
    fn apply_line(&self, l: &Line2<S>) -> Line2<S> {
        let c = &l.coords;
        Line2::new(c.x, c.y, c.z - c.x * self.vector.x - c.y * self.vector.y)
    }
}

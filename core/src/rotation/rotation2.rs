//! [`Rotation2`]: a rotation of the plane.
//!
//! Stored as the unit complex number (cos θ, sin θ). Composition is complex multiplication, the
//! inverse is the conjugate (exact: only a sign flips), and the angle is recovered with `atan2`,
//! which is accurate over the whole circle (unlike `acos(cos θ)`, which loses all digits near
//! θ = 0 and θ = π).

use core::ops::Mul;

use crate::error::{Error, Result};
use crate::linalg::{Matrix2, Point2, Vector2, max_abs};
use crate::math::Real;

/// A rotation of the plane by an angle θ, stored as the unit complex number (cos θ, sin θ).
///
/// Every constructor returns a unit vector up to rounding (|cos² + sin² − 1| ≤ a few ε); long
/// chains of compositions drift by ≈ ε per product, which [`Rotation2::renormalize`] removes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Rotation2<S: Real> {
    cos: S,
    sin: S,
}

impl<S: Real> Default for Rotation2<S> {
    #[inline]
    fn default() -> Self {
        Self::identity()
    }
}

impl<S: Real> Rotation2<S> {
    /// The rotation by 0: (cos, sin) = (1, 0).
    ///
    /// ```
    /// use obscura_core::Rotation2;
    /// let r = Rotation2::<f64>::identity();
    /// assert_eq!((r.cos(), r.sin()), (1.0, 0.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self {
            cos: S::ONE,
            sin: S::ZERO,
        }
    }

    /// The rotation by `angle` radians (counter-clockwise for x right, y up; clockwise on screen
    /// with y down): (cos θ, sin θ).
    ///
    /// Any finite angle is valid (the backend reduces it modulo 2π). A non-finite angle gives
    /// NaN components; [`Rotation2::try_from_angle`] checks instead.
    ///
    /// ```
    /// use obscura_core::Rotation2;
    /// let r = Rotation2::from_angle(core::f64::consts::FRAC_PI_2);
    /// assert!(r.cos().abs() < 1e-15 && (r.sin() - 1.0).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn from_angle(angle: S) -> Self {
        let (sin, cos) = angle.sin_cos();
        Self { cos, sin }
    }

    /// [`Rotation2::from_angle`] for a finite angle.
    ///
    /// # Errors
    /// [`Error::NotFinite`] if `angle` is NaN or ±∞.
    ///
    /// ```
    /// use obscura_core::{Error, Rotation2};
    /// assert!(Rotation2::try_from_angle(0.5_f32).is_ok());
    /// assert_eq!(Rotation2::try_from_angle(f32::NAN), Err(Error::NotFinite));
    /// ```
    #[inline]
    pub fn try_from_angle(angle: S) -> Result<Self> {
        if angle.is_finite() {
            Ok(Self::from_angle(angle))
        } else {
            Err(Error::NotFinite)
        }
    }

    /// The rotation whose (cos θ, sin θ) is the direction of (c, s): (c, s)/√(c² + s²), the norm
    /// computed with `hypot` so that neither huge nor tiny inputs overflow or underflow.
    /// Equivalently θ = atan2(s, c), without evaluating a transcendental function.
    ///
    /// # Errors
    /// [`Error::NotFinite`] if `c` or `s` is NaN or ±∞; [`Error::ZeroVector`] if both are 0.
    ///
    /// ```
    /// use obscura_core::{Error, Rotation2};
    /// let r = Rotation2::try_from_cos_sin(3e20_f32, 4e20).unwrap();
    /// assert!((r.cos() - 0.6).abs() < 1e-7 && (r.sin() - 0.8).abs() < 1e-7);
    /// assert_eq!(Rotation2::try_from_cos_sin(0.0_f64, 0.0), Err(Error::ZeroVector));
    /// ```
    pub fn try_from_cos_sin(c: S, s: S) -> Result<Self> {
        if !(c.is_finite() && s.is_finite()) {
            return Err(Error::NotFinite);
        }
        if c == S::ZERO && s == S::ZERO {
            return Err(Error::ZeroVector);
        }
        // Scale by the larger magnitude first: (c, s)/m has entries in [−1, 1] with one of them
        // ±1, so hypot of the scaled pair is in [1, √2] and the quotients are exact to 1 ulp
        // even for subnormal inputs (where hypot itself would keep too few bits).
        let m = c.abs().max(s.abs());
        let (c, s) = (c / m, s / m);
        let h = c.hypot(s);
        Ok(Self {
            cos: c / h,
            sin: s / h,
        })
    }

    /// The rotation with matrix `m` = [[cos θ, −sin θ], [sin θ, cos θ]], if `m` is orthonormal
    /// within `tol` (max |(mᵀm − I)ᵢⱼ| ≤ tol) and det m > 0.
    ///
    /// The result is the rotation nearest to `m` in the Frobenius norm (its polar factor), whose
    /// angle is atan2(m₁₀ − m₀₁, m₀₀ + m₁₁); for an exact rotation matrix that is `m` itself.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite entry; [`Error::InvalidParameter`] if `tol` is
    /// negative or NaN; [`Error::NotARotation`] for a reflection (det ≤ 0) or a matrix that is
    /// not orthonormal within `tol`.
    ///
    /// ```
    /// use obscura_core::{Error, Rotation2};
    /// use obscura_core::linalg::Matrix2;
    /// let r = Rotation2::from_angle(0.3_f64);
    /// let back = Rotation2::try_from_matrix(&r.matrix(), 1e-12).unwrap();
    /// assert!((back.angle() - 0.3).abs() < 1e-15);
    /// let reflection = Matrix2::new(1.0, 0.0, 0.0, -1.0);
    /// assert_eq!(Rotation2::try_from_matrix(&reflection, 1e-12), Err(Error::NotARotation));
    /// ```
    pub fn try_from_matrix(m: &Matrix2<S>, tol: S) -> Result<Self> {
        if !max_abs(m).is_finite() {
            return Err(Error::NotFinite);
        }
        if !(tol >= S::ZERO) {
            return Err(Error::InvalidParameter);
        }
        let det =
            crate::math::compensated::diff_of_products(m[(0, 0)], m[(1, 1)], m[(0, 1)], m[(1, 0)]);
        if !(det > S::ZERO) {
            return Err(Error::NotARotation);
        }
        let gram = m.transpose() * m - Matrix2::identity();
        if !(max_abs(&gram) <= tol) {
            return Err(Error::NotARotation);
        }
        Self::try_from_cos_sin(m[(0, 0)] + m[(1, 1)], m[(1, 0)] - m[(0, 1)])
            .map_err(|_| Error::NotARotation)
    }

    /// cos θ.
    #[inline]
    #[must_use]
    pub fn cos(&self) -> S {
        self.cos
    }

    /// sin θ.
    #[inline]
    #[must_use]
    pub fn sin(&self) -> S {
        self.sin
    }

    /// θ = atan2(sin, cos) ∈ [−π, π], accurate to ≈ 1 ulp over the whole circle.
    ///
    /// ```
    /// use obscura_core::Rotation2;
    /// let r = Rotation2::from_angle(-2.5_f64);
    /// assert!((r.angle() + 2.5).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn angle(&self) -> S {
        self.sin.atan2(self.cos)
    }

    /// The matrix [[cos θ, −sin θ], [sin θ, cos θ]].
    ///
    /// ```
    /// use obscura_core::Rotation2;
    /// let m = Rotation2::from_angle(0.5_f64).matrix();
    /// assert!((m[(1, 0)] - 0.5_f64.sin()).abs() < 1e-16);
    /// ```
    #[inline]
    #[must_use]
    pub fn matrix(&self) -> Matrix2<S> {
        Matrix2::new(self.cos, -self.sin, self.sin, self.cos)
    }

    /// The inverse rotation, by −θ: the conjugate (cos θ, −sin θ), exact.
    ///
    /// ```
    /// use obscura_core::Rotation2;
    /// let r = Rotation2::from_angle(0.7_f32);
    /// assert_eq!(r.inverse().sin(), -r.sin());
    /// assert_eq!(r.inverse().matrix(), r.matrix().transpose());
    /// ```
    #[inline]
    #[must_use]
    pub fn inverse(&self) -> Self {
        Self {
            cos: self.cos,
            sin: -self.sin,
        }
    }

    /// `self ∘ rhs`, the rotation by θ₁ + θ₂: the complex product
    /// (c₁c₂ − s₁s₂, s₁c₂ + c₁s₂).
    ///
    /// ```
    /// use obscura_core::Rotation2;
    /// let r = Rotation2::from_angle(0.25_f64).compose(&Rotation2::from_angle(0.5));
    /// assert!((r.angle() - 0.75).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self {
            cos: self.cos * rhs.cos - self.sin * rhs.sin,
            sin: self.sin * rhs.cos + self.cos * rhs.sin,
        }
    }

    /// R·v = (c·x − s·y, s·x + c·y).
    ///
    /// ```
    /// use obscura_core::Rotation2;
    /// use obscura_core::linalg::Vector2;
    /// let v = Rotation2::from_angle(core::f64::consts::FRAC_PI_2).rotate(&Vector2::new(1.0, 0.0));
    /// assert!(v.x.abs() < 1e-15 && (v.y - 1.0).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn rotate(&self, v: &Vector2<S>) -> Vector2<S> {
        Vector2::new(
            self.cos * v.x - self.sin * v.y,
            self.sin * v.x + self.cos * v.y,
        )
    }

    /// Rᵀ·v, the inverse rotation applied to `v`.
    ///
    /// ```
    /// use obscura_core::Rotation2;
    /// use obscura_core::linalg::Vector2;
    /// let r = Rotation2::from_angle(1.2_f64);
    /// let v = Vector2::new(0.3, -2.0);
    /// assert!((r.inverse_rotate(&r.rotate(&v)) - v).norm() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn inverse_rotate(&self, v: &Vector2<S>) -> Vector2<S> {
        Vector2::new(
            self.cos * v.x + self.sin * v.y,
            self.cos * v.y - self.sin * v.x,
        )
    }

    /// The same rotation with (cos, sin) rescaled to unit length, removing the drift of long
    /// chains of compositions (each product adds ≈ ε to |cos² + sin² − 1|).
    ///
    /// ```
    /// use obscura_core::Rotation2;
    /// let step = Rotation2::from_angle(1e-3_f32);
    /// let mut r = Rotation2::identity();
    /// for _ in 0..10_000 { r = r.compose(&step); }
    /// let r = r.renormalize();
    /// assert!((r.cos() * r.cos() + r.sin() * r.sin() - 1.0).abs() < 4.0 * f32::EPSILON);
    /// ```
    #[must_use]
    pub fn renormalize(&self) -> Self {
        // The components are finite and (c, s) ≠ 0 for every value this type can hold, so this
        // cannot fail; keep `self` if it ever did rather than produce NaN.
        Self::try_from_cos_sin(self.cos, self.sin).unwrap_or(*self)
    }
}

impl<S: Real> Mul for Rotation2<S> {
    type Output = Self;
    /// [`Rotation2::compose`].
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        self.compose(&rhs)
    }
}

impl<S: Real> Mul<Vector2<S>> for Rotation2<S> {
    type Output = Vector2<S>;
    /// [`Rotation2::rotate`].
    #[inline]
    fn mul(self, rhs: Vector2<S>) -> Vector2<S> {
        self.rotate(&rhs)
    }
}

impl<S: Real> Mul<Point2<S>> for Rotation2<S> {
    type Output = Point2<S>;
    /// Rotates the point about the origin.
    #[inline]
    fn mul(self, rhs: Point2<S>) -> Point2<S> {
        Point2::from(self.rotate(&rhs.coords))
    }
}

//! [`UnitQuaternion`]: a rotation as a unit quaternion (w, x, y, z).
//!
//! This file holds the type, its constructors and group operations. Conversions to and from
//! matrices and rotation vectors are in `quaternion_convert.rs`, interpolation in `slerp.rs`,
//! the rotation taking one direction to another in `arc.rs`.

use core::ops::{Mul, Neg};

use crate::error::{Error, Result};
use crate::linalg::{Point3, Vector3, Vector4, norm, try_normalize};
use crate::math::{Real, c};

/// A unit quaternion q = w + xi + yj + zk representing a rotation (q and −q are the same
/// rotation).
///
/// The components are private: every constructor normalises or states that its input must be
/// unit. **Renormalisation policy:** the Hamilton product ([`UnitQuaternion::compose`], `*`)
/// includes one Newton step q·(3 − ‖q‖²)/2 (eight multiplications, no square root), so ‖q‖
/// stays within a few ε of 1 over chains of any length (hard-cases ROT-8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitQuaternion<S: Real> {
    w: S,
    x: S,
    y: S,
    z: S,
}

impl<S: Real> Default for UnitQuaternion<S> {
    /// The identity.
    fn default() -> Self {
        Self::identity()
    }
}

impl<S: Real> UnitQuaternion<S> {
    /// The identity rotation (1, 0, 0, 0).
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// let q = UnitQuaternion::<f32>::identity();
    /// assert_eq!((q.w(), q.x(), q.y(), q.z()), (1.0, 0.0, 0.0, 0.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self {
            w: S::ONE,
            x: S::ZERO,
            y: S::ZERO,
            z: S::ZERO,
        }
    }

    /// The unit quaternion along (w, x, y, z): the components are divided by their norm
    /// (computed with max-abs scaling, so neither huge nor tiny components overflow or
    /// underflow).
    ///
    /// # Errors
    /// [`Error::NotFinite`] if a component is NaN or ±∞, [`Error::ZeroVector`] if all are 0.
    ///
    /// ```
    /// use obscura_core::{Error, UnitQuaternion};
    /// let q = UnitQuaternion::try_new(2.0, 0.0, 0.0, 2.0)?;
    /// assert!((q.w() - 0.5f64.sqrt()).abs() < 1e-15);
    /// assert_eq!(UnitQuaternion::try_new(0.0, 0.0, 0.0, 0.0f64), Err(Error::ZeroVector));
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn try_new(w: S, x: S, y: S, z: S) -> Result<Self> {
        let v = try_normalize(&Vector4::new(w, x, y, z))?;
        Ok(Self::from_vector4(&v))
    }

    /// Wraps the components without normalising them.
    ///
    /// Precondition: ‖(w, x, y, z)‖ = 1 to a few ε. [`UnitQuaternion::angle`],
    /// [`UnitQuaternion::log`] and [`UnitQuaternion::axis_angle`] are scale-invariant and stay
    /// finite for any finite q with ‖q‖ ∈ [0.5, 2] (hard-cases ROT-5); the other methods
    /// assume a unit q. Use [`UnitQuaternion::try_new`] for anything else.
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// // w rounded up above 1, as q·q* can produce in f32.
    /// let q = UnitQuaternion::new_unchecked(1.0 + f32::EPSILON, 1e-8, 0.0, 0.0);
    /// assert!((q.angle() - 2e-8).abs() <= 2e-8 * 1e-6);
    /// ```
    #[inline]
    #[must_use]
    pub const fn new_unchecked(w: S, x: S, y: S, z: S) -> Self {
        Self { w, x, y, z }
    }

    #[inline]
    fn from_vector4(v: &Vector4<S>) -> Self {
        Self::new_unchecked(v.x, v.y, v.z, v.w)
    }

    /// The scalar part w.
    #[inline]
    #[must_use]
    pub const fn w(&self) -> S {
        self.w
    }
    /// The i component x.
    #[inline]
    #[must_use]
    pub const fn x(&self) -> S {
        self.x
    }
    /// The j component y.
    #[inline]
    #[must_use]
    pub const fn y(&self) -> S {
        self.y
    }
    /// The k component z.
    #[inline]
    #[must_use]
    pub const fn z(&self) -> S {
        self.z
    }

    /// The vector part (x, y, z).
    #[inline]
    #[must_use]
    pub fn vector(&self) -> Vector3<S> {
        Vector3::new(self.x, self.y, self.z)
    }

    /// The components in the crate's order, [w, x, y, z].
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// assert_eq!(UnitQuaternion::<f64>::identity().to_array(), [1.0, 0.0, 0.0, 0.0]);
    /// ```
    #[inline]
    #[must_use]
    pub const fn to_array(&self) -> [S; 4] {
        [self.w, self.x, self.y, self.z]
    }

    /// ‖q‖ (1 up to rounding for values built by this crate), with max-abs scaling.
    #[inline]
    #[must_use]
    pub fn norm(&self) -> S {
        norm(&Vector4::new(self.w, self.x, self.y, self.z))
    }

    /// The 4D dot product w₁w₂ + x₁x₂ + y₁y₂ + z₁z₂ (the cosine of half the relative angle, up
    /// to sign).
    #[inline]
    #[must_use]
    pub fn dot(&self, other: &Self) -> S {
        self.w * other.w + self.x * other.x + self.y * other.y + self.z * other.z
    }

    /// The conjugate (w, −x, −y, −z): the inverse rotation for a unit quaternion.
    #[inline]
    #[must_use]
    pub fn conjugate(&self) -> Self {
        Self::new_unchecked(self.w, -self.x, -self.y, -self.z)
    }

    /// The inverse rotation, equal to [`UnitQuaternion::conjugate`] (exact, never fails).
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// use obscura_core::linalg::Vector3;
    /// let q = UnitQuaternion::exp(&Vector3::new(0.1, 0.2, 0.3));
    /// assert!((q * q.inverse()).angle() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn inverse(&self) -> Self {
        self.conjugate()
    }

    /// The Hamilton product `self · rhs` (apply `rhs` first), followed by one Newton step
    /// q·(3 − ‖q‖²)/2 that removes the first-order norm drift (see the type's policy).
    ///
    /// (w₁, v₁)(w₂, v₂) = (w₁w₂ − v₁·v₂, w₁v₂ + w₂v₁ + v₁ × v₂).
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// use obscura_core::linalg::Vector3;
    /// let a = UnitQuaternion::exp(&Vector3::new(0.0, 0.0, 0.5f64));
    /// let b = UnitQuaternion::exp(&Vector3::new(0.0, 0.0, 0.25));
    /// assert!((a.compose(&b).angle() - 0.75).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        let (a, b) = (self, rhs);
        let q = Self::new_unchecked(
            a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
        );
        q.newton_renormalize()
    }

    /// One Newton step for 1/‖q‖ at 1: q·(3 − ‖q‖²)/2, which maps ‖q‖ = 1 + e to 1 − 1.5e² + …
    /// (used only where e is at the rounding level, so one step suffices).
    #[inline]
    fn newton_renormalize(&self) -> Self {
        let n2 = self.dot(self);
        let f = (c::<S>(3.0) - n2) * S::HALF;
        Self::new_unchecked(self.w * f, self.x * f, self.y * f, self.z * f)
    }

    /// q divided by its norm (full renormalisation: one square root, scaled so it cannot
    /// overflow). A zero or non-finite quaternion, which no constructor produces, is returned
    /// unchanged.
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// let q = UnitQuaternion::new_unchecked(1.5f32, 0.0, 2.0, 0.0).renormalize();
    /// assert!((q.norm() - 1.0).abs() <= f32::EPSILON);
    /// ```
    #[must_use]
    pub fn renormalize(&self) -> Self {
        match try_normalize(&Vector4::new(self.w, self.x, self.y, self.z)) {
            Ok(v) => Self::from_vector4(&v),
            Err(_) => *self,
        }
    }

    /// The rotated vector q·v·q*, computed as v + w·t + u × t with u = (x, y, z), t = 2u × v
    /// (15 multiplications; exact rotation for a unit q).
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// use obscura_core::linalg::Vector3;
    /// let q = UnitQuaternion::exp(&Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2));
    /// assert!((q.rotate(&Vector3::new(1.0, 0.0, 0.0)) - Vector3::new(0.0, 1.0, 0.0)).amax() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn rotate(&self, v: &Vector3<S>) -> Vector3<S> {
        let u = self.vector();
        let t = u.cross(v) * S::TWO;
        v + t * self.w + u.cross(&t)
    }

    /// The rotation angle θ = 2·atan2(‖v‖, |w|) ∈ [0, π] (radians).
    ///
    /// Scale-invariant and finite for every finite non-zero q (hard-cases ROT-5: where
    /// 2·acos(w) is NaN for w rounded above 1, this is exact). ‖v‖ is computed with scaling.
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// use obscura_core::linalg::Vector3;
    /// let q = UnitQuaternion::exp(&Vector3::new(0.0, 3.0, 0.0f64));
    /// assert!((q.angle() - 3.0).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn angle(&self) -> S {
        S::TWO * norm(&self.vector()).atan2(self.w.abs())
    }

    /// The angle (radians, in [0, π]) of the rotation taking `self` to `other`
    /// (the angle of self* · other).
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// use obscura_core::linalg::Vector3;
    /// let a = UnitQuaternion::exp(&Vector3::new(0.5, 0.0, 0.0f64));
    /// let b = UnitQuaternion::exp(&Vector3::new(-0.5, 0.0, 0.0));
    /// assert!((a.angle_to(&b) - 1.0).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn angle_to(&self, other: &Self) -> S {
        self.conjugate().compose(other).angle()
    }

    /// The same rotation with w ≥ 0 (the canonical sign of the double cover). When w = 0
    /// exactly, the first non-zero of (x, y, z) is made positive.
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// let q = UnitQuaternion::try_new(-0.6, 0.0, 0.8, 0.0f64)?.canonical();
    /// assert!(q.w() > 0.0 && q.y() < 0.0);
    /// assert!((q.w() - 0.6).abs() < 1e-15 && (q.y() + 0.8).abs() < 1e-15);
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    #[must_use]
    pub fn canonical(&self) -> Self {
        let lead = if self.w != S::ZERO {
            self.w
        } else if self.x != S::ZERO {
            self.x
        } else if self.y != S::ZERO {
            self.y
        } else {
            self.z
        };
        if lead < S::ZERO { -*self } else { *self }
    }

    /// `true` when every component is finite (always, for values built from finite input).
    #[inline]
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.w.is_finite() && self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }

    /// Checks the components of an unvalidated quaternion without changing them: they must be
    /// finite with ‖q‖ within `tol` of 1.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite component, [`Error::InvalidParameter`] when
    /// |‖q‖ − 1| > tol.
    ///
    /// ```
    /// use obscura_core::{Error, UnitQuaternion};
    /// assert!(UnitQuaternion::try_from_unit(0.6, 0.8, 0.0, 0.0, 1e-12f64).is_ok());
    /// assert_eq!(UnitQuaternion::try_from_unit(0.6, 0.6, 0.0, 0.0, 1e-12f64), Err(Error::InvalidParameter));
    /// ```
    pub fn try_from_unit(w: S, x: S, y: S, z: S, tol: S) -> Result<Self> {
        let q = Self::new_unchecked(w, x, y, z);
        if !q.is_finite() {
            return Err(Error::NotFinite);
        }
        if !((q.norm() - S::ONE).abs() <= tol) {
            return Err(Error::InvalidParameter);
        }
        Ok(q)
    }
}

impl<S: Real> Neg for UnitQuaternion<S> {
    type Output = Self;
    /// −q: the same rotation, the other sheet of the double cover.
    #[inline]
    fn neg(self) -> Self {
        Self::new_unchecked(-self.w, -self.x, -self.y, -self.z)
    }
}

impl<S: Real> Mul for UnitQuaternion<S> {
    type Output = Self;
    /// The Hamilton product, as [`UnitQuaternion::compose`].
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        self.compose(&rhs)
    }
}

impl<S: Real> Mul<Vector3<S>> for UnitQuaternion<S> {
    type Output = Vector3<S>;
    /// q·v·q*, as [`UnitQuaternion::rotate`].
    #[inline]
    fn mul(self, rhs: Vector3<S>) -> Vector3<S> {
        self.rotate(&rhs)
    }
}

impl<S: Real> Mul<Point3<S>> for UnitQuaternion<S> {
    type Output = Point3<S>;
    /// The point rotated about the origin.
    #[inline]
    fn mul(self, rhs: Point3<S>) -> Point3<S> {
        Point3::from(self.rotate(&rhs.coords))
    }
}

//! [`Rotation3`]: a rotation of 3-space as an orthonormal matrix with determinant +1.
//!
//! This file holds the type, its group operations and conversions. The exponential and
//! logarithm are in `rotation3_exp_log.rs`, validation and re-orthonormalisation in
//! `orthonormal.rs`, the Jacobians in `jacobian.rs`.

use core::ops::Mul;

use crate::linalg::{Matrix3, Point3, Vector3};
use crate::math::Real;
use crate::rotation::UnitQuaternion;

/// A rotation of 3-space: an orthonormal 3×3 matrix with determinant +1.
///
/// Every constructor either proves the matrix is a rotation (to the working precision: the
/// orthonormality defect ‖RᵀR − I‖_F of a fresh rotation is ≤ 2ε near the identity and
/// ≤ ≈ 17ε near θ = π, where the entries are sums of O(1) terms) or returns an error;
/// [`Rotation3::from_matrix_unchecked`] states its precondition instead.
///
/// **Renormalisation policy.** A product of rotations is the rounded matrix product; each one
/// adds a rounding-level error (≈ 1ε) to the defect. Code that chains many products calls
/// [`Rotation3::renormalize`] at least every [`Rotation3::RENORMALIZE_INTERVAL`] products and
/// before using the result: renormalize() leaves a defect ≤ 8ε (9.5e-7 in f32), so after 10⁶
/// products the defect is ≤ 1e-6 in f32 and ≤ 1e-14 in f64 (hard-cases ROT-8), and the result
/// is the polar factor (nearest rotation) of the drifted product. Single products, inverses
/// and conversions need no renormalisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation3<S: Real> {
    matrix: Matrix3<S>,
}

impl<S: Real> Default for Rotation3<S> {
    /// The identity.
    fn default() -> Self {
        Self::identity()
    }
}

impl<S: Real> Rotation3<S> {
    /// Number of products after which a chain should call [`Rotation3::renormalize`] (see the
    /// renormalisation policy in the type's docs). Between two calls the defect grows from
    /// ≤ 8ε by ≈ 1ε per product (measured: ≤ 24ε over 10⁶ products in f32 and f64), far from
    /// anything that affects a rotated point; each call costs about two products.
    pub const RENORMALIZE_INTERVAL: usize = 16;

    /// The identity rotation.
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// let r = Rotation3::<f64>::identity();
    /// assert_eq!(r.angle(), 0.0);
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self {
            matrix: Matrix3::identity(),
        }
    }

    /// Wraps a matrix without checking it.
    ///
    /// Precondition: `m` is orthonormal with determinant +1 to the working precision
    /// (‖mᵀm − I‖_F of a few ε), e.g. a matrix this crate produced. Anything else gives a value
    /// that is not a rotation and for which the documented accuracy of every method is void
    /// (nothing panics). Use [`Rotation3::try_from_matrix`] or
    /// [`Rotation3::try_nearest_rotation`] for other matrices.
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Matrix3;
    /// // A quarter turn about z, exactly representable.
    /// let m = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    /// let r = Rotation3::<f64>::from_matrix_unchecked(m);
    /// assert!((r.angle() - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub const fn from_matrix_unchecked(m: Matrix3<S>) -> Self {
        Self { matrix: m }
    }

    /// The orthonormal matrix R (acting on column vectors: x ↦ Rx).
    #[inline]
    #[must_use]
    pub const fn matrix(&self) -> &Matrix3<S> {
        &self.matrix
    }

    /// The inverse rotation Rᵀ (bit-exact transpose, never fails).
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let r = Rotation3::exp(&Vector3::new(0.1, -0.2, 0.3));
    /// assert_eq!(*r.inverse().matrix(), r.matrix().transpose());
    /// ```
    #[inline]
    #[must_use]
    pub fn inverse(&self) -> Self {
        Self {
            matrix: self.matrix.transpose(),
        }
    }

    /// `self ∘ rhs`, the rotation that applies `rhs` first: the matrix product R·R_rhs
    /// (no renormalisation; see the type's policy).
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let a = Rotation3::exp(&Vector3::new(0.0, 0.0, 0.5f64));
    /// let b = Rotation3::exp(&Vector3::new(0.0, 0.0, 0.25));
    /// assert!((a.compose(&b).angle() - 0.75).abs() < 1e-15);
    /// assert_eq!(a.compose(&b), a * b);
    /// ```
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self {
            matrix: self.matrix * rhs.matrix,
        }
    }

    /// R·v.
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let r = Rotation3::exp(&Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2));
    /// let v = r.rotate(&Vector3::new(1.0, 0.0, 0.0));
    /// assert!((v - Vector3::new(0.0, 1.0, 0.0)).amax() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn rotate(&self, v: &Vector3<S>) -> Vector3<S> {
        self.matrix * v
    }

    /// Rᵀ·v, the inverse rotation applied to `v` (without forming the inverse).
    #[inline]
    #[must_use]
    pub fn inverse_rotate(&self, v: &Vector3<S>) -> Vector3<S> {
        self.matrix.tr_mul(v)
    }

    /// The rotation angle θ ∈ [0, π] (radians), computed as 2·atan2(‖v‖, |w|) from the
    /// largest-pivot quaternion: accurate near 0 and near π, where acos((tr R − 1)/2) is not
    /// (hard-cases ROT-2, ROT-5).
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let r = Rotation3::exp(&Vector3::new(1e-9, 0.0, 0.0f64));
    /// assert!((r.angle() - 1e-9).abs() < 1e-24);
    /// ```
    #[inline]
    #[must_use]
    pub fn angle(&self) -> S {
        self.to_quaternion().angle()
    }

    /// The angle (radians, in [0, π]) of the rotation taking `self` to `other`, i.e. of
    /// self⁻¹ ∘ other: the geodesic distance on SO(3).
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let a = Rotation3::exp(&Vector3::new(0.0, 0.3, 0.0f64));
    /// let b = Rotation3::exp(&Vector3::new(0.0, -0.2, 0.0));
    /// assert!((a.angle_to(&b) - 0.5).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn angle_to(&self, other: &Self) -> S {
        // Rᵀ_self · R_other without forming the transpose.
        let rel = Self {
            matrix: self.matrix.tr_mul(&other.matrix),
        };
        rel.angle()
    }

    /// The unit quaternion of this rotation (largest-pivot method, w ≥ 0); see
    /// [`UnitQuaternion::from_rotation`].
    #[inline]
    #[must_use]
    pub fn to_quaternion(&self) -> UnitQuaternion<S> {
        UnitQuaternion::from_rotation(self)
    }

    /// The rotation of a unit quaternion; see [`UnitQuaternion::to_rotation`].
    ///
    /// ```
    /// use obscura_core::{Rotation3, UnitQuaternion};
    /// let q = UnitQuaternion::try_new(0.0, 0.0, 0.0, 1.0f64)?; // a half-turn about z
    /// let r = Rotation3::from_quaternion(&q);
    /// assert_eq!(r.matrix()[(0, 0)], -1.0);
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    #[inline]
    #[must_use]
    pub fn from_quaternion(q: &UnitQuaternion<S>) -> Self {
        q.to_rotation()
    }

    /// `true` when every entry is finite (always, for values built from finite input).
    #[inline]
    #[must_use]
    pub fn is_finite(&self) -> bool {
        crate::linalg::all_finite(&self.matrix)
    }
}

impl<S: Real> Mul for Rotation3<S> {
    type Output = Self;
    /// Composition, as [`Rotation3::compose`].
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        self.compose(&rhs)
    }
}

impl<S: Real> Mul<Vector3<S>> for Rotation3<S> {
    type Output = Vector3<S>;
    /// R·v, as [`Rotation3::rotate`].
    #[inline]
    fn mul(self, rhs: Vector3<S>) -> Vector3<S> {
        self.rotate(&rhs)
    }
}

impl<S: Real> Mul<Point3<S>> for Rotation3<S> {
    type Output = Point3<S>;
    /// R·p (a rotation about the origin).
    #[inline]
    fn mul(self, rhs: Point3<S>) -> Point3<S> {
        Point3::from(self.rotate(&rhs.coords))
    }
}

impl<S: Real> From<UnitQuaternion<S>> for Rotation3<S> {
    #[inline]
    fn from(q: UnitQuaternion<S>) -> Self {
        q.to_rotation()
    }
}

impl<S: Real> From<Rotation3<S>> for Matrix3<S> {
    #[inline]
    fn from(r: Rotation3<S>) -> Self {
        r.matrix
    }
}

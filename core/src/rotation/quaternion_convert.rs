//! Conversions of [`UnitQuaternion`]: to and from rotation matrices (largest-pivot method) and
//! rotation vectors (exp and log), and axis–angle.

use crate::error::{Error, Result};
use crate::linalg::{Matrix3, Vector3, Vector4, all_finite, norm, try_normalize};
use crate::math::{Real, c};
use crate::rotation::coefficients::sinc;
use crate::rotation::rotation3_exp_log::identity_axis;
use crate::rotation::{Rotation3, UnitQuaternion};

impl<S: Real> UnitQuaternion<S> {
    /// The quaternion of a rotation matrix by the largest-pivot method (Shepperd 1978; as in
    /// Ceres' `RotationMatrixToQuaternion` and Eigen), with w ≥ 0.
    ///
    /// Of the four quantities 4w² = 1 + tr R, 4x² = 1 + R₀₀ − R₁₁ − R₂₂, 4y², 4z², the largest
    /// (≥ 1) gives its component by a square root; the other three come from sums and
    /// differences of off-diagonal pairs divided by that component (≥ ½). Nothing divides by a
    /// small number, so half-turns and trace ≈ −1 are exact to a few ε (hard-cases ROT-4),
    /// where the trace-only formula divides 0 by 0. The result is renormalised.
    ///
    /// ```
    /// use obscura_core::{Rotation3, UnitQuaternion};
    /// use obscura_core::linalg::Vector3;
    /// // A half-turn about (0.6, 0.8, 0): trace = −1, w = 0.
    /// let r = Rotation3::from_axis_angle(&Vector3::new(0.6, 0.8, 0.0), core::f64::consts::PI)?;
    /// let q = UnitQuaternion::from_rotation(&r);
    /// assert!(q.w().abs() < 1e-15 && (q.x().abs() - 0.6).abs() < 1e-15);
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    #[must_use]
    pub fn from_rotation(r: &Rotation3<S>) -> Self {
        Self::from_matrix_pivot(r.matrix())
    }

    /// The largest-pivot quaternion of a (near-)orthonormal matrix, canonical sign, normalised.
    pub(crate) fn from_matrix_pivot(m: &Matrix3<S>) -> Self {
        let e = |i: usize, j: usize| m[(i, j)];
        let (m00, m11, m22) = (e(0, 0), e(1, 1), e(2, 2));
        let trace = m00 + m11 + m22;
        let quarter = c::<S>(0.25);
        let raw = if trace >= m00 && trace >= m11 && trace >= m22 {
            let w = S::HALF * (S::ONE + trace).sqrt();
            let k = quarter / w;
            Vector4::new(
                w,
                (e(2, 1) - e(1, 2)) * k,
                (e(0, 2) - e(2, 0)) * k,
                (e(1, 0) - e(0, 1)) * k,
            )
        } else if m00 >= m11 && m00 >= m22 {
            let x = S::HALF * (S::ONE + m00 - m11 - m22).sqrt();
            let k = quarter / x;
            Vector4::new(
                (e(2, 1) - e(1, 2)) * k,
                x,
                (e(0, 1) + e(1, 0)) * k,
                (e(0, 2) + e(2, 0)) * k,
            )
        } else if m11 >= m22 {
            let y = S::HALF * (S::ONE - m00 + m11 - m22).sqrt();
            let k = quarter / y;
            Vector4::new(
                (e(0, 2) - e(2, 0)) * k,
                (e(0, 1) + e(1, 0)) * k,
                y,
                (e(1, 2) + e(2, 1)) * k,
            )
        } else {
            let z = S::HALF * (S::ONE - m00 - m11 + m22).sqrt();
            let k = quarter / z;
            Vector4::new(
                (e(1, 0) - e(0, 1)) * k,
                (e(0, 2) + e(2, 0)) * k,
                (e(1, 2) + e(2, 1)) * k,
                z,
            )
        };
        let raw = if raw.x < S::ZERO { -raw } else { raw };
        match try_normalize(&raw) {
            Ok(v) => Self::new_unchecked(v.x, v.y, v.z, v.w),
            // Only for non-finite entries, which a Rotation3 built from finite input never has.
            Err(_) => Self::new_unchecked(raw.x, raw.y, raw.z, raw.w),
        }
    }

    /// The rotation matrix of q (assumed unit):
    ///
    /// ```text
    /// ⎡1 − 2(y² + z²)   2(xy − wz)      2(xz + wy)  ⎤
    /// ⎢2(xy + wz)       1 − 2(x² + z²)  2(yz − wx)  ⎥
    /// ⎣2(xz − wy)       2(yz + wx)      1 − 2(x² + y²)⎦
    /// ```
    ///
    /// ```
    /// use obscura_core::{Rotation3, UnitQuaternion};
    /// use obscura_core::linalg::Vector3;
    /// let r = Vector3::new(0.3, 0.2, -0.1);
    /// let a = UnitQuaternion::exp(&r).to_rotation();
    /// let b = Rotation3::exp(&r);
    /// assert!((a.matrix() - b.matrix()).amax() < 1e-15);
    /// ```
    #[must_use]
    pub fn to_rotation(&self) -> Rotation3<S> {
        let (w, x, y, z) = (self.w(), self.x(), self.y(), self.z());
        let two = S::TWO;
        let (xx, yy, zz) = (x * x, y * y, z * z);
        let (xy, xz, yz) = (x * y, x * z, y * z);
        let (wx, wy, wz) = (w * x, w * y, w * z);
        Rotation3::from_matrix_unchecked(Matrix3::new(
            S::ONE - two * (yy + zz),
            two * (xy - wz),
            two * (xz + wy),
            two * (xy + wz),
            S::ONE - two * (xx + zz),
            two * (yz - wx),
            two * (xz - wy),
            two * (yz + wx),
            S::ONE - two * (xx + yy),
        ))
    }

    /// The exponential map: q = (cos(θ/2), sin(θ/2)·r/θ) for the rotation vector r (θ = |r|),
    /// with sin(θ/2)/θ = ½·sinc(θ/2) evaluated stably, so exp(0) = (1, 0, 0, 0) exactly and
    /// subnormal r keep their digits.
    ///
    /// Domain: finite r; a non-finite r propagates NaN (use [`UnitQuaternion::try_exp`]).
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// use obscura_core::linalg::Vector3;
    /// let q = UnitQuaternion::exp(&Vector3::new(0.0, 0.0, core::f64::consts::PI));
    /// assert!(q.w().abs() < 1e-16 && (q.z() - 1.0).abs() < 1e-16);
    /// ```
    ///
    /// A finite r whose length overflows is the rotation by `MAX` about r/|r|, as in
    /// [`Rotation3::exp`].
    #[must_use]
    pub fn exp(r: &Vector3<S>) -> Self {
        let theta = norm(r);
        if !theta.is_finite()
            && let Ok(n) = try_normalize(r)
        {
            let (s, c) = (S::MAX * S::HALF).sin_cos();
            return Self::new_unchecked(c, n.x * s, n.y * s, n.z * s);
        }
        let half = theta * S::HALF;
        let k = S::HALF * sinc(half);
        Self::new_unchecked(half.cos(), r.x * k, r.y * k, r.z * k)
    }

    /// [`UnitQuaternion::exp`] for unvalidated input.
    ///
    /// # Errors
    /// [`Error::NotFinite`] if a component of `r` is NaN or ±∞.
    ///
    /// ```
    /// use obscura_core::{Error, UnitQuaternion};
    /// use obscura_core::linalg::Vector3;
    /// assert!(UnitQuaternion::try_exp(&Vector3::new(0.0, 1.0, 0.0f32)).is_ok());
    /// assert_eq!(UnitQuaternion::try_exp(&Vector3::new(0.0, f32::INFINITY, 0.0)), Err(Error::NotFinite));
    /// ```
    pub fn try_exp(r: &Vector3<S>) -> Result<Self> {
        if !all_finite(r) {
            return Err(Error::NotFinite);
        }
        Ok(Self::exp(r))
    }

    /// The logarithm: the rotation vector r = θn̂, θ = 2·atan2(‖v‖, |w|) ∈ [0, π], of the
    /// shorter of the two rotations q and −q represent (so log(q) = log(−q)).
    ///
    /// r = (θ/‖v‖)·sign(w)·v, with θ/‖v‖ → 2/|w| as v → 0; accurate to a few ulp relative to θ
    /// for all angles (hard-cases ROT-2, ROT-3) and scale-invariant in q.
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// use obscura_core::linalg::Vector3;
    /// let r = Vector3::new(-1e-7, 2e-7, 0.0);
    /// assert!((UnitQuaternion::exp(&r).log() - r).amax() < 1e-22);
    /// ```
    #[must_use]
    pub fn log(&self) -> Vector3<S> {
        let v = self.vector();
        let n = norm(&v);
        let w = self.w();
        if n == S::ZERO {
            return Vector3::zeros();
        }
        let k = S::TWO * n.atan2(w.abs()) / n;
        let k = if w < S::ZERO { -k } else { k };
        v * k
    }

    /// The rotation by `angle` (radians) about `axis` (normalised here).
    ///
    /// # Errors
    /// [`Error::ZeroVector`] for a zero axis, [`Error::NotFinite`] for a non-finite axis or
    /// angle.
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// use obscura_core::linalg::Vector3;
    /// let q = UnitQuaternion::from_axis_angle(&Vector3::new(0.0, 3.0, 0.0), 1.0)?;
    /// assert!((q.w() - 0.5f64.cos()).abs() < 1e-16 && (q.y() - 0.5f64.sin()).abs() < 1e-16);
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn from_axis_angle(axis: &Vector3<S>, angle: S) -> Result<Self> {
        let n = try_normalize(axis)?;
        if !angle.is_finite() {
            return Err(Error::NotFinite);
        }
        let half = angle * S::HALF;
        let s = half.sin();
        Ok(Self::new_unchecked(half.cos(), n.x * s, n.y * s, n.z * s))
    }

    /// The unit axis and the angle θ ∈ [0, π] (radians) of the shorter rotation. For the
    /// identity the axis is the x axis (1, 0, 0). Scale-invariant in q.
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// let q = UnitQuaternion::new_unchecked(1.0 + f32::EPSILON, 1e-8, 0.0, 0.0);
    /// let (axis, angle) = q.axis_angle();
    /// assert_eq!(axis.x, 1.0);
    /// assert!((angle - 2e-8).abs() < 2e-14);
    /// ```
    #[must_use]
    pub fn axis_angle(&self) -> (Vector3<S>, S) {
        let v = if self.w() < S::ZERO {
            -self.vector()
        } else {
            self.vector()
        };
        let angle = self.angle();
        match try_normalize(&v) {
            Ok(axis) => (axis, angle),
            Err(_) => (identity_axis(), angle),
        }
    }
}

impl<S: Real> From<Rotation3<S>> for UnitQuaternion<S> {
    #[inline]
    fn from(r: Rotation3<S>) -> Self {
        Self::from_rotation(&r)
    }
}

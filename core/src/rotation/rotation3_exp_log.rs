//! The exponential and logarithm of SO(3) for [`Rotation3`]: rotation vector ↔ matrix, and the
//! axis–angle constructors built on them.

use crate::error::{Error, Result};
use crate::linalg::{Matrix3, Vector3, all_finite, norm, try_normalize};
use crate::math::{Real, c};
use crate::rotation::Rotation3;
use crate::rotation::coefficients::{SERIES_MAX_ANGLE, sinc, versine_sq};

/// The axis reported for the identity (angle 0) by the axis–angle accessors: the x axis.
#[inline]
pub(crate) fn identity_axis<S: Real>() -> Vector3<S> {
    Vector3::new(S::ONE, S::ZERO, S::ZERO)
}

/// θ = |r| and, for θ > [`SERIES_MAX_ANGLE`], the unit axis r/θ (θ > 2, so the division is safe
/// and exact to rounding); for small θ the axis is unused and returned as r itself. A finite r
/// whose length overflows gets θ = `MAX` and the axis of [`try_normalize`] (see
/// [`Rotation3::exp`]); a non-finite r propagates NaN.
#[inline]
pub(crate) fn angle_axis<S: Real>(r: &Vector3<S>) -> (S, Vector3<S>) {
    let theta = norm(r);
    if theta <= c::<S>(SERIES_MAX_ANGLE) {
        (theta, *r)
    } else if theta.is_finite() {
        (theta, r.map(|x| x / theta))
    } else {
        match try_normalize(r) {
            Ok(axis) => (S::MAX, axis),
            Err(_) => (theta, r.map(|x| x / theta)),
        }
    }
}

/// I + a·\[u\]ₓ + b·\[u\]ₓ², with \[u\]ₓ² = uuᵀ − |u|²I written without the |u|² cancellation on the
/// diagonal: (uuᵀ − |u|²I)ᵢᵢ = −(uⱼ² + uₖ²).
#[inline]
fn rodrigues<S: Real>(u: &Vector3<S>, a: S, b: S) -> Matrix3<S> {
    let (x, y, z) = (u.x, u.y, u.z);
    let (bxy, bxz, byz) = (b * x * y, b * x * z, b * y * z);
    let (ax, ay, az) = (a * x, a * y, a * z);
    Matrix3::new(
        S::ONE - b * (y * y + z * z),
        bxy - az,
        bxz + ay,
        bxy + az,
        S::ONE - b * (x * x + z * z),
        byz - ax,
        bxz - ay,
        byz + ax,
        S::ONE - b * (x * x + y * y),
    )
}

/// The Rodrigues matrix of a unit axis `n` and an angle θ:
/// R = I + sin θ \[n\]ₓ + 2 sin²(θ/2) \[n\]ₓ² (1 − cos θ in the half-angle form, which does not
/// cancel for small θ). Valid for every finite θ.
#[inline]
pub(crate) fn rodrigues_unit_axis<S: Real>(n: &Vector3<S>, theta: S) -> Matrix3<S> {
    let s_half = (theta * S::HALF).sin();
    rodrigues(n, theta.sin(), S::TWO * s_half * s_half)
}

impl<S: Real> Rotation3<S> {
    /// The exponential map: the rotation by θ = |r| about r/|r| (Rodrigues),
    ///
    /// ```text
    /// R = I + A(θ)[r]ₓ + B(θ)[r]ₓ²,   A = sin θ/θ,  B = (1 − cos θ)/θ²,
    /// ```
    ///
    /// with A and B evaluated stably (Taylor branch of A where it is exact, B = ½A(θ/2)²; see
    /// [`crate::rotation::coefficients`]), so the second-order term is kept even in f32 at
    /// θ = 1e-4 (hard-cases ROT-1). exp(0) is the identity bit for bit; subnormal r gives
    /// I + \[r\]ₓ without NaN. For θ > [`SERIES_MAX_ANGLE`] the unit axis r/θ is used, so no
    /// product of components can overflow for any finite r.
    ///
    /// Domain: finite r (any magnitude). A non-finite r propagates NaN into the matrix; use
    /// [`Rotation3::try_exp`] for unvalidated input.
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::{Matrix3, Vector3};
    /// assert_eq!(*Rotation3::<f32>::exp(&Vector3::zeros()).matrix(), Matrix3::identity());
    /// let r = Rotation3::exp(&Vector3::new(0.0, 0.0, core::f64::consts::PI / 3.0));
    /// assert!((r.matrix()[(1, 0)] - 0.75f64.sqrt()).abs() < 1e-15);
    /// ```
    ///
    /// A finite r whose length overflows (|r| > `MAX`, possible for components near `MAX`) is
    /// the rotation by `MAX` about r/|r|: the length itself is not representable, and at that
    /// magnitude θ mod 2π has no significant digit, so every angle is within its rounding; the
    /// result is still a rotation, never NaN.
    #[must_use]
    pub fn exp(r: &Vector3<S>) -> Self {
        let (theta, axis) = angle_axis(r);
        let matrix = if theta <= c::<S>(SERIES_MAX_ANGLE) {
            rodrigues(r, sinc(theta), versine_sq(theta))
        } else {
            rodrigues_unit_axis(&axis, theta)
        };
        Self::from_matrix_unchecked(matrix)
    }

    /// [`Rotation3::exp`] for unvalidated input.
    ///
    /// # Errors
    /// [`Error::NotFinite`] if a component of `r` is NaN or ±∞.
    ///
    /// ```
    /// use obscura_core::{Error, Rotation3};
    /// use obscura_core::linalg::Vector3;
    /// assert!(Rotation3::try_exp(&Vector3::new(0.1, 0.2, 0.3)).is_ok());
    /// assert_eq!(Rotation3::try_exp(&Vector3::new(f64::NAN, 0.0, 0.0)), Err(Error::NotFinite));
    /// ```
    pub fn try_exp(r: &Vector3<S>) -> Result<Self> {
        if !all_finite(r) {
            return Err(Error::NotFinite);
        }
        Ok(Self::exp(r))
    }

    /// The logarithm: the rotation vector r = θn̂ with θ ∈ [0, π] and exp(r) = R.
    ///
    /// Computed through the largest-pivot (Shepperd) quaternion q = (w, v) with w ≥ 0 and
    /// r = 2·atan2(‖v‖, w)·v/‖v‖, which is accurate to a few ulp relative to θ near 0 (where
    /// acos((tr − 1)/2) loses everything, hard-cases ROT-2) and near π, with the correct sign
    /// just below π (ROT-3). At exactly θ = π either of the two opposite vectors may be
    /// returned. The identity gives the zero vector.
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let r = Vector3::new(1e-6, 2e-6, 3e-6) / 14f64.sqrt();
    /// let back = Rotation3::exp(&r).log();
    /// assert!((back - r).norm() <= 1e-12 * 1e-6);
    /// ```
    #[must_use]
    pub fn log(&self) -> Vector3<S> {
        self.to_quaternion().log()
    }

    /// The rotation by `angle` (radians, right-hand rule) about `axis` (any non-zero length; it
    /// is normalised): R = I + sin θ\[n\]ₓ + 2sin²(θ/2)\[n\]ₓ².
    ///
    /// # Errors
    /// [`Error::ZeroVector`] for a zero axis, [`Error::NotFinite`] for a non-finite axis or
    /// angle.
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let r = Rotation3::from_axis_angle(&Vector3::new(0.0, 0.0, 2.0), 0.5)?;
    /// assert!((r.log() - Vector3::new(0.0, 0.0, 0.5)).amax() < 1e-15);
    /// assert!(Rotation3::from_axis_angle(&Vector3::zeros(), 0.5).is_err());
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn from_axis_angle(axis: &Vector3<S>, angle: S) -> Result<Self> {
        let n = try_normalize(axis)?;
        if !angle.is_finite() {
            return Err(Error::NotFinite);
        }
        Ok(Self::from_matrix_unchecked(rodrigues_unit_axis(&n, angle)))
    }

    /// The unit axis and the angle θ ∈ [0, π] (radians) of the rotation. For the identity the
    /// axis is the x axis (1, 0, 0) and the angle 0; at θ = π the axis sign is arbitrary.
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let (axis, angle) = Rotation3::exp(&Vector3::new(0.0, -0.4, 0.0f64)).axis_angle();
    /// assert!((axis - Vector3::new(0.0, -1.0, 0.0)).amax() < 1e-15);
    /// assert!((angle - 0.4).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn axis_angle(&self) -> (Vector3<S>, S) {
        self.to_quaternion().axis_angle()
    }
}

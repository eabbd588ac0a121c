//! Jacobians of the SO(3) exponential for the rotation-vector parametrisation (OpenCV's rvec),
//! for the camera projection pipeline and the Levenberg–Marquardt calibrator.
//!
//! Conventions: the *right* Jacobian J_r(r) is defined by exp(r + δ) = exp(r)·exp(J_r(r)·δ) +
//! O(|δ|²). Closed form (Chirikjian; Barfoot, *State Estimation for Robotics*, §7.1.3):
//!
//! ```text
//! J_r(r)  = I − B(θ)[r]ₓ + C(θ)[r]ₓ²        = A·I + C·rrᵀ − B·[r]ₓ
//! J_r⁻¹(r) = I + ½[r]ₓ + D(θ)[r]ₓ²          = E·I + D·rrᵀ + ½[r]ₓ
//! ∂(exp(r)·p)/∂r = −exp(r)·[p]ₓ·J_r(r)
//! ```
//!
//! with A, B, C, D, E the coefficients of [`crate::rotation::coefficients`]. Both are entire
//! (J_r) or analytic for θ < 2π (J_r⁻¹) functions of r: nothing is singular at θ = 0 or θ = π,
//! and the evaluation below has no cancellation anywhere (series for θ ≤ 2, unit-axis forms
//! with 1 − A ≥ 0.54 and 1 − E ≥ 0.35 above).

use crate::error::{Error, Result};
use crate::linalg::{Matrix3, Vector3, all_finite, norm, skew};
use crate::math::{Real, c};
use crate::rotation::Rotation3;
use crate::rotation::coefficients::{
    SERIES_MAX_ANGLE, half_cot_half, jr_inv_coef, sinc, sine_defect, versine_sq,
};
use crate::rotation::rotation3_exp_log::angle_axis;

/// α·I + β·uuᵀ + γ·\[u\]ₓ.
#[inline]
fn iso_outer_skew<S: Real>(u: &Vector3<S>, alpha: S, beta: S, gamma: S) -> Matrix3<S> {
    let bu = u * beta;
    let mut m = bu * u.transpose() + skew(u) * gamma;
    for i in 0..3 {
        m[(i, i)] += alpha;
    }
    m
}

impl<S: Real> Rotation3<S> {
    /// The right Jacobian J_r(r) of SO(3) at the rotation vector r:
    /// exp(r + δ) ≈ exp(r)·exp(J_r(r)δ). J_r(0) = I; accurate to a few ulp for every finite r
    /// (no cancellation at θ → 0, nothing singular at θ = π).
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::{Matrix3, Vector3};
    /// assert_eq!(Rotation3::<f64>::right_jacobian(&Vector3::zeros()), Matrix3::identity());
    /// // J_r(r)·r = r for every r.
    /// let r = Vector3::new(0.3, -1.2, 2.0);
    /// assert!((Rotation3::right_jacobian(&r) * r - r).amax() < 1e-15);
    /// ```
    #[must_use]
    pub fn right_jacobian(r: &Vector3<S>) -> Matrix3<S> {
        // θ = MAX for a finite r whose length overflows, as in `Rotation3::exp`.
        let (theta, axis) = angle_axis(r);
        if theta <= c::<S>(SERIES_MAX_ANGLE) {
            // A·I + C·rrᵀ − B·[r]ₓ
            iso_outer_skew(r, sinc(theta), sine_defect(theta), -versine_sq(theta))
        } else {
            // A·I + (1 − A)·nnᵀ − (1 − cos θ)/θ·[n]ₓ, n = r/θ.
            let n = axis;
            let a = sinc(theta);
            let s_half = (theta * S::HALF).sin();
            let b_theta = S::TWO * s_half * s_half / theta;
            iso_outer_skew(&n, a, S::ONE - a, -b_theta)
        }
    }

    /// The inverse right Jacobian J_r⁻¹(r) = I + ½\[r\]ₓ + D(θ)\[r\]ₓ², the Jacobian of the
    /// logarithm: log(exp(r)·exp(δ)) ≈ r + J_r⁻¹(r)δ. Defined for θ = |r| < 2π.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite r; [`Error::OutsideValidRegion`] for θ ≥ 2π (the
    /// Jacobian of the log does not exist there; reduce r with `Rotation3::exp(r).log()`).
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::{Matrix3, Vector3};
    /// let r = Vector3::new(0.5, 1.0, -2.5);
    /// let j = Rotation3::right_jacobian(&r);
    /// let j_inv = Rotation3::try_right_jacobian_inverse(&r)?;
    /// assert!((j * j_inv - Matrix3::identity()).amax() < 1e-14);
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn try_right_jacobian_inverse(r: &Vector3<S>) -> Result<Matrix3<S>> {
        if !all_finite(r) {
            return Err(Error::NotFinite);
        }
        let theta = norm(r);
        let m = if theta <= c::<S>(SERIES_MAX_ANGLE) {
            // E·I + D·rrᵀ + ½[r]ₓ with E = 1 − D·θ².
            let d = jr_inv_coef(theta);
            iso_outer_skew(r, half_cot_half(theta), d, S::HALF)
        } else {
            // E·I + (1 − E)·nnᵀ + (θ/2)·[n]ₓ; E = cos(θ/2)/sinc(θ/2) needs sinc(θ/2) > 0.
            if !(sinc(theta * S::HALF) > S::ZERO) {
                return Err(Error::OutsideValidRegion);
            }
            let n = r.map(|x| x / theta);
            let e = half_cot_half(theta);
            iso_outer_skew(&n, e, S::ONE - e, theta * S::HALF)
        };
        if !all_finite(&m) {
            return Err(Error::OutsideValidRegion);
        }
        Ok(m)
    }

    /// ∂(exp(r)·p)/∂r, the 3×3 Jacobian of a rotated point with respect to the rotation vector
    /// (OpenCV's rvec): −exp(r)·\[p\]ₓ·J_r(r). Exact and stable for every finite r, including
    /// θ = 0 (where it is −\[p\]ₓ) and θ → π.
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let (r, p) = (Vector3::new(0.2, -0.4, 0.9), Vector3::new(1.0, 2.0, 3.0));
    /// let j = Rotation3::exp_jacobian(&r, &p);
    /// // Central difference along r.x.
    /// let h = 1e-6;
    /// let dx = Vector3::new(h, 0.0, 0.0);
    /// let fd = (Rotation3::exp(&(r + dx)).rotate(&p) - Rotation3::exp(&(r - dx)).rotate(&p)) / (2.0 * h);
    /// assert!((j.column(0) - fd).amax() < 1e-8);
    /// ```
    #[must_use]
    pub fn exp_jacobian(r: &Vector3<S>, p: &Vector3<S>) -> Matrix3<S> {
        Self::exp_with_jacobian(r, p).2
    }

    /// The rotation exp(r), the rotated point exp(r)·p and ∂(exp(r)·p)/∂r in one call (the
    /// rotation is computed once; see [`Rotation3::exp_jacobian`]).
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let (r, p) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0));
    /// let (rot, rp, j) = Rotation3::exp_with_jacobian(&r, &p);
    /// assert_eq!(rot, Rotation3::identity());
    /// assert_eq!(rp, p);
    /// // At r = 0: d(Rp)/dr = −[p]ₓ, so a rotation about z moves (1, 0, 0) along +y.
    /// assert_eq!(j[(1, 2)], 1.0);
    /// ```
    #[must_use]
    pub fn exp_with_jacobian(r: &Vector3<S>, p: &Vector3<S>) -> (Self, Vector3<S>, Matrix3<S>) {
        let rot = Self::exp(r);
        let rp = rot.rotate(p);
        let j = -(rot.matrix() * skew(p) * Self::right_jacobian(r));
        (rot, rp, j)
    }
}

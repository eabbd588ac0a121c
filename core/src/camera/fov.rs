//! Field of view ↔ focal length, and angles between rays.
//!
//! A sensor (or image) extent `d` seen through a centred pinhole of focal length `f` subtends
//! the half angle θ with
//!
//! ```text
//! tan θ = d / (2f),     full field of view  FOV = 2θ ∈ (0, π)
//! ```
//!
//! `d` and `f` are in the same unit: millimetres for a physical sensor, pixels for an image
//! (an image of W pixels spans W pixel widths, from the left edge of pixel 0 to the right edge
//! of pixel W − 1). Horizontal, vertical and diagonal fields of view use the width, the height
//! and the diagonal √(w² + h²).
//!
//! ## Near 180° (hard-cases PROJ-3)
//!
//! The naive inverse `f = d / (2·tan(FOV/2))` breaks at the limit: `f32::consts::PI` rounds
//! *above* π, so `PI/2` is above π/2 and `tan(PI/2)` is a large negative number; the focal
//! length comes out negative, silently. This module
//!
//! - rejects every FOV ≥ the scalar's own [`Real::PI`] (compared with `>=` against the
//!   rounded constant), so every accepted FOV is below the true π in both precisions;
//! - computes the focal length as `f = (d/2)·cos θ / sin θ` instead of dividing by `tan θ`:
//!   libm's `cos` reduces its argument with many more bits of π than the working precision, so
//!   `cos θ` is accurate *relative to itself* even when θ is within an ulp of π/2 (where it is
//!   a tiny positive number), whereas the complement `π/2 − θ` formed in working precision
//!   would lose all its digits to the rounding of π/2, and `tan θ` has its pole there;
//! - computes the FOV from a focal length with `atan2(d/2, f)`, which is exact at both limits
//!   (it never exceeds π/2 by more than the rounding of π/2 itself and needs no division).
//!
//! A focal length so small that `2·atan2(d/2, f)` rounds to `PI` (possible in f32, where `PI`
//! is above π) gives a FOV that [`focal_from_fov`] rejects: a round trip then returns
//! [`Error::InvalidParameter`], never a negative or NaN focal length.
//!
//! ## Angles between rays (hard-cases F32-2)
//!
//! [`angle_between`] uses `atan2(‖a × b‖, a · b)` with error-free products, accurate to a few
//! ulp over the whole range [0, π] (`acos(a · b)` returns 0 for f32 unit vectors closer than
//! ≈ 3e-4 rad). [`one_minus_cos`] and [`one_minus_cos_over_sq`] are the small-angle-safe
//! forms of 1 − cos θ and (1 − cos θ)/θ².

use crate::error::{Error, Result};
use crate::linalg::{Vector3, all_finite, max_abs, norm};
use crate::math::Real;
use crate::math::compensated::{diff_of_products, dot3};

/// The full field of view `2·atan2(extent/2, focal)` (radians, in (0, π]) of a centred extent
/// seen at distance `focal` (same unit for both).
///
/// Exact at the limits: the result never exceeds the scalar's `PI` and is never negative. For
/// an extent far below the focal length it may underflow to 0 (the angle is then below the
/// smallest normal number).
///
/// # Errors
/// [`Error::InvalidParameter`] unless `focal > 0` and `extent > 0`, both finite.
///
/// # Examples
/// ```
/// use obscura_core::camera::fov::fov_from_focal;
/// // A 36 mm wide sensor behind a 50 mm lens: 39.6° horizontally.
/// let fov = fov_from_focal(50.0_f64, 36.0).unwrap();
/// assert!((fov.to_degrees() - 39.5977).abs() < 1e-4);
/// // A focal length of half the extent: 90°.
/// let right = fov_from_focal(320.0_f32, 640.0).unwrap();
/// assert!((right - core::f32::consts::FRAC_PI_2).abs() < 1e-6);
/// ```
#[inline]
pub fn fov_from_focal<S: Real>(focal: S, extent: S) -> Result<S> {
    if !is_positive_finite(focal) || !is_positive_finite(extent) {
        return Err(Error::InvalidParameter);
    }
    Ok(S::TWO * (extent * S::HALF).atan2(focal))
}

/// The focal length `(extent/2)·cos θ / sin θ`, θ = `fov`/2, at which a centred `extent`
/// subtends the full angle `fov` (radians); same unit as `extent`.
///
/// Valid for 0 < `fov` < `PI` (the scalar's rounded π, compared with `<`): every accepted FOV
/// is then below the true π, θ is below π/2 and `cos θ > 0`, so the result is positive. The
/// cosine/sine ratio avoids the pole of `tan` at π/2 (see the [module docs](self)).
///
/// # Errors
/// - [`Error::InvalidParameter`] for `fov` ≤ 0, `fov` ≥ `PI`, NaN, or an `extent` that is not
///   positive and finite.
/// - [`Error::NotFinite`] when the focal length overflows (a FOV so small that f > `MAX`), or
///   when the math backend cannot resolve cos θ > 0 this close to π/2 (an approximate backend
///   such as micromath).
///
/// # Examples
/// ```
/// use obscura_core::camera::fov::focal_from_fov;
/// // 90° across 640 px: f = 320 px.
/// let f = focal_from_fov(core::f64::consts::FRAC_PI_2, 640.0).unwrap();
/// assert!((f - 320.0).abs() < 1e-12);
/// // hard-cases PROJ-3: 3.14 rad across 640 px in f32.
/// let f = focal_from_fov(3.14_f32, 640.0).unwrap();
/// assert!((f - 0.2548078).abs() < 1e-4 * 0.2548078);
/// // 180° (or the rounded PI, which is above π in f32) has no focal length.
/// assert!(focal_from_fov(core::f32::consts::PI, 640.0).is_err());
/// ```
#[inline]
pub fn focal_from_fov<S: Real>(fov: S, extent: S) -> Result<S> {
    let valid = fov > S::ZERO && fov < S::PI && is_positive_finite(extent);
    if !valid {
        return Err(Error::InvalidParameter);
    }
    let (sin, cos) = (fov * S::HALF).sin_cos();
    let focal = extent * S::HALF * cos / sin;
    if is_positive_finite(focal) {
        Ok(focal)
    } else {
        Err(Error::NotFinite)
    }
}

/// The horizontal, vertical and diagonal fields of view of a rectangle (radians, each in
/// (0, π]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FieldOfView<S: Real> {
    /// Across the width.
    pub horizontal: S,
    /// Across the height.
    pub vertical: S,
    /// Across the diagonal.
    pub diagonal: S,
}

impl<S: Real> FieldOfView<S> {
    /// The fields of view of a centred `width` × `height` sensor (or image, in pixels) at
    /// focal length `focal`, all in the same unit: `2·atan2(d/2, f)` for d = width, height
    /// and √(width² + height²) (computed with `hypot`, no overflow).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless all three inputs are positive and finite (and the
    /// diagonal does not overflow).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::fov::FieldOfView;
    /// // Full-frame 36 × 24 mm behind a 50 mm lens.
    /// let fov = FieldOfView::try_from_sensor(36.0_f64, 24.0, 50.0).unwrap();
    /// assert!((fov.horizontal.to_degrees() - 39.5977).abs() < 1e-4);
    /// assert!((fov.vertical.to_degrees() - 26.9915).abs() < 1e-4);
    /// assert!((fov.diagonal.to_degrees() - 46.7930).abs() < 1e-4);
    /// ```
    pub fn try_from_sensor(width: S, height: S, focal: S) -> Result<Self> {
        if !is_positive_finite(width) || !is_positive_finite(height) {
            return Err(Error::InvalidParameter);
        }
        Ok(Self {
            horizontal: fov_from_focal(focal, width)?,
            vertical: fov_from_focal(focal, height)?,
            diagonal: fov_from_focal(focal, width.hypot(height))?,
        })
    }
}

/// The angle between two non-zero vectors, `atan2(‖a × b‖, a · b)` ∈ [0, π] (radians).
///
/// Scale-invariant and accurate to a few ulp over the whole range: each cross-product
/// component is a difference of products computed with an error-free product (Kahan), the
/// dot product is compensated, and both vectors are first scaled by powers of two (exactly)
/// so that nothing overflows or underflows. `acos(â · b̂)` would lose everything below
/// ≈ √ε rad (hard-cases F32-2).
///
/// # Errors
/// [`Error::NotFinite`] for a NaN or infinite component, [`Error::ZeroVector`] if either
/// vector is zero.
///
/// # Examples
/// ```
/// use obscura_core::camera::fov::angle_between;
/// use obscura_core::linalg::Vector3;
/// let a = Vector3::new(1.0_f32, 0.0, 0.0);
/// let b = Vector3::new(1.0_f32, 1.0e-5, 0.0);
/// let angle = angle_between(&a, &b).unwrap();
/// assert!((angle - 1.0e-5).abs() <= 1e-6 * 1.0e-5);
/// let opposite = angle_between(&a, &(-a)).unwrap();
/// assert!((opposite - core::f32::consts::PI).abs() < 1e-6);
/// ```
pub fn angle_between<S: Real>(a: &Vector3<S>, b: &Vector3<S>) -> Result<S> {
    if !all_finite(a) || !all_finite(b) {
        return Err(Error::NotFinite);
    }
    let a = scale_by_power_of_two(a)?;
    let b = scale_by_power_of_two(b)?;
    let cross = Vector3::new(
        diff_of_products(a.y, b.z, a.z, b.y),
        diff_of_products(a.z, b.x, a.x, b.z),
        diff_of_products(a.x, b.y, a.y, b.x),
    );
    let dot = dot3([a.x, a.y, a.z], [b.x, b.y, b.z]);
    Ok(norm(&cross).atan2(dot))
}

/// 1 − cos θ computed as 2·sin²(θ/2): no cancellation, accurate to a few ulp for every θ
/// (including 0 and subnormal θ, where it underflows to the correctly rounded 0). NaN in,
/// NaN out.
///
/// # Examples
/// ```
/// use obscura_core::camera::fov::one_minus_cos;
/// // 1 − cos(1e-4) = 5e-9, which `1.0 - 1e-4_f32.cos()` rounds to 0.
/// let v = one_minus_cos(1.0e-4_f32);
/// assert!((v - 5.0e-9).abs() < 1e-6 * 5.0e-9);
/// ```
#[inline]
#[must_use]
pub fn one_minus_cos<S: Real>(theta: S) -> S {
    let s = (theta * S::HALF).sin();
    S::TWO * (s * s)
}

/// (1 − cos θ)/θ² computed as ½·(sin(θ/2)/(θ/2))²; exactly ½ at θ = 0 and for subnormal θ
/// (where sin h = h), accurate to a few ulp on [0, π] (the coefficient of \[n\]ₓ² in Rodrigues'
/// formula with an unnormalised axis, and of many small-angle Jacobians). NaN in, NaN out.
///
/// # Examples
/// ```
/// use obscura_core::camera::fov::one_minus_cos_over_sq;
/// assert_eq!(one_minus_cos_over_sq(0.0_f32), 0.5);
/// // The naive (1 − cos θ)/θ² is 0 at θ = 1e-4 in f32.
/// let v = one_minus_cos_over_sq(1.0e-4_f32);
/// assert!((v - 0.5).abs() < 1e-6);
/// ```
#[inline]
#[must_use]
pub fn one_minus_cos_over_sq<S: Real>(theta: S) -> S {
    let h = theta * S::HALF;
    let sinc = if h == S::ZERO { S::ONE } else { h.sin() / h };
    S::HALF * (sinc * sinc)
}

/// `x > 0` and finite (false for NaN).
#[inline]
pub(crate) fn is_positive_finite<S: Real>(x: S) -> bool {
    x > S::ZERO && x.is_finite()
}

/// `v · 2⁻ᵏ` with 2ᵏ ≤ max|vᵢ| < 2ᵏ⁺¹ (exact: a power-of-two scaling changes no significand
/// bit, barring underflow of components far below the largest, which are then negligible).
///
/// # Errors
/// [`Error::ZeroVector`] for the zero vector (the caller has checked that it is finite).
pub(crate) fn scale_by_power_of_two<S: Real>(v: &Vector3<S>) -> Result<Vector3<S>> {
    let a = max_abs(v);
    if a == S::ZERO {
        return Err(Error::ZeroVector);
    }
    // ulp(a) = 2^(k − p + 1) for normal a; ulp/ε = 2^k exactly. For subnormal a the spacing is
    // MIN_POSITIVE·ε and the scale MIN_POSITIVE, still an exact power of two.
    let scale = a.ulp() / S::EPSILON;
    Ok(v.map(|x| x / scale))
}

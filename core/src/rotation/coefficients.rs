//! The scalar coefficients of the SO(3) exponential and of its Jacobians, evaluated without
//! cancellation or division by zero for every angle.
//!
//! | name            | function                         | at θ = 0 | used by                     |
//! |-----------------|----------------------------------|----------|-----------------------------|
//! | [`sinc`]        | A(θ) = sin θ / θ                 | 1        | exp, quaternion exp, slerp   |
//! | [`versine_sq`]  | B(θ) = (1 − cos θ)/θ²            | 1/2      | exp, right Jacobian          |
//! | [`sine_defect`] | C(θ) = (θ − sin θ)/θ³            | 1/6      | right Jacobian               |
//! | [`jr_inv_coef`] | D(θ) = (1 − (θ/2)·cot(θ/2))/θ²   | 1/12     | inverse right Jacobian       |
//!
//! The naive quotients fail twice: 0/0 at θ = 0, and catastrophic cancellation for small θ
//! (in f32, 1 − cos θ is 0 for θ < 3.5e-4, so the naive B is 0 instead of 1/2 — hard-cases
//! F32-2). Here A uses a Taylor branch only where it is exact to rounding, B is the half-angle
//! form ½·A(θ/2)², which never cancels, and C and D are power series up to
//! [`SERIES_MAX_ANGLE`] and are only needed there (larger angles use unit-axis forms without
//! cancellation, see [`crate::rotation::Rotation3::right_jacobian`]).

use crate::math::{Real, c};

/// Angle (radians) up to which the callers use the rotation-vector form (coefficients times
/// the components of r) and the series of [`sine_defect`] and [`jr_inv_coef`] are used.
///
/// Above it the callers switch to a unit axis n = r/θ with coefficients that do not cancel:
/// 1 − sinc θ ≥ 0.54 and 1 − (θ/2)cot(θ/2) ≥ 0.35 there. Below it the series converge fast:
/// the first omitted terms are below 2⁻⁵⁵ of the sum (the shared checks `obscura_checks::rot`
/// compare every coefficient with 50-digit mpmath values, ≤ 4 ulp on [0, π] including 0 and
/// subnormal θ). Keeping r unnormalised for θ ≤ 2 means subnormal rotation vectors lose nothing and
/// θ² cannot overflow.
pub const SERIES_MAX_ANGLE: f64 = 2.0;

/// Coefficients of C(θ) = (θ − sin θ)/θ³ = Σₖ (−1)ᵏ θ²ᵏ/(2k+3)!, k = 0..11 (exact rationals
/// rounded to f64). For θ ≤ 2 the first omitted term is 4¹²/27! ≈ 1.5e-21 (relative 1e-20).
const SINE_DEFECT_SERIES: [f64; 12] = [
    0.16666666666666666,
    -0.008333333333333333,
    0.0001984126984126984,
    -2.7557319223985893e-06,
    2.505210838544172e-08,
    -1.6059043836821613e-10,
    7.647163731819816e-13,
    -2.8114572543455206e-15,
    8.22063524662433e-18,
    -1.9572941063391263e-20,
    3.868170170630684e-23,
    -6.446950284384474e-26,
];

/// Coefficients of D(θ) = (1 − (θ/2)cot(θ/2))/θ² = Σₙ |B₂ₙ|/(2n)! · θ²⁽ⁿ⁻¹⁾, n = 1..17
/// (Bernoulli numbers B₂ₙ; computed with mpmath and rounded to f64). All terms are positive.
/// The series converges for θ < 2π; for θ ≤ 2 the first omitted term is ≈ 7e-18 relative.
const JR_INV_SERIES: [f64; 17] = [
    0.08333333333333333,
    0.001388888888888889,
    3.306878306878307e-05,
    8.267195767195768e-07,
    2.08767569878681e-08,
    5.284190138687493e-10,
    1.3382536530684679e-11,
    3.3896802963225827e-13,
    8.586062056277845e-15,
    2.174868698558062e-16,
    5.5090028283602295e-18,
    1.3954464685812522e-19,
    3.534707039629467e-21,
    8.953517427037546e-23,
    2.267952452337683e-24,
    5.744790668872202e-26,
    1.455172475614865e-27,
];

/// Σ coeffs[k]·xᵏ by Horner's rule.
#[inline]
fn horner<S: Real>(coeffs: &[f64], x: S) -> S {
    let mut acc = S::ZERO;
    for &k in coeffs.iter().rev() {
        acc = acc * x + c::<S>(k);
    }
    acc
}

/// A(θ) = sin θ / θ, with A(0) = 1. Even in θ.
///
/// For θ² < ε the Taylor form 1 − θ²/6 is exact to rounding (the next term, θ⁴/120, is below
/// ε²); elsewhere the quotient is accurate to ≈ 2 ulp (sin is ≤ 1 ulp in libm, the division
/// adds ½ ulp). Valid for every finite θ; NaN in, NaN out.
#[inline]
#[must_use]
pub fn sinc<S: Real>(theta: S) -> S {
    let t2 = theta * theta;
    if t2 < S::EPSILON {
        S::ONE - t2 / c::<S>(6.0)
    } else {
        theta.sin() / theta
    }
}

/// B(θ) = (1 − cos θ)/θ² = 2 sin²(θ/2)/θ² = ½·A(θ/2)², with B(0) = ½.
///
/// The half-angle form has no subtraction, so it is accurate to a few ulp for every finite θ,
/// including 0 and subnormal θ.
#[inline]
#[must_use]
pub fn versine_sq<S: Real>(theta: S) -> S {
    let a = sinc(theta * S::HALF);
    S::HALF * a * a
}

/// C(θ) = (θ − sin θ)/θ³, with C(0) = 1/6, for |θ| ≤ [`SERIES_MAX_ANGLE`] (power series; a
/// few ulp). Larger angles are the callers' business: they use 1 − A(θ) = C(θ)·θ² instead.
#[inline]
#[must_use]
pub fn sine_defect<S: Real>(theta: S) -> S {
    horner(&SINE_DEFECT_SERIES, theta * theta)
}

/// D(θ) = (1 − (θ/2)·cot(θ/2))/θ², with D(0) = 1/12, for |θ| ≤ [`SERIES_MAX_ANGLE`] (power
/// series of positive terms; a few ulp).
#[inline]
#[must_use]
pub fn jr_inv_coef<S: Real>(theta: S) -> S {
    horner(&JR_INV_SERIES, theta * theta)
}

/// E(θ) = (θ/2)·cot(θ/2) = cos(θ/2)/A(θ/2), with E(0) = 1; finite for |θ| < 2π (where
/// A(θ/2) > 0) and infinite or of the wrong sign beyond. No cancellation: a few ulp.
#[inline]
#[must_use]
pub fn half_cot_half<S: Real>(theta: S) -> S {
    let h = theta * S::HALF;
    h.cos() / sinc(h)
}

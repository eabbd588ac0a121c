//! The numerics of the specular term: mirror reflection and the Phong cosine lobe.
//!
//! The lobe is max(0, cos α)ᵏ for the angle α between the mirror direction and the viewer.
//! Three hazards of the direct `pow(dot(r, v), k)` (hard-cases PHONG-2, PHONG-3):
//!
//! - the dot of two unit vectors can overshoot ±1 by an ulp, and `pow` of a negative base with
//!   a non-integer exponent is NaN: here the base never leaves [0, 1];
//! - for a large exponent the result is exp(k·ln cos α), and an absolute error δ in cos α
//!   near 1 becomes a relative error k·δ in the result: in f32, k = 10⁴ turns the rounding
//!   of cos α (6e-8) into 6e-4. The lobe is therefore evaluated from q = 1 − cos α, computed
//!   without cancellation, as exp(k·ln_1p(−q)), whose relative error is ≈ |k·ln(1 − q)|·ε
//!   ≤ 14ε wherever the result is ≥ 1e-6;
//! - results far below any quantisation would be subnormal numbers (slow on FPU-less cores,
//!   flushed by FTZ on others); they are returned as 0 (see [`LOBE_LOG_FLOOR`]).
//!
//! For two nearly unit vectors a and b, q = 1 − cos α is computed as ‖a − b‖²/2: the
//! difference of nearly equal vectors is exact, and a length error δ of either vector only
//! scales q by (1 + δ), whereas 1 − a·b would carry an absolute error δ.
//!
//! **Exponent 0.** The lobe is a clamped cosine raised to k: for k = 0 it is 1 wherever
//! cos α > 0 and **0 where cos α ≤ 0** (including cos α = 0 exactly), the limit of
//! max(0, cos α)ᵏ as k → 0⁺ — not IEEE's pow(0, 0) = 1.

use crate::camera::fov::{one_minus_cos, scale_by_power_of_two};
use crate::error::{Error, Result};
use crate::linalg::{Vector3, all_finite};
use crate::math::compensated::dot3;
use crate::math::{Real, c};

/// ln of the smallest lobe value returned as non-zero: e⁻⁸⁰ ≈ 1.8e-35. Smaller values are
/// returned as 0, an absolute error below 2e-35 of the light (far below any 8- to 16-bit
/// output quantisation), so the lobe never produces a subnormal number; e⁻⁸⁰ is itself a
/// normal number in f32 (MIN_POSITIVE ≈ 1.2e-38) and f64.
pub const LOBE_LOG_FLOOR: f64 = -80.0;

/// The mirror image of `v` about the normal direction `n` (any non-zero length):
/// s = (2n̂n̂ᵀ − I)v = 2·(n·v)/(n·n)·n − v. With v the direction towards a light, s is the
/// direction of the reflected ray.
///
/// A non-unit normal is handled exactly rather than normalised first (hard-cases PHONG-4: a
/// normal of length 0.9 used as if unit turns (−0.995, 0, 0.0995) into (0.995, 0, 0.062)
/// instead of (0.995, 0, 0.0995)): n is scaled by a power of two (exact) and both dot
/// products are compensated, so the factor 2(n·v)/(n·n) carries ≈ 1 ulp and
/// |s| = |v| ± 4ε, s·n̂ = v·n̂ ± 4ε (relative to |v|). This costs two compensated dot
/// products; [`crate::shading::PhongModel::shade`] uses a cheaper form on its already
/// normalised vectors.
///
/// # Errors
/// [`crate::Error::NotFinite`] for a non-finite component of `n` or `v`,
/// [`crate::Error::ZeroVector`] for a zero normal, [`crate::Error::NotFinite`] if the result
/// overflows.
///
/// # Examples
/// ```
/// use obscura_core::linalg::Vector3;
/// use obscura_core::shading::lobe::reflect;
/// // A normal of length 0.9 reflects like the unit normal.
/// let s = reflect(&Vector3::new(-0.995_f64, 0.0, 0.0995), &Vector3::new(0.0, 0.0, 0.9)).unwrap();
/// assert!((s.x - 0.995).abs() < 1e-15 && (s.z - 0.0995).abs() < 1e-15);
/// ```
pub fn reflect<S: Real>(v: &Vector3<S>, n: &Vector3<S>) -> Result<Vector3<S>> {
    if !all_finite(v) || !all_finite(n) {
        return Err(Error::NotFinite);
    }
    let n = scale_by_power_of_two(n)?;
    let (na, va) = ([n.x, n.y, n.z], [v.x, v.y, v.z]);
    let k = S::TWO * dot3(na, va) / dot3(na, na);
    let s = n * k - v;
    if all_finite(&s) {
        Ok(s)
    } else {
        Err(Error::NotFinite)
    }
}

/// 2(n·v)n − v for a normal that is already unit length (not checked): the cheap form
/// [`crate::shading::PhongModel::shade`] uses on its normalised vectors.
#[inline]
#[must_use]
pub(crate) fn reflect_unit<S: Real>(v: &Vector3<S>, n: &Vector3<S>) -> Vector3<S> {
    let k = S::TWO * n.dot(v);
    n * k - v
}

/// 1 − cos α = ‖a − b‖²/2 for two (nearly) unit vectors a and b at angle α, without the
/// cancellation of 1 − a·b; in [0, 2] up to rounding.
#[inline]
#[must_use]
pub(crate) fn one_minus_cos_unit<S: Real>(a: &Vector3<S>, b: &Vector3<S>) -> S {
    let d = a - b;
    (d.x * d.x + d.y * d.y + d.z * d.z) * S::HALF
}

/// The Phong lobe max(0, 1 − q)ᵏ from q = 1 − cos α, evaluated as exp(k·ln_1p(−q)):
/// 1 for q ≤ 0, 0 for q ≥ 1 (cos α ≤ 0, whatever k, see the [module docs](self)), and a
/// value in (0, 1] in between (0 once below e⁻⁸⁰, [`LOBE_LOG_FLOOR`]).
///
/// Domain: `exponent` = k ≥ 0 (k = +∞ gives 1 at q ≤ 0 and 0 elsewhere). NaN q or k gives
/// NaN; no other input does.
///
/// # Examples
/// ```
/// use obscura_core::shading::lobe::specular_lobe;
/// assert_eq!(specular_lobe(0.0_f32, 1.0e6), 1.0);
/// assert_eq!(specular_lobe(1.0_f32, 0.0), 0.0); // cos α = 0, exponent 0: 0, not pow(0, 0)
/// let v = specular_lobe(0.5_f64, 2.0);
/// assert!((v - 0.25).abs() < 1e-16);
/// ```
#[inline]
#[must_use]
pub fn specular_lobe<S: Real>(one_minus_cos: S, exponent: S) -> S {
    let q = one_minus_cos;
    if q.is_nan() || exponent.is_nan() {
        return S::NAN;
    }
    if q <= S::ZERO {
        return S::ONE;
    }
    if q >= S::ONE {
        return S::ZERO;
    }
    if exponent == S::ZERO {
        return S::ONE;
    }
    let y = exponent * (-q).ln_1p();
    if y < c::<S>(LOBE_LOG_FLOOR) {
        return S::ZERO;
    }
    y.exp()
}

/// The Phong lobe max(0, x)ᵏ of a given cosine x: 1 for x ≥ 1 (a dot product that overshoots
/// by an ulp), 0 for x ≤ 0, exp(k·ln x) in between — never `pow` of a negative base
/// (hard-cases PHONG-2). For x ≥ ½, where the input x is the exact binary value of 1 − q,
/// this is [`specular_lobe`] of q = 1 − x (exact by Sterbenz's lemma).
///
/// Prefer [`specular_lobe`] when 1 − cos α is available directly: a cosine near 1 has already
/// lost the digits of q that a large exponent amplifies.
///
/// # Examples
/// ```
/// use obscura_core::shading::lobe::specular_lobe_from_cos;
/// let overshoot = 1.0_f32 + f32::EPSILON;
/// assert_eq!(specular_lobe_from_cos(overshoot, 12.5), 1.0);
/// assert_eq!(specular_lobe_from_cos(-0.3_f32, 12.5), 0.0); // powf would give NaN
/// assert!((specular_lobe_from_cos(0.5_f64, 3.0) - 0.125).abs() < 1e-16);
/// ```
#[inline]
#[must_use]
pub fn specular_lobe_from_cos<S: Real>(cos: S, exponent: S) -> S {
    if cos.is_nan() || exponent.is_nan() {
        return S::NAN;
    }
    if cos >= S::ONE {
        return S::ONE;
    }
    if cos <= S::ZERO {
        return S::ZERO;
    }
    if exponent == S::ZERO {
        return S::ONE;
    }
    let y = exponent * cos.ln();
    if y < c::<S>(LOBE_LOG_FLOOR) {
        return S::ZERO;
    }
    y.exp()
}

/// The Phong lobe max(0, cos α)ᵏ of an angle α (radians, any finite value): [`specular_lobe`]
/// of q = 1 − cos α = 2·sin²(α/2), accurate for small α and large k (hard-cases PHONG-3: cos(0.01)¹⁰⁰⁰⁰ to
/// ≈ 1e-6 relative in f32, where `powf(cos(0.01), 1e4)` is off by 8.7e-5).
///
/// # Examples
/// ```
/// use obscura_core::shading::lobe::specular_lobe_from_angle;
/// let v = specular_lobe_from_angle(0.01_f32, 1.0e4);
/// assert!((f64::from(v) - 0.606526).abs() < 2e-4 * 0.606526);
/// ```
#[inline]
#[must_use]
pub fn specular_lobe_from_angle<S: Real>(angle: S, exponent: S) -> S {
    specular_lobe(one_minus_cos(angle), exponent)
}

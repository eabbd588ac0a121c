//! A branch-free arctangent for lanes, so the fisheye kernels vectorise (the scalar backends'
//! `atan` is a call with branches on the argument's range, which LLVM cannot vectorise).
//!
//! ```text
//! |x| > 1:          atan x = π/2 − atan(1/|x|)          (reduces to z ∈ [0, 1])
//! z > tan(π/8):     atan z = π/4 + atan((z − 1)/(z + 1)) (reduces to w ∈ [−tan(π/8), tan(π/8)])
//! |w| ≤ tan(π/8):   atan w = w + w³·P(w²)
//! ```
//!
//! P is a degree-10 polynomial fitted for this module (least squares in relative error on 400
//! Chebyshev nodes of t = w² ∈ [0, tan²(π/8)], in 50-digit arithmetic, by
//! `calib-data/bench/fit_atan.py`): its relative error as a function is 1.6e-18, far below
//! f64's ε = 2.2e-16, so the result carries only the rounding of its ≈ 30 operations. Both
//! reductions are computed for every lane and selected, which is what makes the loop
//! branch-free. Measured against the libm backend over 10⁶ arguments spread on 40 decades
//! (`core/tests/batch_atan.rs`): at most [`ATAN_MAX_ULPS`] ulp in f64 and in f32.

use super::lanes::{LANES, Lane};
use crate::math::{Real, c};

/// The largest difference from the scalar backend's `atan`, in ulps of the result, asserted by
/// the tests (measured over 10⁶ arguments: 2 in f64, 3 in f32 — the two reductions each add
/// the rounding of a constant and of a quotient to the polynomial's).
pub const ATAN_MAX_ULPS: f64 = 3.0;

/// tan(π/8) = √2 − 1, the threshold of the second reduction.
const TAN_PI_8: f64 = 0.414_213_562_373_095_05;

/// π/4.
const FRAC_PI_4: f64 = core::f64::consts::FRAC_PI_4;

/// Coefficients of P(t), t = w², lowest first (module docs for the fit).
const P: [f64; 11] = [
    -0.333_333_333_333_331_87,
    0.199_999_999_999_509_4,
    -0.142_857_142_799_591_3,
    0.111_111_107_726_676_18,
    -0.090_908_974_719_081_12,
    0.076_920_554_905_882_58,
    -0.066_630_538_141_615_33,
    0.058_475_455_697_872_096,
    -0.050_378_420_221_120_136,
    0.038_029_343_584_793_096,
    -0.017_870_555_997_701_647,
];

/// atan of every lane (NaN in, NaN out; ±∞ gives ±π/2), branch-free: within
/// [`ATAN_MAX_ULPS`] of [`Real::atan`] (module docs).
///
/// ```
/// use obscura_core::camera::batch::{LANES, atan_lanes};
/// let x = [0.0_f64, 0.3, -0.7, 1.0, 2.5, -40.0, f64::INFINITY, 1e-300];
/// let a = atan_lanes(&x);
/// for i in 0..LANES {
///     assert!((a[i] - x[i].atan()).abs() <= 4.0 * f64::EPSILON * x[i].atan().abs());
/// }
/// ```
#[inline(always)]
pub fn atan_lanes<S: Real>(x: &Lane<S>) -> Lane<S> {
    let one = S::ONE;
    let tan_pi_8 = c::<S>(TAN_PI_8);
    let pi_4 = c::<S>(FRAC_PI_4);
    let pi_2 = S::FRAC_PI_2;
    let p: [S; 11] = P.map(c::<S>);
    let mut out = *x;
    for i in 0..LANES {
        let a = x[i].abs();
        let big = a > one;
        let z = if big { one / a } else { a };
        let mid = z > tan_pi_8;
        let w = if mid { (z - one) / (z + one) } else { z };
        let t = w * w;
        let mut poly = p[10];
        for k in (0..10).rev() {
            poly = poly * t + p[k];
        }
        let at = w + w * t * poly;
        let v = if mid { pi_4 + at } else { at };
        let r = if big { pi_2 - v } else { v };
        out[i] = r.copysign(x[i]);
    }
    out
}

//! A branch-free arctangent for lanes, so the fisheye kernels vectorise (the scalar backends'
//! `atan` is a call with branches on the argument's range, which LLVM cannot vectorise).
//!
//! For a = |x|, three bands, each reduced to one quotient w = n/d with |w| ≤ tan(π/8):
//!
//! ```text
//! a ≤ tan(π/8):            atan a = 0   + atan(a/1)              n = a,     d = 1
//! tan(π/8) < a < tan(3π/8): atan a = π/4 + atan((a − 1)/(a + 1)) n = a − 1, d = a + 1
//! a ≥ tan(3π/8):           atan a = π/2 + atan(−1/a)             n = −1,    d = a
//! |w| ≤ tan(π/8):          atan w = w + w³·P(w²)
//! ```
//!
//! (the middle band is the addition formula atan a − atan 1 = atan((a − 1)/(1 + a)); the upper
//! one atan a + atan(1/a) = π/2). The band only selects n, d and the offset, so every lane
//! takes the same operations — one division, the polynomial, one addition — and the loop is
//! branch-free. P is a degree-10 polynomial fitted for this module (least squares in relative
//! error on 400 Chebyshev nodes of t = w² ∈ [0, tan²(π/8)], in 50-digit arithmetic, by
//! `calib-data/bench/fit_atan.py`): its relative error as a function is 1.6e-18, far below
//! f64's ε = 2.2e-16, so the result carries only the rounding of its ≈ 28 operations. Measured
//! against the libm backend over 10⁶ arguments spread on 40 decades
//! (`core/tests/batch_atan.rs`): at most [`ATAN_MAX_ULPS`] ulp in f64 and in f32.

use super::lanes::Lane;
use crate::math::{Real, c};

/// The largest difference from the scalar backend's `atan`, in ulps of the result, asserted by
/// the tests (the reduction adds the rounding of one quotient and of the offset π/4 or π/2 to
/// the polynomial's; measured over 10⁶ arguments in `core/tests/batch_atan.rs`).
pub const ATAN_MAX_ULPS: f64 = 3.0;

/// tan(π/8) = √2 − 1, the upper end of the first band.
const TAN_PI_8: f64 = 0.414_213_562_373_095_05;

/// tan(3π/8) = √2 + 1 = 1/tan(π/8), the lower end of the third band.
const TAN_3PI_8: f64 = 2.414_213_562_373_095;

/// π/4, the offset of the middle band.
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

/// atan of every lane (NaN in, NaN out; ±∞ gives ±π/2), branch-free: [`atan_select`] lane by
/// lane, within [`ATAN_MAX_ULPS`] of [`Real::atan`] (module docs).
///
/// ```
/// use obscura_core::camera::batch::{LANES, atan_lanes};
/// let mut x = [0.5_f64; LANES];
/// x[..8].copy_from_slice(&[0.0, 0.3, -0.7, 1.0, 2.5, -40.0, f64::INFINITY, 1e-300]);
/// let a = atan_lanes(&x);
/// for i in 0..LANES {
///     assert!((a[i] - x[i].atan()).abs() <= 4.0 * f64::EPSILON * x[i].atan().abs());
/// }
/// ```
#[inline(always)]
pub fn atan_lanes<S: Real>(x: &Lane<S>) -> Lane<S> {
    let mut out = *x;
    for (o, &v) in out.iter_mut().zip(x) {
        *o = atan_select(v);
    }
    out
}

/// atan x (NaN in, NaN out; ±∞ gives ±π/2) as straight-line code: the band of the module docs
/// chosen by selects, one division, the polynomial, the offset. Within [`ATAN_MAX_ULPS`] of
/// [`Real::atan`]; a loop calling it vectorises.
///
/// ```
/// use obscura_core::camera::batch::atan_select;
/// for x in [0.0_f64, 0.3, -0.7, 1.0, 2.5, -40.0, 1e-300] {
///     assert!((atan_select(x) - x.atan()).abs() <= 4.0 * f64::EPSILON * x.atan().abs());
/// }
/// ```
#[inline(always)]
pub fn atan_select<S: Real>(x: S) -> S {
    let one = S::ONE;
    let a = x.abs();
    let hi = a >= c::<S>(TAN_3PI_8);
    let mid = a > c::<S>(TAN_PI_8);
    // Both candidates of n and d are computed, then selected (module docs: n/d = a,
    // (a − 1)/(a + 1) or −1/a; offset 0, π/4 or π/2).
    let (a_minus_1, a_plus_1) = (a - one, a + one);
    let n_low = if mid { a_minus_1 } else { a };
    let d_low = if mid { a_plus_1 } else { one };
    let n = if hi { -one } else { n_low };
    let d = if hi { a } else { d_low };
    let pi_4 = c::<S>(FRAC_PI_4);
    let offset_low = if mid { pi_4 } else { S::ZERO };
    let offset = if hi { S::FRAC_PI_2 } else { offset_low };
    (offset + atan_reduced(n / d)).copysign(x)
}

/// atan(ρ/z) for ρ ≥ 0 and z > 0 — the angle of a ray off the optical axis, from its distance
/// ρ to the axis and its depth z — without forming ρ/z: the bands of the module docs with
/// a = ρ/z, chosen by ρ ≤ tan(π/8)·z and ρ ≥ tan(3π/8)·z, and the one quotient
/// n/d = ρ/z, (ρ − z)/(ρ + z) or −z/ρ (each band's quotient multiplied through by z). One
/// division, as [`atan_select`] takes after the caller's own ρ/z, so the fisheye projection
/// saves that one. Straight-line code (selects only); for z ≤ 0 or NaN input the result is
/// meaningless but never a panic (the caller flags those rays).
///
/// ```
/// use obscura_core::camera::batch::atan_ratio_select;
/// for (rho, z) in [(0.0_f64, 1.0), (0.3, 1.0), (1.0, 1.0), (2.5, 0.5), (40.0, 1e-3), (1e-300, 2.0)] {
///     let want = (rho / z).atan();
///     assert!((atan_ratio_select(rho, z) - want).abs() <= 4.0 * f64::EPSILON * want);
/// }
/// ```
#[inline(always)]
pub fn atan_ratio_select<S: Real>(rho: S, z: S) -> S {
    atan_ratio_select_lanes([rho], [z])[0]
}

/// atan w = w + w³·P(w²) for |w| ≤ tan(π/8) (module docs), P evaluated by Estrin's scheme:
///
/// ```text
/// P(t) = [(p₀ + p₁t) + (p₂ + p₃t)·t²] + [(p₄ + p₅t) + (p₆ + p₇t)·t²]·t⁴
///        + [(p₈ + p₉t) + p₁₀·t²]·t⁸
/// ```
///
/// Three more operations than Horner's rule (23 against 20) but a dependency chain of 4
/// multiply-add levels instead of 10, so the out-of-order core overlaps more points: a
/// fisheye point's √, division, polynomial and second division are all in one chain.
/// With t ≤ tan²(π/8) ≈ 0.17 every term is smaller than the one before, so the scheme rounds
/// no worse than Horner's (the bound [`ATAN_MAX_ULPS`] is asserted on 10⁶ arguments).
#[inline(always)]
fn atan_reduced<S: Real>(w: S) -> S {
    atan_reduced_lanes([w])[0]
}

/// [`atan_reduced`] of `L` arguments at once, each step done for all of them before the
/// next (the same operations on each argument, so the same bits): `L` independent chains
/// interleaved instruction by instruction, which the out-of-order core overlaps.
#[inline(always)]
fn atan_reduced_lanes<S: Real, const L: usize>(w: [S; L]) -> [S; L] {
    let p = |k: usize| c::<S>(P[k]);
    let mut t = w;
    for k in 0..L {
        t[k] = w[k] * w[k];
    }
    let (mut t2, mut t4, mut t8) = (t, t, t);
    for k in 0..L {
        t2[k] = t[k] * t[k];
    }
    for k in 0..L {
        t4[k] = t2[k] * t2[k];
    }
    for k in 0..L {
        t8[k] = t4[k] * t4[k];
    }
    let mut out = w;
    for k in 0..L {
        let t = t[k];
        let q0 = p(0) + p(1) * t;
        let q1 = p(2) + p(3) * t;
        let q2 = p(4) + p(5) * t;
        let q3 = p(6) + p(7) * t;
        let q4 = p(8) + p(9) * t;
        let r0 = q0 + q1 * t2[k];
        let r1 = q2 + q3 * t2[k];
        let r2 = q4 + p(10) * t2[k];
        let poly = (r0 + r1 * t4[k]) + r2 * t8[k];
        out[k] = w[k] + w[k] * t * poly;
    }
    out
}

/// [`atan_ratio_select`] of `L` rays at once, each step for all of them before the next (the
/// same operations on each ray as the one-ray form, so the same bits; the interleaving only
/// gives the out-of-order core `L` independent chains).
#[inline(always)]
pub(crate) fn atan_ratio_select_lanes<S: Real, const L: usize>(rho: [S; L], z: [S; L]) -> [S; L] {
    let (mut n, mut d, mut offset) = (rho, rho, rho);
    for k in 0..L {
        let (rho, z) = (rho[k], z[k]);
        let hi = rho >= c::<S>(TAN_3PI_8) * z;
        let mid = rho > c::<S>(TAN_PI_8) * z;
        let n_low = if mid { rho - z } else { rho };
        let d_low = if mid { rho + z } else { z };
        n[k] = if hi { -z } else { n_low };
        d[k] = if hi { rho } else { d_low };
        let pi_4 = c::<S>(FRAC_PI_4);
        let offset_low = if mid { pi_4 } else { S::ZERO };
        offset[k] = if hi { S::FRAC_PI_2 } else { offset_low };
    }
    let mut w = n;
    for k in 0..L {
        w[k] = n[k] / d[k];
    }
    let a = atan_reduced_lanes(w);
    let mut out = a;
    for k in 0..L {
        out[k] = offset[k] + a[k];
    }
    out
}

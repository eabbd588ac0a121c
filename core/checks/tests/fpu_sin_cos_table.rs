//! The sine and cosine of every scalar backend that claims a bound, on the mpmath table of the
//! `FPU` checks (exact sine and cosine of f32 inputs near the hard points, rounded to f64):
//! `FpuF32` within its proven `FpuF32::SIN_COS_MAX_ULP` on the inputs it reduces itself, libm's
//! f32 within 1 ulp, libm's f64 within 1.5 ulp (the reference itself is rounded, ≤ ½ ulp).

use obscura_checks::fpu::data::SIN_COS_CASES;
use obscura_core::Real;
use obscura_core::math::FpuF32;

/// ulp of the f32 binade containing the exact value `v` (2⁻¹⁴⁹ below 2⁻¹²⁶).
fn ulp32(v: f64) -> f64 {
    let e = ((v.abs().to_bits() >> 52) & 0x7ff) as i32 - 1023;
    2f64.powi(e.max(-126) - 23)
}

/// One accuracy suite for every scalar backend that claims a bound: the mpmath table of the
/// `FPU` checks (exact sine and cosine of f32 inputs, rounded to f64).
fn sin_cos_table_within<S: Real>(limit_ulp: f64, only_within_reduction_limit: bool) {
    for &(x_bits, sin_bits, cos_bits) in &SIN_COS_CASES {
        let x32 = f32::from_bits(x_bits);
        if only_within_reduction_limit && x32.abs() > FpuF32::REDUCTION_LIMIT {
            continue;
        }
        let x = S::from_f64(f64::from(x32));
        let (s, c) = x.sin_cos();
        for (got, reference) in [(s, f64::from_bits(sin_bits)), (c, f64::from_bits(cos_bits))] {
            let ulp = reference.abs().max(f64::from(f32::MIN_POSITIVE));
            let ulp = if S::MANTISSA_DIGITS == 24 {
                ulp32(ulp)
            } else {
                let e = ((ulp.to_bits() >> 52) & 0x7ff) as i32 - 1023;
                2f64.powi(e - 52)
            };
            let err = (got.to_f64() - reference).abs() / ulp;
            assert!(
                err <= limit_ulp,
                "{}: x = {x32:e}: {err:.3} ulp > {limit_ulp}",
                S::NAME
            );
        }
    }
}

#[test]
fn sin_cos_table_every_backend() {
    sin_cos_table_within::<FpuF32>(FpuF32::SIN_COS_MAX_ULP, true);
    // libm: < 1 ulp; in f64 the reference itself is rounded (≤ ½ ulp), hence 1.5.
    sin_cos_table_within::<f32>(1.0, false);
    sin_cos_table_within::<f64>(1.5, false);
}

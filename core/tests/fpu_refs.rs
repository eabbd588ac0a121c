//! The constants of `FpuF32`'s sine/cosine kernels and the `FPU` hard-case table are exactly
//! what `calib-data/references/fpu/fpu_kernels.py` wrote to `fpu_kernels.json`, bit for bit,
//! so the Rust files cannot drift from the script (and its error analysis).

use obscura_core::checks::fpu::data::SIN_COS_CASES;
use obscura_core::math::FpuF32;
use serde_json::Value;

fn json() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../calib-data/references/fpu/fpu_kernels.json"
    );
    let text = std::fs::read_to_string(path).expect("fpu_kernels.json is readable");
    serde_json::from_str(&text).expect("fpu_kernels.json is valid JSON")
}

fn hex(v: &Value) -> u64 {
    let s = v.as_str().expect("a hex string");
    u64::from_str_radix(s.trim_start_matches("0x"), 16).expect("hex digits")
}

fn bits32(v: &Value) -> u32 {
    u32::try_from(hex(&v["bits"])).expect("32-bit pattern")
}

#[test]
fn reduction_constants_match_the_script() {
    let j = json();
    let r = &j["reduction"];
    let parts = r["frac_pi_2_parts"].as_array().expect("array");
    assert_eq!(parts.len(), 3);
    for (p, c) in parts.iter().zip(FpuF32::FRAC_PI_2_PARTS) {
        assert_eq!(bits32(p), c.to_bits());
    }
    assert_eq!(bits32(&r["two_over_pi"]), FpuF32::TWO_OVER_PI.to_bits());
    assert_eq!(bits32(&r["frac_pi_4"]), FpuF32::KERNEL_LIMIT.to_bits());
    assert_eq!(bits32(&r["limit"]), FpuF32::REDUCTION_LIMIT.to_bits());
    assert_eq!(bits32(&r["tiny"]), FpuF32::TINY.to_bits());
    assert_eq!(bits32(&r["twelfth"]), FpuF32::TWELFTH.to_bits());
    assert_eq!(j["bound_ulp"].as_f64(), Some(FpuF32::SIN_COS_MAX_ULP));
}

#[test]
fn polynomial_coefficients_match_the_script() {
    let j = json();
    for (key, poly) in [
        ("sin_poly", FpuF32::SIN_POLY),
        ("cos_poly", FpuF32::COS_POLY),
    ] {
        let coeffs = j[key].as_array().expect("array");
        assert_eq!(coeffs.len(), poly.len(), "{key}");
        for (c, p) in coeffs.iter().zip(poly) {
            assert_eq!(bits32(c), p.to_bits(), "{key}");
        }
    }
}

#[test]
fn hard_case_table_matches_the_script() {
    let j = json();
    let cases = j["cases"].as_array().expect("array");
    assert_eq!(cases.len(), SIN_COS_CASES.len());
    for (c, &(x, s, co)) in cases.iter().zip(SIN_COS_CASES.iter()) {
        assert_eq!(hex(&c["x_bits"]), u64::from(x));
        assert_eq!(hex(&c["sin_bits"]), s);
        assert_eq!(hex(&c["cos_bits"]), co);
    }
}

/// Independent facts about the constants (not from the script): the first parts are the f32
/// roundings core uses, and the three parts carry π/2 far beyond f64 precision.
#[test]
fn constants_agree_with_core() {
    use core::f32::consts::{FRAC_2_PI, FRAC_PI_2, FRAC_PI_4};
    assert_eq!(FpuF32::FRAC_PI_2_PARTS[0].to_bits(), FRAC_PI_2.to_bits());
    assert_eq!(FpuF32::TWO_OVER_PI.to_bits(), FRAC_2_PI.to_bits());
    assert_eq!(FpuF32::KERNEL_LIMIT.to_bits(), FRAC_PI_4.to_bits());
    assert!(f64::from(FpuF32::KERNEL_LIMIT) > std::f64::consts::FRAC_PI_4);
    // C1 + C2 + C3 is π/2 to f64 precision (c1 + c2 is exact in f64; adding c3 rounds once,
    // and FRAC_PI_2 is within half an ulp of π/2), while C1 + C2 alone is not.
    let [c1, c2, c3] = FpuF32::FRAC_PI_2_PARTS.map(f64::from);
    assert!((c1 + c2 + c3 - std::f64::consts::FRAC_PI_2).abs() <= f64::EPSILON);
    assert!((c1 + c2 - std::f64::consts::FRAC_PI_2).abs() > 4.0 * f64::EPSILON);
    // The parts decrease by at least 2^24 each (each is the rounding of the remainder).
    assert!(c2.abs() <= c1 * 2f64.powi(-24) && c3.abs() <= c2.abs() * 2f64.powi(-24));
}

//! Properties of the generated reference tables, checked by independent arithmetic (not by the
//! generator scripts that wrote them):
//!
//! - f32 tables hold f32 inputs: every input of an f32 case is exactly representable in f32, so
//!   `S::from_f64` in the checks reproduces the binary input the reference was computed from
//!   (HOMO and ROT tables);
//! - HOMO: the public HOMO-1 variant has the intersection stated in the hard cases, HOMO-2 meets
//!   the plane at x = −1/dz, HOMO-4 normalises to (0.6, 0.8) with low parts below half an ulp;
//! - HOMOG: the board images satisfy the true homography to f64 rounding, the opencv #4834
//!   reference has h₂₂ = 0 and maps every source point onto its destination exactly, and the
//!   Frobenius-normalised references (HOMOG and XFORM2) have unit norm.

use obscura_checks::homo::data as homo;
use obscura_checks::homog_fit::data as homog;
use obscura_checks::rot::data as rot;
use obscura_checks::xform2::data as xform2;

/// Whether `x` is an f32 value widened to f64.
fn is_f32(x: f64) -> bool {
    f64::from(x as f32).to_bits() == x.to_bits()
}

fn all_f32(values: &[f64]) -> bool {
    values.iter().all(|&x| is_f32(x))
}

#[test]
fn homo_f32_inputs_are_f32_values() {
    for c in &homo::HOMO1_F32 {
        assert!(all_f32(&c.l1) && all_f32(&c.l2), "{}", c.label);
    }
    for c in &homo::HOMO2_NEAR_PARALLEL_F32 {
        assert!(is_f32(c.dz), "{}", c.label);
    }
    for c in &homo::HOMO4_LINES_F32 {
        assert!(all_f32(&c.line), "{}", c.label);
    }
    for c in &homo::HOMO4_POINTS_F32 {
        assert!(all_f32(&c.point), "{}", c.label);
    }
}

#[test]
fn rot_f32_inputs_are_f32_values() {
    assert!(rot::EXP_F32.iter().all(|c| all_f32(c.r)));
    assert!(rot::LOG_F32.iter().all(|c| all_f32(c.matrix)));
    assert!(rot::HALFTURN_F32.iter().all(|c| all_f32(c.matrix)));
    assert!(rot::QUAT_F32.iter().all(|c| all_f32(c.matrix)));
    assert!(rot::QANGLE_F32.iter().all(|c| all_f32(c.q)));
    assert!(
        rot::SLERP_F32
            .iter()
            .all(|c| all_f32(c.q0) && all_f32(c.q1) && is_f32(c.t))
    );
    assert!(rot::POLAR_F32.iter().all(|c| all_f32(c.matrix)));
    assert!(
        rot::JACOBIAN_F32
            .iter()
            .all(|c| all_f32(c.r) && all_f32(c.p))
    );
    assert!(rot::COEF_F32.iter().all(|c| is_f32(c.theta)));
}

/// Spot checks of the HOMO references against closed forms: the public HOMO-1 variant, x = −1/dz
/// for HOMO-2, 0.6/0.8 for HOMO-4.
#[test]
fn homo_references_agree_with_closed_forms() {
    let public = homo::HOMO1_F64
        .iter()
        .find(|c| c.label.contains("(public)"))
        .expect("public HOMO-1 case");
    assert!((public.point[0] / -1.477_600_843_5e7 - 1.0).abs() < 1e-10);
    assert!((public.point[1] / 4.776_682_508_9e7 - 1.0).abs() < 1e-10);
    for c in homo::HOMO2_NEAR_PARALLEL_F64
        .iter()
        .chain(&homo::HOMO2_NEAR_PARALLEL_F32)
    {
        assert!((c.x * c.dz + 1.0).abs() < 4.0 * f64::EPSILON, "{}", c.label);
    }
    for c in homo::HOMO4_LINES_F64.iter().chain(&homo::HOMO4_LINES_F32) {
        assert!((c.normalized_hi[0] - 0.6).abs() < 1e-7 && (c.normalized_hi[1] - 0.8).abs() < 1e-7);
        // The low parts are below half an ulp of the high parts.
        for (hi, lo) in c.normalized_hi.iter().zip(&c.normalized_lo) {
            assert!(lo.abs() <= 0.5 * f64::EPSILON * hi.abs(), "{}", c.label);
        }
    }
}

/// The board images satisfy the exact H to f64 rounding, and the opencv #4834 reference has
/// h₂₂ = 0 and maps every source point onto its destination.
#[test]
fn homog_references_are_consistent() {
    let hm = &homog::BOARD_H_TRUE;
    for (s, d) in homog::BOARD_SRC.iter().zip(&homog::BOARD_DST) {
        let w = hm[6] * s[0] + hm[7] * s[1] + hm[8];
        let u = (hm[0] * s[0] + hm[1] * s[1] + hm[2]) / w;
        let v = (hm[3] * s[0] + hm[4] * s[1] + hm[5]) / w;
        assert!(
            (u - d[0]).abs() <= 4.0 * f64::EPSILON * 4096.0
                && (v - d[1]).abs() <= 4.0 * f64::EPSILON * 4096.0
        );
        // A patch of ≈ 65 × 45 px near pixel (3900, 2950).
        assert!(
            (3899.0..3966.0).contains(&d[0]) && (2940.0..2990.0).contains(&d[1]),
            "{d:?}"
        );
    }
    let e = &homog::OPENCV_4834_H_EXACT;
    assert_eq!(e[8], 0.0);
    for (s, d) in homog::OPENCV_4834_SRC.iter().zip(&homog::OPENCV_4834_DST) {
        let w = e[6] * s[0] + e[7] * s[1] + e[8];
        assert_eq!((e[0] * s[0] + e[1] * s[1] + e[2]) / w, d[0]);
        assert_eq!((e[3] * s[0] + e[4] * s[1] + e[5]) / w, d[1]);
    }
    // Frobenius-normalised references have unit norm.
    for m in [
        &homog::BOARD_H_CANONICAL,
        &homog::OPENCV_4834_H_CANONICAL,
        &homog::MINIMAL_H_CANONICAL,
        &xform2::HOMOGRAPHY_INVERSE_CANONICAL,
    ] {
        let n: f64 = m.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((n - 1.0).abs() <= 4.0 * f64::EPSILON);
    }
}

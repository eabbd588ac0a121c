//! ROT-1 (exp near 0), ROT-2 (log near the identity), ROT-3 (log near and at π), and the
//! F32-2 coefficients.

use super::data::{
    COEF_F32, COEF_F64, EXP_F32, EXP_F64, HALFTURN_F32, HALFTURN_F64, LOG_F32, LOG_F64,
};
use super::{at, mat3, max_diff_mat, max_diff_mats, table, vec3};
use crate::{Checker, eps, tol};
use obscura_core::linalg::{Matrix3, norm};
use obscura_core::math::Real;
use obscura_core::rotation::coefficients::{
    SERIES_MAX_ANGLE, half_cot_half, jr_inv_coef, sinc, sine_defect, versine_sq,
};
use obscura_core::rotation::{Rotation3, UnitQuaternion, orthonormality_defect};

/// ROT-1: max|R − R_ref| ≤ 2ε for tiny |r| (hard-cases); 4ε for larger angles, times (1 + θ)
/// when θ = |r| is itself rounded (½ ulp of θ moves R by up to θ·ε).
const EXP_TINY_LIMIT: f64 = 2.0;
/// See [`EXP_TINY_LIMIT`].
const EXP_GENERAL_LIMIT: f64 = 4.0;
/// |r| below which the tiny-vector limit applies.
const EXP_TINY_ANGLE: f64 = 1e-6;
/// ROT-1, f32 at |r| = 1e-4: ‖RᵀR − I‖_F ≤ 4ε and each off-diagonal within 2 ulp of the
/// reference (the f64 reference adds ≤ ½ ulp in f64, hence 2.5 there).
const EXP_ORTHO_LIMIT: f64 = 4.0;
/// See [`EXP_ORTHO_LIMIT`].
const EXP_OFFDIAG_ULP_F32: f64 = 2.0;
/// See [`EXP_ORTHO_LIMIT`].
const EXP_OFFDIAG_ULP_F64: f64 = 2.5;
/// The Rodrigues matrix and the matrix of the quaternion exp agree to a few ε: both are
/// accurate to ≈ 2ε and use the same θ, so its rounding does not count (×(1 + min(θ, 1))).
const EXP_QUAT_LIMIT: f64 = 8.0;
/// ROT-2/3: |r − r_ref|/θ ≤ 1e-12 (f64), 2e-6 (f32).
const LOG_REL_F64: f64 = 1e-12;
/// See [`LOG_REL_F64`].
const LOG_REL_F32: f64 = 2e-6;
/// ROT-3 at exactly π: ||r| − π| ≤ 4ε and exp(log R) = R ± 4ε.
const HALFTURN_LIMIT: f64 = 4.0;
/// F32-2: the coefficient helpers are within 4 ulp on [0, π], including 0 and subnormal θ.
const COEF_ULP: f64 = 4.0;

/// Runs the exp, log and coefficient checks.
pub(super) fn run<S: Real>(c: &mut Checker<'_>) {
    exp_cases::<S>(c);
    log_cases::<S>(c);
    halfturn_cases::<S>(c);
    coef_cases::<S>(c);
}

fn exp_cases<S: Real>(c: &mut Checker<'_>) {
    let e = eps::<S>();
    for case in table::<S, _>(EXP_F64, EXP_F32) {
        let r = vec3::<S>(case.r);
        let rot = Rotation3::exp(&r);
        let theta = norm(&r).to_f64();
        // θ = |r| is exact for an axis-aligned r; otherwise its rounding (½ ulp of θ) moves R by
        // up to θ·ε, which the limit allows for.
        let axis_aligned = case.r.iter().filter(|x| **x != 0.0).count() <= 1;
        let limit = if theta < EXP_TINY_ANGLE {
            EXP_TINY_LIMIT * e
        } else if axis_aligned {
            EXP_GENERAL_LIMIT * e
        } else {
            EXP_GENERAL_LIMIT * e * (1.0 + theta)
        };
        c.le(
            case.names[0],
            max_diff_mat(rot.matrix(), case.matrix),
            limit,
        );
        let via_quat = UnitQuaternion::exp(&r).to_rotation();
        c.le(
            case.names[1],
            max_diff_mats(rot.matrix(), via_quat.matrix()),
            EXP_QUAT_LIMIT * e * (1.0 + theta.min(1.0)),
        );
        if case.ulp_check {
            c.le(
                case.names[2],
                orthonormality_defect(rot.matrix()).to_f64() / e,
                EXP_ORTHO_LIMIT,
            );
            let mut worst = 0.0f64;
            for i in 0..3 {
                for j in 0..3 {
                    if i != j {
                        let reference = at(case.matrix, 3 * i + j);
                        let ulp = S::from_f64(reference).ulp().to_f64();
                        worst = worst.max((rot.matrix()[(i, j)].to_f64() - reference).abs() / ulp);
                    }
                }
            }
            c.le(
                case.names[3],
                worst,
                tol::<S>(EXP_OFFDIAG_ULP_F64, EXP_OFFDIAG_ULP_F32),
            );
        }
        if case.exact_identity {
            let id = Matrix3::<S>::identity();
            let exact = rot
                .matrix()
                .iter()
                .zip(id.iter())
                .all(|(a, b)| a.to_bits_u64() == b.to_bits_u64());
            c.holds(case.names[4], exact);
        }
    }
}

fn log_cases<S: Real>(c: &mut Checker<'_>) {
    for case in table::<S, _>(LOG_F64, LOG_F32) {
        let rot = Rotation3::from_matrix_unchecked(mat3::<S>(case.matrix));
        let r = rot.log();
        let mut err2 = 0.0f64;
        for i in 0..3 {
            let d = r[i].to_f64() - at(case.r, i);
            err2 += d * d;
        }
        c.le(
            case.names[0],
            Real::sqrt(err2) / case.theta,
            tol::<S>(LOG_REL_F64, LOG_REL_F32),
        );
    }
}

fn halfturn_cases<S: Real>(c: &mut Checker<'_>) {
    let e = eps::<S>();
    for case in table::<S, _>(HALFTURN_F64, HALFTURN_F32) {
        let m = mat3::<S>(case.matrix);
        let r = Rotation3::from_matrix_unchecked(m).log();
        let angle = norm(&r).to_f64();
        c.le(
            case.names[0],
            (angle - core::f64::consts::PI).abs(),
            HALFTURN_LIMIT * e,
        );
        c.le(
            case.names[1],
            max_diff_mat(Rotation3::exp(&r).matrix(), case.matrix),
            HALFTURN_LIMIT * e,
        );
    }
}

fn coef_cases<S: Real>(c: &mut Checker<'_>) {
    for case in table::<S, _>(COEF_F64, COEF_F32) {
        let theta = S::from_f64(case.theta);
        let ulps = |got: S, reference: f64| {
            let ulp = S::from_f64(reference).ulp().to_f64();
            (got.to_f64() - reference).abs() / ulp
        };
        let mut worst = ulps(sinc(theta), case.sinc).max(ulps(versine_sq(theta), case.versine_sq));
        if case.theta <= SERIES_MAX_ANGLE {
            worst = worst
                .max(ulps(sine_defect(theta), case.sine_defect))
                .max(ulps(jr_inv_coef(theta), case.jr_inv_coef));
        }
        worst = worst.max(ulps(half_cot_half(theta), case.half_cot_half));
        let worst = if worst.is_nan() { f64::INFINITY } else { worst };
        c.le(case.names[0], worst, COEF_ULP);
    }
}

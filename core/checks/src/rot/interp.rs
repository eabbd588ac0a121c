//! ROT-6: slerp of identical, nearly identical and antipodal quaternions.

use super::data::{SLERP_F32, SLERP_F64};
use super::{at, max_diff_vec, quat_array, table};
use crate::{Checker, eps, tol};
use obscura_core::linalg::Vector3;
use obscura_core::math::Real;
use obscura_core::random::SplitMix64;
use obscura_core::rotation::UnitQuaternion;

/// ROT-6: the result is unit ± 4ε.
const UNIT_LIMIT: f64 = 4.0;
/// ROT-6: q = q_ref ± 1e-6 in f32 (hard-cases), ± 1e-14 in f64 (a few ε).
const SLERP_REF_F64: f64 = 1e-14;
/// See [`SLERP_REF_F64`].
const SLERP_REF_F32: f64 = 1e-6;
/// ROT-6: the angle from q0 is t·angle(q0, q1) ± 1e-6 rad in f32 (hard-cases), ± 1e-13 in f64.
const SLERP_ANGLE_F64: f64 = 1e-13;
/// See [`SLERP_ANGLE_F64`].
const SLERP_ANGLE_F32: f64 = 1e-6;
/// Pairs closer than this rotation angle (rad) must agree with nlerp to 1e-6 (the hlslpp pair
/// is 4.5e-4 apart): nlerp deviates from slerp by ≈ Ω³/32 for a half-angle Ω.
const CLOSE_PAIR_ANGLE: f64 = 1e-2;
/// ROT-6: slerp(q, q, t) = q ± 2 ulp.
const SAME_ULP: f64 = 2.0;
/// ROT-6: random pairs (some antipodal, some identical) that must interpolate to finite unit
/// quaternions.
const RANDOM_PAIRS: usize = 32;

/// Runs the slerp checks.
pub(super) fn run<S: Real>(c: &mut Checker<'_>) {
    let e = eps::<S>();
    let mut close_worst = 0.0f64;
    let mut first: Option<UnitQuaternion<S>> = None;
    for case in table::<S, _>(SLERP_F64, SLERP_F32) {
        let quat = |v: &[f64]| {
            UnitQuaternion::<S>::try_new(
                S::from_f64(at(v, 0)),
                S::from_f64(at(v, 1)),
                S::from_f64(at(v, 2)),
                S::from_f64(at(v, 3)),
            )
        };
        let (Ok(q0), Ok(q1)) = (quat(case.q0), quat(case.q1)) else {
            c.holds(case.names[0], false);
            continue;
        };
        first.get_or_insert(q0);
        let t = S::from_f64(case.t);
        let q = q0.slerp(&q1, t);
        c.le(
            case.names[0],
            (q.norm().to_f64() - 1.0).abs(),
            UNIT_LIMIT * e,
        );
        c.le(
            case.names[1],
            max_diff_vec(&quat_array(&q), case.q),
            tol::<S>(SLERP_REF_F64, SLERP_REF_F32),
        );
        c.le(
            case.names[2],
            (q0.angle_to(&q).to_f64() - case.angle).abs(),
            tol::<S>(SLERP_ANGLE_F64, SLERP_ANGLE_F32),
        );
        if case.full_angle < CLOSE_PAIR_ANGLE {
            let d = max_diff_vec(
                &quat_array(&q),
                &quat_array(&q0.nlerp(&q1, t)).map(|x| x.to_f64()),
            );
            close_worst = if d.is_nan() {
                f64::NAN
            } else {
                close_worst.max(d)
            };
        }
    }
    c.le(
        "ROT-6 slerp within 1e-6 of nlerp for pairs < 1e-2 rad apart",
        close_worst,
        1e-6,
    );

    // slerp(q, q, t) = q to 2 ulp per component.
    let q = first.unwrap_or_else(UnitQuaternion::identity);
    let mut worst_ulp = 0.0f64;
    for t in [0.0, 0.3, 0.691265166, 1.0] {
        let m = q.slerp(&q, S::from_f64(t));
        for (a, b) in quat_array(&m).iter().zip(quat_array(&q).iter()) {
            let d = (a.to_f64() - b.to_f64()).abs() / b.ulp().to_f64();
            worst_ulp = if d.is_nan() {
                f64::NAN
            } else {
                worst_ulp.max(d)
            };
        }
    }
    c.le("ROT-6 slerp(q, q, t) = q (ulp)", worst_ulp, SAME_ULP);

    // The two representations of the identity.
    let id = UnitQuaternion::<S>::identity();
    let mut worst = 0.0f64;
    for t in [0.0, 0.25, 0.5, 1.0] {
        let a = id.slerp(&-id, S::from_f64(t)).angle().to_f64();
        worst = if a.is_nan() { f64::NAN } else { worst.max(a) };
    }
    c.le(
        "ROT-6 slerp(I, −I, t) is the identity",
        worst,
        UNIT_LIMIT * e,
    );

    // glam #276: slerp(I, exp(2π x), 1); exp(2π x) is the identity on the other sheet, up to
    // the rounding of 2π.
    let two_pi = S::from_f64(core::f64::consts::TAU);
    let full_turn = UnitQuaternion::exp(&Vector3::new(two_pi, S::ZERO, S::ZERO));
    let m = id.slerp(&full_turn, S::ONE);
    c.le(
        "ROT-6 glam #276: slerp(I, exp(2π x), 1) is the identity",
        m.angle().to_f64(),
        UNIT_LIMIT * e * core::f64::consts::TAU,
    );

    // Random pairs, including exact antipodes and identical pairs: finite and unit.
    let mut rng = SplitMix64::new(0x0b5c_0006);
    let mut ok = true;
    for k in 0..RANDOM_PAIRS {
        let mut r = || {
            Vector3::new(
                S::from_f64(rng.uniform(-3.0, 3.0)),
                S::from_f64(rng.uniform(-3.0, 3.0)),
                S::from_f64(rng.uniform(-3.0, 3.0)),
            )
        };
        let a = UnitQuaternion::exp(&r());
        let b = match k % 4 {
            0 => -a,
            1 => a,
            _ => UnitQuaternion::exp(&r()),
        };
        let t = S::from_f64(rng.next_f64());
        let m = a.slerp(&b, t);
        ok &= m.is_finite() && (m.norm().to_f64() - 1.0).abs() <= UNIT_LIMIT * e;
    }
    c.holds(
        "ROT-6 32 random pairs (antipodal, identical, generic): unit and finite",
        ok,
    );
}

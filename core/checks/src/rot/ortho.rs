//! ROT-8 (composition drift and the renormalisation policy) and ROT-9 (non-orthonormal and
//! reflection input).

use super::data::{POLAR_F32, POLAR_F64};
use super::{mat3, max_diff_mat, max_diff_mats, table};
use crate::{Checker, eps, tol};
use obscura_core::error::Error;
use obscura_core::linalg::{Matrix3, Vector3};
use obscura_core::math::Real;
use obscura_core::rotation::{
    Rotation3, UnitQuaternion, default_orthonormal_tol, orthonormality_defect,
};

/// ROT-8: the polar factor to 1e-6 in f32 (hard-cases), to 1e-14 in f64.
const POLAR_F64_LIMIT: f64 = 1e-14;
/// See [`POLAR_F64_LIMIT`].
const POLAR_F32_LIMIT: f64 = 1e-6;
/// A projected or renormalised matrix is orthonormal to 8ε (the rounding floor).
const ORTHO_FLOOR: f64 = 8.0;
/// ROT-8: ‖RᵀR − I‖_F ≤ 1e-6 (f32) / 1e-14 (f64) with the renormalisation policy.
const DRIFT_F64: f64 = 1e-14;
/// See [`DRIFT_F64`].
const DRIFT_F32: f64 = 1e-6;
/// Products in the on-chip drift checks (the 10⁶-product sweep is a host test).
const CHAIN: usize = 64;
/// A chain of n products of rounded rotations is the exact power to ≈ n·(a few ε); the limit
/// is 8ε per product.
const CHAIN_ANGLE_PER_PRODUCT: f64 = 8.0;
/// ROT-8: a quaternion chain stays unit to 4ε (the Newton step in every product).
const QUAT_CHAIN_LIMIT: f64 = 4.0;

/// Runs the orthonormality checks.
pub(super) fn run<S: Real>(c: &mut Checker<'_>) {
    polar_cases::<S>(c);
    drift::<S>(c);
    rot9::<S>(c);
}

fn polar_cases<S: Real>(c: &mut Checker<'_>) {
    let e = eps::<S>();
    for case in table::<S, _>(POLAR_F64, POLAR_F32) {
        let m = mat3::<S>(case.matrix);
        let nearest = Rotation3::try_nearest_rotation(&m);
        let default = Rotation3::try_from_matrix_default(&m);
        if case.reflection {
            c.holds(case.names[0], nearest == Err(Error::NotARotation));
            c.holds(case.names[1], default == Err(Error::NotARotation));
            // Refused whatever the tolerance.
            c.holds(
                case.names[2],
                Rotation3::try_from_matrix(&m, S::from_f64(10.0)) == Err(Error::NotARotation),
            );
            continue;
        }
        match nearest {
            Ok(p) => {
                c.le(
                    case.names[0],
                    max_diff_mat(p.matrix(), case.polar),
                    tol::<S>(POLAR_F64_LIMIT, POLAR_F32_LIMIT),
                );
                c.le(
                    case.names[2],
                    p.orthonormality_defect().to_f64() / e,
                    ORTHO_FLOOR,
                );
            }
            Err(_) => {
                c.holds(case.names[0], false);
                c.holds(case.names[2], false);
            }
        }
        let decision = match default {
            Ok(r) => {
                case.default_ok
                    && max_diff_mat(r.matrix(), case.polar)
                        <= tol::<S>(POLAR_F64_LIMIT, POLAR_F32_LIMIT)
            }
            Err(err) => !case.default_ok && err == Error::NotARotation,
        };
        c.holds(case.names[1], decision);
    }
}

fn drift<S: Real>(c: &mut Checker<'_>) {
    let e = eps::<S>();
    let r = Vector3::new(
        S::from_f64(3.7e-3),
        S::from_f64(-1.1e-3),
        S::from_f64(2.3e-3),
    );
    let step = Rotation3::exp(&r);
    let mut with_policy = Rotation3::identity();
    let mut drifted = Rotation3::identity();
    let qstep = UnitQuaternion::exp(&r);
    let mut q = UnitQuaternion::identity();
    for k in 1..=CHAIN {
        with_policy = with_policy * step;
        drifted = drifted * step;
        q = q * qstep;
        if k % Rotation3::<S>::RENORMALIZE_INTERVAL == 0 {
            with_policy = with_policy.renormalize();
        }
    }
    c.le(
        "ROT-8 64 products with the renormalisation policy: ‖RᵀR − I‖_F",
        with_policy.orthonormality_defect().to_f64(),
        tol::<S>(DRIFT_F64, DRIFT_F32),
    );
    let n = S::from_f64(CHAIN as f64);
    let exact = Rotation3::exp(&(r * n));
    c.le(
        "ROT-8 64 products: angle to exp(64 r)",
        with_policy.angle_to(&exact).to_f64(),
        CHAIN_ANGLE_PER_PRODUCT * e * CHAIN as f64,
    );
    let renorm = drifted.renormalize();
    let polar = Rotation3::try_nearest_rotation(drifted.matrix());
    let d = match polar {
        Ok(p) => max_diff_mats(renorm.matrix(), p.matrix()),
        Err(_) => f64::NAN,
    };
    c.le(
        "ROT-8 renormalize() equals the Newton polar factor",
        d,
        tol::<S>(POLAR_F64_LIMIT, POLAR_F32_LIMIT),
    );
    c.le(
        "ROT-8 renormalize(): ‖RᵀR − I‖_F / ε",
        renorm.orthonormality_defect().to_f64() / e,
        ORTHO_FLOOR,
    );
    c.le(
        "ROT-8 64 quaternion products: |‖q‖ − 1|",
        (q.norm().to_f64() - 1.0).abs(),
        QUAT_CHAIN_LIMIT * e,
    );
}

fn rot9<S: Real>(c: &mut Checker<'_>) {
    let mut nan = Matrix3::<S>::identity();
    nan[(1, 2)] = S::NAN;
    c.holds(
        "ROT-9 NaN entry: try_from_matrix and try_nearest_rotation are Err(NotFinite)",
        Rotation3::try_from_matrix_default(&nan) == Err(Error::NotFinite)
            && Rotation3::try_nearest_rotation(&nan) == Err(Error::NotFinite),
    );
    c.holds(
        "ROT-9 zero matrix: try_nearest_rotation is Err(Singular)",
        Rotation3::try_nearest_rotation(&Matrix3::<S>::zeros()) == Err(Error::Singular),
    );
    let rank2 = Matrix3::new(
        S::ONE,
        S::TWO,
        S::ZERO,
        S::TWO,
        S::from_f64(4.0),
        S::ZERO,
        S::ZERO,
        S::ZERO,
        S::ONE,
    );
    c.holds(
        "ROT-9 rank-2 matrix: try_nearest_rotation is Err(Singular)",
        Rotation3::try_nearest_rotation(&rank2) == Err(Error::Singular),
    );
    // diag(1 + δ, 1, 1) has defect (1 + δ)² − 1 ≈ 2δ.
    let tol_default = default_orthonormal_tol::<S>();
    let stretched = |delta: S| {
        let mut m = Matrix3::<S>::identity();
        m[(0, 0)] = S::ONE + delta;
        m
    };
    let over = stretched(tol_default);
    let under = stretched(tol_default * S::from_f64(0.25));
    c.holds(
        "ROT-9 defect 2·tol is refused (NotARotation)",
        orthonormality_defect(&over) > tol_default
            && Rotation3::try_from_matrix_default(&over) == Err(Error::NotARotation),
    );
    c.holds(
        "ROT-9 defect tol/2 is accepted and re-orthonormalised",
        Rotation3::try_from_matrix_default(&under).is_ok_and(|r| {
            r.angle().to_f64() == 0.0
                && r.orthonormality_defect().to_f64() <= ORTHO_FLOOR * eps::<S>()
        }),
    );
    let reflection = Matrix3::from_diagonal(&Vector3::new(S::ONE, S::ONE, -S::ONE));
    c.holds(
        "ROT-9 exact reflection diag(1, 1, −1) is Err(NotARotation)",
        Rotation3::try_from_matrix_default(&reflection) == Err(Error::NotARotation)
            && Rotation3::try_nearest_rotation(&reflection) == Err(Error::NotARotation),
    );
}

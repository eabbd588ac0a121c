//! Property suite of the 3D rotations (`Rotation3`, `UnitQuaternion`), run for f32 and f64:
//! exp/log round trips (|r| log-uniform in [1e-12, 1], uniform, and just below π), quaternion ↔
//! matrix round trips, the composition homomorphism, slerp, the rotation taking a to b,
//! projection onto SO(3), subnormal inputs, and the Jacobians against central finite
//! differences (f64) and against the f64 implementation (f32).

use crate::support_rot3;

use obscura_core::linalg::{Matrix3, Vector3};
use obscura_core::rotation::orthonormality_defect;
use obscura_core::{Real, Rotation3, UnitQuaternion};
use proptest::prelude::*;
use support_rot3::*;

type Res = Result<(), TestCaseError>;

/// Orthonormality defect ‖RᵀR − I‖_F of a fresh exp(r), in ε: measured ≤ 17ε (f32 and f64) over
/// 2·10⁵ random rotations, largest near θ = π where the entries are sums of O(1) terms.
const EXP_DEFECT: f64 = 24.0;

/// |a − b| / |b| for vectors (|a| when b = 0).
fn rel_vec(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let nb = b.norm();
    if nb == 0.0 {
        a.norm()
    } else {
        (a - b).norm() / nb
    }
}

/// ROT-2/3: log(exp(r)) = r relative to θ, through the matrix and through the quaternion.
fn log_exp_round_trip<S: Real>(r: [f64; 3], limit: f64) -> Res {
    let rv = v3::<S>(r);
    let exact = v64(&rv);
    let via_matrix = v64(&Rotation3::exp(&rv).log());
    let via_quat = v64(&UnitQuaternion::exp(&rv).log());
    prop_assert!(
        rel_vec(&via_matrix, &exact) <= limit,
        "matrix log: {:e}",
        rel_vec(&via_matrix, &exact)
    );
    prop_assert!(
        rel_vec(&via_quat, &exact) <= limit,
        "quaternion log: {:e}",
        rel_vec(&via_quat, &exact)
    );
    Ok(())
}

/// exp(log(R)) = R for every R (also at and near π, where log may pick either sign).
fn exp_log_round_trip<S: Real>(r: [f64; 3]) -> Res {
    let rot = Rotation3::exp(&v3::<S>(r));
    let back = Rotation3::exp(&rot.log());
    let d = max_diff(&m64(rot.matrix()), &m64(back.matrix()));
    prop_assert!(d <= 8.0 * eps::<S>(), "|exp(log R) − R| = {d:e}");
    Ok(())
}

/// Quaternion ↔ matrix: from_rotation(R(q)) = ±q and R(from_rotation(R)) = R.
fn quat_matrix_round_trip<S: Real>(r: [f64; 3]) -> Res {
    let e = eps::<S>();
    let q = UnitQuaternion::exp(&v3::<S>(r));
    let rot = q.to_rotation();
    let q2 = UnitQuaternion::from_rotation(&rot);
    let a = q.to_array().map(|x| x.to_f64());
    let b = q2.to_array().map(|x| x.to_f64());
    let plus = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let minus = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x + y).abs())
        .fold(0.0, f64::max);
    prop_assert!(
        plus.min(minus) <= 8.0 * e,
        "q vs from_rotation(R(q)): {:e}",
        plus.min(minus)
    );
    prop_assert!(q2.w() >= S::ZERO, "canonical sign");
    let back = q2.to_rotation();
    prop_assert!(max_diff(&m64(rot.matrix()), &m64(back.matrix())) <= 8.0 * e);
    prop_assert!((q2.norm().to_f64() - 1.0).abs() <= 2.0 * e);
    Ok(())
}

/// exp is a homomorphism onto the group structure: quaternion products, matrix products and
/// actions on vectors agree; inverses and angles are consistent.
fn homomorphism<S: Real>(r1: [f64; 3], r2: [f64; 3], v: [f64; 3]) -> Res {
    let e = eps::<S>();
    let (a, b) = (v3::<S>(r1), v3::<S>(r2));
    let (ra, rb) = (Rotation3::exp(&a), Rotation3::exp(&b));
    let (qa, qb) = (UnitQuaternion::exp(&a), UnitQuaternion::exp(&b));
    let vv = v3::<S>(v);
    let scale = 1.0 + v64(&vv).norm();
    prop_assert!(
        max_diff(
            &m64((qa * qb).to_rotation().matrix()),
            &m64((ra * rb).matrix())
        ) <= 16.0 * e
    );
    let d = (v64(&(qa * qb).rotate(&vv)) - v64(&ra.rotate(&rb.rotate(&vv)))).amax();
    prop_assert!(d <= 16.0 * e * scale, "q·v vs R·v: {d:e}");
    prop_assert!(
        max_diff(&m64((ra * ra.inverse()).matrix()), &Matrix3::identity()) <= EXP_DEFECT * e
    );
    prop_assert!(
        max_diff(
            &m64(Rotation3::exp(&-a).matrix()),
            &m64(ra.inverse().matrix())
        ) <= 4.0 * e
    );
    let theta = v64(&a).norm();
    prop_assert!((ra.angle().to_f64() - theta).abs() <= 8.0 * e * (1.0 + theta));
    prop_assert!((qa.angle().to_f64() - theta).abs() <= 8.0 * e * (1.0 + theta));
    let ab = ra.angle_to(&rb).to_f64();
    prop_assert!((ab - rb.angle_to(&ra).to_f64()).abs() <= 16.0 * e);
    prop_assert!((ab - qa.angle_to(&qb).to_f64()).abs() <= 16.0 * e);
    // Rotations preserve lengths and the cross product.
    let w = v3::<S>([v[1], v[2], v[0]]);
    let lhs = v64(&ra.rotate(&vv.cross(&w)));
    let rhs = v64(&ra.rotate(&vv)).cross(&v64(&ra.rotate(&w)));
    prop_assert!((lhs - rhs).amax() <= 32.0 * e * scale * scale);
    Ok(())
}

/// Axis–angle and its inverse.
fn axis_angle<S: Real>(n: [f64; 3], angle: f64) -> Res {
    let e = eps::<S>();
    let axis = v3::<S>(n);
    let rot = Rotation3::from_axis_angle(&axis, s(angle))
        .map_err(|e| TestCaseError::fail(format!("{e}")))?;
    let via_exp = Rotation3::exp(&(axis * s::<S>(angle)));
    prop_assert!(max_diff(&m64(rot.matrix()), &m64(via_exp.matrix())) <= 8.0 * e * (1.0 + angle));
    let (got_axis, got_angle) = rot.axis_angle();
    prop_assert!((got_angle.to_f64() - angle).abs() <= 8.0 * e * (1.0 + angle));
    prop_assert!((v64(&got_axis) - v64(&axis)).amax() <= tol::<S>(1e-12, 1e-4) / angle.max(1e-3));
    let q = UnitQuaternion::from_axis_angle(&axis, s(angle))
        .map_err(|e| TestCaseError::fail(format!("{e}")))?;
    prop_assert!(max_diff(&m64(q.to_rotation().matrix()), &m64(rot.matrix())) <= 8.0 * e);
    Ok(())
}

/// slerp: endpoints, constant angular speed, symmetry, unit norm.
fn slerp_props<S: Real>(r1: [f64; 3], r2: [f64; 3], t: f64) -> Res {
    let e = eps::<S>();
    let (a, b) = (
        UnitQuaternion::exp(&v3::<S>(r1)),
        UnitQuaternion::exp(&v3::<S>(r2)),
    );
    let b = if t > 0.5 { -b } else { b }; // exercise both sheets
    let ts = s::<S>(t);
    let m = a.slerp(&b, ts);
    prop_assert!((m.norm().to_f64() - 1.0).abs() <= 4.0 * e);
    let full = a.angle_to(&b).to_f64();
    let limit = tol::<S>(1e-12, 2e-6);
    prop_assert!(a.angle_to(&a.slerp(&b, S::ZERO)).to_f64() <= limit);
    prop_assert!(b.angle_to(&a.slerp(&b, S::ONE)).to_f64() <= limit);
    let tf = ts.to_f64();
    prop_assert!(
        (a.angle_to(&m).to_f64() - tf * full).abs() <= limit,
        "speed"
    );
    prop_assert!(
        (m.angle_to(&b).to_f64() - (1.0 - tf) * full).abs() <= limit,
        "geodesic"
    );
    let reverse = b.slerp(&a, S::ONE - ts);
    prop_assert!(m.angle_to(&reverse).to_f64() <= limit, "symmetry");
    Ok(())
}

/// ROT-7: the rotation taking a to b, for random non-unit a, b.
fn arc<S: Real>(a: [f64; 3], b: [f64; 3], la: f64, lb: f64) -> Res {
    let e = eps::<S>();
    let (a, b) = (v3::<S>(a) * s::<S>(la), v3::<S>(b) * s::<S>(lb));
    let rot =
        Rotation3::rotation_between(&a, &b).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    let (au, bu) = (v64(&a).normalize(), v64(&b).normalize());
    let d = (m64(rot.matrix()) * au - bu).amax();
    // Within a few ε of exact; the f32 inputs are normalised in f32 first.
    prop_assert!(d <= 8.0 * e, "|R·a − b| = {d:e}");
    // The shortest rotation: its angle is the angle between a and b.
    let angle = au.dot(&bu).clamp(-1.0, 1.0).acos();
    prop_assert!((rot.angle().to_f64() - angle).abs() <= tol::<S>(1e-7, 2e-3));
    Ok(())
}

/// Projection onto SO(3) is scale-invariant and idempotent; a fresh rotation needs no
/// renormalisation.
fn nearest<S: Real>(r: [f64; 3], scale: f64, noise: [f64; 3]) -> Res {
    let e = eps::<S>();
    let rot = Rotation3::exp(&v3::<S>(r));
    // Rodrigues is orthonormal to ≈ 17ε near π (2ε near 0); renormalize() brings any fresh
    // rotation to ≤ 8ε and moves it by no more than the defect, and leaves a clean one alone.
    let defect = orthonormality_defect(rot.matrix()).to_f64();
    prop_assert!(defect <= EXP_DEFECT * e, "exp defect {:e} ε", defect / e);
    let renorm = rot.renormalize();
    prop_assert!(renorm.orthonormality_defect().to_f64() <= 8.0 * e);
    prop_assert!(max_diff(&m64(renorm.matrix()), &m64(rot.matrix())) <= defect.max(e));
    if defect <= 8.0 * e {
        prop_assert_eq!(renorm, rot);
    }
    let m = rot.matrix().map(|x| x * s::<S>(scale));
    let p = Rotation3::try_nearest_rotation(&m).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    prop_assert!(max_diff(&m64(p.matrix()), &m64(rot.matrix())) <= 8.0 * e);
    // A perturbed matrix: equal to nalgebra's SVD polar factor.
    let mut noisy = m64(rot.matrix());
    noisy[(0, 1)] += noise[0];
    noisy[(1, 2)] += noise[1];
    noisy[(2, 0)] += noise[2];
    let noisy_s = noisy.map(s::<S>);
    let p = Rotation3::try_nearest_rotation(&noisy_s)
        .map_err(|e| TestCaseError::fail(format!("{e}")))?;
    let reference = svd_polar(&m64(&noisy_s));
    prop_assert!(
        max_diff(&m64(p.matrix()), &reference) <= 16.0 * e,
        "vs SVD polar"
    );
    Ok(())
}

/// F32-5: subnormal rotation vectors give I + [r]ₓ, finite, in exp, log and the Jacobians.
fn subnormal<S: Real>(r: [f64; 3], scale: f64) -> Res {
    let rv = v3::<S>(r).map(|x| x * s::<S>(scale));
    let rot = Rotation3::exp(&rv);
    prop_assert!(rot.is_finite());
    let skew = obscura_core::linalg::skew(&v64(&rv));
    prop_assert!(max_diff(&m64(rot.matrix()), &(Matrix3::identity() + skew)) <= 2.0 * eps::<S>());
    prop_assert!(rot.log().iter().all(|x| x.is_finite()));
    prop_assert!(UnitQuaternion::exp(&rv).is_finite());
    prop_assert!(Rotation3::right_jacobian(&rv).iter().all(|x| x.is_finite()));
    prop_assert!(
        Rotation3::exp_jacobian(&rv, &v3([1.0, 2.0, 3.0]))
            .iter()
            .all(|x| x.is_finite())
    );
    Ok(())
}

/// The angles of the Jacobian tests (the brief's set, including both branch sides).
fn jacobian_angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(1e-9),
        Just(1e-4),
        Just(0.5),
        Just(2.0),
        Just(3.0),
        Just(std::f64::consts::PI - 1e-6),
    ]
}

/// Central difference of f at x along each axis with step h (a 3×3 Jacobian).
fn central_diff(
    f: impl Fn(&Vector3<f64>) -> Vector3<f64>,
    x: &Vector3<f64>,
    h: f64,
) -> Matrix3<f64> {
    let mut j = Matrix3::zeros();
    for k in 0..3 {
        let mut dx = Vector3::zeros();
        dx[k] = h;
        j.set_column(k, &((f(&(x + dx)) - f(&(x - dx))) / (2.0 * h)));
    }
    j
}

fn rel_mat(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

/// f64: ∂(R(r)p)/∂r, J_r and J_r⁻¹ against central differences, rel ≤ 1e-7.
fn jacobians_fd(n: [f64; 3], theta: f64, p: [f64; 3]) -> Res {
    let r = Vector3::new(n[0] * theta, n[1] * theta, n[2] * theta);
    let p = Vector3::from(p);
    let analytic = Rotation3::exp_jacobian(&r, &p);
    let fd = central_diff(|x| Rotation3::exp(x).rotate(&p), &r, 1e-5);
    prop_assert!(
        rel_mat(&analytic, &fd) <= 1e-7,
        "d(Rp)/dr: {:e}",
        rel_mat(&analytic, &fd)
    );
    // J_r: exp(r + δ) = exp(r)·exp(J_r δ)  ⇒  J_r δ = log(exp(r)ᵀ exp(r + δ)).
    let rot = Rotation3::exp(&r);
    let jr_fd = central_diff(
        |x| rot.inverse().compose(&Rotation3::exp(x)).log(),
        &r,
        1e-5,
    );
    let jr = Rotation3::right_jacobian(&r);
    prop_assert!(
        rel_mat(&jr, &jr_fd) <= 1e-7,
        "J_r: {:e}",
        rel_mat(&jr, &jr_fd)
    );
    // J_r⁻¹: log(exp(r)·exp(δ)) = r + J_r⁻¹δ. A step below the distance to π keeps the log on
    // one branch.
    let h = if std::f64::consts::PI - theta < 1e-4 {
        1e-7
    } else {
        1e-5
    };
    let jinv_fd = central_diff(
        |d| rot.compose(&Rotation3::exp(d)).log(),
        &Vector3::zeros(),
        h,
    );
    let jinv = Rotation3::try_right_jacobian_inverse(&r)
        .map_err(|e| TestCaseError::fail(format!("{e}")))?;
    prop_assert!(
        rel_mat(&jinv, &jinv_fd) <= 1e-7,
        "J_r⁻¹: {:e}",
        rel_mat(&jinv, &jinv_fd)
    );
    prop_assert!((jr * jinv - Matrix3::identity()).amax() <= 1e-13);
    Ok(())
}

/// f32: the Jacobians agree with the f64 implementation at the same (f32) inputs.
fn jacobians_f32_vs_f64(n: [f64; 3], theta: f64, p: [f64; 3]) -> Res {
    let r32 = v3::<f32>([n[0] * theta, n[1] * theta, n[2] * theta]);
    let p32 = v3::<f32>(p);
    let (r64, p64) = (v64(&r32), v64(&p32));
    let limit = 4e-6;
    let a = m64(&Rotation3::exp_jacobian(&r32, &p32));
    prop_assert!(rel_mat(&a, &Rotation3::exp_jacobian(&r64, &p64)) <= limit);
    let a = m64(&Rotation3::right_jacobian(&r32));
    prop_assert!(rel_mat(&a, &Rotation3::right_jacobian(&r64)) <= limit);
    let a = Rotation3::try_right_jacobian_inverse(&r32).map(|m| m64(&m));
    let b = Rotation3::try_right_jacobian_inverse(&r64);
    match (a, b) {
        (Ok(a), Ok(b)) => prop_assert!(rel_mat(&a, &b) <= limit),
        _ => prop_assert!(false, "inverse right Jacobian failed"),
    }
    Ok(())
}

macro_rules! rotation_suite {
    ($name:ident, $s:ty, small_tol: $small:expr, near_pi_k: $k_lo:expr, $k_hi:expr, pi_tol: $pi:expr) => {
        mod $name {
            use super::*;
            type S = $s;

            proptest! {

                #[test]
                fn log_exp_small_angles(r in rvec_with(log_uniform(-12.0, 0.0))) {
                    log_exp_round_trip::<S>(r, $small)?;
                }

                #[test]
                fn log_exp_any_angle(r in rvec_with(0.0..3.1)) {
                    log_exp_round_trip::<S>(r, $small)?;
                }

                #[test]
                fn log_exp_near_pi(r in rvec_with(near_pi($k_lo, $k_hi))) {
                    log_exp_round_trip::<S>(r, $pi)?;
                }

                #[test]
                fn exp_log_any(r in any_rvec()) {
                    exp_log_round_trip::<S>(r)?;
                }

                #[test]
                fn exp_log_near_pi(r in rvec_with(near_pi(0.0, 16.0))) {
                    exp_log_round_trip::<S>(r)?;
                }

                #[test]
                fn quaternion_matrix(r in prop_oneof![any_rvec(), rvec_with(near_pi(3.0, 16.0)), rvec_with(log_uniform(-12.0, 0.0))]) {
                    quat_matrix_round_trip::<S>(r)?;
                }

                #[test]
                fn composition_homomorphism(a in any_rvec(), b in any_rvec(), v in point(10.0)) {
                    homomorphism::<S>(a, b, v)?;
                }

                #[test]
                fn axis_angle_consistent(n in unit_vector(), angle in 1e-3f64..3.1) {
                    axis_angle::<S>(n, angle)?;
                }

                #[test]
                fn slerp_geodesic(a in any_rvec(), b in any_rvec(), t in 0.0f64..1.0) {
                    slerp_props::<S>(a, b, t)?;
                }

                #[test]
                fn rotation_between(a in unit_vector(), b in unit_vector(), la in log_uniform(-3.0, 3.0), lb in log_uniform(-3.0, 3.0)) {
                    arc::<S>(a, b, la, lb)?;
                }

                #[test]
                fn projection_onto_so3(r in any_rvec(), scale in log_uniform(-3.0, 3.0), noise in point(0.05)) {
                    nearest::<S>(r, scale, noise)?;
                }

                #[test]
                fn subnormal_rotation_vectors(r in point(1.0), k in 0usize..3) {
                    let scale = if <S as Real>::MANTISSA_DIGITS > 24 { [1e-310, 1e-315, 1e-320][k] } else { [1e-39, 1e-41, 1e-44][k] };
                    subnormal::<S>(r, scale)?;
                }
            }
        }
    };
}

rotation_suite!(f64_suite, f64, small_tol: 1e-13, near_pi_k: 4.0, 12.0, pi_tol: 1e-12);
rotation_suite!(f32_suite, f32, small_tol: 2e-6, near_pi_k: 2.0, 4.0, pi_tol: 2e-6);

proptest! {

    #[test]
    fn jacobians_against_finite_differences_f64(n in unit_vector(), theta in jacobian_angle(), p in point(3.0)) {
        jacobians_fd(n, theta, p)?;
    }

    #[test]
    fn jacobians_f32_agree_with_f64(n in unit_vector(), theta in jacobian_angle(), p in point(3.0)) {
        jacobians_f32_vs_f64(n, theta, p)?;
    }
}

//! ROT-4 (matrix → quaternion at trace ≈ −1), ROT-5 (quaternion angle for |w| ≥ 1 and
//! non-unit q), ROT-7 (rotation taking a to b, antiparallel).

use super::data::{QANGLE_F32, QANGLE_F64, QUAT_F32, QUAT_F64};
use super::{mat3, max_diff_mat, max_diff_vec, quat_array, quat_unchecked, table};
use crate::{Checker, eps, tol};
use obscura_core::error::Error;
use obscura_core::linalg::{Vector3, try_normalize};
use obscura_core::math::Real;
use obscura_core::random::SplitMix64;
use obscura_core::rotation::{Rotation3, UnitQuaternion};

/// ROT-4: ‖q‖ = 1 ± 2ε, R(q) = R ± 8ε; and q = ±q_ref ± 4ε (the pivot method is
/// well-conditioned at trace −1).
const QUAT_NORM_LIMIT: f64 = 2.0;
/// See [`QUAT_NORM_LIMIT`].
const QUAT_MATRIX_LIMIT: f64 = 8.0;
/// See [`QUAT_NORM_LIMIT`].
const QUAT_REF_LIMIT: f64 = 4.0;
/// ROT-5: angle within 1e-6 relative in f32 (hard-cases); 1e-14 in f64 (a few ulp of
/// 2·atan2).
const ANGLE_REL_F64: f64 = 1e-14;
/// See [`ANGLE_REL_F64`].
const ANGLE_REL_F32: f64 = 1e-6;
/// ROT-5: the axis within 4ε.
const AXIS_LIMIT: f64 = 4.0;
/// ROT-5: random quaternions with ‖q‖ ∈ [0.5, 2] that must give finite results.
const RANDOM_QUATERNIONS: usize = 64;
/// ROT-7: R·a = b ± 4ε, ‖q‖ = 1 ± 2ε; nearly antiparallel in f32: |R·a − b| ≤ 2e-6.
const ARC_LIMIT: f64 = 4.0;
/// See [`ARC_LIMIT`].
const ARC_NEAR_ANTIPARALLEL_F32: f64 = 2e-6;

/// Runs the quaternion checks.
pub(super) fn run<S: Real>(c: &mut Checker<'_>) {
    rot4::<S>(c);
    rot5::<S>(c);
    rot7::<S>(c);
}

fn rot4<S: Real>(c: &mut Checker<'_>) {
    let e = eps::<S>();
    for case in table::<S, _>(QUAT_F64, QUAT_F32) {
        let rot = Rotation3::from_matrix_unchecked(mat3::<S>(case.matrix));
        let q = UnitQuaternion::from_rotation(&rot);
        c.le(
            case.names[0],
            (q.norm().to_f64() - 1.0).abs(),
            QUAT_NORM_LIMIT * e,
        );
        c.le(
            case.names[1],
            max_diff_mat(q.to_rotation().matrix(), case.matrix),
            QUAT_MATRIX_LIMIT * e,
        );
        let plus = max_diff_vec(&quat_array(&q), case.q);
        let minus = max_diff_vec(&quat_array(&-q), case.q);
        c.le(case.names[2], plus.min(minus), QUAT_REF_LIMIT * e);
    }
}

fn rot5<S: Real>(c: &mut Checker<'_>) {
    let e = eps::<S>();
    for case in table::<S, _>(QANGLE_F64, QANGLE_F32) {
        let q = quat_unchecked::<S>(case.q);
        let theta = q.angle().to_f64();
        let err = if case.theta == 0.0 {
            theta.abs()
        } else {
            (theta - case.theta).abs() / case.theta
        };
        c.le(case.names[0], err, tol::<S>(ANGLE_REL_F64, ANGLE_REL_F32));
        let (axis, _) = q.axis_angle();
        c.le(
            case.names[1],
            max_diff_vec(axis.as_slice(), case.axis),
            AXIS_LIMIT * e,
        );
    }
    c.holds(
        "ROT-5 try_new(0, 0, 0, 0) is Err(ZeroVector)",
        UnitQuaternion::<S>::try_new(S::ZERO, S::ZERO, S::ZERO, S::ZERO) == Err(Error::ZeroVector),
    );
    c.holds(
        "ROT-5 try_new with a NaN is Err(NotFinite)",
        UnitQuaternion::<S>::try_new(S::NAN, S::ONE, S::ZERO, S::ZERO) == Err(Error::NotFinite),
    );
    let mut rng = SplitMix64::new(0x0b5c_0005);
    let mut all_finite = true;
    for _ in 0..RANDOM_QUATERNIONS {
        let mut comps = [0.0f64; 4];
        for x in comps.iter_mut() {
            *x = rng.uniform(-1.0, 1.0);
        }
        let target = rng.uniform(0.5, 2.0);
        let n = Real::sqrt(comps.iter().map(|x| x * x).sum::<f64>());
        let k = if n > 0.0 { target / n } else { 1.0 };
        let [w, x, y, z] = comps.map(|x| S::from_f64(x * k));
        let q = UnitQuaternion::new_unchecked(w, x, y, z);
        let (axis, angle) = q.axis_angle();
        let r = q.log();
        all_finite &= angle.is_finite() && axis.iter().chain(r.iter()).all(|x| x.is_finite());
    }
    c.holds(
        "ROT-5 64 random q with ‖q‖ ∈ [0.5, 2]: angle, axis and log finite",
        all_finite,
    );
}

/// |R·a − b| (max component) for the unit vectors of a and b, through the quaternion and the
/// matrix; and |‖q‖ − 1|.
fn arc_errors<S: Real>(a: &Vector3<S>, b: &Vector3<S>) -> (f64, f64) {
    let (Ok(au), Ok(bu)) = (try_normalize(a), try_normalize(b)) else {
        return (f64::NAN, f64::NAN);
    };
    let (Ok(q), Ok(r)) = (
        UnitQuaternion::from_rotation_arc(a, b),
        Rotation3::rotation_between(a, b),
    ) else {
        return (f64::NAN, f64::NAN);
    };
    let dq = obscura_core::linalg::max_abs(&(q.rotate(&au) - bu)).to_f64();
    let dr = obscura_core::linalg::max_abs(&(r.rotate(&au) - bu)).to_f64();
    let worst = if dq.is_nan() || dr.is_nan() {
        f64::NAN
    } else {
        dq.max(dr)
    };
    (worst, (q.norm().to_f64() - 1.0).abs())
}

fn rot7<S: Real>(c: &mut Checker<'_>) {
    let e = eps::<S>();
    let v = |x: f64, y: f64, z: f64| Vector3::new(S::from_f64(x), S::from_f64(y), S::from_f64(z));
    let (d, n) = arc_errors(&v(0.0, 1.0, 0.0), &v(0.0, -1.0, 0.0));
    c.le("ROT-7 a = (0,1,0), b = −a: |R·a − b|", d, ARC_LIMIT * e);
    c.le("ROT-7 a = (0,1,0), b = −a: |‖q‖ − 1|", n, 2.0 * e);
    let near = v(1e-7, 0.0, -1.0);
    let (d, n) = arc_errors(&v(0.0, 0.0, 1.0), &near);
    c.le(
        "ROT-7 a = (0,0,1), b = normalize(1e-7, 0, −1): |R·a − b|",
        d,
        tol::<S>(ARC_LIMIT * eps::<f64>(), ARC_NEAR_ANTIPARALLEL_F32),
    );
    c.le(
        "ROT-7 a = (0,0,1), b = normalize(1e-7, 0, −1): |‖q‖ − 1|",
        n,
        2.0 * e,
    );
    let a = v(1.8, 0.0, 2.4);
    let (d, _) = arc_errors(&a, &a);
    c.le("ROT-7 a = b: |R·a − b|", d, ARC_LIMIT * e);
    c.holds(
        "ROT-7 a = b: exactly the identity",
        UnitQuaternion::from_rotation_arc(&a, &a) == Ok(UnitQuaternion::identity()),
    );
    let (d, n) = arc_errors(&v(0.3, -0.5, 0.2), &v(-2.0, 0.1, 0.7));
    c.le("ROT-7 generic pair: |R·a − b|", d, ARC_LIMIT * e);
    c.le("ROT-7 generic pair: |‖q‖ − 1|", n, 2.0 * e);
    c.holds(
        "ROT-7 zero vector is Err(ZeroVector)",
        Rotation3::rotation_between(&v(1.0, 0.0, 0.0), &v(0.0, 0.0, 0.0)) == Err(Error::ZeroVector),
    );
    // Antiparallel along each axis and a skew direction: the fallback axis must be orthogonal.
    let mut worst = 0.0f64;
    for a in [
        v(1.0, 0.0, 0.0),
        v(0.0, 0.0, -3.0),
        v(0.6, -0.8, 0.0),
        v(0.48, 0.6, 0.64),
    ] {
        let (d, _) = arc_errors(&a, &-a);
        worst = if d.is_nan() { f64::NAN } else { worst.max(d) };
    }
    c.le(
        "ROT-7 four antiparallel pairs: |R·a − b|",
        worst,
        ARC_LIMIT * e,
    );
}

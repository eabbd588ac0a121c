//! Target `rotation`: the exponential and logarithm of `Rotation3` and `UnitQuaternion`, and
//! the checked matrix and quaternion constructors, in f32 and f64.
//!
//! Decoded: a rotation vector (adversarial components, or an ordinary axis with an angle
//! log-uniform from subnormal to π − 10⁻³, or anywhere up to 10⁶ rad), a 3×3 matrix (an exact
//! rotation perturbed, or adversarial entries) with a tolerance, and a quaternion (any 4 scalars).
//!
//! Contract asserted:
//! - `Rotation3::try_exp`, `UnitQuaternion::try_exp`: `Err(NotFinite)` exactly for a non-finite
//!   component; `Ok` is a rotation (‖RᵀR − I‖_max ≤ 16ε measured in f64, det > 0; ‖q‖ = 1 ± 4ε), also for
//!   components near `MAX` whose length overflows; `exp` (unchecked) agrees with `try_exp`.
//! - `Rotation3::log`, `UnitQuaternion::log`: finite, |r| ≤ π(1 + 4ε), and exp(log(R)) = R to
//!   64ε per entry (the docs: accurate to a few ulp relative to θ at every angle).
//! - Round trip log(exp(r)) = r for θ = |r| ≤ π − 10⁻³: ‖·‖∞ error ≤ 64εθ·max(1, 0.1/(π − θ)),
//!   plus 16 smallest subnormals for subnormal r (hard-cases ROT-1…3).
//! - `Rotation3::try_from_matrix`, `UnitQuaternion::try_new`: only their documented errors;
//!   `Ok` values are rotations whose log is finite.

use obscura_core::linalg::{Matrix3, Vector3};
use obscura_core::{Error, Rotation3, UnitQuaternion};

use crate::{FuzzReal, Input, allowed, finite};

fn is_rotation<S: FuzzReal>(what: &str, m: &Matrix3<S>) {
    finite(what, m.as_slice());
    let m64 = m.map(|x| x.to_f64());
    let defect = (m64.transpose() * m64 - Matrix3::<f64>::identity())
        .abs()
        .max();
    let eps = S::EPSILON.to_f64();
    assert!(
        defect <= 16.0 * eps,
        "{what}: not orthonormal (defect {defect:e}): {m:?}"
    );
    assert!(m64.determinant() > 0.0, "{what}: det ≤ 0: {m:?}");
}

fn check_log<S: FuzzReal>(what: &str, r: &Vector3<S>) -> f64 {
    finite(what, r.as_slice());
    let n = r.map(|x| x.to_f64()).norm();
    let pi = core::f64::consts::PI;
    assert!(
        n <= pi * (1.0 + 4.0 * S::EPSILON.to_f64()),
        "{what}: |log| = {n} > π"
    );
    n
}

/// A rotation vector: adversarial, an ordinary axis with an angle in (0, π − 10⁻³], or large.
fn rotation_vector<S: FuzzReal>(inp: &mut Input<'_>) -> (Vector3<S>, bool) {
    match inp.byte() % 4 {
        0 => (
            Vector3::new(inp.scalar(), inp.scalar(), inp.scalar()),
            false,
        ),
        1 => (
            Vector3::new(
                inp.range(-1e6, 1e6),
                inp.range(-1e6, 1e6),
                inp.range(-1e6, 1e6),
            ),
            false,
        ),
        _ => {
            let a = Vector3::new(
                inp.range::<f64>(-1.0, 1.0),
                inp.range(-1.0, 1.0),
                inp.range(-1.0, 1.0),
            );
            let n = a.norm();
            if !(n > 1e-3) {
                return (Vector3::zeros(), true);
            }
            // log-uniform angle from 2⁻¹⁰⁸⁰ (subnormal or zero in both types) to π − 10⁻³.
            let top = core::f64::consts::PI - 1e-3;
            let theta = if inp.byte() % 4 == 0 {
                top * inp.unit()
            } else {
                top * 2f64.powf(-1080.0 * inp.unit())
            };
            let r = a * (theta / n);
            (
                Vector3::new(S::from_f64(r.x), S::from_f64(r.y), S::from_f64(r.z)),
                true,
            )
        }
    }
}

/// Decodes one input and checks the contract.
pub fn run<S: FuzzReal>(data: &[u8]) {
    let mut inp = Input::new(data);
    let eps = S::EPSILON.to_f64();
    let tiny = (S::MIN_POSITIVE * S::EPSILON).to_f64();
    let (r, round_trip) = rotation_vector::<S>(&mut inp);
    let r_finite = r.iter().all(|x| x.is_finite());

    let e = Rotation3::try_exp(&r);
    allowed("Rotation3::try_exp", &e, &[Error::NotFinite]);
    assert_eq!(e.is_err(), !r_finite, "Rotation3::try_exp of {r:?}: {e:?}");
    if let Ok(rot) = e {
        is_rotation("Rotation3::try_exp", rot.matrix());
        assert_eq!(Rotation3::exp(&r), rot, "exp and try_exp disagree");
        let log = rot.log();
        let theta = check_log("Rotation3::log", &log);
        let back = Rotation3::exp(&log);
        let d = (back.matrix() - rot.matrix())
            .map(|x| x.to_f64())
            .abs()
            .max();
        assert!(
            d <= 64.0 * eps,
            "exp(log(R)) differs from R by {d:e}: r = {r:?}, log = {log:?}"
        );
        if round_trip {
            let pi = core::f64::consts::PI;
            let th = r.map(|x| x.to_f64()).norm();
            let tol = 64.0 * eps * th * (0.1 / (pi - th)).max(1.0) + 16.0 * tiny;
            let err = (log - r).map(|x| x.to_f64()).amax();
            assert!(
                err <= tol,
                "log(exp(r)) - r = {err:e} > {tol:e} for r = {r:?} (θ = {theta})"
            );
        }
    }

    let q = UnitQuaternion::try_exp(&r);
    allowed("UnitQuaternion::try_exp", &q, &[Error::NotFinite]);
    assert_eq!(
        q.is_err(),
        !r_finite,
        "UnitQuaternion::try_exp of {r:?}: {q:?}"
    );
    if let Ok(q) = q {
        let n = q
            .to_array()
            .iter()
            .map(|x| x.to_f64().powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            (n - 1.0).abs() <= 4.0 * eps,
            "exp quaternion not unit: {q:?}"
        );
        let log = q.log();
        check_log("UnitQuaternion::log", &log);
        if round_trip {
            let pi = core::f64::consts::PI;
            let th = r.map(|x| x.to_f64()).norm();
            let tol = 64.0 * eps * th * (0.1 / (pi - th)).max(1.0) + 16.0 * tiny;
            let err = (log - r).map(|x| x.to_f64()).amax();
            assert!(
                err <= tol,
                "quaternion log(exp(r)) - r = {err:e} > {tol:e} for r = {r:?}"
            );
        }
    }

    // A matrix: an exact rotation perturbed, or arbitrary entries.
    let m: Matrix3<S> = match (inp.byte() % 2, &e) {
        (0, Ok(rot)) => {
            let k: S = inp.scalar();
            let mut m = *rot.matrix();
            let i = usize::from(inp.byte()) % 9;
            m[i] += k * S::EPSILON;
            m
        }
        _ => Matrix3::from_fn(|_, _| inp.scalar()),
    };
    let tol: S = inp.scalar();
    let rm = Rotation3::try_from_matrix(&m, tol);
    allowed(
        "Rotation3::try_from_matrix",
        &rm,
        &[
            Error::NotFinite,
            Error::NotARotation,
            Error::Singular,
            Error::IllConditioned,
            Error::NotConverged,
        ],
    );
    if let Ok(rot) = rm {
        is_rotation("Rotation3::try_from_matrix", rot.matrix());
        check_log("Rotation3::try_from_matrix log", &rot.log());
    }

    let qa: [S; 4] = core::array::from_fn(|_| inp.scalar());
    let q = UnitQuaternion::try_new(qa[0], qa[1], qa[2], qa[3]);
    allowed(
        "UnitQuaternion::try_new",
        &q,
        &[Error::NotFinite, Error::ZeroVector],
    );
    if let Ok(q) = q {
        let n = q
            .to_array()
            .iter()
            .map(|x| x.to_f64().powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            (n - 1.0).abs() <= 4.0 * eps,
            "try_new quaternion not unit: {q:?}"
        );
        check_log("UnitQuaternion::log (try_new)", &q.log());
        is_rotation("UnitQuaternion::to_rotation", q.to_rotation().matrix());
    }
}

//! Shared helpers of the rotation and 3D transform test suites: proptest strategies built from
//! f64 draws rounded to the scalar under test, tolerances in units of the scalar's ε, and
//! f64 reference computations (nalgebra's own f64 SVD, which is independent of the crate's
//! kernels).

#![allow(dead_code)]

use obscura_core::Real;
use obscura_core::linalg::{Matrix3, Vector3};
use proptest::prelude::*;

/// `x` rounded to `S`.
pub(crate) fn s<S: Real>(x: f64) -> S {
    S::from_f64(x)
}

/// ε of `S` as an f64.
pub(crate) fn eps<S: Real>() -> f64 {
    S::EPSILON.to_f64()
}

/// `f64_tol` for 53-bit scalars, `f32_tol` for 24-bit ones.
pub(crate) fn tol<S: Real>(f64_tol: f64, f32_tol: f64) -> f64 {
    if S::MANTISSA_DIGITS > 24 {
        f64_tol
    } else {
        f32_tol
    }
}

/// A vector of `S` from f64 components.
pub(crate) fn v3<S: Real>(v: [f64; 3]) -> Vector3<S> {
    Vector3::new(s(v[0]), s(v[1]), s(v[2]))
}

/// A matrix of `S` widened to f64.
pub(crate) fn m64<S: Real>(m: &Matrix3<S>) -> Matrix3<f64> {
    m.map(|x| x.to_f64())
}

/// A vector of `S` widened to f64.
pub(crate) fn v64<S: Real>(v: &Vector3<S>) -> Vector3<f64> {
    v.map(|x| x.to_f64())
}

/// A uniformly distributed unit vector (normalised Gaussian-free draw: rejection from the
/// cube).
pub(crate) fn unit_vector() -> impl Strategy<Value = [f64; 3]> {
    [-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0]
        .prop_filter("inside the unit ball, not tiny", |v| {
            let n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            (0.01..=1.0).contains(&n2)
        })
        .prop_map(|v| {
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            [v[0] / n, v[1] / n, v[2] / n]
        })
}

/// A rotation vector θ·n with n uniform on the sphere and θ from `angle`.
pub(crate) fn rvec_with(angle: impl Strategy<Value = f64>) -> impl Strategy<Value = [f64; 3]> {
    (unit_vector(), angle).prop_map(|(n, t)| [n[0] * t, n[1] * t, n[2] * t])
}

/// θ log-uniform in [10^lo, 10^hi].
pub(crate) fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi).prop_map(|e| 10f64.powf(e))
}

/// θ just below π: π − 10^(−k), k uniform in [k_lo, k_hi].
pub(crate) fn near_pi(k_lo: f64, k_hi: f64) -> impl Strategy<Value = f64> {
    (k_lo..k_hi).prop_map(|k| std::f64::consts::PI - 10f64.powf(-k))
}

/// A general rotation vector, θ uniform in [0, π).
pub(crate) fn any_rvec() -> impl Strategy<Value = [f64; 3]> {
    rvec_with(0.0..std::f64::consts::PI)
}

/// A point in the cube [−r, r]³.
pub(crate) fn point(r: f64) -> impl Strategy<Value = [f64; 3]> {
    [-r..r, -r..r, -r..r]
}

/// The orthogonal polar factor of `m` in f64 by nalgebra's SVD (independent of the crate).
pub(crate) fn svd_polar(m: &Matrix3<f64>) -> Matrix3<f64> {
    let svd = m.svd(true, true);
    let (u, vt) = (svd.u.expect("U"), svd.v_t.expect("Vᵀ"));
    u * vt
}

/// max |a − b| over the entries.
pub(crate) fn max_diff(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).amax()
}

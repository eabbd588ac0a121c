//! Shared checks: group `rot` — the rotation hard cases ROT-1 … ROT-9 of docs/hard-cases.md, the
//! SO(3) coefficients (F32-2) and the exp Jacobian, over the mpmath tables of [`data`].
//!
//! Every check is a few hundred floating-point operations (ROT-8 composes 64 rotations), so the
//! whole group runs on the Cortex-M firmware; the large randomized sweeps (10⁵ random
//! rotations, 10⁶ compositions) are host tests in `core/tests/rotation3_*.rs`.
//!
//! Tolerances follow docs/hard-cases.md, per precision through [`crate::tol`]; where the
//! catalogue gives none, the limit is stated beside the check in ε units of the scalar.

#[rustfmt::skip] // generated: formatted by its generator
pub mod data;
mod exp_log;
mod interp;
mod jacobian;
mod ortho;
mod quat;

use crate::Checker;
use obscura_core::linalg::{Matrix3, Vector3};
use obscura_core::math::Real;
use obscura_core::rotation::UnitQuaternion;

/// Runs every check of this group.
pub fn run<S: Real>(c: &mut Checker<'_>) {
    exp_log::run::<S>(c);
    quat::run::<S>(c);
    interp::run::<S>(c);
    ortho::run::<S>(c);
    jacobian::run::<S>(c);
}

/// The table for the precision of `S`: `f64_table` for more than 24 significand bits.
fn table<S: Real, T>(f64_table: &'static [T], f32_table: &'static [T]) -> &'static [T] {
    if S::MANTISSA_DIGITS > 24 {
        f64_table
    } else {
        f32_table
    }
}

/// Entry `i` of a table slice (NaN if missing, which then fails the check instead of
/// panicking).
#[inline]
fn at(v: &[f64], i: usize) -> f64 {
    v.get(i).copied().unwrap_or(f64::NAN)
}

/// A 3-vector of `S` from a table slice.
fn vec3<S: Real>(v: &[f64]) -> Vector3<S> {
    Vector3::new(
        S::from_f64(at(v, 0)),
        S::from_f64(at(v, 1)),
        S::from_f64(at(v, 2)),
    )
}

/// A 3×3 matrix of `S` from a row-major table slice.
fn mat3<S: Real>(v: &[f64]) -> Matrix3<S> {
    Matrix3::from_fn(|i, j| S::from_f64(at(v, 3 * i + j)))
}

/// A quaternion of `S` from a (w, x, y, z) table slice, without normalisation.
fn quat_unchecked<S: Real>(v: &[f64]) -> UnitQuaternion<S> {
    let e = |i| S::from_f64(at(v, i));
    UnitQuaternion::new_unchecked(e(0), e(1), e(2), e(3))
}

/// max |m − ref| over the entries (row-major reference), in f64; NaN-propagating.
fn max_diff_mat<S: Real>(m: &Matrix3<S>, reference: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let d = (m[(i, j)].to_f64() - at(reference, 3 * i + j)).abs();
            if d.is_nan() {
                return f64::NAN;
            }
            worst = worst.max(d);
        }
    }
    worst
}

/// max |a − b| over the entries, in f64; NaN-propagating.
fn max_diff_mats<S: Real>(a: &Matrix3<S>, b: &Matrix3<S>) -> f64 {
    let mut worst = 0.0f64;
    for (x, y) in a.iter().zip(b.iter()) {
        let d = (x.to_f64() - y.to_f64()).abs();
        if d.is_nan() {
            return f64::NAN;
        }
        worst = worst.max(d);
    }
    worst
}

/// max |v − ref| over the components, in f64; NaN-propagating.
fn max_diff_vec<S: Real>(v: &[S], reference: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for (i, x) in v.iter().enumerate() {
        let d = (x.to_f64() - at(reference, i)).abs();
        if d.is_nan() {
            return f64::NAN;
        }
        worst = worst.max(d);
    }
    worst
}

/// ‖m − ref‖_F / ‖ref‖_F (row-major reference), in f64.
fn rel_frobenius<S: Real>(m: &Matrix3<S>, reference: &[f64]) -> f64 {
    let (mut num, mut den) = (0.0f64, 0.0f64);
    for i in 0..3 {
        for j in 0..3 {
            let r = at(reference, 3 * i + j);
            let d = m[(i, j)].to_f64() - r;
            num += d * d;
            den += r * r;
        }
    }
    Real::sqrt(num) / Real::sqrt(den)
}

/// The quaternion's components as an array, (w, x, y, z).
fn quat_array<S: Real>(q: &UnitQuaternion<S>) -> [S; 4] {
    q.to_array()
}

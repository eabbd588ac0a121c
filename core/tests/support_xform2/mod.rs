//! Shared generators and comparisons for the Rotation2 / Transform2 / fit test suites.
//!
//! Transforms are sampled from 8 uniform parameters in [−1, 1], so the same draw builds the
//! same map in f32 and in f64 (tests generate noise-free data in f64 and round it to `S`).
//! Sampled maps are well conditioned by construction (scales in [½, 2], cond(A) ≤ 4,
//! perspective terms ≤ 0.05) so that compositions of three stay far from singular and points
//! of [−1, 1]² never approach the line at infinity.
#![allow(dead_code)]

use nalgebra::{Matrix2, Matrix3, Point2, Vector2, Vector3};
use obscura_core::{
    Affine2, Homography2, Real, Rigid2, Rotation2, Similarity2, Transform2, Translation2,
};
use proptest::prelude::*;
use std::f64::consts::PI;

/// ε of `S` as an f64.
pub(crate) fn eps<S: Real>() -> f64 {
    S::EPSILON.to_f64()
}

/// `k·ε_S·max(1, scale)`: the absolute tolerance for a quantity of magnitude `scale` after a
/// bounded number of well-conditioned operations.
pub(crate) fn tol<S: Real>(k: f64, scale: f64) -> f64 {
    k * eps::<S>() * scale.max(1.0)
}

/// A literal in `S`.
pub(crate) fn s<S: Real>(x: f64) -> S {
    S::from_f64(x)
}

/// The point (x, y) in `S`.
pub(crate) fn pt<S: Real>(x: f64, y: f64) -> Point2<S> {
    Point2::new(s(x), s(y))
}

/// A point widened to f64.
pub(crate) fn p64<S: Real>(p: &Point2<S>) -> Point2<f64> {
    Point2::new(p.x.to_f64(), p.y.to_f64())
}

/// A matrix widened to f64.
pub(crate) fn m64<S: Real>(m: &Matrix3<S>) -> Matrix3<f64> {
    m.map(|x| x.to_f64())
}

/// `m/‖m‖_F` with det ≥ 0: the representative of a homogeneous matrix up to scale.
pub(crate) fn canonical(m: &Matrix3<f64>) -> Matrix3<f64> {
    let n = m.norm();
    let u = m / n;
    if u.determinant() < 0.0 { -u } else { u }
}

/// max |canonical(a) − canonical(b)|: 0 when a and b are the same projective map.
pub(crate) fn map_distance(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (canonical(a) - canonical(b)).abs().max()
}

/// Strategy: the 8 parameters of a sampled transform.
pub(crate) fn params() -> impl Strategy<Value = [f64; 8]> {
    proptest::array::uniform8(-1.0f64..1.0)
}

/// Strategy: a point of [−1, 1]².
pub(crate) fn unit_point() -> impl Strategy<Value = (f64, f64)> {
    (-1.0f64..1.0, -1.0f64..1.0)
}

fn rot(angle: f64) -> Matrix2<f64> {
    let (s, c) = angle.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// The linear part R(πu₀)·diag(2^u₁, ±2^u₂)·R(πu₃), the sign from u₄: cond ≤ 4, either
/// orientation.
fn sample_linear(u: &[f64; 8]) -> Matrix2<f64> {
    let sign = if u[4] >= 0.0 { 1.0 } else { -1.0 };
    rot(PI * u[0])
        * Matrix2::new(2f64.powf(u[1]), 0.0, 0.0, sign * 2f64.powf(u[2]))
        * rot(PI * u[3])
}

/// A transform of the class built from 8 uniform parameters (the f64 matrix of the same draw
/// is [`Sample::sample_matrix`]).
pub(crate) trait Sample<S: Real>: Transform2<S> {
    /// The transform in `S`.
    fn sample(u: &[f64; 8]) -> Self;
    /// The exact (f64) matrix of the same draw.
    fn sample_matrix(u: &[f64; 8]) -> Matrix3<f64>;
}

fn affine_matrix(a: &Matrix2<f64>, t: &Vector2<f64>) -> Matrix3<f64> {
    Matrix3::new(
        a[(0, 0)],
        a[(0, 1)],
        t.x,
        a[(1, 0)],
        a[(1, 1)],
        t.y,
        0.0,
        0.0,
        1.0,
    )
}

impl<S: Real> Sample<S> for Translation2<S> {
    fn sample(u: &[f64; 8]) -> Self {
        Translation2::new(s(2.0 * u[5]), s(2.0 * u[6]))
    }
    fn sample_matrix(u: &[f64; 8]) -> Matrix3<f64> {
        affine_matrix(&Matrix2::identity(), &Vector2::new(2.0 * u[5], 2.0 * u[6]))
    }
}

impl<S: Real> Sample<S> for Rigid2<S> {
    fn sample(u: &[f64; 8]) -> Self {
        Rigid2::new(
            Rotation2::from_angle(s(PI * u[0])),
            Vector2::new(s(2.0 * u[5]), s(2.0 * u[6])),
        )
    }
    fn sample_matrix(u: &[f64; 8]) -> Matrix3<f64> {
        affine_matrix(&rot(PI * u[0]), &Vector2::new(2.0 * u[5], 2.0 * u[6]))
    }
}

impl<S: Real> Sample<S> for Similarity2<S> {
    fn sample(u: &[f64; 8]) -> Self {
        Similarity2::try_new(
            s(2f64.powf(u[1])),
            Rotation2::from_angle(s(PI * u[0])),
            Vector2::new(s(2.0 * u[5]), s(2.0 * u[6])),
        )
        .expect("valid similarity")
    }
    fn sample_matrix(u: &[f64; 8]) -> Matrix3<f64> {
        affine_matrix(
            &(rot(PI * u[0]) * 2f64.powf(u[1])),
            &Vector2::new(2.0 * u[5], 2.0 * u[6]),
        )
    }
}

impl<S: Real> Sample<S> for Affine2<S> {
    fn sample(u: &[f64; 8]) -> Self {
        let a = sample_linear(u);
        Affine2::try_new(a.map(s), Vector2::new(s(2.0 * u[5]), s(2.0 * u[6])))
            .expect("valid affine")
    }
    fn sample_matrix(u: &[f64; 8]) -> Matrix3<f64> {
        affine_matrix(&sample_linear(u), &Vector2::new(2.0 * u[5], 2.0 * u[6]))
    }
}

impl<S: Real> Sample<S> for Homography2<S> {
    fn sample(u: &[f64; 8]) -> Self {
        Homography2::try_from_matrix(&<Self as Sample<S>>::sample_matrix(u).map(s))
            .expect("valid homography")
    }
    fn sample_matrix(u: &[f64; 8]) -> Matrix3<f64> {
        // Smaller translation and a small perspective row keep compositions regular.
        let mut m = affine_matrix(
            &(sample_linear(u) * 0.75),
            &Vector2::new(0.5 * u[5], 0.5 * u[6]),
        );
        m[(2, 0)] = 0.05 * u[7];
        m[(2, 1)] = 0.05 * u[6] * u[0];
        m
    }
}

/// H·(x, y, 1) dehomogenised, in f64.
pub(crate) fn apply64(m: &Matrix3<f64>, p: &Point2<f64>) -> Point2<f64> {
    let v = m * Vector3::new(p.x, p.y, 1.0);
    Point2::new(v.x / v.z, v.y / v.z)
}

/// Twice the signed area of the triangle (p, q, r).
pub(crate) fn orient(p: &Point2<f64>, q: &Point2<f64>, r: &Point2<f64>) -> f64 {
    (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x)
}

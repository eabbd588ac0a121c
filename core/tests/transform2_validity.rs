//! The checked constructors of the 2D hierarchy, for f32 and f64: the rcond rule of
//! `Affine2::try_new` against exact condition numbers (XFORM-2), the scale, sign and units
//! invariance of `Homography2` (XFORM-3), points on the line sent to infinity (HOMOG-3), and
//! the validation of similarity scales.

use crate::support_xform2;

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use obscura_core::homog::Line2;
use obscura_core::linalg::RCOND_FACTOR;
use obscura_core::{Affine2, Error, Homography2, Real, Rotation2, Similarity2, Transform2};
use proptest::prelude::*;
use support_xform2::*;

/// [[1, 1], [1, 1 + 2⁻ᵏ]]: exact rcond₁ = δ/(2 + δ)² for the δ that S can represent.
fn ill_conditioned<S: Real>() {
    let threshold = RCOND_FACTOR * eps::<S>();
    for k in 1..64 {
        let delta = 2f64.powi(-k);
        let d = s::<S>(1.0 + delta) - S::ONE; // the δ that survives rounding
        let a = Matrix2::new(S::ONE, S::ONE, S::ONE, S::ONE + d);
        let got = Affine2::try_new(a, Vector2::zeros());
        let d = d.to_f64();
        if d == 0.0 {
            assert_eq!(got, Err(Error::Singular), "k = {k}");
            continue;
        }
        let rcond = d / (2.0 + d).powi(2);
        if rcond < threshold / 2.0 {
            assert_eq!(got, Err(Error::IllConditioned), "k = {k}, rcond {rcond:e}");
        } else if rcond > threshold * 2.0 {
            assert!(got.is_ok(), "k = {k}, rcond {rcond:e}: {got:?}");
        }
    }
}

#[test]
fn affine_rcond_rule_f32() {
    ill_conditioned::<f32>();
}

#[test]
fn affine_rcond_rule_f64() {
    ill_conditioned::<f64>();
}

fn rot(a: f64) -> Matrix2<f64> {
    let (s, c) = a.sin_cos();
    Matrix2::new(c, -s, s, c)
}

fn conditioning<S: Real>(a: f64, b: f64, e: f64) -> Result<(), TestCaseError> {
    // Singular values 1 and σ = 10⁻ᵉ; 1-norm and 2-norm condition agree within a factor 2.
    let sigma = 10f64.powf(-e);
    let m = rot(a) * Matrix2::new(1.0, 0.0, 0.0, sigma) * rot(b);
    let got = Affine2::try_new(m.map(s::<S>), Vector2::zeros());
    let threshold = RCOND_FACTOR * eps::<S>();
    if sigma > 8.0 * threshold {
        prop_assert!(got.is_ok(), "σ = {sigma:e}: {got:?}");
    } else if sigma < threshold / 8.0 {
        prop_assert!(
            matches!(got, Err(Error::IllConditioned | Error::Singular)),
            "σ = {sigma:e}: {got:?}"
        );
    }
    Ok(())
}

fn homography_scale_sign_units<S: Real>(u: &[f64; 8], k: i32, j: i32) -> Result<(), TestCaseError> {
    let m = <Homography2<S> as Sample<S>>::sample_matrix(u).map(s::<S>);
    let h = Homography2::try_from_matrix(&m).unwrap();
    // λ = ±2ᵏ scales exactly: the stored matrix is bit-identical.
    for lambda in [2f64.powi(k), -(2f64.powi(k))] {
        let scaled = Homography2::try_from_matrix(&(m * s::<S>(lambda))).unwrap();
        prop_assert_eq!(scaled.matrix(), h.matrix());
    }
    // A change of units in either plane, diag(2ʲ, 2ʲ, 1), keeps the map regular.
    let d = Matrix3::new(
        2f64.powi(j),
        0.0,
        0.0,
        0.0,
        2f64.powi(j),
        0.0,
        0.0,
        0.0,
        1.0,
    )
    .map(s::<S>);
    prop_assert!(Homography2::try_from_matrix(&(d * m)).is_ok());
    prop_assert!(Homography2::try_from_matrix(&(m * d)).is_ok());
    prop_assert!(Homography2::try_from_matrix(&(d * m * d)).is_ok());
    // Stored form: unit Frobenius norm, positive determinant.
    let st = m64(&h.matrix());
    prop_assert!((st.norm() - 1.0).abs() <= 4.0 * eps::<S>());
    prop_assert!(st.determinant() > 0.0);
    Ok(())
}

/// Regular maps whose zeros defeat a single pass of row-then-column scaling (the first was
/// found by the proptest above in CI, f32, j = −16): a translation along one axis only, no
/// perspective row, or a perspective row along one axis. Each in units 2ʲ on either side
/// and on both, with j over the whole range the proptest draws.
fn sparse_units_are_regular<S: Real>() {
    let (c, sn) = (0.75 * (0.1f64).cos(), 0.75 * (0.1f64).sin());
    let shapes = [
        // [[0.75R, (0.36, 0)ᵀ], [0, 0, 1]]: the CI case.
        Matrix3::new(c, -sn, 0.36, sn, c, 0.0, 0.0, 0.0, 1.0),
        // A perspective row along x and a translation along x.
        Matrix3::new(c, -sn, 0.36, sn, c, 0.0, 0.04, 0.0, 1.0),
        // Translation along y, perspective along y.
        Matrix3::new(c, -sn, 0.0, sn, c, -0.3, 0.0, 0.03, 1.0),
        // Pure linear part.
        Matrix3::new(c, -sn, 0.0, sn, c, 0.0, 0.0, 0.0, 1.0),
    ];
    for (n, m) in shapes.iter().enumerate() {
        let m = m.map(s::<S>);
        for j in -30..30 {
            let k = s::<S>(2f64.powi(j));
            let d = Matrix3::new(
                k,
                S::ZERO,
                S::ZERO,
                S::ZERO,
                k,
                S::ZERO,
                S::ZERO,
                S::ZERO,
                S::ONE,
            );
            let (dl, kd) = (d.map(|v| v.to_f64()), 2f64.powi(-j));
            let dl_inv = Matrix3::new(kd, 0.0, 0.0, 0.0, kd, 0.0, 0.0, 0.0, 1.0);
            // (matrix, the scaling on its left)
            for (side, x, left) in [
                ("d·m", d * m, true),
                ("m·d", m * d, false),
                ("d·m·d", d * m * d, true),
            ] {
                let got = Homography2::try_from_matrix(&x);
                assert!(got.is_ok(), "shape {n}, {side}, j = {j}: {got:?}");
                // The inverse exists too: D_l⁻¹·H·H⁻¹·D_l ∝ I (D_l undone so that every entry of
                // the product is on the scale of m's, where rounding is a few ε).
                let h = got.unwrap();
                let inv = h.try_inverse();
                assert!(inv.is_ok(), "shape {n}, {side}, j = {j}: {inv:?}");
                let p = m64(&h.matrix()) * m64(&inv.unwrap().matrix());
                let q = if left { dl_inv * p * dl } else { p };
                let err = (q / q[(0, 0)] - Matrix3::identity()).abs().max();
                assert!(
                    err <= 64.0 * eps::<S>(),
                    "shape {n}, {side}, j = {j}: {err:e}"
                );
            }
        }
    }
}

#[test]
fn sparse_homographies_in_any_units_are_regular_f32() {
    sparse_units_are_regular::<f32>();
}

#[test]
fn sparse_homographies_in_any_units_are_regular_f64() {
    sparse_units_are_regular::<f64>();
}

fn homography_singular<S: Real>(v: &[f64; 8], w: &[f64; 8]) -> Result<(), TestCaseError> {
    // Rank 2: a sum of two outer products.
    let (a, b) = (
        Vector3::new(v[0], v[1], v[2]),
        Vector3::new(v[3], v[4], v[5]),
    );
    let (c, d) = (
        Vector3::new(w[0], w[1], w[2]),
        Vector3::new(w[3], w[4], w[5]),
    );
    prop_assume!(a.cross(&c).norm() > 0.1 && b.cross(&d).norm() > 0.1);
    let m = a * b.transpose() + c * d.transpose();
    prop_assert_eq!(
        Homography2::try_from_matrix(&m.map(s::<S>)).err(),
        Some(Error::Singular)
    );
    // Rank 1 and the zero matrix too.
    prop_assert_eq!(
        Homography2::try_from_matrix(&(a * b.transpose()).map(s::<S>)).err(),
        Some(Error::Singular)
    );
    prop_assert_eq!(
        Homography2::<S>::try_from_matrix(&Matrix3::zeros()).err(),
        Some(Error::Singular)
    );
    Ok(())
}

fn vanishing_line<S: Real>(x: i32, near: f64) -> Result<(), TestCaseError> {
    // Last row (½, ¼, 1): points with ½x + ¼y + 1 = 0, i.e. y = −4 − 2x, go to infinity.
    let m = Matrix3::new(2.0, 0.5, 2.0, -0.25, 1.0, 1.0, 0.5, 0.25, 1.0).map(s::<S>);
    let h = Homography2::try_from_matrix(&m).unwrap();
    let xf = f64::from(x) / 8.0;
    let p = pt::<S>(xf, -4.0 - 2.0 * xf);
    prop_assert_eq!(h.try_apply_point(&p), Err(Error::AtInfinity));
    // Near the line: a finite point or an explicit error, never ±∞ or NaN.
    let q = pt::<S>(xf, -4.0 - 2.0 * xf + near);
    match h.try_apply_point(&q) {
        Ok(r) => prop_assert!(r.x.is_finite() && r.y.is_finite()),
        Err(e) => prop_assert!(e == Error::AtInfinity || e == Error::NotFinite),
    }
    // The vanishing line itself maps to the line at infinity (0, 0, c).
    let l = h
        .apply_line(&Line2::new(m[(2, 0)], m[(2, 1)], m[(2, 2)]))
        .coords
        .map(|c| c.to_f64());
    prop_assert!(l.x.abs().max(l.y.abs()) <= 8.0 * eps::<S>() * l.z.abs());
    Ok(())
}

macro_rules! suite {
    ($name:ident, $s:ty, $kmax:expr) => {
        mod $name {
            use super::*;
            type S = $s;
            proptest! {
                #![proptest_config(ProptestConfig::with_cases(128))]
                #[test]
                fn affine_conditioning(a in -3.2f64..3.2, b in -3.2f64..3.2, e in 0.0f64..18.0) {
                    conditioning::<S>(a, b, e)?;
                }
                #[test]
                fn homography_is_scale_sign_and_units_invariant(u in params(), k in -$kmax..$kmax, j in -30i32..30) {
                    homography_scale_sign_units::<S>(&u, k, j)?;
                }
                #[test]
                fn singular_homographies_are_rejected(v in params(), w in params()) {
                    homography_singular::<S>(&v, &w)?;
                }
                #[test]
                fn vanishing_line_goes_to_infinity(x in -800i32..800, near in -1e-3f64..1e-3) {
                    vanishing_line::<S>(x, near)?;
                }
            }
        }
    };
}

suite!(f32_suite, f32, 60i32);
suite!(f64_suite, f64, 400i32);

fn similarity_validation<S: Real>() {
    let (r, t) = (Rotation2::<S>::identity(), Vector2::<S>::zeros());
    assert_eq!(Similarity2::try_new(S::NAN, r, t), Err(Error::NotFinite));
    assert_eq!(
        Similarity2::try_new(S::INFINITY, r, t),
        Err(Error::NotFinite)
    );
    assert_eq!(
        Similarity2::try_new(-S::ONE, r, t),
        Err(Error::InvalidParameter)
    );
    assert_eq!(
        Similarity2::try_new(S::ZERO, r, t),
        Err(Error::InvalidParameter)
    );
    assert_eq!(
        Similarity2::try_new(S::MIN_POSITIVE * S::EPSILON, r, t),
        Err(Error::InvalidParameter)
    );
    assert_eq!(
        Similarity2::try_new(S::ONE, r, Vector2::new(S::NAN, S::ZERO)),
        Err(Error::NotFinite)
    );
    // The largest scale with a finite reciprocal, and the smallest normal one, are valid.
    assert!(Similarity2::try_new(S::MAX, r, t).is_ok());
    let tiny = Similarity2::try_new(S::MIN_POSITIVE, r, Vector2::new(s(1e10), S::ZERO)).unwrap();
    // Its inverse translation −t/s overflows: an error, not ∞.
    assert_eq!(tiny.try_inverse().err(), Some(Error::NotFinite));
    assert!(
        Similarity2::try_new(S::MIN_POSITIVE, r, t)
            .unwrap()
            .try_inverse()
            .is_ok()
    );
    // Affine: non-finite entries.
    assert_eq!(
        Affine2::try_new(Matrix2::identity(), Vector2::new(S::INFINITY, S::ZERO)),
        Err(Error::NotFinite)
    );
    assert_eq!(
        Affine2::try_new(Matrix2::from_element(S::NAN), Vector2::zeros()),
        Err(Error::NotFinite)
    );
    assert_eq!(
        Homography2::try_from_matrix(&Matrix3::from_element(S::NAN)),
        Err(Error::NotFinite)
    );
}

#[test]
fn similarity_and_affine_validation_f32() {
    similarity_validation::<f32>();
}

#[test]
fn similarity_and_affine_validation_f64() {
    similarity_validation::<f64>();
}

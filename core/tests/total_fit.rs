//! Totality of `fit`: every estimator, for adversarial correspondences — mismatched lengths,
//! empty and minimal sets, NaN/±∞ coordinates, coincident, repeated, exactly and nearly
//! collinear sets, sets scaled to huge or tiny magnitudes and moved far from the origin, exact
//! affine and projective images (the `Ok` paths), noisy images, and counts up to a few hundred —
//! in f32 and f64.
//!
//! Contract: the error is `LengthMismatch` exactly when the lengths differ (checked first),
//! `TooFewPoints` exactly when there are fewer than the class minimum, `NotFinite` for a
//! non-finite coordinate (before any degeneracy test), otherwise one of the documented
//! variants (`NotFinite`, `Degenerate`, and `NotConverged` for the homography); an `Ok` fit
//! holds a valid transform of its class, and its residuals count every correspondence, are
//! never NaN, have 0 ≤ rms ≤ max (+∞ allowed, as documented); a homography fit has
//! σ₈/σ₁ ∈ (0, 1] and σ₉/σ₁ ∈ [0, 1]. The homography (Jacobi SVD) runs under the wall-clock
//! guard.
//!
//! Entry points (property `fit_all`, `residuals_any`): `fit::translation2`, `fit::rigid2`,
//! `fit::similarity2`, `fit::similarity2_from_2`, `fit::affine2`, `fit::affine2_from_3`,
//! `fit::homography2`, `fit::homography2_from_4`, `fit::residuals` (every class of
//! transform, also transforms that send points to infinity), `thresholds::precision_floor`.

use crate::support_total;

use obscura_core::fit::thresholds::{DLT_MIN_INVERSE_CONDITION, precision_floor};
use obscura_core::fit::{
    Residuals, affine2, affine2_from_3, homography2, homography2_from_4, residuals, rigid2,
    similarity2, similarity2_from_2, translation2,
};
use obscura_core::linalg::{Matrix3, Point2};
use obscura_core::math::c;
use obscura_core::{Error, Homography2, Real, Transform2, Translation2};
use proptest::prelude::*;
use support_total::*;

fn check_residuals<S: Real>(what: &str, r: &Residuals<S>, n: usize) {
    assert_eq!(r.count, n, "{what}: count");
    assert!(
        !r.rms.is_nan() && !r.max.is_nan(),
        "{what}: NaN residuals {r:?}"
    );
    assert!(r.rms >= S::ZERO && r.max >= S::ZERO);
    assert!(
        r.rms <= r.max * (S::ONE + c::<S>(8.0) * S::EPSILON),
        "{what}: rms > max {r:?}"
    );
}

/// The error every estimator must report first, if any.
fn expected_first<S: Real>(src: &[Point2<S>], dst: &[Point2<S>], min: usize) -> Option<Error> {
    if src.len() != dst.len() {
        return Some(Error::LengthMismatch);
    }
    if src.len() < min {
        return Some(Error::TooFewPoints);
    }
    let bad = |p: &Point2<S>| !(p.x.is_finite() && p.y.is_finite());
    if src.iter().any(bad) || dst.iter().any(bad) {
        return Some(Error::NotFinite);
    }
    None
}

#[track_caller]
fn classify<T: core::fmt::Debug, S: Real>(
    what: &str,
    r: &Result<T, Error>,
    src: &[Point2<S>],
    dst: &[Point2<S>],
    min: usize,
    later: &[Error],
) {
    match expected_first(src, dst, min) {
        Some(e) => assert_eq!(r.as_ref().err(), Some(&e), "{what}: expected {e:?}"),
        None => allowed(what, r, later),
    }
}

fn fit_all<S: Adv + Send>(src: Vec<Point2<S>>, dst: Vec<Point2<S>>) {
    let n = src.len();
    let later = [Error::NotFinite, Error::Degenerate];

    let r = translation2(&src, &dst);
    classify("translation2", &r, &src, &dst, 1, &[Error::NotFinite]);
    if let Ok(f) = r {
        finite("translation2", [f.transform.vector.x, f.transform.vector.y]);
        check_residuals("translation2", &f.residuals, n);
    }

    let r = rigid2(&src, &dst);
    classify("rigid2", &r, &src, &dst, 2, &later);
    if let Ok(f) = r {
        let t = f.transform;
        finite(
            "rigid2",
            [
                t.rotation.cos(),
                t.rotation.sin(),
                t.translation.x,
                t.translation.y,
            ],
        );
        let u = t.rotation.cos().to_f64().hypot(t.rotation.sin().to_f64());
        assert!((u - 1.0).abs() <= 8.0 * eps::<S>());
        check_residuals("rigid2", &f.residuals, n);
    }

    let r = similarity2(&src, &dst);
    classify("similarity2", &r, &src, &dst, 2, &later);
    if let Ok(f) = r {
        let t = f.transform;
        assert!(t.scale() > S::ZERO && t.scale().is_finite() && t.scale().recip().is_finite());
        finite("similarity2", [t.translation().x, t.translation().y]);
        check_residuals("similarity2", &f.residuals, n);
    }
    if let (Ok(s2), Ok(d2)) = (
        <[Point2<S>; 2]>::try_from(&src[..]),
        <[Point2<S>; 2]>::try_from(&dst[..]),
    ) {
        assert_eq!(similarity2_from_2(&s2, &d2), similarity2(&src, &dst));
    }

    let r = affine2(&src, &dst);
    classify("affine2", &r, &src, &dst, 3, &later);
    if let Ok(f) = r {
        finite_m("affine2 A", &f.transform.linear());
        finite(
            "affine2 t",
            [f.transform.translation().x, f.transform.translation().y],
        );
        assert!(
            f.transform.try_inverse().is_ok(),
            "accepted affine map has no inverse"
        );
        check_residuals("affine2", &f.residuals, n);
    }
    if let (Ok(s3), Ok(d3)) = (
        <[Point2<S>; 3]>::try_from(&src[..]),
        <[Point2<S>; 3]>::try_from(&dst[..]),
    ) {
        assert_eq!(affine2_from_3(&s3, &d3), affine2(&src, &dst));
    }

    let (s, d) = (src.clone(), dst.clone());
    let r = guarded("homography2", move || homography2(&s, &d));
    classify(
        "homography2",
        &r,
        &src,
        &dst,
        4,
        &[Error::NotFinite, Error::Degenerate, Error::NotConverged],
    );
    if let Ok(f) = r {
        let m = f.transform.matrix();
        finite_m("homography2", &m);
        let n2: f64 = m.iter().map(|x| x.to_f64().powi(2)).sum();
        assert!((n2.sqrt() - 1.0).abs() <= 16.0 * eps::<S>());
        let ic = f.inverse_condition;
        assert!(
            ic.is_finite() && ic > S::ZERO && ic <= S::ONE,
            "inverse_condition {ic:?}"
        );
        assert!(ic > precision_floor::<S>(DLT_MIN_INVERSE_CONDITION) * (S::ONE - S::EPSILON));
        let rr = f.residual_ratio;
        assert!(
            rr.is_finite() && rr >= S::ZERO && rr <= S::ONE,
            "residual_ratio {rr:?}"
        );
        check_residuals("homography2", &f.residuals, n);
    }
    if let (Ok(s4), Ok(d4)) = (
        <[Point2<S>; 4]>::try_from(&src[..]),
        <[Point2<S>; 4]>::try_from(&dst[..]),
    ) {
        let r4 = guarded("homography2_from_4", move || homography2_from_4(&s4, &d4));
        allowed(
            "homography2_from_4",
            &r4,
            &[Error::NotFinite, Error::Degenerate, Error::NotConverged],
        );
    }
}

fn residuals_any<S: Adv>(src: Vec<Point2<S>>, dst: Vec<Point2<S>>, h: Matrix3<S>, t: [S; 2]) {
    let tr = Translation2::new(t[0], t[1]);
    let r = residuals(&tr, &src, &dst);
    classify("residuals", &r, &src, &dst, 1, &[]);
    if let Ok(res) = r {
        check_residuals("residuals", &res, src.len());
    }
    if let Ok(hg) = Homography2::try_from_matrix(&h) {
        let r = residuals(&hg, &src, &dst);
        classify("residuals (homography)", &r, &src, &dst, 1, &[]);
        if let Ok(res) = r {
            check_residuals("residuals (homography)", &res, src.len());
        }
    }
    for b in [0.0, 1e-10, 1e3, 1e300] {
        let f = precision_floor::<S>(b);
        assert!(f > S::ZERO && !f.is_nan());
    }
}

macro_rules! suite {
    ($m:ident, $s:ty) => {
        mod $m {
            use super::*;
            type S = $s;
            proptest! {
                #![proptest_config(config_div(2))]

                #[test]
                fn fit_all_prop((src, dst) in correspondences::<S>(300)) {
                    fit_all::<S>(src, dst);
                }

                #[test]
                fn residuals_any_prop(
                    (src, dst) in correspondences::<S>(60), h in mat3::<S>(), t in array::<S, 2>(),
                ) {
                    residuals_any::<S>(src, dst, h, t);
                }
            }
        }
    };
}

suite!(f32_suite, f32);
suite!(f64_suite, f64);

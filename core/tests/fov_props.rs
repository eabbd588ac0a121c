//! Property suite of the field-of-view conversions and the angle helpers, for f32 and f64
//! (hard-cases PROJ-3, F32-2).
//!
//! References: `std`'s f64 `tan`/`atan` (glibc, an implementation independent of the
//! crate's libm backend), the f64 instantiation for f32 inputs, the 50-digit sweeps of the
//! reference JSON, and exact identities (symmetry, power-of-two scale invariance).

use crate::support_optics;

use obscura_core::camera::fov::{
    FieldOfView, angle_between, focal_from_fov, fov_from_focal, one_minus_cos,
    one_minus_cos_over_sq,
};
use obscura_core::linalg::Vector3;
use obscura_core::{Error, Real};
use proptest::prelude::*;
use support_optics::{Worst, nums, rel_err, rows, ulps};

fn eps<S: Real>() -> f64 {
    S::EPSILON.to_f64()
}

/// A full field of view in (0, π): uniform, near 0, and within 10⁻¹..10⁻⁷ of π.
fn fov() -> impl Strategy<Value = f64> {
    prop_oneof![
        1.0e-6..3.1f64,
        (-12.0..0.0f64).prop_map(|e| 10f64.powf(e)),
        (-7.0..-1.0f64).prop_map(|e| std::f64::consts::PI - 10f64.powf(e)),
    ]
}

/// The S value of `x`, kept only if it is a valid field of view for S (below S::PI).
fn fov_in<S: Real>(x: f64) -> Option<S> {
    let f = S::from_f64(x);
    (f > S::ZERO && f < S::PI).then_some(f)
}

/// focal_from_fov: positive, finite, and accurate against std's tan; the round trip through
/// fov_from_focal is never negative or NaN and returns the angle to a few ε.
fn focal_round_trip<S: Real>(x: f64, extent: f64) -> Result<(), TestCaseError> {
    let Some(fov) = fov_in::<S>(x) else {
        return Ok(());
    };
    let d = S::from_f64(extent);
    let focal = focal_from_fov(fov, d);
    // std reference on the same binary inputs (tan of the exact half angle, in f64).
    let (fov64, d64) = (fov.to_f64(), d.to_f64());
    let reference = (d64 / 2.0) / (fov64 / 2.0).tan();
    if !(reference <= S::MAX.to_f64()) {
        prop_assert_eq!(focal, Err(Error::NotFinite));
        return Ok(());
    }
    let focal = focal.expect("valid fov");
    prop_assert!(focal > S::ZERO && focal.is_finite());
    let rel = ((focal.to_f64() - reference) / reference).abs();
    // f64: the reference itself carries ≈ 2 ε (tan and the division).
    prop_assert!(rel <= 6.0 * eps::<S>(), "rel {rel:e} at fov {fov64}");
    match fov_from_focal(focal, d) {
        Ok(back) => {
            prop_assert!(back > S::ZERO && back <= S::PI);
            let e = (back - fov).abs().to_f64() / eps::<S>();
            prop_assert!(e <= 8.0, "round trip {e} eps at {fov64}");
        }
        Err(e) => prop_assert!(false, "round trip failed: {e:?}"),
    }
    Ok(())
}

/// fov_from_focal against std's atan, and never above S::PI.
fn fov_of_focal<S: Real>(focal: f64, extent: f64) -> Result<(), TestCaseError> {
    let (f, d) = (S::from_f64(focal), S::from_f64(extent));
    let fov = fov_from_focal(f, d).expect("valid");
    let reference = 2.0 * (d.to_f64() / (2.0 * f.to_f64())).atan();
    prop_assert!(fov >= S::ZERO && fov <= S::PI);
    let rel = ((fov.to_f64() - reference) / reference).abs();
    prop_assert!(rel <= 3.0 * eps::<S>(), "rel {rel:e}");
    // And the inverse is never negative or NaN.
    match focal_from_fov(fov, d) {
        Ok(g) => prop_assert!(g > S::ZERO && g.is_finite()),
        Err(e) => prop_assert!(e == Error::InvalidParameter || e == Error::NotFinite),
    }
    Ok(())
}

/// focal_from_fov is non-increasing in the field of view.
fn monotonic<S: Real>(a: f64, b: f64, extent: f64) -> Result<(), TestCaseError> {
    let (Some(x), Some(y)) = (fov_in::<S>(a.min(b)), fov_in::<S>(a.max(b))) else {
        return Ok(());
    };
    let d = S::from_f64(extent);
    if let (Ok(fx), Ok(fy)) = (focal_from_fov(x, d), focal_from_fov(y, d)) {
        prop_assert!(fx >= fy, "{x} -> {fx}, {y} -> {fy}");
    }
    Ok(())
}

/// tan²(h/2) + tan²(v/2) = tan²(d/2) for a sensor's three fields of view.
fn pythagoras<S: Real>(w: f64, h: f64, f: f64) -> Result<(), TestCaseError> {
    let fov = FieldOfView::try_from_sensor(S::from_f64(w), S::from_f64(h), S::from_f64(f))
        .expect("valid");
    let t = |a: S| (a.to_f64() / 2.0).tan();
    let (th, tv, td) = (t(fov.horizontal), t(fov.vertical), t(fov.diagonal));
    let rel = ((th * th + tv * tv) - td * td).abs() / (td * td);
    // tan(a/2) amplifies an angle error δ by 1/sin(a) relative: near 180° the relation is
    // ill-conditioned, so the tolerance carries the condition number of each term.
    let cond = |a: S| {
        let a = a.to_f64();
        1.0 + a / a.sin()
    };
    let limit = 8.0 * eps::<S>() * (cond(fov.horizontal) + cond(fov.vertical) + cond(fov.diagonal));
    prop_assert!(rel <= limit, "rel {rel:e} > {limit:e}");
    prop_assert!(fov.diagonal >= fov.horizontal && fov.diagonal >= fov.vertical);
    Ok(())
}

fn v3<S: Real>(v: [f64; 3]) -> Vector3<S> {
    Vector3::new(S::from_f64(v[0]), S::from_f64(v[1]), S::from_f64(v[2]))
}

/// Exact identities of angle_between: symmetry, power-of-two scale invariance, and the
/// supplement against the f64 instantiation.
fn angle_identities<S: Real>(a: [f64; 3], b: [f64; 3], k: i32) -> Result<(), TestCaseError> {
    let (a, b) = (v3::<S>(a), v3::<S>(b));
    let (Ok(t), Ok(t2)) = (angle_between(&a, &b), angle_between(&b, &a)) else {
        return Ok(()); // a zero vector (not generated in practice)
    };
    prop_assert_eq!(t.to_bits_u64(), t2.to_bits_u64());
    let scale = S::from_f64(2f64.powi(k));
    let ts = angle_between(&(a * scale), &b).expect("scaled");
    prop_assert_eq!(
        t.to_bits_u64(),
        ts.to_bits_u64(),
        "2^{} scaling changed the angle",
        k
    );
    prop_assert!(t >= S::ZERO && t <= S::PI);
    // Against the f64 computation on the same binary inputs (f32: rel ≤ 1e-6 required).
    let a64 = Vector3::new(a.x.to_f64(), a.y.to_f64(), a.z.to_f64());
    let b64 = Vector3::new(b.x.to_f64(), b.y.to_f64(), b.z.to_f64());
    let r = angle_between(&a64, &b64).expect("f64");
    let neg = angle_between(&a64, &(-b64)).expect("f64");
    prop_assert!((r + neg - std::f64::consts::PI).abs() <= 4.0 * f64::EPSILON);
    if S::MANTISSA_DIGITS <= 24 && r > 0.0 {
        let rel = (t.to_f64() - r).abs() / r;
        prop_assert!(rel <= 1.0e-6, "rel {rel:e}");
    }
    Ok(())
}

macro_rules! fov_suite {
    ($m:ident, $S:ty) => {
        mod $m {
            use super::*;

            type S = $S;

            proptest! {
                #![proptest_config(ProptestConfig { cases: 2048, failure_persistence: None, ..ProptestConfig::default() })]

                #[test]
                fn focal_round_trip_holds(x in fov(), extent in 1.0..10000.0f64) {
                    focal_round_trip::<S>(x, extent)?;
                }

                #[test]
                fn fov_of_focal_holds(
                    focal in prop_oneof![1.0e-3..1.0e5f64, (-30.0..-3.0f64).prop_map(|e| 10f64.powf(e))],
                    extent in 1.0..10000.0f64,
                ) {
                    fov_of_focal::<S>(focal, extent)?;
                }

                #[test]
                fn focal_decreases_with_fov(a in fov(), b in fov(), extent in 1.0..10000.0f64) {
                    monotonic::<S>(a, b, extent)?;
                }

                #[test]
                fn sensor_fovs_satisfy_pythagoras(w in 1.0..100.0f64, h in 1.0..100.0f64, f in 1.0..500.0f64) {
                    pythagoras::<S>(w, h, f)?;
                }

                #[test]
                fn angle_identities_hold(
                    a in prop::array::uniform3(-10.0..10.0f64),
                    b in prop::array::uniform3(-10.0..10.0f64),
                    k in -60i32..60,
                ) {
                    angle_identities::<S>(a, b, k)?;
                }
            }

            #[test]
            fn at_and_beyond_pi_is_an_error() {
                let w = <S as Real>::from_f64(640.0);
                for fov in [S::PI, S::PI + S::PI.ulp(), 4.0, S::INFINITY, S::NAN, 0.0, -0.0, -1.0] {
                    assert_eq!(focal_from_fov(fov, w), Err(Error::InvalidParameter), "{fov}");
                }
                // The largest value below PI is accepted, positive and finite.
                let below = <S as Real>::from_f64(S::PI.to_f64() - S::PI.ulp().to_f64() / 2.0);
                let below = if below < S::PI { below } else { S::PI - S::PI.ulp() };
                let f = focal_from_fov(below, w).expect("below PI");
                assert!(f > 0.0 && f.is_finite(), "{f}");
            }

            /// F32-2: angle_between against the 50-digit sweeps.
            #[test]
            fn angle_between_matches_references() {
                let wide = <S as Real>::MANTISSA_DIGITS > 24;
                let limit = if wide { 8.0 * f64::EPSILON } else { 1.0e-6 };
                let mut worst = Worst::new(format!("{} angle_between sweep: max rel err", stringify!($S)), limit);
                let mut tables = vec!["ANGLE_SWEEP"];
                if wide {
                    tables.push("ANGLE_SWEEP_F64");
                }
                for name in tables {
                    for row in rows("sweeps", name) {
                        let (a, b) = (v3::<S>(nums::<3>(&row["a"])), v3::<S>(nums::<3>(&row["b"])));
                        let r = nums::<2>(&row["angle"]);
                        let got = angle_between(&a, &b).expect("valid");
                        worst.add(rel_err(got.to_f64(), r), (name, r[0]));
                    }
                }
            }

            /// F32-2: the small-angle helpers within 4 ulp on [0, π] (50-digit sweep).
            #[test]
            fn small_angle_helpers_within_4_ulp() {
                let mut omc = Worst::new(format!("{} one_minus_cos sweep: max ulp", stringify!($S)), 4.0);
                let mut ratio = Worst::new(format!("{} one_minus_cos_over_sq sweep: max ulp", stringify!($S)), 4.0);
                for row in rows("sweeps", "SMALL_ANGLES_SWEEP") {
                    let t = <S as Real>::from_f64(support_optics::num(&row["theta"]));
                    omc.add(ulps(one_minus_cos(t), nums::<2>(&row["one_minus_cos"])), t);
                    ratio.add(
                        ulps(one_minus_cos_over_sq(t), nums::<2>(&row["one_minus_cos_over_sq"])),
                        t,
                    );
                }
                assert_eq!(one_minus_cos(0.0 as S), 0.0);
                assert_eq!(one_minus_cos_over_sq(0.0 as S), 0.5);
                assert!(one_minus_cos(S::NAN).is_nan() && one_minus_cos_over_sq(S::NAN).is_nan());
            }
        }
    };
}

fov_suite!(f32_suite, f32);
fov_suite!(f64_suite, f64);

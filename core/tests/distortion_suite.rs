//! One generic property suite for every distortion model, run for each model × {f32, f64}
//! (sophus `test_suite`, mrcal `test-gradients.c`, cam-geom's shared intrinsics tests):
//!
//! - the model table agrees with the type (count, name round trip);
//! - zero coefficients reduce to the closed form (identity; equidistant for the fisheye);
//! - distort∘undistort round trips over a 50×50 grid of the whole sampled valid region, in
//!   undistorted and in distorted coordinates: converged, forward residual ≤ 1e-12 (f64) or
//!   4e-6 (f32) normalised (hard-cases DIST-2/3), and ≤ 10 Newton steps in the image of an
//!   ordinary lens (DIST-3);
//! - analytic Jacobians (point and coefficients) against central differences of the f64 twin,
//!   with the maximum relative error per column reported, Ceres-gradient-checker style;
//! - invalid coefficient sets and non-finite inputs rejected; points outside the valid region
//!   rejected both ways; no panics and no NaN for random coefficients and inputs (proptest).
//!
//! Run with `--nocapture` to see the measured figures.

use crate::support_dist;

use obscura_core::Real;
use obscura_core::camera::distortion::{
    DEFAULT_MAX_ITERATIONS, Distortion, KannalaBrandt4, LensModel, NoDistortion, OpenCv4, OpenCv5,
    OpenCv8, OpenCv12, UndistortOptions,
};
use obscura_core::linalg::Point2;
use obscura_core::{Error, Result};
use proptest::prelude::*;
use support_dist::*;

/// Forward residual bound of a returned undistortion at the solution x, normalised:
/// hard-cases DIST-2/3's 1e-12 (f64) and 4e-6 (f32) where the model's terms are O(1), scaled
/// by their size Σ|terms| beyond (no evaluation in the precision can resolve less: at r = 2.6
/// the typical lens has terms of 16 and ulp_f32(16) = 1.9e-6; next to a pole they are larger).
/// On the image of an ordinary lens (DIST-3) the absolute bound is asserted unscaled.
fn residual_tol<S: Real, const N: usize, D: Model<S, N>>(d: &D, x: [f64; 2]) -> f64 {
    let k: Vec<f64> = d.coefficients().iter().map(|v| v.to_f64()).collect();
    tol::<S>(1e-12, 4e-6) * D::term_magnitude(&k, x).max(1.0)
}

fn tol<S: Real>(f64_tol: f64, f32_tol: f64) -> f64 {
    if S::MANTISSA_DIGITS > 24 {
        f64_tol
    } else {
        f32_tol
    }
}

/// Newton steps allowed for an ordinary lens over its image (DIST-3).
const ORDINARY_MAX_ITERATIONS: u32 = 10;
/// Half-extent of the DIST-3 image grid in normalised units (4:3, |x| ≤ 0.6, |y| ≤ 0.45).
const IMAGE_HALF: [f64; 2] = [0.6, 0.45];
/// Grid size of the round trips.
const GRID: usize = 50;
/// Central-difference step (normalised units / coefficient units). The difference is
/// Richardson-extrapolated from h and h/2, so the truncation error is O(h⁴) even where the
/// map is steep in a coefficient (u³ ≈ 400 at r = 2.7), and rounding stays ≈ ε/h ≈ 2e-11.
const FD_STEP: f64 = 1e-5;

/// (4·D(h/2) − D(h))/3 with D the central difference of `f` along `t`.
fn richardson(f: impl Fn(f64) -> [f64; 2], h: f64) -> [f64; 2] {
    let d = |h: f64| {
        let (p, m) = (f(h), f(-h));
        [(p[0] - m[0]) / (2.0 * h), (p[1] - m[1]) / (2.0 * h)]
    };
    let (a, b) = (d(h), d(h / 2.0));
    [(4.0 * b[0] - a[0]) / 3.0, (4.0 * b[1] - a[1]) / 3.0]
}
/// Column scale below which Jacobian errors are judged absolutely (FD noise floor).
const FD_FLOOR: f64 = 1e-4;

fn build<S: Real, const N: usize, D: Model<S, N>>(ex: &Example) -> D {
    D::build(&cast::<S>(ex.k)).unwrap_or_else(|e| panic!("{}: {e}", ex.name))
}

fn table<S: Real, const N: usize, D: Model<S, N>>() {
    assert_eq!(D::MODEL.n_distortion(), N);
    assert_eq!(LensModel::from_name(D::MODEL.name()), Ok(D::MODEL));
    if let Some(m) = D::MODEL.mrcal_name() {
        assert_eq!(LensModel::from_name(m), Ok(D::MODEL));
    }
    assert!(LensModel::ALL.contains(&D::MODEL));
}

fn zero_coefficients<S: Real, const N: usize, D: Model<S, N>>() {
    let d = D::build(&vec![S::ZERO; N]).unwrap();
    let o = UndistortOptions::default();
    let mut worst = 0.0_f64;
    for x in disc_grid(21, 2.0) {
        let xs = pt::<S>(x);
        let want = D::zero_map(p64(&xs));
        let got = d.distort(&xs).unwrap();
        let e = dist2(p64(&got), want) / (1.0 + want[0].hypot(want[1]));
        worst = worst.max(e);
        let back = d.undistort(&got, &o).unwrap().point;
        assert!(dist2(p64(&back), p64(&xs)) <= 8.0 * tol::<S>(2.2e-16, 1.2e-7) * (1.0 + 2.0));
    }
    // Identity is exact for the OpenCV models (1·x + 0 rounds to x); the fisheye's
    // equidistant map is atan(r)/r·x, a few ulp.
    assert!(
        worst <= 4.0 * S::EPSILON.to_f64(),
        "{}: {worst:e}",
        D::MODEL
    );
    println!(
        "{:16} {:8} zero coefficients: max rel err {worst:.1e}",
        D::MODEL.name(),
        S::NAME
    );
}

fn round_trip_undistorted<S: Real, const N: usize, D: Model<S, N>>() {
    let o = UndistortOptions::default();
    for ex in D::examples() {
        let d: D = build(ex);
        let d64 = twin(&d);
        let r = D::sample_radius(&d);
        let (mut worst_res, mut worst_it, mut worst_point, mut count) = (0.0_f64, 0, 0.0_f64, 0);
        for x in disc_grid(GRID, r) {
            let xs = pt::<S>(x);
            let xd = d
                .distort(&xs)
                .unwrap_or_else(|e| panic!("{} {x:?}: distort {e}", ex.name));
            let u = d
                .undistort(&xd, &o)
                .unwrap_or_else(|e| panic!("{} {x:?}: undistort {e}", ex.name));
            assert!(
                d.is_valid(&u.point),
                "{} {x:?}: result outside the region",
                ex.name
            );
            let back = d64
                .distort(&Point2::new(u.point.x.to_f64(), u.point.y.to_f64()))
                .unwrap();
            let res = dist2(p64(&back), p64(&xd));
            assert!(
                res <= residual_tol(&d, p64(&u.point)),
                "{} {x:?}: residual {res:e}",
                ex.name
            );
            assert!(u.iterations <= DEFAULT_MAX_ITERATIONS);
            worst_res = worst_res.max(res);
            worst_it = worst_it.max(u.iterations);
            worst_point = worst_point.max(dist2(p64(&u.point), p64(&xs)));
            count += 1;
        }
        assert!(count > GRID * GRID / 2);
        println!(
            "{:16} {:8} {:18} r ≤ {r:.3}: {count} pts, residual {worst_res:.1e}, \
             |x̂ − x| {worst_point:.1e}, ≤ {worst_it} it",
            D::MODEL.name(),
            S::NAME,
            ex.name
        );
    }
}

/// Radius of a disc of distorted points that all have a preimage in the sampled region.
fn distorted_sample_radius<S: Real, const N: usize, D: Model<S, N>>(d: &D) -> f64 {
    let r = D::sample_radius(d);
    let mut m = REGION_FRACTION * d.valid_region().inner_distorted_radius.to_f64();
    for i in 0..16 {
        let a = f64::from(i) * std::f64::consts::PI / 8.0;
        let p = d.distort(&pt::<S>([r * a.cos(), r * a.sin()])).unwrap();
        m = m.min(REGION_FRACTION * p.x.to_f64().hypot(p.y.to_f64()));
    }
    m
}

fn round_trip_distorted<S: Real, const N: usize, D: Model<S, N>>() {
    let o = UndistortOptions::default();
    for ex in D::examples() {
        let d: D = build(ex);
        let d64 = twin(&d);
        let rd = distorted_sample_radius(&d);
        let (mut worst_res, mut worst_it) = (0.0_f64, 0);
        for xd in disc_grid(GRID, rd) {
            let xds = pt::<S>(xd);
            let u = d
                .undistort(&xds, &o)
                .unwrap_or_else(|e| panic!("{} {xd:?}: {e}", ex.name));
            let back = d64
                .distort(&Point2::new(u.point.x.to_f64(), u.point.y.to_f64()))
                .unwrap();
            let res = dist2(p64(&back), p64(&xds));
            assert!(
                res <= residual_tol(&d, p64(&u.point)),
                "{} {xd:?}: residual {res:e}",
                ex.name
            );
            worst_res = worst_res.max(res);
            worst_it = worst_it.max(u.iterations);
        }
        let mut image_it = None;
        if ex.ordinary {
            // DIST-3: the image of an ordinary lens, 50×50 distorted points.
            for i in 0..GRID {
                for j in 0..GRID {
                    let x = IMAGE_HALF[0] * (-1.0 + 2.0 * i as f64 / (GRID - 1) as f64);
                    let y = IMAGE_HALF[1] * (-1.0 + 2.0 * j as f64 / (GRID - 1) as f64);
                    let xds = pt::<S>([x, y]);
                    let u = d.undistort(&xds, &o).unwrap();
                    let back = d64
                        .distort(&Point2::new(u.point.x.to_f64(), u.point.y.to_f64()))
                        .unwrap();
                    assert!(dist2(p64(&back), p64(&xds)) <= tol::<S>(1e-12, 4e-6));
                    image_it = image_it.max(Some(u.iterations));
                }
            }
            assert!(
                image_it <= Some(ORDINARY_MAX_ITERATIONS),
                "{}: {image_it:?} Newton steps on the DIST-3 image grid",
                ex.name
            );
        }
        println!(
            "{:16} {:8} {:18} r_d ≤ {rd:.3}: residual {worst_res:.1e}, ≤ {worst_it} it; \
             DIST-3 image grid: {}",
            D::MODEL.name(),
            S::NAME,
            ex.name,
            image_it.map_or("-".to_string(), |n| format!("≤ {n} it"))
        );
    }
}

/// max over columns of max|a − n| / max(max|n|, FD_FLOOR) for 2×M matrices given by columns.
fn column_rel_error(a: &[[f64; 2]], n: &[[f64; 2]]) -> f64 {
    a.iter()
        .zip(n)
        .map(|(ac, nc)| {
            let scale = nc[0].abs().max(nc[1].abs()).max(FD_FLOOR);
            (ac[0] - nc[0]).abs().max((ac[1] - nc[1]).abs()) / scale
        })
        .fold(0.0, f64::max)
}

fn jacobians<S: Real, const N: usize, D: Model<S, N>>() {
    for ex in D::examples() {
        let d: D = build(ex);
        let d64 = twin(&d);
        let k64: Vec<f64> = d.coefficients().iter().map(|v| v.to_f64()).collect();
        let r = 0.9 * D::sample_radius(&d);
        let (mut worst_x, mut worst_k) = (0.0_f64, 0.0_f64);
        for x in disc_grid(9, r) {
            let xs = pt::<S>(x);
            let x = p64(&xs);
            let j = d.distort_with_jacobians(&xs).unwrap();
            assert_eq!(j.point, d.distort(&xs).unwrap());
            let f = |p: [f64; 2]| p64(&d64.distort(&Point2::new(p[0], p[1])).unwrap());
            let mut num_x = Vec::new();
            let mut ana_x = Vec::new();
            for c in 0..2 {
                num_x.push(richardson(
                    |t| {
                        let mut p = x;
                        p[c] += t;
                        f(p)
                    },
                    FD_STEP,
                ));
                ana_x.push([j.d_point[(0, c)].to_f64(), j.d_point[(1, c)].to_f64()]);
            }
            worst_x = worst_x.max(column_rel_error(&ana_x, &num_x));
            let mut num_k = Vec::new();
            let mut ana_k = Vec::new();
            for c in 0..N {
                let p = Point2::new(x[0], x[1]);
                num_k.push(richardson(
                    |t| {
                        let mut k = k64.clone();
                        k[c] += t;
                        p64(&D::F64::build(&k).unwrap().distort(&p).unwrap())
                    },
                    FD_STEP * k64[c].abs().max(1.0),
                ));
                ana_k.push([
                    j.d_coefficients[(0, c)].to_f64(),
                    j.d_coefficients[(1, c)].to_f64(),
                ]);
            }
            worst_k = worst_k.max(column_rel_error(&ana_k, &num_k));
        }
        let limit = tol::<S>(1e-6, 2e-5);
        assert!(worst_x <= limit, "{}: d/dx rel err {worst_x:e}", ex.name);
        assert!(worst_k <= limit, "{}: d/dk rel err {worst_k:e}", ex.name);
        println!(
            "{:16} {:8} {:18} Jacobian vs central differences: d/dx {worst_x:.1e}, d/dk {worst_k:.1e}",
            D::MODEL.name(),
            S::NAME,
            ex.name
        );
    }
}

fn invalid_parameters<S: Real, const N: usize, D: Model<S, N>>() {
    let base = cast::<S>(D::examples()[0].k);
    for i in 0..N {
        for bad in [S::NAN, S::INFINITY, -S::INFINITY] {
            let mut k = base.clone();
            k[i] = bad;
            assert_eq!(
                D::build(&k).err(),
                Some(Error::InvalidParameter),
                "slot {i} = {bad}"
            );
        }
    }
    if N > 0 {
        // Every polynomial overflows: no interval can be evaluated.
        assert_eq!(
            D::build(&vec![S::MAX; N]).err(),
            Some(Error::InvalidParameter)
        );
        assert_eq!(
            D::build(&base[..N - 1]).err(),
            Some(Error::InvalidParameter)
        );
    }
    let mut longer = base.clone();
    longer.push(S::ZERO);
    assert_eq!(D::build(&longer).err(), Some(Error::InvalidParameter));
}

fn non_finite_inputs<S: Real, const N: usize, D: Model<S, N>>() {
    let o = UndistortOptions::default();
    for ex in D::examples() {
        let d: D = build(ex);
        for bad in [S::NAN, S::INFINITY, -S::INFINITY] {
            for p in [Point2::new(bad, S::ZERO), Point2::new(S::ZERO, bad)] {
                assert_eq!(d.distort(&p), Err(Error::NotFinite));
                assert_eq!(d.distort_with_jacobians(&p).err(), Some(Error::NotFinite));
                assert_eq!(d.undistort(&p, &o).err(), Some(Error::NotFinite));
                assert!(!d.is_valid(&p));
            }
        }
        // The axis is a fixed point of every model, exactly and in zero iterations.
        let zero = Point2::new(S::ZERO, S::ZERO);
        assert_eq!(d.distort(&zero), Ok(zero));
        let u = d.undistort(&zero, &o).unwrap();
        assert_eq!((u.point, u.iterations), (zero, 0));
        // ... and its Jacobian there is finite (no 0/0) and the limit of the Jacobians of
        // nearby points, down to subnormal radii.
        let j = d.distort_with_jacobians(&zero).unwrap();
        assert!(
            j.d_point
                .iter()
                .chain(j.d_coefficients.iter())
                .all(|v| v.is_finite())
        );
        for r in [1e-3, 1e-8, 1e-20, 1e-30, 1e-40, 1e-310] {
            let p = Point2::new(S::from_f64(r), S::from_f64(-r));
            let jt = d.distort_with_jacobians(&p).unwrap();
            let diff = jt
                .d_point
                .iter()
                .zip(j.d_point.iter())
                .map(|(a, b)| (a.to_f64() - b.to_f64()).abs())
                .fold(0.0, f64::max);
            // The Jacobian varies like r near the axis (tangential terms: 6·p·r) or r².
            let limit = 4.0 * S::EPSILON.to_f64() + 10.0 * r;
            assert!(diff <= limit, "{} r {r:e}: {diff:e}", ex.name);
        }
    }
}

/// Points just outside the region are rejected both ways; in the band where the image bounds
/// are not decisive the answer is a valid converged point or OutsideValidRegion, nothing else.
fn outside_region<S: Real, const N: usize, D: Model<S, N>>() {
    let o = UndistortOptions::default();
    for ex in D::examples() {
        let d: D = build(ex);
        let region = d.valid_region();
        let d64 = twin(&d);
        for i in 0..16 {
            let a = f64::from(i) * std::f64::consts::PI / 8.0 + 0.1;
            let dir = [a.cos(), a.sin()];
            let r = region.max_radius.to_f64();
            if r.is_finite() {
                let p = pt::<S>([1.0001 * r * dir[0], 1.0001 * r * dir[1]]);
                assert_eq!(d.distort(&p), Err(Error::OutsideValidRegion), "{}", ex.name);
                assert!(!d.is_valid(&p));
            }
            let rd = region.max_distorted_radius.to_f64();
            if rd.is_finite() {
                let p = pt::<S>([1.0001 * rd * dir[0], 1.0001 * rd * dir[1]]);
                assert_eq!(
                    d.undistort(&p, &o).err(),
                    Some(Error::OutsideValidRegion),
                    "{}",
                    ex.name
                );
            }
            let inner = region.inner_distorted_radius.to_f64();
            if rd.is_finite() && inner < rd {
                for t in [0.1, 0.5, 0.9] {
                    let r = inner + t * (rd - inner);
                    let p = pt::<S>([r * dir[0], r * dir[1]]);
                    match d.undistort(&p, &o) {
                        Ok(u) => {
                            assert!(d.is_valid(&u.point));
                            let back = d64
                                .distort(&Point2::new(u.point.x.to_f64(), u.point.y.to_f64()))
                                .unwrap();
                            let res = dist2(p64(&back), p64(&p));
                            assert!(
                                res <= residual_tol(&d, p64(&u.point)),
                                "{} {:?}: residual {res:e}, {u:?}",
                                ex.name,
                                p64(&p)
                            );
                        }
                        Err(e) => assert_eq!(e, Error::OutsideValidRegion, "{}", ex.name),
                    }
                }
            }
        }
    }
}

/// Random finite coefficients and arbitrary inputs: no panic, Ok means finite, valid, and a
/// small residual (hard-cases DIST-2: Ok with residual > 1e-6 is a failure).
fn random_inputs<S: Real, const N: usize, D: Model<S, N>>(
    k: &[f64],
    p: [f64; 2],
) -> std::result::Result<(), TestCaseError> {
    let d: Result<D> = D::build(&cast::<S>(&k[..N]));
    let Ok(d) = d else { return Ok(()) };
    let region = d.valid_region();
    prop_assert!(!region.max_radius.is_nan() && !region.max_distorted_radius.is_nan());
    let o = UndistortOptions::default();
    let x = pt::<S>(p);
    if let Ok(xd) = d.distort(&x) {
        prop_assert!(xd.x.is_finite() && xd.y.is_finite());
        prop_assert!(d.is_valid(&x));
        if let Ok(u) = d.undistort(&xd, &o) {
            prop_assert!(d.is_valid(&u.point));
            // Residual in f64 (the f64 twin's region may end an ulp earlier: then in S).
            let back = match twin(&d).distort(&Point2::new(u.point.x.to_f64(), u.point.y.to_f64()))
            {
                Ok(b) => p64(&b),
                Err(_) => p64(&d.distort(&u.point).unwrap()),
            };
            let res = dist2(back, p64(&xd));
            let k64: Vec<f64> = d.coefficients().iter().map(|v| v.to_f64()).collect();
            let bound = tol::<S>(1e-10, 1e-5) * D::term_magnitude(&k64, p64(&u.point)).max(1.0);
            prop_assert!(res <= bound, "residual {res:e} > {bound:e}");
        }
    }
    if let Ok(j) = d.distort_with_jacobians(&x) {
        prop_assert!(
            j.d_point
                .iter()
                .chain(j.d_coefficients.iter())
                .all(|v| v.is_finite())
        );
    }
    match d.undistort(&x, &o) {
        Ok(u) => {
            prop_assert!(d.is_valid(&u.point));
            prop_assert!(u.residual.is_finite());
        }
        Err(e) => prop_assert!(matches!(
            e,
            Error::OutsideValidRegion
                | Error::NotConverged
                | Error::NotFinite
                | Error::BehindCamera
        )),
    }
    Ok(())
}

/// A coefficient: 0 with probability 1/4, otherwise ±10^U(−6, 1).
fn coefficient() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        3 => (-6.0_f64..1.0, any::<bool>()).prop_map(|(e, neg)| {
            let v = 10f64.powf(e);
            if neg { -v } else { v }
        }),
    ]
}

/// A point coordinate: mostly moderate, sometimes huge, tiny or zero.
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -3.0_f64..3.0,
        1 => prop::num::f64::NORMAL,
        1 => Just(0.0),
        1 => -1e-200_f64..1e-200,
    ]
}

macro_rules! suite {
    ($module:ident, $ty:ident, $n:literal) => {
        mod $module {
            use super::*;
            #[test]
            fn table_f64() {
                table::<f64, $n, $ty<f64>>();
            }
            #[test]
            fn table_f32() {
                table::<f32, $n, $ty<f32>>();
            }
            #[test]
            fn zero_coefficients_f64() {
                zero_coefficients::<f64, $n, $ty<f64>>();
            }
            #[test]
            fn zero_coefficients_f32() {
                zero_coefficients::<f32, $n, $ty<f32>>();
            }
            #[test]
            fn round_trip_undistorted_f64() {
                round_trip_undistorted::<f64, $n, $ty<f64>>();
            }
            #[test]
            fn round_trip_undistorted_f32() {
                round_trip_undistorted::<f32, $n, $ty<f32>>();
            }
            #[test]
            fn round_trip_distorted_f64() {
                round_trip_distorted::<f64, $n, $ty<f64>>();
            }
            #[test]
            fn round_trip_distorted_f32() {
                round_trip_distorted::<f32, $n, $ty<f32>>();
            }
            #[test]
            fn jacobians_f64() {
                jacobians::<f64, $n, $ty<f64>>();
            }
            #[test]
            fn jacobians_f32() {
                jacobians::<f32, $n, $ty<f32>>();
            }
            #[test]
            fn invalid_parameters_f64() {
                invalid_parameters::<f64, $n, $ty<f64>>();
            }
            #[test]
            fn invalid_parameters_f32() {
                invalid_parameters::<f32, $n, $ty<f32>>();
            }
            #[test]
            fn non_finite_inputs_f64() {
                non_finite_inputs::<f64, $n, $ty<f64>>();
            }
            #[test]
            fn non_finite_inputs_f32() {
                non_finite_inputs::<f32, $n, $ty<f32>>();
            }
            #[test]
            fn outside_region_f64() {
                outside_region::<f64, $n, $ty<f64>>();
            }
            #[test]
            fn outside_region_f32() {
                outside_region::<f32, $n, $ty<f32>>();
            }
            proptest! {
                #![proptest_config(ProptestConfig {
                    cases: 256,
                    failure_persistence: None,
                    ..ProptestConfig::default()
                })]
                #[test]
                fn random_inputs_f64(
                    k in prop::collection::vec(coefficient(), 12),
                    x in coordinate(),
                    y in coordinate(),
                ) {
                    random_inputs::<f64, $n, $ty<f64>>(&k, [x, y])?;
                }
                #[test]
                fn random_inputs_f32(
                    k in prop::collection::vec(coefficient(), 12),
                    x in coordinate(),
                    y in coordinate(),
                ) {
                    random_inputs::<f32, $n, $ty<f32>>(&k, [x, y])?;
                }
            }
        }
    };
}

suite!(pinhole, NoDistortion, 0);
suite!(opencv4, OpenCv4, 4);
suite!(opencv5, OpenCv5, 5);
suite!(opencv8, OpenCv8, 8);
suite!(opencv12, OpenCv12, 12);
suite!(kannala_brandt4, KannalaBrandt4, 4);

/// The fisheye's ray interface: round trips over the sphere up to θ_max (beyond 90° where the
/// model allows), scale invariance, agreement with the normalised-point interface in front of
/// the camera, rejection beyond θ_max, and the ray Jacobians against central differences.
fn fisheye_rays<S: Real>() {
    for ex in KB4_EXAMPLES {
        let kb: KannalaBrandt4<S> = build(ex);
        let kb64 = twin(&kb);
        let theta_max = kb.max_angle().to_f64();
        let (mut worst_norm, mut worst_res, mut worst_angle, mut worst_jr, mut worst_jk) =
            (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
        for i in 0..=40 {
            let theta = REGION_FRACTION * theta_max * f64::from(i) / 40.0;
            for j in 0..12 {
                let phi = f64::from(j) * std::f64::consts::PI / 6.0 + 0.05;
                let scale = if j % 2 == 0 { 0.5 } else { 3.0 };
                let ray = [
                    scale * theta.sin() * phi.cos(),
                    scale * theta.sin() * phi.sin(),
                    scale * theta.cos(),
                ];
                let v = obscura_core::linalg::Vector3::new(
                    S::from_f64(ray[0]),
                    S::from_f64(ray[1]),
                    S::from_f64(ray[2]),
                );
                let xd = kb
                    .project_ray(&v)
                    .unwrap_or_else(|e| panic!("{} θ {theta}: {e}", ex.name));
                let back = kb.unproject_ray(&xd).unwrap();
                let b = [back.x.to_f64(), back.y.to_f64(), back.z.to_f64()];
                let n = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
                worst_norm = worst_norm.max((n - 1.0).abs() / S::EPSILON.to_f64());
                // Forward residual of the returned ray, and its angle to the input.
                let again = kb64.project_ray(&obscura_core::linalg::Vector3::new(b[0], b[1], b[2]));
                if let Ok(again) = again {
                    let res = dist2(p64(&again), p64(&xd));
                    let mag = theta
                        * (1.0
                            + ex.k
                                .iter()
                                .rev()
                                .fold(0.0, |a, k| (a + k.abs()) * theta * theta));
                    assert!(
                        res <= tol::<S>(1e-12, 4e-6) * mag.max(1.0),
                        "{} θ {theta}: {res:e}",
                        ex.name
                    );
                    worst_res = worst_res.max(res);
                }
                let vin = [v.x.to_f64(), v.y.to_f64(), v.z.to_f64()];
                let nin = (vin[0] * vin[0] + vin[1] * vin[1] + vin[2] * vin[2]).sqrt();
                let cross = [
                    vin[1] * b[2] - vin[2] * b[1],
                    vin[2] * b[0] - vin[0] * b[2],
                    vin[0] * b[1] - vin[1] * b[0],
                ];
                let dot = (vin[0] * b[0] + vin[1] * b[1] + vin[2] * b[2]) / nin;
                let sin =
                    (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt() / nin;
                worst_angle = worst_angle.max(sin.atan2(dot));
                // In front of the camera the ray and the normalised point agree.
                if ray[2] > 0.0 && theta < 1.45 {
                    let p = Point2::new(v.x / v.z, v.y / v.z);
                    let xd2 = kb.distort(&p).unwrap();
                    let e = dist2(p64(&xd), p64(&xd2));
                    assert!(
                        e <= 16.0 * S::EPSILON.to_f64() * (1.0 + theta),
                        "{}: {e:e}",
                        ex.name
                    );
                }
                // Jacobians against central differences of the f64 twin.
                if i % 5 == 0 {
                    let jr = kb.project_ray_with_jacobians(&v).unwrap();
                    assert_eq!(jr.point, xd);
                    let f = |r: [f64; 3]| {
                        p64(&kb64
                            .project_ray(&obscura_core::linalg::Vector3::new(r[0], r[1], r[2]))
                            .unwrap())
                    };
                    let mut ana = Vec::new();
                    let mut num = Vec::new();
                    for c in 0..3 {
                        num.push(richardson(
                            |t| {
                                let mut r = vin;
                                r[c] += t;
                                f(r)
                            },
                            FD_STEP * nin,
                        ));
                        ana.push([
                            jr.d_ray[(0, c)].to_f64() * nin,
                            jr.d_ray[(1, c)].to_f64() * nin,
                        ]);
                    }
                    for c in num.iter_mut() {
                        c[0] *= nin;
                        c[1] *= nin;
                    }
                    worst_jr = worst_jr.max(column_rel_error(&ana, &num));
                    let k64: Vec<f64> = kb.coefficients().iter().map(|v| v.to_f64()).collect();
                    let mut ana = Vec::new();
                    let mut num = Vec::new();
                    for c in 0..4 {
                        num.push(richardson(
                            |t| {
                                let mut k = k64.clone();
                                k[c] += t;
                                let m = KannalaBrandt4::try_from_slice(&k).unwrap();
                                p64(&m
                                    .project_ray(&obscura_core::linalg::Vector3::new(
                                        vin[0], vin[1], vin[2],
                                    ))
                                    .unwrap())
                            },
                            FD_STEP * k64[c].abs().max(1.0),
                        ));
                        ana.push([
                            jr.d_coefficients[(0, c)].to_f64(),
                            jr.d_coefficients[(1, c)].to_f64(),
                        ]);
                    }
                    worst_jk = worst_jk.max(column_rel_error(&ana, &num));
                }
            }
        }
        assert!(
            worst_norm <= 4.0,
            "{}: | |ray| − 1 | = {worst_norm} ε",
            ex.name
        );
        let limit = tol::<S>(1e-6, 2e-5);
        assert!(
            worst_jr <= limit && worst_jk <= limit,
            "{}: {worst_jr:e} {worst_jk:e}",
            ex.name
        );
        // Beyond θ_max: rejected (including straight back, θ = π).
        if theta_max < std::f64::consts::PI {
            let t = theta_max * 1.001;
            let v = obscura_core::linalg::Vector3::new(
                S::from_f64(t.sin()),
                S::ZERO,
                S::from_f64(t.cos()),
            );
            assert_eq!(
                kb.project_ray(&v),
                Err(Error::OutsideValidRegion),
                "{}",
                ex.name
            );
        }
        let back = obscura_core::linalg::Vector3::new(S::ZERO, S::ZERO, -S::ONE);
        assert_eq!(kb.project_ray(&back), Err(Error::OutsideValidRegion));
        let zero = obscura_core::linalg::Vector3::new(S::ZERO, S::ZERO, S::ZERO);
        assert_eq!(kb.project_ray(&zero), Err(Error::ZeroVector));
        // On the axis at any distance, even where 1/Z overflows.
        for z in [1e-300, 1e-40, 1.0, 1e30] {
            let v = obscura_core::linalg::Vector3::new(S::ZERO, S::ZERO, S::from_f64(z));
            if v.z > S::ZERO {
                assert_eq!(kb.project_ray(&v), Ok(Point2::new(S::ZERO, S::ZERO)));
            }
        }
        println!(
            "kannala_brandt4  {:8} {:18} rays θ ≤ {:.3}: | |r| − 1 | ≤ {worst_norm:.1} ε, residual \
             {worst_res:.1e}, angle {worst_angle:.1e} rad, d/dray {worst_jr:.1e}, d/dk {worst_jk:.1e}",
            S::NAME,
            ex.name,
            REGION_FRACTION * theta_max
        );
    }
}

#[test]
fn fisheye_rays_f64() {
    fisheye_rays::<f64>();
}

#[test]
fn fisheye_rays_f32() {
    fisheye_rays::<f32>();
}

/// Runtime dispatch agrees with the concrete types, and every model of the table builds.
#[test]
fn any_distortion_matches_concrete_models() {
    use obscura_core::camera::distortion::{AnyDistortion, MAX_DISTORTION_COEFFICIENTS};
    let o = UndistortOptions::default();
    let all: [(&[Example], LensModel); 6] = [
        (NONE_EXAMPLES, LensModel::Pinhole),
        (OPENCV4_EXAMPLES, LensModel::OpenCv4),
        (OPENCV5_EXAMPLES, LensModel::OpenCv5),
        (OPENCV8_EXAMPLES, LensModel::OpenCv8),
        (OPENCV12_EXAMPLES, LensModel::OpenCv12),
        (KB4_EXAMPLES, LensModel::KannalaBrandt4),
    ];
    assert_eq!(all.len(), LensModel::ALL.len());
    for (examples, model) in all {
        for ex in examples {
            let d = AnyDistortion::try_new(model, ex.k).unwrap();
            assert_eq!(d.model(), model);
            assert_eq!(&d.coefficients()[..], ex.k);
            let p = Point2::new(0.3, -0.2);
            let j = d.distort_with_jacobians(&p).unwrap();
            assert_eq!(j.point, d.distort(&p).unwrap());
            for c in model.n_distortion()..MAX_DISTORTION_COEFFICIENTS {
                assert_eq!(
                    (j.d_coefficients[(0, c)], j.d_coefficients[(1, c)]),
                    (0.0, 0.0)
                );
            }
            let u = d.undistort(&j.point, &o).unwrap();
            assert!(dist2(p64(&u.point), [0.3, -0.2]) < 1e-14);
            let direct = match model {
                LensModel::OpenCv5 => OpenCv5::try_from_slice(ex.k).unwrap().distort(&p).unwrap(),
                LensModel::KannalaBrandt4 => KannalaBrandt4::try_from_slice(ex.k)
                    .unwrap()
                    .distort(&p)
                    .unwrap(),
                _ => j.point,
            };
            assert_eq!(direct, j.point);
        }
        let mut wrong = vec![0.0; model.n_distortion() + 1];
        assert_eq!(
            AnyDistortion::try_new(model, &wrong).err(),
            Some(Error::InvalidParameter)
        );
        wrong.truncate(model.n_distortion());
        assert!(AnyDistortion::try_new(model, &wrong).is_ok());
    }
}

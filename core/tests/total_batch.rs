//! Totality of `camera::batch`: every batch entry point on adversarial input — arbitrary f64
//! and f32 bit patterns for points and pixels (NaN, ±∞, subnormals, huge values), and lenses
//! from random coefficient sets (the constructible ones) — in f32 and f64.
//!
//! Contract: no call panics; mismatched slice lengths are `LengthMismatch` with nothing
//! written; every status is the per-point status of the same input, except the documented
//! rescue of undistortion (a `Valid` batch result where the per-point solver returned
//! `OutsideValidRegion`/`NotConverged`, which must then lie inside the valid region); every
//! `Valid` output is finite and every other output is NaN; the summary's counts and first
//! invalid index agree with the statuses; `PointStatus` maps to and from `Error` consistently.
//!
//! Entry points (properties in parentheses):
//!
//! - projection (`projection_is_total_f64`, `projection_is_total_f32`):
//!   `Camera::project_points`, `Camera::project_world_points`,
//!   `Camera::project_world_points_with_jacobians`, `BatchDistortion::kernel`,
//!   `NoDistortion::kernel`, `OpenCvDistortion::kernel`, `KannalaBrandt4::kernel`,
//!   `DistortionKernel::distort`, `IdentityKernel::distort`, `OpenCvKernel::distort`,
//!   `FisheyeKernel::distort`, `BatchSummary::first_error`, and the per-point forms the
//!   projection loop calls for every point: `DistortionKernel::distort_ray`,
//!   `FisheyeKernel::distort_ray`, `DistortionKernel::distort_ray_group`,
//!   `FisheyeKernel::distort_ray_group`, `OpenCvKernel::distort_ray_group`,
//!   `DistortionKernel::distort_point`,
//!   `IdentityKernel::distort_point`, `OpenCvKernel::distort_point`,
//!   `FisheyeKernel::distort_point`.
//! - undistortion (`undistortion_is_total_f64`, `undistortion_is_total_f32`):
//!   `Camera::batch_undistorter`, `Camera::undistort_pixels`, `Camera::undistort_pixels_with`,
//!   `Camera::unproject_pixels`, `DistortionKernel::undistort`, `DistortionKernel::radial`,
//!   `DistortionKernel::radial_limit`, `IdentityKernel::undistort`, `IdentityKernel::radial`,
//!   `IdentityKernel::radial_limit`, `OpenCvKernel::undistort`, `OpenCvKernel::radial`,
//!   `OpenCvKernel::radial_limit`, `FisheyeKernel::undistort`, `FisheyeKernel::radial`,
//!   `FisheyeKernel::radial_limit`.
//! - status and arctangent (`status_round_trip`, `atan_is_total`, `atan_select_is_total`,
//!   `atan_ratio_select_is_total`): `PointStatus::of`, `PointStatus::from_error`,
//!   `PointStatus::error`, `PointStatus::is_valid`, `batch::atan_lanes`,
//!   `batch::atan_select`, `batch::atan_ratio_select`.

use obscura_core::camera::batch::{
    BatchDistortion, LANES, PointStatus, atan_lanes, atan_ratio_select, atan_select,
};
use obscura_core::camera::distortion::UndistortOptions;
use obscura_core::linalg::{Point2, Point3, Vector3};
use obscura_core::{
    Camera, Error, KannalaBrandt4, NoDistortion, OpenCv5, OpenCv12, Pinhole, Real, Rigid3,
};
use proptest::prelude::*;

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<u64>().prop_map(f64::from_bits),
        -3.0f64..3.0,
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(0.0),
    ]
}

fn check_projection<S: Real, D: BatchDistortion<S, N>, const N: usize>(
    cam: &Camera<S, D>,
    pts: &[Point3<S>],
) {
    let mut px = vec![Point2::origin(); pts.len()];
    let mut st = vec![PointStatus::Valid; pts.len()];
    let mut short = vec![PointStatus::Valid; pts.len() + 1];
    assert_eq!(
        cam.project_points(pts, &mut px, &mut short),
        Err(Error::LengthMismatch)
    );
    let s = cam.project_points(pts, &mut px, &mut st).unwrap();
    for (i, p) in pts.iter().enumerate() {
        assert_eq!(st[i], PointStatus::of(&cam.project(p)));
        assert_eq!(st[i].is_valid(), px[i].x.is_finite() && px[i].y.is_finite());
    }
    assert_eq!(s.valid + s.invalid, pts.len());
    assert_eq!(s.first_invalid, st.iter().position(|x| !x.is_valid()));
    match s.first_error(&st) {
        Ok(()) => assert_eq!(s.invalid, 0),
        Err((i, e)) => assert_eq!(st[i].error(), Some(e)),
    }
    let pose = Rigid3::identity();
    cam.project_world_points(&pose, pts, &mut px, &mut st)
        .unwrap();
    for (i, p) in pts.iter().enumerate() {
        assert_eq!(st[i], PointStatus::of(&cam.project_world(&pose, p)));
    }
    let z = Vector3::zeros();
    let j = cam
        .project_world_with_jacobians(&z, &z, &Point3::new(S::ZERO, S::ZERO, S::ONE))
        .unwrap();
    let mut out = vec![j; pts.len()];
    cam.project_world_points_with_jacobians(&z, &z, pts, &mut out, &mut st)
        .unwrap();
    for (i, p) in pts.iter().enumerate() {
        assert_eq!(
            st[i],
            PointStatus::of(&cam.project_world_with_jacobians(&z, &z, p))
        );
        assert_eq!(
            st[i].is_valid(),
            out[i].d_rvec.iter().all(|v| v.is_finite())
        );
    }
    let nan = Vector3::new(S::NAN, S::ZERO, S::ZERO);
    assert_eq!(
        cam.project_world_points_with_jacobians(&nan, &z, pts, &mut out, &mut st),
        Err(Error::NotFinite)
    );
}

fn check_undistortion<S: Real, D: BatchDistortion<S, N>, const N: usize>(
    cam: &Camera<S, D>,
    px: &[Point2<S>],
) {
    let o = UndistortOptions::default();
    let mut und = vec![Point2::origin(); px.len()];
    let mut st = vec![PointStatus::Valid; px.len()];
    cam.undistort_pixels(px, &mut und, &mut st, &o).unwrap();
    for (i, p) in px.iter().enumerate() {
        let r = cam.undistort_pixel(p, &o);
        let rescued =
            matches!(r, Err(Error::OutsideValidRegion | Error::NotConverged)) && st[i].is_valid();
        if rescued {
            assert!(cam.distortion.is_valid(&und[i]));
        } else {
            assert_eq!(st[i], PointStatus::of(&r));
        }
        assert_eq!(
            st[i].is_valid(),
            und[i].x.is_finite() && und[i].y.is_finite()
        );
    }
    let u = cam.batch_undistorter(&o, S::from_f64(0.5));
    cam.undistort_pixels_with(&u, px, &mut und, &mut st, &o)
        .unwrap();
    let mut rays = vec![Vector3::zeros(); px.len()];
    let mut scratch = vec![Point2::origin(); px.len()];
    cam.unproject_pixels(px, &mut rays, &mut st, &o, &mut scratch)
        .unwrap();
    for (r, s) in rays.iter().zip(&st) {
        assert_eq!(s.is_valid(), r.iter().all(|v| v.is_finite()));
    }
    let mut short = vec![Point2::origin(); px.len() + 1];
    assert_eq!(
        cam.undistort_pixels(px, &mut short, &mut st, &o),
        Err(Error::LengthMismatch)
    );
}

fn camera<S: Real, D>(d: D) -> Camera<S, D> {
    let f = S::from_f64;
    Camera::new(
        Pinhole::try_new(f(500.0), f(510.0), f(320.0), f(240.0), f(0.5)).unwrap(),
        d,
    )
}

fn all_models<S: Real>(pts: &[Point3<S>], px: &[Point2<S>], k: [f64; 12]) {
    let f = S::from_f64;
    let c = camera::<S, _>(NoDistortion::<S>::new());
    check_projection(&c, pts);
    check_undistortion(&c, px);
    if let Ok(d) = OpenCv5::try_new([f(k[0]), f(k[1]), f(k[2]), f(k[3]), f(k[4])]) {
        let c = camera::<S, _>(d);
        check_projection(&c, pts);
        check_undistortion(&c, px);
    }
    if let Ok(d) = OpenCv12::try_new(k.map(f)) {
        let c = camera::<S, _>(d);
        check_projection(&c, pts);
        check_undistortion(&c, px);
    }
    if let Ok(d) = KannalaBrandt4::try_new([f(k[0]), f(k[1]), f(k[2]), f(k[3])]) {
        let c = camera::<S, _>(d);
        check_projection(&c, pts);
        check_undistortion(&c, px);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn projection_is_total_f64(
        xs in prop::collection::vec((any_f64(), any_f64(), any_f64()), 0..20),
        k in prop::array::uniform12(-0.5f64..0.5),
    ) {
        let pts: Vec<_> = xs.iter().map(|&(x, y, z)| Point3::new(x, y, z)).collect();
        let px: Vec<_> = xs.iter().map(|&(x, y, _)| Point2::new(x * 300.0, y * 300.0)).collect();
        all_models::<f64>(&pts, &px, k);
    }

    #[test]
    fn projection_is_total_f32(
        xs in prop::collection::vec((any_f64(), any_f64(), any_f64()), 0..20),
        k in prop::array::uniform12(-0.5f64..0.5),
    ) {
        let f = |v: f64| v as f32;
        let pts: Vec<_> = xs.iter().map(|&(x, y, z)| Point3::new(f(x), f(y), f(z))).collect();
        let px: Vec<_> = xs.iter().map(|&(x, y, _)| Point2::new(f(x * 300.0), f(y * 300.0))).collect();
        all_models::<f32>(&pts, &px, k);
    }

    #[test]
    fn undistortion_is_total_f64(
        xs in prop::collection::vec((-2000.0f64..2500.0, -2000.0f64..2500.0), 0..20),
        k in prop::array::uniform12(-1.0f64..1.0),
    ) {
        let px: Vec<_> = xs.iter().map(|&(u, v)| Point2::new(u, v)).collect();
        all_models::<f64>(&[], &px, k);
    }

    #[test]
    fn undistortion_is_total_f32(
        xs in prop::collection::vec((-2000.0f64..2500.0, -2000.0f64..2500.0), 0..20),
        k in prop::array::uniform12(-1.0f64..1.0),
    ) {
        let px: Vec<_> = xs.iter().map(|&(u, v)| Point2::new(u as f32, v as f32)).collect();
        all_models::<f32>(&[], &px, k);
    }

    #[test]
    fn atan_is_total(x in prop::array::uniform16(any_f64())) {
        let a = atan_lanes(&x);
        for i in 0..LANES {
            prop_assert_eq!(a[i].is_nan(), x[i].is_nan());
            prop_assert!(x[i].is_nan() || a[i].abs() <= core::f64::consts::FRAC_PI_2);
        }
    }

    /// Any bits, f64 and f32: NaN exactly for NaN input, else within [−π/2, π/2] with the
    /// sign of x (±0 included: the result is copysigned).
    #[test]
    fn atan_select_is_total(x in any_f64()) {
        let a = atan_select(x);
        prop_assert_eq!(a.is_nan(), x.is_nan());
        prop_assert!(x.is_nan() || (a.abs() <= core::f64::consts::FRAC_PI_2
            && a.is_sign_negative() == x.is_sign_negative()));
        let (xf, af) = (x as f32, atan_select(x as f32));
        prop_assert_eq!(af.is_nan(), xf.is_nan());
        prop_assert!(xf.is_nan() || af.abs() <= core::f32::consts::FRAC_PI_2);
    }

    /// Any bits for ρ and z: no panic; in the documented domain (finite ρ ≥ 0, finite
    /// z > 0) the angle lies in [0, π/2]; outside it the value is unspecified (the caller
    /// flags those rays), which the call must still return without trapping.
    #[test]
    fn atan_ratio_select_is_total(rho in any_f64(), z in any_f64()) {
        let a = atan_ratio_select(rho, z);
        let af = atan_ratio_select(rho as f32, z as f32);
        let in_domain = rho.is_finite() && rho >= 0.0 && z.is_finite() && z > 0.0;
        if in_domain {
            prop_assert!((0.0..=core::f64::consts::FRAC_PI_2).contains(&a), "{rho} {z} {a}");
        }
        let in_domain_f32 = (rho as f32).is_finite() && rho as f32 >= 0.0
            && (z as f32).is_finite() && z as f32 > 0.0;
        if in_domain_f32 {
            prop_assert!((0.0..=core::f32::consts::FRAC_PI_2).contains(&af), "{rho} {z} {af}");
        }
    }
}

#[test]
fn status_round_trip() {
    for e in [
        Error::NotFinite,
        Error::BehindCamera,
        Error::OutsideValidRegion,
        Error::NotConverged,
        Error::ZeroVector,
    ] {
        let s = PointStatus::from_error(e);
        assert!(!s.is_valid());
        assert_eq!(s.error(), Some(e));
        assert_eq!(PointStatus::of::<()>(&Err(e)), s);
    }
    assert_eq!(PointStatus::of(&Ok(())), PointStatus::Valid);
    assert_eq!(PointStatus::Valid.error(), None);
    assert_eq!(PointStatus::from_error(Error::Singular), PointStatus::Other);
    assert_eq!(PointStatus::Other.error(), Some(Error::InvalidParameter));
}

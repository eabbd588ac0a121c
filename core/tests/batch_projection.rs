//! The batch APIs of `obscura_core::camera::batch` against the per-point API, for every lens
//! model in f64 and f32: pixels bit for bit (OpenCV models, pinhole) or within the stated ulp
//! bound (fisheye), Jacobians bit for bit, statuses identical for points behind the camera,
//! NaN/∞ input, points outside or on the edge of the valid region; undistortion statuses
//! identical and every valid result meeting the tolerance; random lenses and points by
//! proptest.

use obscura_core::camera::batch::{BatchDistortion, PointStatus};
use obscura_core::camera::distortion::{Distortion, UndistortOptions};
use obscura_core::linalg::{Point2, Point3, Vector3};
use obscura_core::random::SplitMix64;
use obscura_core::{
    Camera, Error, KannalaBrandt4, NoDistortion, OpenCv4, OpenCv5, OpenCv8, OpenCv12, Pinhole,
    Real, Rigid3, WorldProjectionJacobians,
};
use proptest::prelude::*;

/// Points of every kind: ordinary ones filling a wide field of view, then the hard ones
/// (behind, on the image plane, NaN, ∞, huge, tiny depth, and rays at the model's edge).
fn points<S: Real>(n: usize, seed: u64, edge_radius: f64) -> Vec<Point3<S>> {
    let mut g = SplitMix64::new(seed);
    let mut v: Vec<Point3<S>> = (0..n)
        .map(|_| {
            let z = g.uniform(0.2, 5.0);
            Point3::new(
                S::from_f64(g.uniform(-1.2, 1.2) * z),
                S::from_f64(g.uniform(-0.9, 0.9) * z),
                S::from_f64(z),
            )
        })
        .collect();
    let f = S::from_f64;
    let hard = [
        Point3::new(f(0.1), f(0.2), f(-1.0)),
        Point3::new(f(0.1), f(0.2), f(0.0)),
        Point3::new(f(0.1), f(0.2), f(-0.0)),
        Point3::new(S::NAN, f(0.2), f(1.0)),
        Point3::new(f(0.1), S::NAN, f(1.0)),
        Point3::new(f(0.1), f(0.2), S::NAN),
        Point3::new(S::INFINITY, f(0.2), f(1.0)),
        Point3::new(f(0.1), f(0.2), S::INFINITY),
        Point3::new(f(1e30), f(-1e30), f(1.0)),
        Point3::new(f(1.0), f(1.0), f(1e-30)),
        Point3::new(f(0.0), f(0.0), f(1.0)),
        Point3::new(f(50.0), f(0.0), f(1.0)),
        Point3::new(f(0.0), f(-50.0), f(1.0)),
    ];
    for (k, p) in hard.iter().enumerate() {
        let at = (k * 97 + 5) % v.len();
        v[at] = *p;
    }
    // Rays straddling the edge of the valid region, within a few ulps and a few per cent.
    for k in 0..64 {
        let t = 1.0 + (k as f64 - 32.0) * if k % 2 == 0 { 1e-15 } else { 1e-3 };
        let a = g.uniform(0.0, core::f64::consts::TAU);
        let r = edge_radius * t;
        let at = (k * 131 + 11) % v.len();
        v[at] = Point3::new(f(r * a.cos()), f(r * a.sin()), f(1.0));
    }
    v
}

fn pose<S: Real>() -> Rigid3<S> {
    let f = S::from_f64;
    Rigid3::from_rvec_tvec(
        &Vector3::new(f(0.05), f(-0.1), f(0.02)),
        &Vector3::new(f(0.01), f(-0.02), f(0.3)),
    )
}

/// |Δu| allowed between the fisheye batch and the per-point pixel (module docs of the batch):
/// (3κ + 4) ulps of the offset fx·|x_d| + |s·y_d| plus one ulp of the pixel, with
/// κ = θ·θ_d′(θ)/θ_d(θ) the condition number of the fisheye polynomial at the pixel's angle
/// (the lane arctangent's 3 ulps of θ become 3κ ulps of θ_d).
fn fisheye_bound<S: Real>(cam: &Camera<S, KannalaBrandt4<S>>, a: &Point2<S>) -> [f64; 2] {
    let k = cam.pinhole;
    let e = S::EPSILON.to_f64();
    let xd = k.normalized_from_pixel(a).unwrap();
    let theta_d = xd.x.hypot(xd.y);
    let kappa = match cam
        .distortion
        .undistort_angle(theta_d, &UndistortOptions::default())
    {
        Ok(theta) if theta_d > S::ZERO => {
            let [k1, k2, k3, k4] = cam.distortion.coefficients().map(|v| v.to_f64());
            let t = theta.to_f64().powi(2);
            let d = 1.0 + t * (3.0 * k1 + t * (5.0 * k2 + t * (7.0 * k3 + t * 9.0 * k4)));
            (theta.to_f64() * d / theta_d.to_f64()).abs()
        }
        _ => 1.0,
    };
    let ulps = 3.0 * kappa + 4.0;
    let dx = (a.x.to_f64() - k.cx().to_f64()).abs();
    let dy = (a.y.to_f64() - k.cy().to_f64()).abs();
    [
        ulps * e * (dx + dy * (k.skew().to_f64() / k.fy().to_f64()).abs()) + a.x.ulp().to_f64(),
        ulps * e * dy + a.y.ulp().to_f64(),
    ]
}

/// Whether two pixels are the same bits (NaN equal to NaN).
fn same_bits<S: Real>(a: &Point2<S>, b: &Point2<S>) -> bool {
    a.x.to_bits_u64() == b.x.to_bits_u64() && a.y.to_bits_u64() == b.y.to_bits_u64()
}

/// Batch world and camera-frame projection vs the per-point calls: statuses equal, pixels by
/// `close`. Returns the number of valid points.
fn check_projection<S: Real, D: BatchDistortion<S, N>, const N: usize>(
    cam: &Camera<S, D>,
    pts: &[Point3<S>],
    close: impl Fn(&Point2<S>, &Point2<S>) -> bool,
) -> usize {
    let pose = pose::<S>();
    let mut px = vec![Point2::origin(); pts.len()];
    let mut st = vec![PointStatus::Valid; pts.len()];
    let sum = cam
        .project_world_points(&pose, pts, &mut px, &mut st)
        .unwrap();
    for (i, p) in pts.iter().enumerate() {
        let r = cam.project_world(&pose, p);
        assert_eq!(st[i], PointStatus::of(&r), "world point {i} {p:?}");
        match r {
            Ok(u) => assert!(
                close(&px[i], &u),
                "world point {i} {p:?}: {:?} vs {u:?}",
                px[i]
            ),
            Err(_) => assert!(px[i].x.is_nan() && px[i].y.is_nan()),
        }
    }
    assert_eq!(sum.valid + sum.invalid, pts.len());
    assert_eq!(sum.first_invalid, st.iter().position(|s| !s.is_valid()));
    cam.project_points(pts, &mut px, &mut st).unwrap();
    for (i, p) in pts.iter().enumerate() {
        let r = cam.project(p);
        assert_eq!(st[i], PointStatus::of(&r), "point {i} {p:?}");
        if let Ok(u) = r {
            assert!(close(&px[i], &u), "point {i} {p:?}: {:?} vs {u:?}", px[i]);
        }
    }
    sum.valid
}

/// Jacobians: every field bit for bit, statuses equal.
fn check_jacobians<S: Real, D: Distortion<S, N>, const N: usize>(
    cam: &Camera<S, D>,
    pts: &[Point3<S>],
) where
    WorldProjectionJacobians<S, N>: PartialEq,
{
    let f = S::from_f64;
    let (r, t) = (
        Vector3::new(f(0.05), f(-0.1), f(0.02)),
        Vector3::new(f(0.01), f(-0.02), f(0.3)),
    );
    let pts = &pts[..pts.len().min(2000)];
    let first = cam
        .project_world_with_jacobians(&r, &t, &Point3::new(f(0.0), f(0.0), f(1.0)))
        .unwrap();
    let mut out = vec![first; pts.len()];
    let mut st = vec![PointStatus::Valid; pts.len()];
    cam.project_world_points_with_jacobians(&r, &t, pts, &mut out, &mut st)
        .unwrap();
    let bits = |m: &[S]| m.iter().map(|v| v.to_bits_u64()).collect::<Vec<_>>();
    for (i, p) in pts.iter().enumerate() {
        let one = cam.project_world_with_jacobians(&r, &t, p);
        assert_eq!(st[i], PointStatus::of(&one), "point {i}");
        if let Ok(j) = one {
            let b = &out[i];
            assert_eq!(
                bits(j.pixel.coords.as_slice()),
                bits(b.pixel.coords.as_slice())
            );
            assert_eq!(bits(j.d_rvec.as_slice()), bits(b.d_rvec.as_slice()));
            assert_eq!(bits(j.d_tvec.as_slice()), bits(b.d_tvec.as_slice()));
            assert_eq!(
                bits(j.d_local_rotation.as_slice()),
                bits(b.d_local_rotation.as_slice())
            );
            assert_eq!(
                bits(j.d_world_point.as_slice()),
                bits(b.d_world_point.as_slice())
            );
            assert_eq!(bits(j.d_pinhole.as_slice()), bits(b.d_pinhole.as_slice()));
            assert_eq!(
                bits(j.d_distortion.as_slice()),
                bits(b.d_distortion.as_slice())
            );
        }
    }
}

/// Undistortion: statuses equal to the per-point ones; each valid point's forward residual,
/// recomputed with the per-point `distort`, within the tolerance or the rounding floor, and
/// the point within the per-point solution's error. Returns (valid, handed to per-point).
fn check_undistortion<S: Real, D: BatchDistortion<S, N>, const N: usize>(
    cam: &Camera<S, D>,
    pts: &[Point3<S>],
    tolerance_px: f64,
) -> (usize, usize) {
    let mut px = vec![Point2::origin(); pts.len()];
    let mut st = vec![PointStatus::Valid; pts.len()];
    cam.project_points(pts, &mut px, &mut st).unwrap();
    // Add pixels far outside any image and non-finite ones.
    let f = S::from_f64;
    px.extend([
        Point2::new(S::NAN, f(1.0)),
        Point2::new(f(1.0), S::INFINITY),
        Point2::new(f(1e7), f(-1e7)),
        Point2::new(f(-3e4), f(2e4)),
        cam.pinhole
            .pixel_from_normalized(&Point2::origin())
            .unwrap(),
    ]);
    let focal = cam.pinhole.fx().max(cam.pinhole.fy());
    let opts = UndistortOptions::from_pixels(f(tolerance_px), focal).unwrap();
    let mut und = vec![Point2::origin(); px.len()];
    let mut ust = vec![PointStatus::Valid; px.len()];
    let sum = cam
        .undistort_pixels(&px, &mut und, &mut ust, &opts)
        .unwrap();
    let eps = S::EPSILON.to_f64();
    let mut rescues = 0;
    for (i, u) in px.iter().enumerate() {
        let r = cam.undistort_pixel(u, &opts);
        let rescued =
            matches!(r, Err(Error::OutsideValidRegion | Error::NotConverged)) && ust[i].is_valid();
        if !rescued {
            assert_eq!(
                ust[i],
                PointStatus::of(&r),
                "pixel {i} {u:?} N = {N} {:?}",
                cam.distortion.coefficients()
            );
        }
        let xd = cam
            .pinhole
            .normalized_from_pixel(u)
            .unwrap_or(Point2::origin());
        let x = und[i];
        let exact = match r {
            Ok(e) => e.point,
            // The per-point solver gave up next to the region's edge where the batch found a
            // preimage: it must be inside the valid region (distort succeeds) and meet the
            // tolerance (checked below).
            Err(_) if rescued => {
                rescues += 1;
                assert!(
                    cam.distortion.is_valid(&x),
                    "pixel {i}: rescued point outside"
                );
                x
            }
            Err(_) => {
                assert!(und[i].x.is_nan());
                continue;
            }
        };
        let scale = xd.x.abs().max(xd.y.abs()).to_f64() + x.x.abs().max(x.y.abs()).to_f64();
        // The residual the solvers test, in the model's own terms (for the fisheye the radial
        // residual |θ_d(θ) − r_d|, which bounds the 2-D one).
        if same_bits(&x, &exact) {
            continue; // the per-point answer (a pixel handed to the per-point solver)
        }
        let back = cam.distortion.distort(&x).unwrap();
        let res = (back.x - xd.x).abs().max((back.y - xd.y).abs()).to_f64();
        let allowed = opts.tolerance.to_f64().max(64.0 * eps * scale) + 8.0 * eps * scale;
        assert!(
            res <= allowed,
            "pixel {i} {u:?} (N = {N}, {:?}): residual {res:e} > {allowed:e}, status {:?}",
            cam.distortion.coefficients(),
            ust[i]
        );
        let d = (x.x - exact.x).to_f64().hypot((x.y - exact.y).to_f64());
        assert!(
            d <= 100.0 * allowed,
            "pixel {i}: {d:e} from the per-point point"
        );
    }
    assert!(rescues <= 16, "{rescues} pixels solved only by the batch");
    (sum.valid, sum.per_point)
}

fn cam<S: Real, D>(d: D) -> Camera<S, D> {
    let f = S::from_f64;
    Camera::new(
        Pinhole::try_new(f(800.0), f(790.0), f(639.5), f(479.5), f(0.25)).unwrap(),
        d,
    )
}

fn f<S: Real, const N: usize>(v: [f64; N]) -> [S; N] {
    v.map(S::from_f64)
}

fn run_all<S: Real>(seed: u64) {
    let n = 5000;
    let bits = |a: &Point2<S>, b: &Point2<S>| same_bits(a, b);
    let tol = if S::EPSILON.to_f64() < 1e-10 {
        1e-6
    } else {
        1e-3
    };

    let c = cam::<S, _>(NoDistortion::<S>::new());
    let pts = points::<S>(n, seed, 3.0);
    assert!(check_projection(&c, &pts, bits) > n * 9 / 10);
    check_jacobians(&c, &pts);
    check_undistortion(&c, &pts, tol);

    let lenses4: [[f64; 4]; 2] = [[-0.28, 0.07, 5e-4, -3e-4], [0.0, 0.0, 0.3, 0.0]];
    for k in lenses4 {
        let d = OpenCv4::try_new(f::<S, 4>(k)).unwrap();
        let c = cam::<S, _>(d);
        let pts = points::<S>(n, seed + 1, d.max_valid_radius().to_f64());
        check_projection(&c, &pts, bits);
        check_jacobians(&c, &pts);
        check_undistortion(&c, &pts, tol);
    }
    let lenses5: [[f64; 5]; 2] = [
        [-0.42, 0.18, 1e-3, -8e-4, -0.03],
        [-0.6, 0.0, 0.0, 0.0, 0.0],
    ];
    for k in lenses5 {
        let d = OpenCv5::try_new(f::<S, 5>(k)).unwrap();
        let c = cam::<S, _>(d);
        let pts = points::<S>(n, seed + 2, d.max_valid_radius().to_f64());
        check_projection(&c, &pts, bits);
        check_jacobians(&c, &pts);
        let (valid, per_point) = check_undistortion(&c, &pts, tol);
        let invalid = pts.len() + 5 - valid;
        assert!(
            per_point <= invalid + valid / 20,
            "{per_point} per-point, {invalid} invalid of {}",
            pts.len()
        );
    }
    let lenses8: [[f64; 8]; 2] = [
        [1.2, 0.3, 1e-4, -2e-4, 0.005, 1.6, 0.6, 0.02],
        [0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0],
    ];
    for k in lenses8 {
        let d = OpenCv8::try_new(f::<S, 8>(k)).unwrap();
        let c = cam::<S, _>(d);
        let pts = points::<S>(n, seed + 3, d.max_valid_radius().to_f64());
        check_projection(&c, &pts, bits);
        check_jacobians(&c, &pts);
        check_undistortion(&c, &pts, tol);
    }
    let k12 = [
        -0.3, 0.1, 1e-3, -5e-4, -0.01, 0.02, 0.001, 0.0, 2e-3, -1e-4, 1e-3, 2e-4,
    ];
    let d = OpenCv12::try_new(f::<S, 12>(k12)).unwrap();
    let c = cam::<S, _>(d);
    let pts = points::<S>(n, seed + 4, d.max_valid_radius().to_f64());
    check_projection(&c, &pts, bits);
    check_jacobians(&c, &pts);
    check_undistortion(&c, &pts, tol);

    let fisheyes: [[f64; 4]; 3] = [
        [0.05, -0.01, 0.002, -3e-4],
        [-0.2, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0],
    ];
    for k in fisheyes {
        let d = KannalaBrandt4::try_new(f::<S, 4>(k)).unwrap();
        let c = cam::<S, _>(d);
        let edge = d.max_angle().to_f64().min(1.5).tan();
        let pts = points::<S>(n, seed + 5, edge);
        let close = |a: &Point2<S>, b: &Point2<S>| {
            let [bx, by] = fisheye_bound(&c, b);
            (a.x - b.x).abs().to_f64() <= bx && (a.y - b.y).abs().to_f64() <= by
        };
        check_projection(&c, &pts, close);
        check_jacobians(&c, &pts);
        check_undistortion(&c, &pts, tol);
    }
}

#[test]
fn every_model_f64_matches_the_per_point_api() {
    run_all::<f64>(17);
}

#[test]
fn every_model_f32_matches_the_per_point_api() {
    run_all::<f32>(23);
}

/// A point's batch pixel and status do not depend on where it sits in the batch: the fisheye
/// projection runs four interleaved streams (quarters of the batch) and the remainder one by
/// one, so every sub-slice of every length from 0 to 41, at every offset modulo 4, must give
/// the pixels of the whole batch bit for bit — the four-ray form and the one-ray form are the
/// same operations.
fn check_position_independent<S: Real, D: BatchDistortion<S, N>, const N: usize>(
    cam: &Camera<S, D>,
    pts: &[Point3<S>],
) {
    let pose = pose::<S>();
    let mut whole = vec![Point2::origin(); pts.len()];
    let mut whole_st = vec![PointStatus::Valid; pts.len()];
    cam.project_world_points(&pose, pts, &mut whole, &mut whole_st)
        .unwrap();
    for len in 0..42 {
        for start in [0, 1, 2, 3, 7, 100] {
            let sub = &pts[start..start + len];
            let mut px = vec![Point2::origin(); len];
            let mut st = vec![PointStatus::Valid; len];
            cam.project_world_points(&pose, sub, &mut px, &mut st)
                .unwrap();
            for i in 0..len {
                assert!(
                    same_bits(&px[i], &whole[start + i]),
                    "len {len} start {start} point {i}: {:?} vs {:?}",
                    px[i],
                    whole[start + i]
                );
                assert_eq!(st[i], whole_st[start + i]);
            }
        }
    }
}

#[test]
fn fisheye_pixels_do_not_depend_on_the_position_in_the_batch() {
    let kb = KannalaBrandt4::try_new([0.05, -0.01, 0.002, -3e-4]).unwrap();
    check_position_independent(&cam::<f64, _>(kb), &points::<f64>(400, 5, 1.3));
    let kb = KannalaBrandt4::try_new(f([0.05, -0.01, 0.002, -3e-4])).unwrap();
    check_position_independent(&cam::<f32, _>(kb), &points::<f32>(400, 6, 1.3));
    let o5 = OpenCv5::try_new([-0.25, 0.08, 1e-3, -5e-4, -0.01]).unwrap();
    check_position_independent(&cam::<f64, _>(o5), &points::<f64>(400, 7, 1.0));
}

#[test]
fn length_mismatch_is_an_error_and_writes_nothing() {
    let c = cam::<f64, _>(OpenCv5::try_new([-0.2, 0.05, 0.0, 0.0, 0.0]).unwrap());
    let pts = [Point3::new(0.0, 0.0, 1.0); 3];
    let mut px = [Point2::new(7.0, 7.0); 2];
    let mut st = [PointStatus::Valid; 3];
    assert!(c.project_points(&pts, &mut px, &mut st).is_err());
    assert_eq!(px[0], Point2::new(7.0, 7.0));
    let o = UndistortOptions::default();
    let mut und = [Point2::origin(); 3];
    assert!(c.undistort_pixels(&px, &mut und, &mut st, &o).is_err());
}

#[test]
fn unprojected_rays_are_unit_and_reproject() {
    let c = cam::<f64, _>(OpenCv5::try_new([-0.28, 0.07, 5e-4, -3e-4, 0.0]).unwrap());
    let pts = points::<f64>(1000, 5, c.distortion.max_valid_radius());
    let mut px = vec![Point2::origin(); pts.len()];
    let mut st = vec![PointStatus::Valid; pts.len()];
    c.project_points(&pts, &mut px, &mut st).unwrap();
    let mut rays = vec![Vector3::zeros(); px.len()];
    let mut scratch = vec![Point2::origin(); px.len()];
    let o = UndistortOptions::from_pixels(1e-6, 800.0).unwrap();
    c.unproject_pixels(&px, &mut rays, &mut st, &o, &mut scratch)
        .unwrap();
    for ((p, r), s) in px.iter().zip(&rays).zip(&st) {
        assert_eq!(*s, PointStatus::of(&c.unproject(p, &o)));
        if s.is_valid() {
            assert!((r.norm() - 1.0).abs() < 1e-15);
            let back = c.project(&Point3::from(*r)).unwrap();
            assert!((back - p).norm() < 1e-5, "{back:?} vs {p:?}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Random OpenCV8 lenses and points (any finite values): batch and per-point agree bit for
    /// bit with the same statuses.
    #[test]
    fn random_opencv8_lenses_match(
        k in prop::array::uniform8(-0.5f64..0.5),
        xs in prop::collection::vec((-3.0f64..3.0, -3.0f64..3.0, -1.0f64..4.0), 1..40),
    ) {
        if let Ok(d) = OpenCv8::try_new(k) {
            let c = cam::<f64, _>(d);
            let pts: Vec<_> = xs.iter().map(|&(x, y, z)| Point3::new(x, y, z)).collect();
            let mut px = vec![Point2::origin(); pts.len()];
            let mut st = vec![PointStatus::Valid; pts.len()];
            c.project_points(&pts, &mut px, &mut st).unwrap();
            for (i, p) in pts.iter().enumerate() {
                let r = c.project(p);
                prop_assert_eq!(st[i], PointStatus::of(&r));
                if let Ok(u) = r {
                    prop_assert!(same_bits(&px[i], &u));
                }
            }
        }
    }

    /// Random fisheye lenses: the ulp bound and the statuses hold.
    #[test]
    fn random_fisheye_lenses_match(
        k in prop::array::uniform4(-0.3f64..0.3),
        xs in prop::collection::vec((-4.0f64..4.0, -4.0f64..4.0, -1.0f64..4.0), 1..40),
    ) {
        if let Ok(d) = KannalaBrandt4::try_new(k) {
            let c = cam::<f64, _>(d);
            let pts: Vec<_> = xs.iter().map(|&(x, y, z)| Point3::new(x, y, z)).collect();
            let mut px = vec![Point2::origin(); pts.len()];
            let mut st = vec![PointStatus::Valid; pts.len()];
            c.project_points(&pts, &mut px, &mut st).unwrap();
            for (i, p) in pts.iter().enumerate() {
                let r = c.project(p);
                prop_assert_eq!(st[i], PointStatus::of(&r));
                if let Ok(u) = r {
                    let [bx, by] = fisheye_bound(&c, &u);
                    prop_assert!((px[i].x - u.x).abs() <= bx && (px[i].y - u.y).abs() <= by);
                }
            }
        }
    }

    /// Random OpenCV5 lenses: every pixel the per-point solver undistorts, the batch does too,
    /// to the same tolerance.
    #[test]
    fn random_opencv5_undistortion_statuses_match(
        k in prop::array::uniform5(-0.3f64..0.3),
        xs in prop::collection::vec((-1500.0f64..2500.0, -1500.0f64..2500.0), 1..40),
    ) {
        let mut k = k;
        k[2] *= 0.01;
        k[3] *= 0.01;
        if let Ok(d) = OpenCv5::try_new(k) {
            let c = cam::<f64, _>(d);
            let px: Vec<_> = xs.iter().map(|&(u, v)| Point2::new(u, v)).collect();
            let o = UndistortOptions::from_pixels(1e-6, 800.0).unwrap();
            let mut und = vec![Point2::origin(); px.len()];
            let mut st = vec![PointStatus::Valid; px.len()];
            c.undistort_pixels(&px, &mut und, &mut st, &o).unwrap();
            for (i, p) in px.iter().enumerate() {
                let r = c.undistort_pixel(p, &o);
                prop_assert_eq!(st[i], PointStatus::of(&r));
                if let Ok(e) = r {
                    prop_assert!((und[i] - e.point).norm() < 1e-7);
                }
            }
        }
    }
}

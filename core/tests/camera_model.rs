//! `Camera` (pinhole ∘ distortion): analytic Jacobians against central differences for every
//! model in f64 and f32, round trips pixel → ray → pixel, and explicit rejections.

use obscura_core::camera::model::Camera;
use obscura_core::linalg::{Point2, Point3, SMatrix};
use obscura_core::{
    Distortion, Error, KannalaBrandt4, NoDistortion, OpenCv4, OpenCv5, OpenCv8, OpenCv12, Pinhole,
    Real, UndistortOptions,
};

fn pinhole<S: Real>() -> Pinhole<S> {
    Pinhole::try_new(
        S::from_f64(810.0),
        S::from_f64(790.0),
        S::from_f64(641.5),
        S::from_f64(479.25),
        S::from_f64(1.5),
    )
    .unwrap()
}

/// Points in front of the camera inside a 1280×960 image's field of view.
fn points() -> Vec<Point3<f64>> {
    let mut v = Vec::new();
    for i in 0..7 {
        for j in 0..5 {
            let z = 1.0 + 0.37 * f64::from(i + j);
            v.push(Point3::new(
                (f64::from(i) - 3.0) * 0.22 * z,
                (f64::from(j) - 2.0) * 0.2 * z,
                z,
            ));
        }
    }
    v
}

/// Max relative error of the analytic Jacobian columns against central differences in f64.
fn check_jacobians<D: Distortion<f64, N> + Copy, const N: usize>(
    cam: &Camera<f64, D>,
    rebuild: impl Fn(&[f64; N]) -> D,
) -> f64 {
    let mut worst = 0.0_f64;
    // Error relative to the largest column of the same block (Ceres' gradient checker does the
    // same): a column that is nearly zero at this point is not held to a relative bound that
    // finite differences cannot resolve.
    let rel = |a: f64, b: f64, scale: f64| (a - b).abs() / scale.max(1e-12);
    let block_scale = |m: &dyn Fn(usize) -> f64, n: usize| (0..n).map(m).fold(0.0_f64, f64::max);
    for p in points() {
        let Ok(j) = cam.project_with_jacobians(&p) else {
            continue;
        };
        let sp = block_scale(&|k| j.d_point.column(k).norm(), 3);
        let sk = block_scale(&|k| j.d_pinhole.column(k).norm(), 5);
        let sd = block_scale(&|k| j.d_distortion.column(k).norm(), N);
        // Point columns.
        for k in 0..3 {
            let h = 1e-6 * p.coords.norm().max(1.0);
            let (mut a, mut b) = (p, p);
            a[k] += h;
            b[k] -= h;
            let fd = (cam.project(&a).unwrap() - cam.project(&b).unwrap()) / (2.0 * h);
            let col = j.d_point.column(k);
            worst = worst.max(rel(col[0], fd.x, sp)).max(rel(col[1], fd.y, sp));
        }
        // Pinhole columns.
        let base = cam.pinhole.params();
        for k in 0..5 {
            let h = 1e-6 * base[k].abs().max(1.0);
            let mut pa = base;
            let mut pb = base;
            pa[k] += h;
            pb[k] -= h;
            let ca = Camera::new(Pinhole::try_from_params(pa).unwrap(), cam.distortion);
            let cb = Camera::new(Pinhole::try_from_params(pb).unwrap(), cam.distortion);
            let fd = (ca.project(&p).unwrap() - cb.project(&p).unwrap()) / (2.0 * h);
            let col = j.d_pinhole.column(k);
            worst = worst.max(rel(col[0], fd.x, sk)).max(rel(col[1], fd.y, sk));
        }
        // Distortion columns.
        let coeffs = cam.distortion.coefficients();
        for k in 0..N {
            // The pixel is linear in most coefficients: a large step costs no truncation error
            // and keeps the rounding of ≈ 1000 px values (1e-13) far below the derivative.
            let h = 1e-4;
            let mut ka = coeffs;
            let mut kb = coeffs;
            ka[k] += h;
            kb[k] -= h;
            let (Ok(a), Ok(b)) = (
                Camera::new(cam.pinhole, rebuild(&ka)).project(&p),
                Camera::new(cam.pinhole, rebuild(&kb)).project(&p),
            ) else {
                continue;
            };
            let fd = (a - b) / (2.0 * h);
            let col = j.d_distortion.column(k);
            worst = worst.max(rel(col[0], fd.x, sd)).max(rel(col[1], fd.y, sd));
        }
    }
    worst
}

const K12: [f64; 12] = [
    -0.28, 0.07, 5e-4, -3e-4, -0.01, 0.02, -0.004, 0.001, 1e-4, -2e-4, 5e-5, 1e-5,
];

#[test]
fn analytic_jacobians_match_central_differences_for_every_model() {
    let k = pinhole::<f64>();
    let cases: Vec<(&str, f64)> = vec![
        (
            "pinhole",
            check_jacobians(&Camera::new(k, NoDistortion::new()), |_: &[f64; 0]| {
                NoDistortion::new()
            }),
        ),
        (
            "opencv4",
            check_jacobians(
                &Camera::new(
                    k,
                    OpenCv4::try_new([K12[0], K12[1], K12[2], K12[3]]).unwrap(),
                ),
                |c| OpenCv4::try_new(*c).unwrap(),
            ),
        ),
        (
            "opencv5",
            check_jacobians(
                &Camera::new(
                    k,
                    OpenCv5::try_new(core::array::from_fn(|i| K12[i])).unwrap(),
                ),
                |c| OpenCv5::try_new(*c).unwrap(),
            ),
        ),
        (
            "opencv8",
            check_jacobians(
                &Camera::new(
                    k,
                    OpenCv8::try_new(core::array::from_fn(|i| K12[i])).unwrap(),
                ),
                |c| OpenCv8::try_new(*c).unwrap(),
            ),
        ),
        (
            "opencv12",
            check_jacobians(&Camera::new(k, OpenCv12::try_new(K12).unwrap()), |c| {
                OpenCv12::try_new(*c).unwrap()
            }),
        ),
        (
            "kb4",
            check_jacobians(
                &Camera::new(
                    k,
                    KannalaBrandt4::try_new([-0.02, 0.003, -0.001, 2e-4]).unwrap(),
                ),
                |c| KannalaBrandt4::try_new(*c).unwrap(),
            ),
        ),
    ];
    for (name, worst) in &cases {
        println!("{name}: worst relative Jacobian error {worst:.2e}");
        assert!(*worst < 1e-6, "{name}: {worst:e}");
    }
}

fn round_trip<S: Real, D: Distortion<S, N>, const N: usize>(cam: &Camera<S, D>, limit_px: f64) {
    let opts = UndistortOptions::default();
    let mut worst = 0.0_f64;
    for i in 0..=16 {
        for j in 0..=12 {
            let px = Point2::new(
                S::from_f64(80.0 * f64::from(i)),
                S::from_f64(80.0 * f64::from(j)),
            );
            let Ok(ray) = cam.unproject(&px, &opts) else {
                continue;
            };
            let n2 = ray.dot(&ray).to_f64();
            assert!((n2 - 1.0).abs() < 8.0 * S::EPSILON.to_f64());
            let back = cam.project(&Point3::from(ray)).unwrap();
            worst = worst
                .max((back.x - px.x).abs().to_f64())
                .max((back.y - px.y).abs().to_f64());
        }
    }
    println!(
        "{}: worst pixel → ray → pixel error {worst:.2e} px",
        S::NAME
    );
    assert!(worst <= limit_px, "{worst}");
}

#[test]
fn pixel_ray_pixel_round_trips_over_the_image() {
    // f64: far below a nanopixel; f32: a few ulp of 1280 px (ulp = 1.2e-4 px).
    round_trip(
        &Camera::new(
            pinhole::<f64>(),
            OpenCv5::try_new(core::array::from_fn(|i| K12[i])).unwrap(),
        ),
        1e-9,
    );
    round_trip(
        &Camera::new(
            pinhole::<f32>(),
            OpenCv5::try_new(core::array::from_fn(|i| K12[i] as f32)).unwrap(),
        ),
        1e-3,
    );
    round_trip(
        &Camera::new(
            pinhole::<f64>(),
            KannalaBrandt4::try_new([-0.02, 0.003, -0.001, 2e-4]).unwrap(),
        ),
        1e-9,
    );
    round_trip(
        &Camera::new(
            pinhole::<f32>(),
            KannalaBrandt4::try_new([-0.02f32, 0.003, -0.001, 2e-4]).unwrap(),
        ),
        1e-3,
    );
}

#[test]
fn points_behind_or_outside_are_rejected_not_projected() {
    let cam = Camera::new(
        pinhole::<f64>(),
        OpenCv5::try_new([-0.6, 0.0, 0.0, 0.0, 0.0]).unwrap(),
    );
    assert_eq!(
        cam.project(&Point3::new(0.1, 0.1, -1.0)),
        Err(Error::BehindCamera)
    );
    assert_eq!(
        cam.project(&Point3::new(0.1, 0.1, 0.0)),
        Err(Error::BehindCamera)
    );
    assert_eq!(
        cam.project(&Point3::new(f64::NAN, 0.1, 1.0)),
        Err(Error::NotFinite)
    );
    // Beyond the fold radius r* = 0.745 of k1 = −0.6 (hard-cases DIST-1).
    assert_eq!(
        cam.project(&Point3::new(1.2, 0.0, 1.0)),
        Err(Error::OutsideValidRegion)
    );
    assert!(
        cam.project_with_jacobians(&Point3::new(1.2, 0.0, 1.0))
            .is_err()
    );
    let j: SMatrix<f64, 2, 3> = cam
        .project_with_jacobians(&Point3::new(0.3, 0.1, 1.0))
        .unwrap()
        .d_point;
    assert!(j.iter().all(|v| v.is_finite()));
}

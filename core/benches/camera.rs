//! What camera accuracy costs: project+distort and undistort for every distortion model and
//! every scalar backend, and the undistortion tolerance knob, each as ns per point beside the
//! worst pixel error against an f64 reference over a 1280×960 image.
//!
//! Run: `cargo bench -p obscura-core --bench camera` (≈ 1–2 min; `OBSCURA_BENCH_QUICK=1` for a
//! smoke run). Results: the printed table and `target/bench-results/camera.json`.

mod support;

use obscura_core::camera::model::Camera;
use obscura_core::linalg::{Point2, Point3};
use obscura_core::math::{FpuF32, MicromathF32};
use obscura_core::{
    Distortion, KannalaBrandt4, OpenCv4, OpenCv5, OpenCv8, OpenCv12, Pinhole, Real,
    UndistortOptions,
};
use support::{ErrorStats, Suite};

/// Image and intrinsics: 1280×960 at f = 800 px.
const WIDTH: f64 = 1280.0;
const HEIGHT: f64 = 960.0;
const K: [f64; 5] = [800.0, 800.0, 639.5, 479.5, 0.0];
/// Typical lens (hard-cases DIST-3) plus small higher-order terms for the longer models.
const COEFFS: [f64; 12] = [
    -0.28, 0.07, 5e-4, -3e-4, -0.01, 0.02, -0.004, 0.001, 1e-4, -2e-4, 5e-5, 1e-5,
];
const KB: [f64; 4] = [-0.02, 0.003, -0.001, 2e-4];
/// Points per input set (cycled by the timing loop).
const N_POINTS: usize = 4096;

fn pinhole<S: Real>() -> Pinhole<S> {
    let p = K.map(S::from_f64);
    Pinhole::try_from_params(p).expect("valid intrinsics")
}

/// Camera-frame points whose undistorted projections cover the image on a jittered grid.
fn scene_points() -> Vec<Point3<f64>> {
    let side = (N_POINTS as f64).sqrt() as usize;
    let mut v = Vec::with_capacity(N_POINTS);
    for i in 0..side {
        for j in 0..side {
            let u = (i as f64 + 0.5) / side as f64 * WIDTH;
            let w = (j as f64 + 0.5) / side as f64 * HEIGHT;
            let z = 1.0 + ((i * 7 + j * 3) % 11) as f64 * 0.3;
            v.push(Point3::new(
                (u - K[2]) / K[0] * z * 0.92,
                (w - K[3]) / K[1] * z * 0.92,
                z,
            ));
        }
    }
    v
}

fn cast_point<S: Real>(p: &Point3<f64>) -> Point3<S> {
    Point3::new(S::from_f64(p.x), S::from_f64(p.y), S::from_f64(p.z))
}

/// Times `project` in scalar S for one model and records the pixel error against the same model
/// in f64.
fn bench_project<S, D, D64, const N: usize>(
    suite: &mut Suite,
    model: &str,
    cam: &Camera<S, D>,
    reference: &Camera<f64, D64>,
    points: &[Point3<f64>],
) where
    S: Real,
    D: Distortion<S, N>,
    D64: Distortion<f64, N>,
{
    let inputs: Vec<Point3<S>> = points.iter().map(cast_point).collect();
    let errors = points.iter().zip(&inputs).filter_map(|(p64, p)| {
        let r = reference.project(p64).ok()?;
        Some(match cam.project(p) {
            Ok(q) => (q.x.to_f64() - r.x).hypot(q.y.to_f64() - r.y),
            Err(_) => f64::INFINITY,
        })
    });
    let stats = ErrorStats::of(errors);
    suite.bench(
        "project+distort",
        model,
        S::NAME,
        &inputs,
        |p| cam.project(p),
        Some(stats),
        "px",
    );
}

/// Times `undistort_pixel` in scalar S and records the pixel error of the result (re-projected
/// through the exact f64 model) against the input pixel.
fn bench_undistort<S, D, D64, const N: usize>(
    suite: &mut Suite,
    group: &str,
    model: &str,
    variant: &str,
    cam: &Camera<S, D>,
    reference: &Camera<f64, D64>,
    pixels: &[Point2<f64>],
    options: &UndistortOptions<S>,
) where
    S: Real,
    D: Distortion<S, N>,
    D64: Distortion<f64, N>,
{
    let inputs: Vec<Point2<S>> = pixels
        .iter()
        .map(|p| Point2::new(S::from_f64(p.x), S::from_f64(p.y)))
        .collect();
    let errors = pixels
        .iter()
        .zip(&inputs)
        .map(|(p64, p)| match cam.undistort_pixel(p, options) {
            Ok(u) => {
                let x = Point3::new(u.point.x.to_f64(), u.point.y.to_f64(), 1.0);
                reference
                    .project(&x)
                    .map_or(f64::INFINITY, |q| (q.x - p64.x).hypot(q.y - p64.y))
            }
            Err(_) => f64::INFINITY,
        });
    let stats = ErrorStats::of(errors);
    let variant = if variant.is_empty() {
        S::NAME.to_string()
    } else {
        format!("{} {variant}", S::NAME)
    };
    suite.bench(
        group,
        model,
        &variant,
        &inputs,
        |p| cam.undistort_pixel(p, options),
        Some(stats),
        "px",
    );
}

/// Distorted pixels of the scene points through the f64 camera (those inside the image).
fn distorted_pixels<D: Distortion<f64, N>, const N: usize>(
    cam: &Camera<f64, D>,
    points: &[Point3<f64>],
) -> Vec<Point2<f64>> {
    points
        .iter()
        .filter_map(|p| cam.project(p).ok())
        .filter(|q| (0.0..WIDTH).contains(&q.x) && (0.0..HEIGHT).contains(&q.y))
        .collect()
}

macro_rules! model_rows {
    ($suite:ident, $points:ident, $name:literal, $make:expr) => {{
        let reference = Camera::new(pinhole::<f64>(), $make(f64::from_f64));
        let pixels = distorted_pixels(&reference, &$points);
        macro_rules! per_scalar {
            ($s:ty) => {{
                let cam = Camera::new(pinhole::<$s>(), $make(<$s>::from_f64));
                bench_project(&mut $suite, $name, &cam, &reference, &$points);
                bench_undistort(
                    &mut $suite,
                    "undistort",
                    $name,
                    "",
                    &cam,
                    &reference,
                    &pixels,
                    &UndistortOptions::default(),
                );
            }};
        }
        per_scalar!(f64);
        per_scalar!(f32);
        per_scalar!(FpuF32);
        per_scalar!(MicromathF32);
        (reference, pixels)
    }};
}

fn main() {
    let mut suite = Suite::new("camera");
    let points = scene_points();
    model_rows!(suite, points, "opencv4", |f: fn(f64) -> _| {
        OpenCv4::try_new([f(COEFFS[0]), f(COEFFS[1]), f(COEFFS[2]), f(COEFFS[3])]).expect("valid")
    });
    let (reference5, pixels5) = model_rows!(suite, points, "opencv5", |f: fn(f64) -> _| {
        OpenCv5::try_new(core::array::from_fn(|i| f(COEFFS[i]))).expect("valid")
    });
    model_rows!(suite, points, "opencv8", |f: fn(f64) -> _| {
        OpenCv8::try_new(core::array::from_fn(|i| f(COEFFS[i]))).expect("valid")
    });
    model_rows!(suite, points, "opencv12", |f: fn(f64) -> _| {
        OpenCv12::try_new(core::array::from_fn(|i| f(COEFFS[i]))).expect("valid")
    });
    model_rows!(suite, points, "kb4", |f: fn(f64) -> _| {
        KannalaBrandt4::try_new(KB.map(f)).expect("valid")
    });

    // The undistortion knob: tolerance (in pixels at f = 800) and iteration cap, opencv5, f64
    // and f32. A loose tolerance stops Newton early; the error column shows what that buys.
    for (scalar_is_f32, tolerances) in [
        (false, [1.0, 1e-2, 1e-4, 1e-8]),
        (true, [1.0, 1e-2, 1e-3, 1e-4]),
    ] {
        for tol_px in tolerances {
            let label = format!("tol {tol_px:e} px");
            if scalar_is_f32 {
                let cam = Camera::new(
                    pinhole::<f32>(),
                    OpenCv5::try_new(core::array::from_fn(|i| COEFFS[i] as f32)).expect("valid"),
                );
                let opts = UndistortOptions::from_pixels(tol_px as f32, K[0] as f32)
                    .expect("valid tolerance");
                bench_undistort(
                    &mut suite,
                    "undistort tolerance",
                    "opencv5",
                    &label,
                    &cam,
                    &reference5,
                    &pixels5,
                    &opts,
                );
            } else {
                let cam = Camera::new(
                    pinhole::<f64>(),
                    OpenCv5::try_new(core::array::from_fn(|i| COEFFS[i])).expect("valid"),
                );
                let opts = UndistortOptions::from_pixels(tol_px, K[0]).expect("valid tolerance");
                bench_undistort(
                    &mut suite,
                    "undistort tolerance",
                    "opencv5",
                    &label,
                    &cam,
                    &reference5,
                    &pixels5,
                    &opts,
                );
            }
        }
    }
    suite.finish();
}

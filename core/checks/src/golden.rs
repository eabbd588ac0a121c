//! Shared checks: group `golden` — OpenCV's own projections and undistortions, embedded, and
//! reproduced through [`Camera`] in the check's scalar, on the host and on the chips.
//!
//! The vectors in [`data`] are a subset of `calib-data/opencv/distortion_golden.json` (cv2 4.6,
//! float64), selected by `calib-data/firmware/make_golden_table.py`: for each of six lenses
//! (OpenCV with 4, 5, 8 and 12 coefficients, two Kannala–Brandt fisheyes) 20 camera-frame
//! points (x, y, 1), 10 world points seen through a pose (rvec, tvec), and 18 pixels that
//! OpenCV undistorted to convergence. Each check runs one lens: ≈ 50 projections or
//! undistortions, so the group stays cheap on the firmware.
//!
//! Tolerances, per pixel (the f32 budget of `camera::distortion`):
//! - f32: |Δu| ≤ 4ε·f·(1 + |x|)², with ε the scalar's epsilon, f = max(fx, fy) and |x| the
//!   normalised radius of the undistorted point. The f32 results start from the f32 rounding
//!   of OpenCV's float64 inputs (points, coefficients, pose), so the bound covers that
//!   quantisation as well as the arithmetic;
//! - f64: |Δu| ≤ 1e-9 px (OpenCV and obscura differ only in the order of a dozen roundings).
//!
//! Undistortion errors are measured as pixels of the ideal pinhole image, |(fx·Δx, fy·Δy)|,
//! and their tolerance is divided by min(1, σ_min(J)), J = ∂x_d/∂x at the solution: inverting
//! the lens amplifies the forward error by ‖J⁻¹‖ = 1/σ_min. For ordinary pixels σ_min ≈ 0.3–1
//! and the bound is the forward one; next to a fold it is not (the top-left corner of the
//! `opencv12_prism` image has σ_min = 0.014, and its f32 undistortion is off by 0.028 px, 13
//! times the forward bound there, as the conditioning says it must be).
//! Each check records the worst error/tolerance ratio (limit 1), and each lens emits a digest
//! of every result's bits, so the host and the chips are compared bit for bit as well.

#[rustfmt::skip]
pub mod data;

use crate::{Checker, Digest, eps, tol};
use obscura_core::camera::distortion::{
    Distortion, KannalaBrandt4, OpenCv4, OpenCv5, OpenCv8, OpenCv12, UndistortOptions,
};
use obscura_core::camera::model::Camera;
use obscura_core::camera::pinhole::Pinhole;
use obscura_core::linalg::{Matrix2, Point2, Point3, Vector3};
use obscura_core::math::Real;
use obscura_core::transform3::Rigid3;

/// The f32 budget in units of ε·f·(1 + |x|)² (the bound `camera::distortion` states and
/// `core/tests/distortion_f32_budget.rs` asserts over whole images).
pub const F32_BUDGET_ULPS: f64 = 4.0;
/// The f64 agreement with OpenCV, pixels.
pub const F64_TOL_PX: f64 = 1e-9;
/// The ratio recorded for a call that failed where OpenCV produced a result.
const FAILED: f64 = f64::INFINITY;

/// The lens model of a case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// OpenCV k1 k2 p1 p2.
    OpenCv4,
    /// OpenCV k1 k2 p1 p2 k3.
    OpenCv5,
    /// OpenCV rational, 8 coefficients.
    OpenCv8,
    /// OpenCV thin prism, 12 coefficients.
    OpenCv12,
    /// Kannala–Brandt (OpenCV fisheye), k1..k4.
    KannalaBrandt4,
}

/// One projection by OpenCV: a point and its pixel.
#[derive(Clone, Copy, Debug)]
pub struct Projection {
    /// Index of the point in the JSON's `object_points`.
    pub index: u16,
    /// The point (camera frame for the pure case, world frame for the posed one).
    pub object: [f64; 3],
    /// OpenCV's pixel.
    pub pixel: [f64; 2],
}

/// One undistortion by OpenCV: a pixel and its undistorted normalised point.
#[derive(Clone, Copy, Debug)]
pub struct Undistortion {
    /// Index of the pixel in the JSON's `undistort.pixels`.
    pub index: u16,
    /// The pixel (u, v).
    pub pixel: [f64; 2],
    /// OpenCV's undistorted normalised point (x, y).
    pub normalized: [f64; 2],
}

/// One lens of the JSON with its selected vectors.
#[derive(Clone, Copy, Debug)]
pub struct GoldenCase {
    /// The JSON's case name.
    pub name: &'static str,
    /// Where it comes from: (`"opencv"` or `"fisheye"`, index in that array).
    pub source: (&'static str, u16),
    /// The lens model.
    pub model: Model,
    /// (fx, fy, cx, cy).
    pub k: [f64; 4],
    /// Distortion coefficients in OpenCV's order.
    pub dist: &'static [f64],
    /// The pose of the posed projections (OpenCV rvec).
    pub rvec: [f64; 3],
    /// The pose of the posed projections (OpenCV tvec).
    pub tvec: [f64; 3],
    /// Check names: pure projection, posed projection, undistortion.
    pub checks: [&'static str; 3],
    /// Points (x, y, 1) through rvec = tvec = 0.
    pub pure: &'static [Projection],
    /// World points through (rvec, tvec).
    pub general: &'static [Projection],
    /// Pixels OpenCV undistorted to convergence.
    pub undistort: &'static [Undistortion],
}

/// Runs every check of this group.
pub fn run<S: Real>(c: &mut Checker<'_>) {
    for case in &data::CASES {
        run_case::<S>(c, case);
    }
}

#[inline]
fn s<S: Real>(x: f64) -> S {
    S::from_f64(x)
}

/// The coefficients as an array of `N`, `None` for a wrong count.
fn coefficients<S: Real, const N: usize>(dist: &[f64]) -> Option<[S; N]> {
    if dist.len() != N {
        return None;
    }
    let mut out = [S::ZERO; N];
    for (o, &d) in out.iter_mut().zip(dist) {
        *o = s(d);
    }
    Some(out)
}

fn run_case<S: Real>(c: &mut Checker<'_>, case: &GoldenCase) {
    let [fx, fy, cx, cy] = case.k.map(s::<S>);
    let Ok(pinhole) = Pinhole::try_new(fx, fy, cx, cy, S::ZERO) else {
        c.holds(case.checks[0], false);
        return;
    };
    let built = match case.model {
        Model::OpenCv4 => coefficients(case.dist)
            .and_then(|k| OpenCv4::try_new(k).ok())
            .map(|d| check_lens::<S, 4, _>(c, case, &Camera::new(pinhole, d))),
        Model::OpenCv5 => coefficients(case.dist)
            .and_then(|k| OpenCv5::try_new(k).ok())
            .map(|d| check_lens::<S, 5, _>(c, case, &Camera::new(pinhole, d))),
        Model::OpenCv8 => coefficients(case.dist)
            .and_then(|k| OpenCv8::try_new(k).ok())
            .map(|d| check_lens::<S, 8, _>(c, case, &Camera::new(pinhole, d))),
        Model::OpenCv12 => coefficients(case.dist)
            .and_then(|k| OpenCv12::try_new(k).ok())
            .map(|d| check_lens::<S, 12, _>(c, case, &Camera::new(pinhole, d))),
        Model::KannalaBrandt4 => coefficients(case.dist)
            .and_then(|k| KannalaBrandt4::try_new(k).ok())
            .map(|d| check_lens::<S, 4, _>(c, case, &Camera::new(pinhole, d))),
    };
    if built.is_none() {
        c.holds(case.checks[0], false);
    }
}

/// The pixel tolerance at normalised radius `radius` for a camera of focal length `f`.
fn tolerance<S: Real>(f: f64, radius: f64) -> f64 {
    let r1 = 1.0 + radius;
    tol::<S>(F64_TOL_PX, F32_BUDGET_ULPS * eps::<S>() * f * r1 * r1)
}

/// The smallest singular value of a 2×2 matrix, |det| / σ_max with
/// σ_max² = (T + √(T² − 4 det²))/2, T the sum of the squared entries (evaluated in f64).
///
/// The f64 square roots and hypotenuses of this group are called through [`Real`] by path
/// (`Real::sqrt(x)`), never as `x.sqrt()`: when `std` is in the build graph (a workspace test
/// build pulls it in through dev-dependencies), method syntax on a concrete `f64` resolves to
/// std's inherent method, whose last bit can differ from libm's, and the host's results would
/// no longer match the chip's bit for bit.
fn sigma_min<S: Real>(m: &Matrix2<S>) -> f64 {
    let (a, b, c, d) = (
        m.m11.to_f64(),
        m.m12.to_f64(),
        m.m21.to_f64(),
        m.m22.to_f64(),
    );
    let t = a * a + b * b + c * c + d * d;
    let det = a * d - b * c;
    let disc = (t * t - 4.0 * det * det).max(0.0);
    let sigma_max = Real::sqrt((t + Real::sqrt(disc)) / 2.0);
    if sigma_max > 0.0 {
        det.abs() / sigma_max
    } else {
        0.0
    }
}

/// The larger of two ratios, NaN if either is NaN (so a NaN result fails its check).
#[inline]
fn worst(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

#[inline]
fn point3<S: Real>(p: [f64; 3]) -> Point3<S> {
    Point3::new(s(p[0]), s(p[1]), s(p[2]))
}

/// Error/tolerance of a projected pixel against OpenCV's, and the pixel's bits into `digest`.
fn pixel_ratio<S: Real>(
    got: obscura_core::Result<Point2<S>>,
    want: [f64; 2],
    normalized: Point2<f64>,
    f: f64,
    digest: &mut Digest,
) -> f64 {
    let Ok(px) = got else {
        return FAILED;
    };
    digest.add(px.x);
    digest.add(px.y);
    let err = Real::hypot(px.x.to_f64() - want[0], px.y.to_f64() - want[1]);
    err / tolerance::<S>(f, Real::hypot(normalized.x, normalized.y))
}

fn check_lens<S: Real, const N: usize, D: Distortion<S, N>>(
    c: &mut Checker<'_>,
    case: &GoldenCase,
    cam: &Camera<S, D>,
) {
    let f = case.k[0].max(case.k[1]);
    let mut digest = Digest::new();

    let mut pure = 0.0_f64;
    for p in case.pure {
        let normalized = Point2::new(p.object[0] / p.object[2], p.object[1] / p.object[2]);
        let got = cam.project(&point3(p.object));
        pure = worst(pure, pixel_ratio(got, p.pixel, normalized, f, &mut digest));
    }
    c.le(case.checks[0], pure, 1.0);

    let mut posed = 0.0_f64;
    let rvec = Vector3::new(s(case.rvec[0]), s(case.rvec[1]), s(case.rvec[2]));
    let tvec = Vector3::new(s(case.tvec[0]), s(case.tvec[1]), s(case.tvec[2]));
    match Rigid3::<S>::try_from_rvec_tvec(&rvec, &tvec) {
        Ok(pose) => {
            for p in case.general {
                let q = pose.transform_point(&point3(p.object));
                let z = q.z.to_f64();
                let normalized = Point2::new(q.x.to_f64() / z, q.y.to_f64() / z);
                let got = cam.project(&q);
                posed = worst(posed, pixel_ratio(got, p.pixel, normalized, f, &mut digest));
            }
        }
        Err(_) => posed = FAILED,
    }
    c.le(case.checks[1], posed, 1.0);

    let options = UndistortOptions::default();
    let mut undistorted = 0.0_f64;
    for u in case.undistort {
        let pixel = Point2::new(s(u.pixel[0]), s(u.pixel[1]));
        let ratio = match cam.undistort_pixel(&pixel, &options) {
            Ok(x) => {
                digest.add(x.point.x);
                digest.add(x.point.y);
                let ex = case.k[0] * (x.point.x.to_f64() - u.normalized[0]);
                let ey = case.k[1] * (x.point.y.to_f64() - u.normalized[1]);
                let radius = Real::hypot(u.normalized[0], u.normalized[1]);
                let x = Point2::new(s(u.normalized[0]), s(u.normalized[1]));
                match cam.distortion.distort_with_jacobians(&x) {
                    Ok(j) => {
                        let amplification = 1.0 / sigma_min(&j.d_point).min(1.0);
                        Real::hypot(ex, ey) / (tolerance::<S>(f, radius) * amplification)
                    }
                    Err(_) => FAILED,
                }
            }
            Err(_) => FAILED,
        };
        undistorted = worst(undistorted, ratio);
    }
    c.le(case.checks[2], undistorted, 1.0);
    c.digest(case.name, &digest);
}

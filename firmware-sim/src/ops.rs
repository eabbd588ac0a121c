//! The operations whose cost the firmware measures, with their input sets.
//!
//! The same input sets are used on the host to compute each operation's error against the f64
//! reference, so the cost table can put the instructions and the error side by side.

use crate::cost::{Meter, report};
use core::fmt::Write;
use obscura_core::linalg::{Matrix3, Point2, Vector2, try_inverse};
use obscura_core::math::c;
use obscura_core::{
    Distortion, Homography2, KannalaBrandt4, Line2, OpenCv4, OpenCv5, OpenCv8, OpenCv12, Real,
    Rigid2, Rotation2, Transform2, UndistortOptions, fit,
};

/// Scalar inputs in [0.1, 3): arguments for the elementary functions.
pub const SCALARS: [f64; 8] = [0.1, 0.37, 0.5, 0.93, 1.2, 1.7, 2.4, 2.9];

/// Measures every operation for the scalar `S`.
pub fn measure_all<S: Real, W: Write>(out: &mut W, meter: &Meter) {
    let xs: [S; 8] = SCALARS.map(c::<S>);
    report(
        out,
        "sqrt",
        S::NAME,
        meter.instructions(&xs, |x: S| x.sqrt()),
    );
    report(
        out,
        "sin_cos",
        S::NAME,
        meter.instructions(&xs, |x: S| x.sin_cos()),
    );
    report(
        out,
        "atan2",
        S::NAME,
        meter.instructions(&xs, |x: S| x.atan2(S::ONE - x)),
    );
    report(
        out,
        "hypot",
        S::NAME,
        meter.instructions(&xs, |x: S| x.hypot(S::TWO)),
    );
    let ms: [Matrix3<S>; 2] = [
        Matrix3::new(
            c(2.0),
            c(0.5),
            c(0.1),
            c(-0.3),
            c(1.5),
            c(0.2),
            c(0.05),
            c(-0.4),
            c(1.0),
        ),
        Matrix3::new(
            c(1.0),
            c(0.2),
            c(0.0),
            c(0.1),
            c(3.0),
            c(0.7),
            c(0.0),
            c(0.3),
            c(0.5),
        ),
    ];
    report(
        out,
        "matrix3_inverse",
        S::NAME,
        meter.instructions(&ms, |m| try_inverse(&m)),
    );
    geometry_2d::<S, W>(out, meter);
    distortion::<S, W>(out, meter);
}

/// Normalised image points inside a 640×480 image at f ≈ 500 px (|x| ≤ 0.6, |y| ≤ 0.45).
fn normalized_points<S: Real>() -> [Point2<S>; 4] {
    [
        Point2::new(c(0.05), c(-0.02)),
        Point2::new(c(0.31), c(0.22)),
        Point2::new(c(-0.52), c(0.17)),
        Point2::new(c(0.44), c(-0.4)),
    ]
}

/// Distort and undistort one normalised point with the model `d`, reporting both costs.
fn distortion_model<S: Real, W: Write, const N: usize>(
    out: &mut W,
    meter: &Meter,
    name: &str,
    d: &impl Distortion<S, N>,
) {
    let pts = normalized_points::<S>();
    let distorted = pts.map(|p| d.distort(&p).unwrap_or(p));
    let opts = UndistortOptions::default();
    let mut op = heapless::String::<48>::new();
    let _ = write!(op, "{name}_distort");
    report(
        out,
        &op,
        S::NAME,
        meter.instructions(&pts, |p| d.distort(&p)),
    );
    op.clear();
    let _ = write!(op, "{name}_undistort");
    report(
        out,
        &op,
        S::NAME,
        meter.instructions(&distorted, |p| d.undistort(&p, &opts)),
    );
}

/// The typical lens of HARD-CASES DIST-3 (k1 = −0.28, k2 = 0.07, p1 = 5e-4, p2 = −3e-4), with
/// small higher-order terms for the longer models.
fn distortion<S: Real, W: Write>(out: &mut W, meter: &Meter) {
    let k = [
        -0.28, 0.07, 5e-4, -3e-4, -0.01, 0.02, -0.004, 0.001, 1e-4, -2e-4, 5e-5, 1e-5,
    ];
    if let Ok(d) = OpenCv4::<S>::try_new([c(k[0]), c(k[1]), c(k[2]), c(k[3])]) {
        distortion_model(out, meter, "opencv4", &d);
    }
    if let Ok(d) = OpenCv5::<S>::try_new([c(k[0]), c(k[1]), c(k[2]), c(k[3]), c(k[4])]) {
        distortion_model(out, meter, "opencv5", &d);
    }
    if let Ok(d) = OpenCv8::<S>::try_new(core::array::from_fn(|i| c(k[i]))) {
        distortion_model(out, meter, "opencv8", &d);
    }
    if let Ok(d) = OpenCv12::<S>::try_new(core::array::from_fn(|i| c(k[i]))) {
        distortion_model(out, meter, "opencv12", &d);
    }
    if let Ok(d) = KannalaBrandt4::<S>::try_new([c(-0.02), c(0.003), c(-0.001), c(2e-4)]) {
        distortion_model(out, meter, "kb4", &d);
    }
}

/// A 9×6 board of 30 mm squares seen through a mild homography: the fixed-size DLT's input.
fn board<S: Real>() -> ([Point2<S>; 54], [Point2<S>; 54]) {
    let h = [
        [1.9, 0.12, 310.0],
        [-0.08, 2.05, 205.0],
        [1.2e-4, -0.9e-4, 1.0],
    ];
    let mut src = [Point2::new(S::ZERO, S::ZERO); 54];
    let mut dst = src;
    for (k, (s, d)) in src.iter_mut().zip(dst.iter_mut()).enumerate() {
        let (x, y) = (30.0 * (k % 9) as f64, 30.0 * (k / 9) as f64);
        let w = h[2][0] * x + h[2][1] * y + h[2][2];
        *s = Point2::new(c(x), c(y));
        *d = Point2::new(
            c((h[0][0] * x + h[0][1] * y + h[0][2]) / w),
            c((h[1][0] * x + h[1][1] * y + h[1][2]) / w),
        );
    }
    (src, dst)
}

fn geometry_2d<S: Real, W: Write>(out: &mut W, meter: &Meter) {
    let lines: [(Line2<S>, Line2<S>); 2] = [
        (
            Line2::new(c(0.955), c(0.2955), c(-2.0)),
            Line2::new(c(0.9553), c(0.2956), c(-2.5)),
        ),
        (
            Line2::new(c(1.0), c(-2.0), c(3.0)),
            Line2::new(c(0.5), c(1.5), c(-1.0)),
        ),
    ];
    report(
        out,
        "line2_meet",
        S::NAME,
        meter.instructions(&lines, |(l, m)| l.meet(&m)),
    );
    report(
        out,
        "line2_meet_plain",
        S::NAME,
        meter.instructions(&lines, |(l, m)| l.meet_plain(&m)),
    );
    let rigid = Rigid2::new(Rotation2::from_angle(c(0.3)), Vector2::new(c(1.5), c(-2.0)));
    let pts: [Point2<S>; 4] = [
        Point2::new(c(0.1), c(2.0)),
        Point2::new(c(-3.0), c(0.5)),
        Point2::new(c(7.0), c(-1.0)),
        Point2::new(c(0.0), c(4.5)),
    ];
    report(
        out,
        "rigid2_transform_point",
        S::NAME,
        meter.instructions(&pts, |p| rigid.transform_point(&p)),
    );
    report(
        out,
        "rigid2_compose",
        S::NAME,
        meter.instructions(&[rigid], |r| r.compose(&rigid)),
    );
    let (src, dst) = board::<S>();
    let h = fit::homography2(&src, &dst).map_or_else(|_| Homography2::identity(), |f| f.transform);
    report(
        out,
        "homography2_apply_point",
        S::NAME,
        meter.instructions(&pts, |p| h.try_apply_point(&p)),
    );
    report(
        out,
        "homography2_compose",
        S::NAME,
        meter.instructions(&[h], |g| g.compose(&h)),
    );
    report(
        out,
        "homography2_fit_dlt_54",
        S::NAME,
        meter.instructions(&[0u8], |_| fit::homography2(&src, &dst)),
    );
    let four = (
        [src[0], src[8], src[53], src[45]],
        [dst[0], dst[8], dst[53], dst[45]],
    );
    report(
        out,
        "homography2_fit_4",
        S::NAME,
        meter.instructions(&[four], |(s, d)| fit::homography2_from_4(&s, &d)),
    );
}

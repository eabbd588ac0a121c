//! Knob: scalar type and math backend (f64/libm, f32/libm, f32/fpu, f32/micromath) for every
//! distortion model — projection and undistortion pixel error over the whole image against
//! f64, host ns/point, and the firmware's instruction counts from `calib-data/firmware/costs.json`.
//!
//! The camera is the core benchmark's (`core/benches/camera.rs`): 1280×960, f = 800 px, a
//! typical barrel lens (k1 = −0.28) with small higher-order terms, and a mild fisheye for kb4,
//! so the figures are comparable with `cargo bench -p obscura-core --bench camera`.
//! * projection: camera-frame points on a grid whose pinhole images cover the image (at 92 %
//!   of the half-extent, depths 1–4 m); error = ‖project_S(p) − project_f64(p)‖ in pixels, so
//!   the f64 row is 0 by construction;
//! * undistortion: the distorted f64 pixels of those points inside the image; error =
//!   ‖project_f64(undistort_S(q)) − q‖ (the round trip through the exact model), which is not
//!   0 for f64 either.

use std::hint::black_box;

use obscura_core::camera::model::Camera;
use obscura_core::linalg::{Point2, Point3};
use obscura_core::math::{FpuF32, MicromathF32};
use obscura_core::{
    Distortion, KannalaBrandt4, OpenCv4, OpenCv5, OpenCv8, OpenCv12, Pinhole, Real,
    UndistortOptions,
};
use serde::Serialize;

use super::firmware::FirmwareCosts;
use super::table::{Cell, Knob, Row};
use super::timing::ns_per_item;
use crate::stats::ErrorStats;

/// Image width (px) of the benchmark camera.
pub const WIDTH: f64 = 1280.0;
/// Image height (px).
pub const HEIGHT: f64 = 960.0;
/// fx, fy, cx, cy, skew (px).
pub const K: [f64; 5] = [800.0, 800.0, 639.5, 479.5, 0.0];
/// OpenCV coefficients (k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4); each model takes its prefix.
pub const COEFFS: [f64; 12] = [
    -0.28, 0.07, 5e-4, -3e-4, -0.01, 0.02, -0.004, 0.001, 1e-4, -2e-4, 5e-5, 1e-5,
];
/// Kannala–Brandt k1…k4.
pub const KB: [f64; 4] = [-0.02, 0.003, -0.001, 2e-4];
/// Fraction of the half-image the undistorted grid spans (keeps the distorted points near the
/// image for the strong barrel).
const GRID_EXTENT: f64 = 0.92;

/// The pinhole of the benchmark camera in scalar `S`.
///
/// # Panics
/// Never: the constants are valid intrinsics.
#[must_use]
pub fn pinhole<S: Real>() -> Pinhole<S> {
    match Pinhole::try_from_params(K.map(S::from_f64)) {
        Ok(p) => p,
        Err(_) => unreachable!("the benchmark intrinsics are valid"),
    }
}

/// Camera-frame points on a `cols × rows` grid whose pinhole projections cover the image
/// (depth cycles over 1–4 m so that the division is exercised).
#[must_use]
pub fn scene_points(cols: usize, rows: usize) -> Vec<Point3<f64>> {
    let mut v = Vec::with_capacity(cols * rows);
    for i in 0..cols {
        for j in 0..rows {
            let u = (i as f64 + 0.5) / cols as f64 * WIDTH;
            let w = (j as f64 + 0.5) / rows as f64 * HEIGHT;
            let z = 1.0 + ((i * 7 + j * 3) % 11) as f64 * 0.3;
            v.push(Point3::new(
                (u - K[2]) / K[0] * z * GRID_EXTENT,
                (w - K[3]) / K[1] * z * GRID_EXTENT,
                z,
            ));
        }
    }
    v
}

/// The distorted pixels (through the f64 camera) of `points` that fall inside the image.
pub fn distorted_pixels<D: Distortion<f64, N>, const N: usize>(
    cam: &Camera<f64, D>,
    points: &[Point3<f64>],
) -> Vec<Point2<f64>> {
    points
        .iter()
        .filter_map(|p| cam.project(p).ok())
        .filter(|q| (0.0..WIDTH).contains(&q.x) && (0.0..HEIGHT).contains(&q.y))
        .collect()
}

/// Error of one undistorted pixel `q` in scalar S: the round trip through the f64 model.
pub fn undistort_error<S, D, D64, const N: usize>(
    cam: &Camera<S, D>,
    reference: &Camera<f64, D64>,
    q: &Point2<f64>,
    options: &UndistortOptions<S>,
) -> Result<f64, obscura_core::Error>
where
    S: Real,
    D: Distortion<S, N>,
    D64: Distortion<f64, N>,
{
    let p = Point2::new(S::from_f64(q.x), S::from_f64(q.y));
    let u = cam.undistort_pixel(&p, options)?;
    let x = Point3::new(u.point.x.to_f64(), u.point.y.to_f64(), 1.0);
    let back = reference.project(&x)?;
    Ok((back.x - q.x).hypot(back.y - q.y))
}

/// One (model, scalar) measurement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BackendPoint {
    /// Distortion model (`opencv5`, …).
    pub model: String,
    /// Scalar and backend (`f32/libm`, …).
    pub scalar: String,
    /// Projection error (px).
    pub project: ErrorStats,
    /// Undistortion round-trip error (px).
    pub undistort: ErrorStats,
    /// Host ns per projected point (median).
    pub project_ns: f64,
    /// Host ns per undistorted pixel (median).
    pub undistort_ns: f64,
    /// Firmware instructions per projection on the Cortex-M4F, if in costs.json.
    pub project_m4f: Option<f64>,
    /// Firmware instructions per undistortion on the Cortex-M4F.
    pub undistort_m4f: Option<f64>,
    /// The same on the Cortex-M3.
    pub project_m3: Option<f64>,
    /// The same on the Cortex-M3.
    pub undistort_m3: Option<f64>,
}

fn measure<S, D, D64, const N: usize>(
    model: &str,
    cam: &Camera<S, D>,
    reference: &Camera<f64, D64>,
    points: &[Point3<f64>],
    pixels: &[Point2<f64>],
    repeats: usize,
    firmware: &FirmwareCosts,
) -> BackendPoint
where
    S: Real,
    D: Distortion<S, N>,
    D64: Distortion<f64, N>,
{
    let inputs: Vec<Point3<S>> = points
        .iter()
        .map(|p| Point3::new(S::from_f64(p.x), S::from_f64(p.y), S::from_f64(p.z)))
        .collect();
    let project = ErrorStats::of(points.iter().zip(&inputs).filter_map(|(p64, p)| {
        let r = reference.project(p64).ok()?;
        Some(cam.project(p).map_or(f64::INFINITY, |q| {
            (q.x.to_f64() - r.x).hypot(q.y.to_f64() - r.y)
        }))
    }));
    let options = UndistortOptions::default();
    let undistort = ErrorStats::of(
        pixels
            .iter()
            .map(|q| undistort_error(cam, reference, q, &options).unwrap_or(f64::INFINITY)),
    );
    let project_ns = ns_per_item(repeats, inputs.len(), || {
        for p in &inputs {
            black_box(cam.project(black_box(p)).ok());
        }
    });
    let pix_s: Vec<Point2<S>> = pixels
        .iter()
        .map(|q| Point2::new(S::from_f64(q.x), S::from_f64(q.y)))
        .collect();
    let undistort_ns = ns_per_item(repeats, pix_s.len(), || {
        for q in &pix_s {
            black_box(cam.undistort_pixel(black_box(q), &options).ok());
        }
    });
    let fw = |op: &str, chip: &str| firmware.instructions(&format!("{op}_{model}"), chip, S::NAME);
    BackendPoint {
        model: model.into(),
        scalar: S::NAME.into(),
        project,
        undistort,
        project_ns,
        undistort_ns,
        project_m4f: fw("project", "M4F"),
        undistort_m4f: fw("undistort", "M4F"),
        project_m3: fw("project", "M3"),
        undistort_m3: fw("undistort", "M3"),
    }
}

macro_rules! per_model {
    ($out:ident, $name:literal, $make:expr, $points:expr, $repeats:expr, $fw:expr) => {{
        let reference = Camera::new(pinhole::<f64>(), $make(f64::from_f64));
        let pixels = distorted_pixels(&reference, $points);
        macro_rules! per_scalar {
            ($s:ty) => {{
                let cam = Camera::new(pinhole::<$s>(), $make(<$s>::from_f64));
                $out.push(measure(
                    $name, &cam, &reference, $points, &pixels, $repeats, $fw,
                ));
            }};
        }
        per_scalar!(f64);
        per_scalar!(f32);
        per_scalar!(FpuF32);
        per_scalar!(MicromathF32);
    }};
}

/// Unwraps a model built from the valid benchmark constants.
fn valid<T>(r: obscura_core::Result<T>) -> T {
    match r {
        Ok(t) => t,
        Err(_) => unreachable!("the benchmark coefficients are valid"),
    }
}

/// Measures every (model, scalar) pair on a `cols × rows` grid, timing `repeats` passes.
#[must_use]
pub fn measure_all(
    cols: usize,
    rows: usize,
    repeats: usize,
    firmware: &FirmwareCosts,
) -> Vec<BackendPoint> {
    let points = scene_points(cols, rows);
    let mut out = Vec::new();
    per_model!(
        out,
        "opencv4",
        |f: fn(f64) -> _| valid(OpenCv4::try_new(core::array::from_fn(|i| f(COEFFS[i])))),
        &points,
        repeats,
        firmware
    );
    per_model!(
        out,
        "opencv5",
        |f: fn(f64) -> _| valid(OpenCv5::try_new(core::array::from_fn(|i| f(COEFFS[i])))),
        &points,
        repeats,
        firmware
    );
    per_model!(
        out,
        "opencv8",
        |f: fn(f64) -> _| valid(OpenCv8::try_new(core::array::from_fn(|i| f(COEFFS[i])))),
        &points,
        repeats,
        firmware
    );
    per_model!(
        out,
        "opencv12",
        |f: fn(f64) -> _| valid(OpenCv12::try_new(core::array::from_fn(|i| f(COEFFS[i])))),
        &points,
        repeats,
        firmware
    );
    per_model!(
        out,
        "kannala_brandt4",
        |f: fn(f64) -> _| valid(KannalaBrandt4::try_new(KB.map(f))),
        &points,
        repeats,
        firmware
    );
    out
}

fn opt(x: Option<f64>) -> Cell {
    x.map_or_else(|| Cell::Text("—".into()), Cell::Num)
}

/// The knob tables: one for projection, one for undistortion (cost: host ns/point; error: max
/// px over the image; firmware instructions as extra columns).
#[must_use]
pub fn knobs(points: &[BackendPoint], cols: usize, rows: usize) -> Vec<Knob> {
    let method = |what: &str| {
        format!(
            "{what} over a {cols}×{rows} grid covering a 1280×960 image (f = 800 px; the core \
             benchmark's camera), every model × every scalar backend; error against f64 \
             (see `host/src/report/backends.rs`), host time = median of repeated passes over \
             the grid; firmware = instructions per call under QEMU from \
             `calib-data/firmware/costs.json` (not re-run)."
        )
    };
    let columns = ["RMS px", "M4F instr.", "M3 instr.", "× f64 host time"];
    let make = |undistort: bool| {
        let rows_: Vec<Row> = points
            .iter()
            .map(|p| {
                let f64_ns = points
                    .iter()
                    .find(|q| q.model == p.model && q.scalar == "f64/libm")
                    .map_or(f64::NAN, |q| {
                        if undistort {
                            q.undistort_ns
                        } else {
                            q.project_ns
                        }
                    });
                let (stats, ns, m4, m3) = if undistort {
                    (p.undistort, p.undistort_ns, p.undistort_m4f, p.undistort_m3)
                } else {
                    (p.project, p.project_ns, p.project_m4f, p.project_m3)
                };
                Row {
                    group: p.model.clone(),
                    label: p.scalar.clone(),
                    cost: ns,
                    error: stats.max,
                    extra: vec![
                        Cell::Num(stats.rms),
                        opt(m4),
                        opt(m3),
                        Cell::Num(ns / f64_ns),
                    ],
                }
            })
            .collect();
        rows_
    };
    let firmware = |undistort: bool| -> Vec<Row> {
        points
            .iter()
            .filter_map(|p| {
                let (stats, m4, m3) = if undistort {
                    (p.undistort, p.undistort_m4f?, p.undistort_m3)
                } else {
                    (p.project, p.project_m4f?, p.project_m3)
                };
                Some(Row {
                    group: p.model.clone(),
                    label: p.scalar.clone(),
                    cost: m4,
                    error: stats.max,
                    extra: vec![Cell::Num(stats.rms), opt(m3)],
                })
            })
            .collect()
    };
    let fw_method = |what: &str| {
        format!(
            "{what}: the same errors as the host table, against the firmware's cost — \
             instructions per call on the Cortex-M4F (QEMU `-icount`, mean over the firmware's \
             input set) from `calib-data/firmware/costs.json`; the Cortex-M3 (no FPU) beside it."
        )
    };
    vec![
        Knob::new(
            "backend-firmware-project",
            "Scalar type and math backend on the Cortex-M4F: projection",
            fw_method("project + distort"),
            "M4F instructions",
            "max px error",
            &["RMS px", "M3 instr."],
            firmware(false),
            PIXEL_GOOD_ENOUGH,
        ),
        Knob::new(
            "backend-firmware-undistort",
            "Scalar type and math backend on the Cortex-M4F: undistortion",
            fw_method("undistort"),
            "M4F instructions",
            "max px error",
            &["RMS px", "M3 instr."],
            firmware(true),
            PIXEL_GOOD_ENOUGH,
        ),
        Knob::new(
            "backend-project",
            "Scalar type and math backend: projection",
            method("project + distort"),
            "host ns/point",
            "max px error",
            &columns,
            make(false),
            PIXEL_GOOD_ENOUGH,
        ),
        Knob::new(
            "backend-undistort",
            "Scalar type and math backend: undistortion",
            method("undistort (Newton, default options)"),
            "host ns/point",
            "max px error",
            &columns,
            make(true),
            PIXEL_GOOD_ENOUGH,
        ),
    ]
}

/// A geometric error below this (px) is invisible next to corner noise (≥ 0.01 px): "good
/// enough" for the sweet spot.
pub const PIXEL_GOOD_ENOUGH: f64 = 1e-3;

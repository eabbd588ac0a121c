//! Knob: the undistortion iteration cap and tolerance — residual pixel error vs ns/point.
//!
//! The benchmark camera of [`super::backends`], models opencv5 and kb4, scalars f64 and f32.
//! Error per pixel q: ‖project_f64(undistort_S(q)) − q‖. A pixel whose Newton iteration hits
//! the cap gets no answer from the core ([`obscura_core::Error::NotConverged`]); it is counted
//! with the error of the iteration's starting point, the distorted point itself taken as
//! undistorted (what a caller has without an answer), so that the error over the whole image
//! is defined for every cap. With that convention a larger cap can only turn a starting-point
//! error into a converged one: the error never increases with the cap, which the test checks.

use std::hint::black_box;

use obscura_core::camera::model::Camera;
use obscura_core::linalg::{Point2, Point3};
use obscura_core::{Distortion, KannalaBrandt4, OpenCv5, Real, UndistortOptions};
use serde::Serialize;

use super::backends::{
    COEFFS, K, KB, PIXEL_GOOD_ENOUGH, distorted_pixels, pinhole, scene_points, undistort_error,
};
use super::table::{Cell, Knob, Row};
use super::timing::ns_per_item;
use crate::stats::ErrorStats;

/// Iteration caps swept (tolerance 0: "as accurate as the precision allows").
pub const CAPS: [u32; 10] = [1, 2, 3, 4, 5, 6, 8, 12, 16, 32];
/// Tolerances swept (px at f = 800; cap = the core's default 32). 0 is the default.
pub const TOLERANCES_PX: [f64; 8] = [1.0, 0.1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-9, 0.0];

/// One (model, scalar, options) measurement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UndistortPoint {
    /// `opencv5` or `kb4`.
    pub model: String,
    /// Scalar and backend.
    pub scalar: String,
    /// Iteration cap.
    pub max_iterations: u32,
    /// Tolerance (px at f = 800).
    pub tolerance_px: f64,
    /// Error over the image (px), non-converged pixels at their starting-point error.
    pub error: ErrorStats,
    /// Fraction of pixels that converged within the cap.
    pub converged_fraction: f64,
    /// Mean Newton steps of the converged pixels.
    pub mean_iterations: f64,
    /// Host ns per pixel (median of repeated passes).
    pub ns_per_point: f64,
}

fn sweep<S, D, D64, const N: usize>(
    model: &str,
    cam: &Camera<S, D>,
    reference: &Camera<f64, D64>,
    pixels: &[Point2<f64>],
    settings: &[(u32, f64)],
    repeats: usize,
    out: &mut Vec<UndistortPoint>,
) where
    S: Real,
    D: Distortion<S, N>,
    D64: Distortion<f64, N>,
{
    let starts: Vec<f64> = pixels
        .iter()
        .map(|q| {
            // The starting point: the distorted normalised point taken as undistorted.
            let x = reference
                .pinhole
                .normalized_from_pixel(q)
                .ok()
                .and_then(|xd| reference.project(&Point3::new(xd.x, xd.y, 1.0)).ok());
            x.map_or(f64::INFINITY, |b| (b.x - q.x).hypot(b.y - q.y))
        })
        .collect();
    let pix_s: Vec<Point2<S>> = pixels
        .iter()
        .map(|q| Point2::new(S::from_f64(q.x), S::from_f64(q.y)))
        .collect();
    for &(cap, tol_px) in settings {
        let Ok(options) =
            UndistortOptions::<S>::from_pixels(S::from_f64(tol_px), S::from_f64(K[0]))
        else {
            continue;
        };
        let options = options.with_max_iterations(cap);
        let (mut converged, mut iterations) = (0usize, 0u64);
        let errors: Vec<f64> = pixels
            .iter()
            .zip(&pix_s)
            .zip(&starts)
            .map(
                |((q, qs), &start)| match cam.undistort_pixel(qs, &options) {
                    Ok(u) => {
                        converged += 1;
                        iterations += u64::from(u.iterations);
                        undistort_error(cam, reference, q, &options).unwrap_or(f64::INFINITY)
                    }
                    Err(_) => start,
                },
            )
            .collect();
        let ns = ns_per_item(repeats, pix_s.len(), || {
            for q in &pix_s {
                black_box(cam.undistort_pixel(black_box(q), &options).ok());
            }
        });
        out.push(UndistortPoint {
            model: model.into(),
            scalar: S::NAME.into(),
            max_iterations: cap,
            tolerance_px: tol_px,
            error: ErrorStats::of(errors),
            converged_fraction: converged as f64 / pixels.len().max(1) as f64,
            mean_iterations: iterations as f64 / converged.max(1) as f64,
            ns_per_point: ns,
        });
    }
}

fn valid<T>(r: obscura_core::Result<T>) -> T {
    match r {
        Ok(t) => t,
        Err(_) => unreachable!("the benchmark coefficients are valid"),
    }
}

/// The benchmark opencv5 lens in scalar S.
fn opencv5<S: Real>() -> OpenCv5<S> {
    valid(OpenCv5::try_new(core::array::from_fn(|i| {
        S::from_f64(COEFFS[i])
    })))
}

/// The benchmark fisheye in scalar S.
fn kb4<S: Real>() -> KannalaBrandt4<S> {
    valid(KannalaBrandt4::try_new(KB.map(S::from_f64)))
}

/// Runs both sweeps (caps at tolerance 0, tolerances at the default cap) on a `cols × rows`
/// grid.
#[must_use]
pub fn measure_all(cols: usize, rows: usize, repeats: usize) -> Vec<UndistortPoint> {
    let points = scene_points(cols, rows);
    let mut settings: Vec<(u32, f64)> = CAPS.iter().map(|&c| (c, 0.0)).collect();
    settings.extend(
        TOLERANCES_PX
            .iter()
            .filter(|&&t| t > 0.0)
            .map(|&t| (obscura_core::camera::distortion::DEFAULT_MAX_ITERATIONS, t)),
    );
    let mut out = Vec::new();
    let reference = Camera::new(pinhole::<f64>(), opencv5::<f64>());
    let pixels = distorted_pixels(&reference, &points);
    sweep(
        "opencv5", &reference, &reference, &pixels, &settings, repeats, &mut out,
    );
    let cam = Camera::new(pinhole::<f32>(), opencv5::<f32>());
    sweep(
        "opencv5", &cam, &reference, &pixels, &settings, repeats, &mut out,
    );
    let reference = Camera::new(pinhole::<f64>(), kb4::<f64>());
    let pixels = distorted_pixels(&reference, &points);
    sweep(
        "kannala_brandt4",
        &reference,
        &reference,
        &pixels,
        &settings,
        repeats,
        &mut out,
    );
    let cam = Camera::new(pinhole::<f32>(), kb4::<f32>());
    sweep(
        "kannala_brandt4",
        &cam,
        &reference,
        &pixels,
        &settings,
        repeats,
        &mut out,
    );
    out
}

/// Whether the points of one (model, scalar) at tolerance 0 have a non-increasing error
/// (max and RMS) as the cap grows.
#[must_use]
pub fn error_never_increases_with_cap(points: &[UndistortPoint]) -> bool {
    let mut series: Vec<(&str, &str)> = points
        .iter()
        .map(|p| (p.model.as_str(), p.scalar.as_str()))
        .collect();
    series.dedup();
    series.iter().all(|&(m, s)| {
        let mut caps: Vec<&UndistortPoint> = points
            .iter()
            .filter(|p| p.model == m && p.scalar == s && p.tolerance_px == 0.0)
            .collect();
        caps.sort_by_key(|p| p.max_iterations);
        caps.windows(2)
            .all(|w| w[1].error.max <= w[0].error.max && w[1].error.rms <= w[0].error.rms)
    })
}

/// The two knob tables.
#[must_use]
pub fn knobs(points: &[UndistortPoint], cols: usize, rows: usize) -> Vec<Knob> {
    let columns = ["RMS px", "converged", "mean steps"];
    let row = |p: &UndistortPoint, label: String| Row {
        group: format!("{} {}", p.model, p.scalar),
        label,
        cost: p.ns_per_point,
        error: p.error.max,
        extra: vec![
            Cell::Num(p.error.rms),
            Cell::Text(format!("{:.1} %", 100.0 * p.converged_fraction)),
            Cell::Num(p.mean_iterations),
        ],
    };
    let caps: Vec<Row> = points
        .iter()
        .filter(|p| p.tolerance_px == 0.0)
        .map(|p| row(p, format!("cap {}", p.max_iterations)))
        .collect();
    let tols: Vec<Row> = points
        .iter()
        .filter(|p| p.max_iterations == obscura_core::camera::distortion::DEFAULT_MAX_ITERATIONS)
        .map(|p| {
            let t = if p.tolerance_px == 0.0 {
                "0 (default)".to_string()
            } else {
                format!("{:e} px", p.tolerance_px)
            };
            row(p, format!("tolerance {t}"))
        })
        .collect();
    let method = |what: &str| {
        format!(
            "{what}; the core benchmark's camera, distorted pixels of a {cols}×{rows} grid inside \
             the 1280×960 image; error = round trip through the exact f64 model; a pixel that \
             hits the cap counts with its starting-point error (module docs of \
             `host/src/report/undistort.rs`)."
        )
    };
    vec![
        Knob::new(
            "undistort-cap",
            "Undistortion iteration cap (tolerance 0)",
            method("Newton iteration cap 1…32 at tolerance 0"),
            "ns/point",
            "max px error",
            &columns,
            caps,
            PIXEL_GOOD_ENOUGH,
        ),
        Knob::new(
            "undistort-tolerance",
            "Undistortion tolerance (cap 32)",
            method("forward-residual tolerance 1 px … 1e-9 px and 0, cap 32"),
            "ns/point",
            "max px error",
            &columns,
            tols,
            PIXEL_GOOD_ENOUGH,
        ),
    ]
}

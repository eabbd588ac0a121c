//! The OpenCV comparisons of `obscura xcheck --opencv` (feature `opencv`):
//!
//! 1. **Calibration, like-for-like**: `calibrateCamera` (or `fisheye::calibrate`) against
//!    Obscura's plain least squares, both on the corners rounded to `f32`.
//! 2. **Projection**: OpenCV's solution (camera and poses) projected through
//!    `cv::projectPoints` and through the core, every board point of every view.
//! 3. **Undistortion**: every corner pixel undistorted by `cv::undistortPoints` (iterated to
//!    [`UNDISTORT_EPS_PX`], at most [`UNDISTORT_MAX_ITERATIONS`] times) and by the core
//!    (Newton to the precision floor), the difference in pixels (normalised difference × fx).
//! 4. **Corner detection**: `findChessboardCorners` + `cornerSubPix` on the same images
//!    against Obscura's corners (after [`super::compare::align_corners`]), and for a scene
//!    both against the true corners.

use super::compare::{align_corners, project_core};
use super::error::XcheckError;
use super::opencv::{self as cv, CALIBRATION_EPS, CALIBRATION_MAX_ITERATIONS};
use super::report::{Check, XcheckReport};
use super::run::{ImageSource, XcheckInput, compare_camera, round_to_f32};
use crate::calibrate::{CalibrationOptions, Observations, calibrate};
use crate::formats::camera_json::CameraFile;
use crate::formats::corners_json::ImageEntry;
use obscura_core::camera::distortion::UndistortOptions;
use obscura_core::linalg::Point2;

/// OpenCV's undistortion iteration cap in the check.
pub const UNDISTORT_MAX_ITERATIONS: i32 = 1000;
/// OpenCV's undistortion stopping threshold in the check (px, on its reprojection).
pub const UNDISTORT_EPS_PX: f64 = 1e-12;

/// Largest ‖a − b‖ and √(mean ‖a − b‖²).
fn max_rms(pairs: impl Iterator<Item = ([f64; 2], [f64; 2])>) -> (f64, f64, usize) {
    let (mut max, mut sum, mut n) = (0.0_f64, 0.0, 0usize);
    for (a, b) in pairs {
        let d2 = (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
        max = max.max(d2.sqrt());
        sum += d2;
        n += 1;
    }
    (
        max,
        if n > 0 {
            (sum / n as f64).sqrt()
        } else {
            f64::NAN
        },
        n,
    )
}

/// The projection check: OpenCV's camera and poses through `cv::projectPoints` and the core.
///
/// # Errors
/// As [`cv::project_points`] and [`project_core`].
pub fn projection_check(
    obs: &Observations,
    camera: &CameraFile,
    rvecs: &[[f64; 3]],
    tvecs: &[[f64; 3]],
) -> Result<(f64, usize), XcheckError> {
    let mut pairs = Vec::new();
    for ((v, r), t) in obs.views.iter().zip(rvecs).zip(tvecs) {
        let pts: Vec<[f64; 3]> = v
            .corners
            .iter()
            .map(|c| [c.board_point.x, c.board_point.y, c.board_point.z])
            .collect();
        let theirs = cv::project_points(camera, *r, *t, &pts)?;
        for (p, q) in pts.iter().zip(theirs) {
            pairs.push((project_core(camera, *r, *t, *p)?, q));
        }
    }
    let (max, _, n) = max_rms(pairs.into_iter());
    Ok((max, n))
}

/// The undistortion check: (largest difference in px, largest forward residual of OpenCV's
/// points through the core's distortion in px, points).
///
/// # Errors
/// As [`cv::undistort_points`]; [`XcheckError::Camera`] for a camera or pixel the core
/// rejects.
pub fn undistortion_check(
    obs: &Observations,
    camera: &CameraFile,
) -> Result<(f64, f64, usize), XcheckError> {
    let pixels: Vec<[f64; 2]> = obs
        .views
        .iter()
        .flat_map(|v| v.corners.iter().map(|c| c.pixel))
        .collect();
    let theirs = cv::undistort_points(camera, &pixels, UNDISTORT_MAX_ITERATIONS, UNDISTORT_EPS_PX)?;
    let bad = |e: obscura_core::Error| XcheckError::Camera {
        which: "undistortion".into(),
        reason: e.to_string(),
    };
    let k = camera.pinhole().map_err(bad)?;
    let d = camera.distortion().map_err(bad)?;
    let (fx, fy) = (camera.pinhole[0], camera.pinhole[1]);
    let options = UndistortOptions::default();
    let (mut worst, mut worst_residual) = (0.0_f64, 0.0_f64);
    for (u, t) in pixels.iter().zip(&theirs) {
        let xd = k
            .normalized_from_pixel(&Point2::new(u[0], u[1]))
            .map_err(bad)?;
        let ours = d.undistort(&xd, &options).map_err(bad)?.point;
        worst = worst.max(((ours.x - t[0]) * fx).hypot((ours.y - t[1]) * fy));
        let back = d
            .distort(&Point2::new(t[0], t[1]))
            .and_then(|p| k.pixel_from_normalized(&p))
            .map_err(bad)?;
        worst_residual = worst_residual.max((back.x - u[0]).hypot(back.y - u[1]));
    }
    Ok((worst, worst_residual, pixels.len()))
}

/// OpenCV's detector on every image Obscura found the board in.
fn detection_checks(input: &XcheckInput, report: &mut XcheckReport) -> Result<(), XcheckError> {
    let board = input.corners.board;
    let found: Vec<(usize, &ImageEntry, Vec<[f64; 2]>)> = input
        .corners
        .images
        .iter()
        .enumerate()
        .filter_map(|(k, e)| {
            e.outcome
                .as_ref()
                .ok()
                // findChessboardCorners reports whole boards only: a partial board has
                // nothing to compare with (its views still enter the calibration check,
                // with the object points of their indices).
                .filter(|b| b.is_full())
                .map(|b| (k, e, b.corners.iter().map(|c| c.position).collect()))
        })
        .collect();
    let partial = input
        .corners
        .images
        .iter()
        .filter(|e| e.outcome.as_ref().is_ok_and(|b| !b.is_full()))
        .count();
    if partial > 0 {
        report.notes.push(format!(
            "OpenCV's detector: {partial} partial board(s) not compared (findChessboardCorners \
             finds whole boards only); their views enter the calibration checks with the \
             object points of their board indices"
        ));
    }
    let mut pairs = Vec::new();
    let mut truth_ours = Vec::new();
    let mut truth_theirs = Vec::new();
    let (mut tried, mut cv_found, mut reordered) = (0usize, 0usize, 0usize);
    for (k, entry, ours) in &found {
        let mat = match &input.images {
            ImageSource::None => break,
            ImageSource::Files(files) => {
                let Some((_, path)) = files.iter().find(|(name, _)| *name == entry.image) else {
                    continue;
                };
                cv::read_grey(path)?
            }
            ImageSource::Memory(images) => {
                let Some(img) = images.iter().find(|i| i.name == entry.image) else {
                    continue;
                };
                cv::grey_mat(img)?
            }
        };
        tried += 1;
        let Some(theirs) = cv::find_corners(&mat, board)? else {
            continue;
        };
        let Some((aligned, how)) = align_corners(ours, &theirs, board) else {
            continue;
        };
        cv_found += 1;
        if how != "as is" {
            reordered += 1;
        }
        pairs.extend(ours.iter().copied().zip(aligned.iter().copied()));
        if let Some(truth) = input.true_corners.as_ref().and_then(|t| t.get(*k)) {
            for ((o, c), t) in ours.iter().zip(&aligned).zip(truth) {
                if let Some(t) = t {
                    truth_ours.push((*o, *t));
                    truth_theirs.push((*c, *t));
                }
            }
        }
    }
    if tried == 0 {
        report.notes.push(
            "OpenCV's detector: not compared — the images of the corners file were not found"
                .into(),
        );
        return Ok(());
    }
    let (max, rms, n) = max_rms(pairs.into_iter());
    let detail = format!(
        "{n} corners of the {cv_found} of {tried} images where both found the board \
         (OpenCV's order differed in {reordered}, matched by the grid's symmetries); \
         findChessboardCorners(ADAPTIVE_THRESH|NORMALIZE_IMAGE) + cornerSubPix"
    );
    report.checks.push(Check {
        name: "OpenCV corners vs Obscura corners, RMS".into(),
        value: rms,
        unit: "px",
        detail: detail.clone(),
    });
    report.checks.push(Check {
        name: "OpenCV corners vs Obscura corners, max".into(),
        value: max,
        unit: "px",
        detail,
    });
    if !truth_ours.is_empty() {
        for (name, set) in [("Obscura", truth_ours), ("OpenCV", truth_theirs)] {
            let (max, rms, n) = max_rms(set.into_iter());
            report.checks.push(Check {
                name: format!("{name} corners vs the truth, RMS"),
                value: rms,
                unit: "px",
                detail: format!("{n} corners, max {max:.4} px"),
            });
        }
    }
    Ok(())
}

/// Runs the OpenCV comparisons (module docs) into `report`.
///
/// # Errors
/// [`XcheckError`] from Obscura's solve or OpenCV.
pub fn run(
    input: &XcheckInput,
    obs: &Observations,
    plain: &CalibrationOptions,
    report: &mut XcheckReport,
    say: &mut dyn FnMut(&str),
) -> Result<(), XcheckError> {
    cv::single_threaded()?;
    let obs32 = round_to_f32(obs);
    say("xcheck: Obscura, plain least squares (f32 corners)");
    let ours = calibrate(&obs32, plain)?;
    say("xcheck: OpenCV calibration");
    let theirs = cv::calibrate(&obs32, plain)?;
    let call = if theirs.camera.model == obscura_core::camera::distortion::LensModel::KannalaBrandt4
    {
        "cv::fisheye::calibrate"
    } else {
        "cv::calibrateCameraExtended"
    };
    report.comparisons.push(compare_camera(
        &format!("OpenCV {} ({call}), like-for-like", cv::version()),
        "plain least squares on the same corners rounded to f32",
        &ours,
        "opencv",
        &theirs.camera,
        Some(theirs.rms_px),
        vec![format!(
            "flags: {}; criteria (COUNT+EPS, {CALIBRATION_MAX_ITERATIONS}, {CALIBRATION_EPS:e})",
            if theirs.flags.is_empty() {
                "none".to_owned()
            } else {
                theirs.flags.join(" | ")
            }
        )],
    )?);
    say("xcheck: OpenCV projection and undistortion");
    let (proj, n) = projection_check(&obs32, &theirs.camera, &theirs.rvecs, &theirs.tvecs)?;
    report.checks.push(Check {
        name: format!(
            "{} vs the core's projection, max",
            if theirs.camera.model == obscura_core::camera::distortion::LensModel::KannalaBrandt4 {
                "cv::fisheye::projectPoints"
            } else {
                "cv::projectPoints"
            }
        ),
        value: proj,
        unit: "px",
        detail: format!("{n} board points, OpenCV's camera and poses, f64"),
    });
    let (und, residual, n) = undistortion_check(obs, &theirs.camera)?;
    report.checks.push(Check {
        name: "cv::undistortPoints vs the core's undistortion, max".into(),
        value: und,
        unit: "px",
        detail: format!(
            "{n} corner pixels, OpenCV's camera; OpenCV iterated to {UNDISTORT_EPS_PX:e} px \
             (≤ {UNDISTORT_MAX_ITERATIONS} iterations), its points re-distorted by the core \
             land within {residual:.2e} px of the input"
        ),
    });
    say("xcheck: OpenCV's corner detector");
    detection_checks(input, report)
}

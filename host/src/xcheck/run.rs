//! The cross-check pipeline: Obscura's two solves, then each reference asked for, into an
//! [`XcheckReport`].
//!
//! | comparison | Obscura solve | reference |
//! |------------|---------------|-----------|
//! | OpenCV, like-for-like | plain least squares, corners rounded to f32 | `calibrateCamera` / `fisheye::calibrate` |
//! | mrcal, like-for-like | plain least squares, f64 corners | `mrcal-calibrate-cameras` with regularisation, board warp and outlier rejection off |
//! | mrcal, best practice | Obscura's default (outlier rejection, checks) | mrcal's defaults |
//! | truth (`--scene`) | Obscura's default | the scene's camera |
//!
//! "Plain least squares" is [`CalibrationOptions::plain_least_squares`] with the same fixes:
//! every corner with weight 1, nothing fixed automatically — the problem `calibrateCamera`
//! and mrcal's like-for-like run solve.

use std::path::{Path, PathBuf};

use super::compare::{parameter_rows, projection_difference};
use super::error::XcheckError;
use super::mrcal::{MrcalMode, run_mrcal};
use super::report::{Comparison, XcheckReport};
use super::scene::GreyImage;
use crate::calibrate::{Calibration, CalibrationOptions, Observations, calibrate};
use crate::formats::camera_json::CameraFile;
use crate::formats::corners_json::CornersFile;

/// Where the images of the corners are, for OpenCV's detector.
#[derive(Clone, Debug, PartialEq)]
pub enum ImageSource {
    /// No images (a corners file whose images cannot be found).
    None,
    /// Files: the path of each image entry of the corners, by its `image` string.
    Files(Vec<(String, PathBuf)>),
    /// Rendered in memory (`--scene`).
    Memory(Vec<GreyImage>),
}

/// What to cross-check.
#[derive(Clone, Debug, PartialEq)]
pub struct XcheckInput {
    /// How the input was given (for the report).
    pub label: String,
    /// Obscura's corners.
    pub corners: CornersFile,
    /// The images, for OpenCV's detector.
    pub images: ImageSource,
    /// The true camera (`--scene`).
    pub truth: Option<CameraFile>,
    /// The true corners (`--scene`), per image entry.
    pub true_corners: Option<Vec<Vec<Option<[f64; 2]>>>>,
}

/// How to cross-check.
#[derive(Clone, Debug, PartialEq)]
pub struct XcheckOptions {
    /// Square size (board units).
    pub square: f64,
    /// Obscura's best-practice options (model, fixes, outliers); the like-for-like solves use
    /// the same model and fixes as plain least squares.
    pub calibration: CalibrationOptions,
    /// Compare with OpenCV (feature `opencv`).
    pub opencv: bool,
    /// Compare with mrcal.
    pub mrcal: bool,
    /// Directory for mrcal's files.
    pub work_dir: PathBuf,
}

/// The observations with every corner and every board point rounded to `f32`, as
/// `calibrateCamera` stores them (`CV_32FC2` image points, `CV_32FC3` object points): with a
/// square that `f32` does not represent exactly (0.035 m), the board points alone move the
/// optimum by ≈ 2e-5 px at 1280×960.
#[must_use]
pub fn round_to_f32(obs: &Observations) -> Observations {
    let round = |x: f64| f64::from(x as f32);
    let mut out = obs.clone();
    for v in &mut out.views {
        for c in &mut v.corners {
            c.pixel = c.pixel.map(round);
            let p = c.board_point;
            c.board_point = obscura_core::linalg::Point3::new(round(p.x), round(p.y), round(p.z));
        }
    }
    out
}

/// A comparison of an Obscura calibration with a reference camera.
///
/// # Errors
/// As [`parameter_rows`] and [`projection_difference`].
pub fn compare_camera(
    title: &str,
    obscura: &str,
    cal: &Calibration,
    reference_name: &str,
    reference: &CameraFile,
    reference_rms_px: Option<f64>,
    notes: Vec<String>,
) -> Result<Comparison, XcheckError> {
    let ours = CameraFile::from_calibration(cal);
    Ok(Comparison {
        title: title.to_owned(),
        obscura: obscura.to_owned(),
        reference: reference_name.to_owned(),
        rows: parameter_rows(&ours, reference)?,
        obscura_rms_px: cal.rms_px,
        reference_rms_px,
        projection: projection_difference(&ours, reference, reference_name)?,
        notes,
    })
}

/// The plain-least-squares options of `best` (same model and fixes).
#[must_use]
pub fn plain_options(best: &CalibrationOptions) -> CalibrationOptions {
    let mut o = CalibrationOptions::plain_least_squares(best.model);
    o.fixes = best.fixes.clone();
    o.lm = best.lm;
    o
}

/// The message for `--opencv` in a build without the feature.
pub const OPENCV_NOT_BUILT: &str = "--opencv: this obscura was built without OpenCV; rebuild \
    with `cargo build --release -p obscura --features opencv` (needs Debian's libopencv-dev, \
    clang, libclang-dev and pkg-config: apt-get install libopencv-dev clang libclang-dev \
    pkg-config)";

/// Runs the cross-check (module docs); `say` receives progress lines.
///
/// # Errors
/// [`XcheckError`]: Obscura's calibration failing, a reference failing or missing
/// (`--opencv` without the feature, mrcal not installed), files that cannot be written.
pub fn cross_check(
    input: &XcheckInput,
    options: &XcheckOptions,
    say: &mut dyn FnMut(&str),
) -> Result<XcheckReport, XcheckError> {
    if options.opencv && !cfg!(feature = "opencv") {
        return Err(XcheckError::Unsupported(OPENCV_NOT_BUILT.into()));
    }
    let (obs, skipped) = Observations::from_corners_file(&input.corners, options.square)?;
    for s in &skipped {
        say(&format!("xcheck: skipping {}: {}", s.image, s.reason));
    }
    let model = options.calibration.model;
    let plain = plain_options(&options.calibration);
    say("xcheck: Obscura, best practice");
    let best = calibrate(&obs, &options.calibration)?;
    let mut report = XcheckReport {
        input: input.label.clone(),
        model: model.name().to_owned(),
        image_size: obs.image_size,
        views: best.views.len(),
        corners: best.n_corners,
        ..XcheckReport::default()
    };
    if let Some(truth) = &input.truth {
        report.comparisons.push(compare_camera(
            "ground truth (the scene's camera)",
            "best practice (outlier rejection, checks)",
            &best,
            "truth",
            truth,
            None,
            vec![],
        )?);
    }
    if options.opencv {
        #[cfg(feature = "opencv")]
        super::opencv_checks::run(input, &obs, &plain, &mut report, say)?;
    }
    if options.mrcal {
        if super::mrcal::mrcal_lensmodel(model).is_err() {
            report.notes.push(format!(
                "mrcal: not compared — mrcal has no {} model",
                model.name()
            ));
        } else {
            say("xcheck: Obscura, plain least squares (f64 corners)");
            let plain_cal = calibrate(&obs, &plain)?;
            let focal = plain_cal.solver.zhang.pinhole[0];
            for (mode, cal, label) in [
                (
                    MrcalMode::LikeForLike,
                    &plain_cal,
                    "plain least squares on the same f64 corners",
                ),
                (
                    MrcalMode::BestPractice,
                    &best,
                    "best practice (outlier rejection, checks)",
                ),
            ] {
                say(&format!("xcheck: mrcal-calibrate-cameras, {}", mode.name()));
                let run = run_mrcal(
                    &obs,
                    model,
                    focal,
                    mode,
                    &options.work_dir.join(mode.name()),
                )?;
                let mut notes = vec![format!(
                    "{}: {:.2} s wall",
                    run.command.join(" "),
                    run.seconds
                )];
                if let Some(n) = run.outliers {
                    notes.push(format!(
                        "mrcal rejected {n} outlier corner(s); Obscura {}",
                        cal.outliers.len()
                    ));
                }
                if let Some([a, b]) = run.calobject_warp {
                    notes.push(format!(
                        "mrcal's board warp estimate (x, y) = ({a:.3e}, {b:.3e}) board units; \
                         Obscura assumes a flat board"
                    ));
                }
                report.comparisons.push(compare_camera(
                    &format!("mrcal {}", mode.name()),
                    label,
                    cal,
                    &format!("mrcal {}", mode.name()),
                    &run.camera,
                    Some(run.rms_px),
                    notes,
                )?);
            }
        }
    }
    Ok(report)
}

/// The file of an image entry: as given, else relative to `base` (the corners file's
/// directory), else `None`.
#[must_use]
pub fn find_image(image: &str, base: Option<&Path>) -> Option<PathBuf> {
    let p = PathBuf::from(image);
    if p.is_file() {
        return Some(p);
    }
    let q = base?.join(&p);
    q.is_file().then_some(q)
}

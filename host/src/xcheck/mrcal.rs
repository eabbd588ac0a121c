//! mrcal's side: `mrcal-calibrate-cameras` (Debian packages `mrcal` and `python3-mrcal`, run
//! by Debian's `/usr/bin/python3`) on the same corners, read back from its `.cameramodel`.
//!
//! Each run gets its own directory with the corners as `corners.vnl` ([`crate::formats::corners_vnl::observations_to_vnl`]) and the
//! model mrcal writes, `camera-0.cameramodel`:
//!
//! ```text
//! mrcal-calibrate-cameras --corners-cache corners.vnl --corners-cache-has-weights
//!     --lensmodel LENSMODEL_OPENCV5 --focal F --imagersize W H
//!     --object-spacing S --object-width-n W --object-height-n H --outdir .
//!     [--skip-regularization --skip-outlier-rejection --skip-calobject-warp-solve]
//!     'frame-*.png'
//! ```
//!
//! [`MrcalMode::LikeForLike`] passes the three `--skip-…` options (see [`super`] for what
//! cannot be turned off); [`MrcalMode::BestPractice`] runs mrcal as its documentation
//! recommends: regularisation, a board-warp (paraboloid) estimate and outlier rejection on.
//! `--focal` is only the seed of mrcal's own initialisation (Obscura passes the focal length of
//! its closed-form estimate).
//!
//! mrcal prints its RMS per coordinate (`## RMS error: r` on standard error, √(Σe²/2N));
//! [`MrcalRun::rms_px`] converts it to OpenCV's and Obscura's convention √(Σ‖e‖²/N) = √2·r.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use obscura_core::camera::distortion::LensModel;

use super::error::XcheckError;
use crate::calibrate::Observations;
use crate::formats::camera_json::CameraFile;
use crate::formats::cameramodel::read_cameramodel;
use crate::formats::corners_vnl::{FRAME_GLOB, observations_to_vnl};

/// The tool run.
pub const MRCAL_CALIBRATE: &str = "mrcal-calibrate-cameras";
/// How to install it (Debian).
pub const MRCAL_INSTALL: &str = "install Debian's mrcal and python3-mrcal (apt-get install \
                                 mrcal python3-mrcal), which run with /usr/bin/python3";

/// How mrcal is run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MrcalMode {
    /// Regularisation, board warp and outlier rejection off: the same least-squares problem
    /// as Obscura's plain solve.
    LikeForLike,
    /// mrcal's defaults: regularisation, board warp and outlier rejection on.
    BestPractice,
}

impl MrcalMode {
    /// `like-for-like` or `best-practice`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::LikeForLike => "like-for-like",
            Self::BestPractice => "best-practice",
        }
    }

    /// The options that make the difference.
    #[must_use]
    pub fn options(self) -> &'static [&'static str] {
        match self {
            Self::LikeForLike => &[
                "--skip-regularization",
                "--skip-outlier-rejection",
                "--skip-calobject-warp-solve",
            ],
            Self::BestPractice => &[],
        }
    }
}

/// One mrcal solve.
#[derive(Clone, Debug, PartialEq)]
pub struct MrcalRun {
    /// How it was run.
    pub mode: MrcalMode,
    /// The camera it wrote.
    pub camera: CameraFile,
    /// Its RMS in OpenCV's convention (√2 × mrcal's per-coordinate RMS), px.
    pub rms_px: f64,
    /// Outliers it rejected (best practice), from its report.
    pub outliers: Option<usize>,
    /// Its board-warp estimate (best practice), from its report.
    pub calobject_warp: Option<[f64; 2]>,
    /// The command line.
    pub command: Vec<String>,
    /// Wall time of the whole tool, s.
    pub seconds: f64,
    /// The model file.
    pub model_file: PathBuf,
}

/// The mrcal name of a model the tool fits.
///
/// # Errors
/// [`XcheckError::Unsupported`] for kb4 (mrcal has no Kannala-Brandt model).
pub fn mrcal_lensmodel(model: LensModel) -> Result<&'static str, XcheckError> {
    match model {
        LensModel::OpenCv4 | LensModel::OpenCv5 | LensModel::OpenCv8 | LensModel::OpenCv12 => model
            .mrcal_name()
            .ok_or_else(|| XcheckError::Unsupported(format!("mrcal has no name for {model}"))),
        other => Err(XcheckError::Unsupported(format!(
            "--mrcal: mrcal has no {other} model (it fits opencv4, opencv5, opencv8, opencv12)"
        ))),
    }
}

/// The number after `prefix` on the last line of `text` that has it.
fn last_number_after(text: &str, prefix: &str) -> Option<f64> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix(prefix))
        .filter_map(|rest| rest.split_whitespace().next()?.parse::<f64>().ok())
        .next_back()
}

/// `calobject_warp = [a b]` of mrcal's report.
fn warp(text: &str) -> Option<[f64; 2]> {
    let line = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("calobject_warp ="))?;
    let v: Vec<f64> = line
        .replace(['[', ']', ','], " ")
        .split_whitespace()
        .filter_map(|s| s.parse().ok())
        .collect();
    match v.as_slice() {
        [a, b] => Some([*a, *b]),
        _ => None,
    }
}

/// Runs `mrcal-calibrate-cameras` on the views of `obs` with `model`, in `dir` (created;
/// module docs). `focal_px` seeds mrcal's initialisation.
///
/// # Errors
/// [`XcheckError::Tool`] when mrcal is not installed (saying how to install it) or fails
/// (with its message); [`XcheckError::Io`] for the directory or the corners;
/// [`XcheckError::Parse`] for a model file that cannot be read; [`XcheckError::Unsupported`]
/// for kb4.
pub fn run_mrcal(
    obs: &Observations,
    model: LensModel,
    focal_px: f64,
    mode: MrcalMode,
    dir: &Path,
) -> Result<MrcalRun, XcheckError> {
    let lensmodel = mrcal_lensmodel(model)?;
    std::fs::create_dir_all(dir).map_err(XcheckError::io(dir))?;
    let vnl = dir.join("corners.vnl");
    std::fs::write(&vnl, observations_to_vnl(obs)).map_err(XcheckError::io(&vnl))?;
    let model_file = dir.join("camera-0.cameramodel");
    if model_file.exists() {
        std::fs::remove_file(&model_file).map_err(XcheckError::io(&model_file))?;
    }
    let [w, h] = obs.image_size;
    let mut args: Vec<String> = vec![
        "--corners-cache".into(),
        "corners.vnl".into(),
        "--corners-cache-has-weights".into(),
        "--lensmodel".into(),
        lensmodel.into(),
        "--focal".into(),
        format!("{focal_px}"),
        "--imagersize".into(),
        w.to_string(),
        h.to_string(),
        "--object-spacing".into(),
        format!("{}", obs.square),
        "--object-width-n".into(),
        obs.board.cols().to_string(),
        "--object-height-n".into(),
        obs.board.rows().to_string(),
        "--outdir".into(),
        ".".into(),
    ];
    args.extend(mode.options().iter().map(|s| (*s).to_owned()));
    args.push(FRAME_GLOB.into());
    let started = Instant::now();
    let out = Command::new(MRCAL_CALIBRATE)
        .args(&args)
        .current_dir(dir)
        .output()
        .map_err(|e| XcheckError::Tool {
            tool: MRCAL_CALIBRATE.into(),
            message: if e.kind() == std::io::ErrorKind::NotFound {
                format!("not found on PATH: {MRCAL_INSTALL}")
            } else {
                format!("cannot run it: {e}")
            },
        })?;
    let seconds = started.elapsed().as_secs_f64();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        let tail: Vec<&str> = stderr.lines().rev().take(6).collect();
        return Err(XcheckError::Tool {
            tool: MRCAL_CALIBRATE.into(),
            message: format!(
                "failed ({}) in {}: {}",
                out.status,
                dir.display(),
                tail.into_iter().rev().collect::<Vec<_>>().join(" | ")
            ),
        });
    }
    let camera = read_cameramodel(&model_file)?;
    let rms = last_number_after(&stderr, "## RMS error:").ok_or_else(|| XcheckError::Tool {
        tool: MRCAL_CALIBRATE.into(),
        message: "its output has no \"## RMS error:\" line".into(),
    })?;
    let outliers = last_number_after(&stdout, "Noutliers:").map(|v| v as usize);
    let mut command = vec![MRCAL_CALIBRATE.to_owned()];
    command.extend(args);
    Ok(MrcalRun {
        mode,
        camera,
        rms_px: std::f64::consts::SQRT_2 * rms,
        outliers,
        calobject_warp: warp(&stdout),
        command,
        seconds,
        model_file,
    })
}

/// Whether `mrcal-calibrate-cameras` can be started (for messages; the runs themselves fail
/// with [`XcheckError::Tool`]).
#[must_use]
pub fn mrcal_available() -> bool {
    Command::new(MRCAL_CALIBRATE)
        .arg("--help")
        .output()
        .is_ok_and(|o| o.status.success())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn report_lines() {
        let err = "## RMS error: 0.5\n\n## final\n## RMS error: 0.11215720805258585\n";
        assert_eq!(
            last_number_after(err, "## RMS error:"),
            Some(0.11215720805258585)
        );
        let out = "RMS reprojection error: 0.1 pixels\nNoutliers: 3 out of 702 total points: \
                   0.4% of the data\ncalobject_warp = [-0.00103  0.00052]\n";
        assert_eq!(last_number_after(out, "Noutliers:"), Some(3.0));
        assert_eq!(warp(out), Some([-0.00103, 0.00052]));
        assert!(mrcal_lensmodel(LensModel::KannalaBrandt4).is_err());
    }
}

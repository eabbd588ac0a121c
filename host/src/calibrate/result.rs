//! [`Calibration`]: everything a calibration produces — the camera, its uncertainty, the
//! poses, the residuals, the outliers, the warnings and what the solver did.

use obscura_core::camera::distortion::LensModel;

use super::covariance::Covariance;
use super::coverage::Coverage;
use super::degeneracy::NormalSpread;
use super::init::InitSummary;
use super::lm::LmReport;
use super::misfit::Misfit;
use super::observations::SkippedImage;
use super::params::{CX, CY, FX, FY, N_PINHOLE, SKEW};
use super::zhang::ZhangIntrinsics;

/// One view's result.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewResult {
    /// The image.
    pub image: String,
    /// OpenCV's rvec of camera_from_board.
    pub rvec: [f64; 3],
    /// OpenCV's tvec (board units).
    pub tvec: [f64; 3],
    /// Standard deviations of (rvec, tvec).
    pub stddev: [f64; 6],
    /// √(mean ‖e‖²) over the view's used corners (px).
    pub rms_px: f64,
    /// Corners used.
    pub n_corners: usize,
    /// Corners dropped as outliers.
    pub n_outliers: usize,
}

/// A corner dropped as an outlier.
#[derive(Clone, Debug, PartialEq)]
pub struct Outlier {
    /// View index (in [`Calibration::views`]).
    pub view: usize,
    /// The view's image.
    pub image: String,
    /// Board corner index (row·W + col).
    pub corner: usize,
    /// Board row.
    pub row: usize,
    /// Board column.
    pub col: usize,
    /// Its residual at the solution (px).
    pub residual_px: f64,
}

/// What the solver did.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverSummary {
    /// Zhang's closed form; when it failed (or for kb4, where it is not used, when it failed),
    /// the starting pinhole of the generic start with `inverse_condition` 0.
    pub zhang: ZhangIntrinsics,
    /// How the start was found ([`super::init`]).
    pub init: InitSummary,
    /// The last Levenberg–Marquardt run.
    pub lm: LmReport,
    /// Levenberg–Marquardt runs (1 + outlier rounds + re-solves after fixing parameters).
    pub runs: usize,
    /// Total LM iterations over all runs.
    pub total_iterations: usize,
    /// The spread of the board orientations.
    pub normal_spread: NormalSpread,
    /// The outlier threshold of the last round (px), if outliers were searched.
    pub outlier_threshold_px: Option<f64>,
}

/// A calibrated camera with its uncertainty and diagnostics.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    /// The lens model.
    pub model: LensModel,
    /// `[width, height]`.
    pub image_size: [usize; 2],
    /// Names of the raw parameters: fx fy cx cy skew, then the coefficients.
    pub names: Vec<&'static str>,
    /// The raw intrinsic vector `[fx, fy, cx, cy, skew, d₁ … d_N]`.
    pub intrinsics: Vec<f64>,
    /// Standard deviations of the raw parameters (0 for fixed ones; fy = a·fx has a·σ_fx).
    pub stddev: Vec<f64>,
    /// Names of the estimated parameters.
    pub free: Vec<&'static str>,
    /// √(Σ‖e‖²/N) over the N used corners (OpenCV's RMS convention, px).
    pub rms_px: f64,
    /// √σ², σ² = Σ‖e‖²/(2N − p): the per-coordinate noise estimate (px).
    pub sigma_px: f64,
    /// Corners used (N).
    pub n_corners: usize,
    /// Free parameters, intrinsics and poses (p).
    pub n_parameters: usize,
    /// Per view.
    pub views: Vec<ViewResult>,
    /// Dropped corners.
    pub outliers: Vec<Outlier>,
    /// Images or views not used, with the reason.
    pub skipped: Vec<SkippedImage>,
    /// Warnings (poor coverage, unobservable parameters fixed, coupling, …).
    pub warnings: Vec<String>,
    /// Covariance of the free parameters.
    pub covariance: Covariance,
    /// max over views of |corr(fx, t_z)| (LM-1).
    pub max_corr_fx_tz: f64,
    /// Coverage of the image by the used corners.
    pub coverage: Coverage,
    /// Where and by how much the model underfits ([`super::misfit`]).
    pub misfit: Misfit,
    /// What the solver did.
    pub solver: SolverSummary,
}

impl Calibration {
    /// fx.
    #[must_use]
    pub fn fx(&self) -> f64 {
        self.intrinsics.get(FX).copied().unwrap_or(f64::NAN)
    }
    /// fy.
    #[must_use]
    pub fn fy(&self) -> f64 {
        self.intrinsics.get(FY).copied().unwrap_or(f64::NAN)
    }
    /// cx.
    #[must_use]
    pub fn cx(&self) -> f64 {
        self.intrinsics.get(CX).copied().unwrap_or(f64::NAN)
    }
    /// cy.
    #[must_use]
    pub fn cy(&self) -> f64 {
        self.intrinsics.get(CY).copied().unwrap_or(f64::NAN)
    }
    /// The skew.
    #[must_use]
    pub fn skew(&self) -> f64 {
        self.intrinsics.get(SKEW).copied().unwrap_or(f64::NAN)
    }
    /// The distortion coefficients (model order, OpenCV's).
    #[must_use]
    pub fn distortion(&self) -> &[f64] {
        self.intrinsics.get(N_PINHOLE..).unwrap_or(&[])
    }
    /// Standard deviations of the distortion coefficients.
    #[must_use]
    pub fn distortion_stddev(&self) -> &[f64] {
        self.stddev.get(N_PINHOLE..).unwrap_or(&[])
    }
    /// The standard deviation of a raw parameter by name.
    #[must_use]
    pub fn stddev_of(&self, name: &str) -> Option<f64> {
        let i = self.names.iter().position(|n| *n == name)?;
        self.stddev.get(i).copied()
    }
    /// The value of a raw parameter by name.
    #[must_use]
    pub fn value_of(&self, name: &str) -> Option<f64> {
        let i = self.names.iter().position(|n| *n == name)?;
        self.intrinsics.get(i).copied()
    }
}

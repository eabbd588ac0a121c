//! `obscura twin`: the user's own calibration, re-rendered with known truth — how accurate is
//! *this* calibration, including what its σ cannot see?
//!
//! ```text
//! camera.json + corners.json + photos
//!   │ inputs     the camera, every view's pose, the board, each view's corners and photo
//!   │ effects    levels, vignetting, noise, colour, bit depth from the photos; then the blur:
//!   │            a sharp twin rendered to measure each edge without blur, the thin lens
//!   │            fitted, the blurred twin rendered once to correct its scale
//!   │ scene      the twin's scene file (written to --out, read back: what is rendered)
//!   │ runs       N renderings with different noise seeds → detect → calibrate (in parallel)
//!   ▼ summary    bias and spread of every free parameter against the twin's truth beside σ;
//!                the projection error over the image beside the linearised uncertainty;
//!                the verdict
//! ```
//!
//! One job per module: [`inputs`], [`effects`], [`scene`], [`runs`], [`summary`], and
//! [`output`] (the `--json` document and the text).
//!
//! # What a twin is, and what it cannot see
//! The twin's world is the calibration's answer — its camera, its poses — photographed the way
//! the photos were (their blur, levels, noise, …, each measured, rendered only where the photos
//! show it). Its calibrations' errors against that known answer are the spread and the bias
//! that the photos' own noise and the detector's behaviour under their conditions give a
//! calibration of this geometry; set beside σ (which assumes independent Gaussian corner noise
//! and an unbiased detector), they say how far σ can be trusted. The twin renders the *fitted*
//! lens model: a lens the model does not fit is a world the twin does not have, and the twin
//! cannot reveal it — the calibration's misfit diagnosis ([`crate::calibrate::misfit`]) and
//! cross-validation ([`crate::calibrate::cross_validation`]) look for that. Effects outside the
//! renderer's model (motion blur, compression, a bowed or non-flat board, lighting that varies
//! over a board) are not in the twin either ([`effects`] lists them).
//!
//! In particular the twin models **neither JPEG compression nor demosaicing**: it renders
//! lossless images with white per-pixel noise, grey or with full colour at every pixel. Photos
//! that are JPEGs, or come from a Bayer sensor, have corner errors the twin does not have (block
//! artefacts, noise correlated between neighbours, colour interpolation at the edges). What it
//! means for the verdict: X, the twins' error, is then a lower bound of the calibration's; and Z
//! compares that lower bound with σ — which the calibration scales by the photos' own, larger
//! residuals — so it understates what σ misses and can even read "σ overestimates it" when the
//! photos' corners scatter more than the twins' (the residual check then warns, and the verdict
//! is to be read as a lower bound). On rendered or raw, lossless grey photos the twin has what
//! the photos have, and its intervals are the ones to trust (`obscura report`'s twin coverage).
//!
//! # Re-calibration
//! The linearised uncertainty needs the calibration's covariance, which a camera file does
//! not store: the photos' corners are calibrated again with the twins' options
//! ([`runs::calibration_options`]), and the result's camera is compared with the camera file's
//! over the image ([`Twin::reference_difference_px`]); they agree when the camera file is the
//! calibration of these corners.

pub mod effects;
pub mod inputs;
pub mod output;
pub mod runs;
pub mod scene;
pub mod summary;

use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;

use crate::calibrate::observations::Observations;
use crate::calibrate::problem::State;
use crate::calibrate::uncertainty::UncertaintyError;
use crate::calibrate::{CalibrateError, Calibration, calibrate};
use crate::compare::{Alignment, calibrated_camera, projection_difference};
use crate::render::{RenderError, Renderer};
use crate::scene::{Scene, SceneError};
use effects::blur::{BLUR_MIN_PX, fit_thin_lens};
use effects::photo::load_photo;
use effects::{BlurEstimate, Effects, NOT_ESTIMATED, Photometric, ViewSamples};
use inputs::TwinInputs;
use runs::{RunOutcome, RunSetup, calibration_options, run_seeds, run_twins};
use scene::{SceneEffects, twin_scene};
use summary::{ParameterStats, ProjectionStats, ResidualCheck};

/// Runs of `obscura twin` without `--runs`: enough for a spread known to ≈ ±18 %
/// (1/√(2(N − 1))) and a 95 % prediction interval only 1.12× wider than with the spread known
/// ([`summary::prediction_factor`]: 2.20 against 1.96), at ≈ N calibrations' cost.
pub const DEFAULT_RUNS: usize = 16;
/// Fewest runs: a spread needs two.
pub const MIN_RUNS: usize = 2;
/// Most runs: beyond, the spread is known to better than 2 % and time is all that grows.
pub const MAX_RUNS: usize = 1000;
/// The seed of the runs' noise seeds without `--seed`.
pub const DEFAULT_SEED: u64 = 1;
/// The re-calibration and the camera file agree when their cameras differ by less than this
/// over the image (px, as is): far below any σ, well above the solver's convergence.
pub const REFERENCE_AGREEMENT_PX: f64 = 1e-3;

/// Why the twin could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TwinError {
    /// The camera file, the corners or the photos do not fit together (bad input).
    #[error("{0}")]
    Inputs(String),
    /// Fewer views than a calibration needs.
    #[error("{found} views with a pose; a calibration needs at least {needed}")]
    TooFewViews {
        /// Views found.
        found: usize,
        /// Views needed.
        needed: usize,
    },
    /// No photo could be read, or none shows a measurable square.
    #[error("the effects cannot be estimated: {0}")]
    NoPhotos(String),
    /// The twin's scene was refused by the scene reader.
    #[error("the twin's scene: {0}")]
    Scene(SceneError),
    /// The twin could not be rendered.
    #[error("rendering the twin: {0}")]
    Render(#[from] RenderError),
    /// The photos' corners could not be calibrated again.
    #[error("re-calibrating the photos' corners: {0}")]
    Calibrate(#[from] CalibrateError),
    /// No run calibrated.
    #[error("none of the {runs} twins could be calibrated (first: {first})")]
    AllRunsFailed {
        /// Runs made.
        runs: usize,
        /// The first run's reason.
        first: String,
    },
    /// The projection uncertainty could not be evaluated.
    #[error("projection uncertainty: {0}")]
    Uncertainty(#[from] UncertaintyError),
}

/// What to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TwinOptions {
    /// Twins rendered.
    pub runs: usize,
    /// Seed of the runs' noise seeds.
    pub seed: u64,
}

impl Default for TwinOptions {
    fn default() -> Self {
        Self {
            runs: DEFAULT_RUNS,
            seed: DEFAULT_SEED,
        }
    }
}

/// A step of the twin, as it happens (from worker threads).
#[derive(Clone, Copy, Debug)]
pub enum TwinProgress<'a> {
    /// A stage begins.
    Stage(&'a str),
    /// Photo `done` of `total` sampled (its image, and a problem if it could not be read).
    Photo {
        /// Photos done.
        done: usize,
        /// Photos to read.
        total: usize,
        /// The view's image.
        image: &'a str,
        /// Why it could not be read.
        problem: Option<&'a str>,
    },
    /// A run finished.
    Run {
        /// Its outcome.
        outcome: &'a RunOutcome,
        /// Runs done.
        done: usize,
        /// Runs to make.
        total: usize,
    },
}

/// Wall time of each stage (s).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct TwinSeconds {
    /// Reading and sampling the photos, fitting the effects (the estimation's renderings
    /// included).
    pub estimate: f64,
    /// The runs.
    pub runs: f64,
    /// Re-calibration and statistics.
    pub summary: f64,
    /// Everything.
    pub total: f64,
}

/// A made twin and what it says.
#[derive(Clone, Debug)]
pub struct Twin {
    /// What was re-rendered.
    pub inputs: TwinInputs,
    /// The effects estimated from the photos.
    pub effects: Effects,
    /// The scene file's text.
    pub scene_text: String,
    /// The scene rendered.
    pub scene: Scene,
    /// The photos' corners calibrated again (its covariance gives the linearised σ).
    pub reference: Calibration,
    /// How far the re-calibration's camera is from the camera file's over the image (px, RMS
    /// over the comparison grid, as is).
    pub reference_difference_px: f64,
    /// Every run.
    pub outcomes: Vec<RunOutcome>,
    /// Each free parameter over the runs.
    pub parameters: Vec<ParameterStats>,
    /// The projection error over the image.
    pub projection: ProjectionStats,
    /// The photos' reprojection RMS beside the twins'.
    pub residuals: ResidualCheck,
    /// The one-line verdict.
    pub verdict: String,
    /// Stage times.
    pub seconds: TwinSeconds,
}

impl Twin {
    /// The twin's truth: the calibration's camera and every view's pose, as rendered.
    #[must_use]
    pub fn truth(&self) -> State {
        truth_state(self.inputs.intrinsics(), &self.scene)
    }

    /// The runs that calibrated.
    #[must_use]
    pub fn calibrations(&self) -> Vec<&Calibration> {
        self.outcomes
            .iter()
            .filter_map(|o| o.result.as_ref().ok())
            .collect()
    }
}

/// The camera and poses a scene renders, as a calibration's state: `intrinsics` (raw, in
/// the scene's model's layout `[fx, fy, cx, cy, skew, d…]`) and every view's pose.
#[must_use]
pub fn truth_state(intrinsics: Vec<f64>, scene: &Scene) -> State {
    State {
        intrinsics,
        poses: scene
            .views
            .iter()
            .map(|r| crate::calibrate::pose::Pose::from_rvec_tvec(&r.rvec(), &r.translation))
            .collect(),
    }
}

/// A photo file's bit depth, and whether it is a colour file.
type PhotoFile = (u8, bool);

/// The photos' samples, in view order, on the current pool; `photos` gets (bit depth, colour
/// file) of each photo read.
fn sample_photos(
    inputs: &TwinInputs,
    progress: &(dyn Fn(TwinProgress<'_>) + Sync),
) -> (Vec<ViewSamples>, Vec<PhotoFile>, inputs::LeftOut) {
    let total = inputs.views.iter().filter(|v| v.photo.is_some()).count();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let board = (inputs.board.cols(), inputs.board.rows(), inputs.square);
    let per_view: Vec<Option<Result<(ViewSamples, PhotoFile), String>>> = inputs
        .views
        .par_iter()
        .enumerate()
        .map(|(k, v)| {
            let path = v.photo.as_ref()?;
            let result = load_photo(path)
                .map_err(|e| e.to_string())
                .and_then(|photo| {
                    let size = [photo.grey.width(), photo.grey.height()];
                    if size == inputs.camera.image_size {
                        let s = effects::sample_photo(&photo, k, v, &inputs.lens, board);
                        Ok((s, (photo.bit_depth, photo.colour_file)))
                    } else {
                        Err(format!(
                            "{}x{} pixels, not the camera's {}x{}",
                            size[0],
                            size[1],
                            inputs.camera.image_size[0],
                            inputs.camera.image_size[1]
                        ))
                    }
                });
            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(TwinProgress::Photo {
                done: d,
                total,
                image: &v.image,
                problem: result.as_ref().err().map(String::as_str),
            });
            Some(result)
        })
        .collect();
    let mut samples = Vec::with_capacity(per_view.len());
    let (mut photos, mut unreadable) = (Vec::new(), Vec::new());
    for (v, r) in inputs.views.iter().zip(per_view) {
        match r {
            Some(Ok((s, p))) => {
                samples.push(s);
                photos.push(p);
            }
            Some(Err(e)) => {
                samples.push(ViewSamples::default());
                unreadable.push((v.image.clone(), e));
            }
            None => samples.push(ViewSamples::default()),
        }
    }
    (samples, photos, unreadable)
}

/// Renders the views that have edge sites and measures the edges' widths in them.
fn twin_widths(
    renderer: &Renderer,
    samples: &[ViewSamples],
) -> Result<Vec<Vec<Option<f64>>>, TwinError> {
    samples
        .iter()
        .enumerate()
        .map(|(k, s)| {
            if s.edges.iter().all(|(_, w)| w.is_none()) {
                return Ok(vec![None; s.edges.len()]);
            }
            let grey = renderer.render_view(k, &|_| {})?.to_grey();
            Ok(effects::rendered_widths(&grey, &s.edges))
        })
        .collect()
}

/// The blur: fitted from the photos' widths against the sharp twin's, corrected once against
/// the blurred twin's (module docs of [`effects`]).
fn estimate_blur(
    inputs: &TwinInputs,
    photometric: &Photometric,
    samples: &[ViewSamples],
    progress: &(dyn Fn(TwinProgress<'_>) + Sync),
) -> Result<BlurEstimate, TwinError> {
    let path = Path::new("(twin: sharp)");
    progress(TwinProgress::Stage("blur: rendering the sharp twin"));
    let sharp_effects = SceneEffects {
        photometric,
        blur: None,
        noise: false,
        seed: 0,
    };
    let (_, sharp_scene) = twin_scene(inputs, &sharp_effects, "", path)?;
    let sharp = twin_widths(&Renderer::new(&sharp_scene)?, samples)?;
    let all_edges: Vec<_> = samples.iter().flat_map(|s| s.edges.clone()).collect();
    let all_sharp: Vec<Option<f64>> = sharp.into_iter().flatten().collect();
    let blur_samples = effects::blur_samples(&all_edges, &all_sharp);
    let mut r2: Vec<f64> = blur_samples.iter().map(|s| s.r2).collect();
    let median_r2 = crate::stats::median(&mut r2);
    let fit = fit_thin_lens(&blur_samples);
    let mut estimate = BlurEstimate {
        sites: blur_samples.len(),
        median_r2_px2: median_r2,
        fit,
        correction: None,
        rendered: None,
        reason: String::new(),
    };
    let Some(fit) = fit else {
        estimate.reason = format!(
            "not measurable: {} edges measured in both the photos and the twin (at least {})",
            blur_samples.len(),
            effects::blur::MIN_SITES
        );
        return Ok(estimate);
    };
    if fit.median_radius_px < BLUR_MIN_PX {
        estimate.reason = format!(
            "{:.2} px at the median depth, below the {BLUR_MIN_PX} px that counts",
            fit.median_radius_px
        );
        return Ok(estimate);
    }
    progress(TwinProgress::Stage("blur: rendering the blurred twin"));
    let blurred_effects = SceneEffects {
        blur: Some(&fit),
        ..sharp_effects
    };
    let (_, blurred_scene) = twin_scene(inputs, &blurred_effects, "", path)?;
    let blurred: Vec<Option<f64>> = twin_widths(&Renderer::new(&blurred_scene)?, samples)?
        .into_iter()
        .flatten()
        .collect();
    let c = effects::correction(&all_edges, &all_sharp, &blurred);
    estimate.correction = c;
    let rendered = fit.scaled(c.unwrap_or(1.0));
    estimate.reason = format!(
        "{:.2} px at the median depth ({:.2}–{:.2} px over the edges' depths), from {} edges{}",
        rendered.median_radius_px,
        rendered.radius_range_px[0],
        rendered.radius_range_px[1],
        fit.sites,
        c.map_or_else(String::new, |c| format!(
            "; scale corrected by {c:.3} against the blurred twin"
        ))
    );
    estimate.rendered = Some(rendered);
    Ok(estimate)
}

/// The effects of the photos (module docs of [`effects`]).
///
/// # Errors
/// [`TwinError::NoPhotos`] when no photo could be read or measured; [`TwinError::Scene`] and
/// [`TwinError::Render`] from the estimation's renderings.
pub fn estimate_effects(
    inputs: &TwinInputs,
    progress: &(dyn Fn(TwinProgress<'_>) + Sync),
) -> Result<Effects, TwinError> {
    progress(TwinProgress::Stage("reading the photos"));
    let (samples, photos, unreadable) = sample_photos(inputs, progress);
    if photos.is_empty() {
        let why = unreadable.first().map_or_else(
            || "no view has a photo (give the images as arguments)".to_owned(),
            |(image, e)| format!("no photo could be read (first: {image}: {e})"),
        );
        return Err(TwinError::NoPhotos(why));
    }
    let photometric =
        effects::fit_photometric(&samples, &photos, &inputs.lens, inputs.camera.image_size)
            .map_err(|e| TwinError::NoPhotos(e.0))?;
    let blur = estimate_blur(inputs, &photometric, &samples, progress)?;
    Ok(Effects {
        photos: [photos.len(), inputs.views.len()],
        unreadable,
        photometric,
        blur,
        not_estimated: NOT_ESTIMATED.to_vec(),
    })
}

/// The header of the scene file.
fn scene_header(inputs: &TwinInputs, effects: &Effects) -> String {
    let mut rendered = Vec::new();
    let p = &effects.photometric;
    if effects.blur.rendered.is_some() {
        rendered.push("blur");
    }
    if p.levels.vignetting.is_some() {
        rendered.push("vignetting");
    }
    if p.noise.rendered {
        rendered.push("noise");
    }
    if p.colour.rendered_rgb {
        rendered.push("colour");
    }
    format!(
        "The twin of a calibration (obscura twin): the calibrated {} camera, the poses of its {} \
         views ({}),\nthe {} board, under the effects measured in {} of its photos: {}.\n\
         Lengths are in the unit of the calibration's square ({}), not metres; a [camera.lens] \
         reproduces the\nmeasured blur, it is not the real lens. Render it: obscura render \
         twin.toml --out DIR",
        inputs.camera.model.name(),
        inputs.views.len(),
        inputs.pose_source.name(),
        inputs.board,
        effects.photos[0],
        if rendered.is_empty() {
            "levels only (no blur, vignetting or noise measurable)".to_owned()
        } else {
            format!("levels, {}", rendered.join(", "))
        },
        inputs.square
    )
}

/// The twin's scene for the estimated `effects` (text and scene), `path` naming it.
///
/// # Errors
/// As [`scene::twin_scene`].
pub fn make_scene(
    inputs: &TwinInputs,
    effects: &Effects,
    seed: u64,
    path: &Path,
) -> Result<(String, Scene), TwinError> {
    let e = SceneEffects {
        photometric: &effects.photometric,
        blur: effects.blur.rendered.as_ref(),
        noise: true,
        seed,
    };
    twin_scene(inputs, &e, &scene_header(inputs, effects), path)
}

/// The photos' corners calibrated again with the twins' options.
fn recalibrate(inputs: &TwinInputs) -> Result<Calibration, TwinError> {
    let mut obs = Observations::new(inputs.board, inputs.square, inputs.camera.image_size)?;
    for v in &inputs.views {
        obs.push_view(v.image.clone(), &v.corners)?;
    }
    Ok(calibrate(&obs, &calibration_options(&inputs.camera))?)
}

/// Makes the twin of `inputs` (module docs): estimates the effects, writes the scene (named
/// `scene_path`), renders and calibrates `options.runs` twins on the current rayon pool, and
/// sums them up.
///
/// # Errors
/// [`TwinError`] naming the stage that failed; runs that fail are counted, not errors, unless
/// all of them fail.
pub fn run(
    inputs: &TwinInputs,
    options: &TwinOptions,
    scene_path: &Path,
    progress: &(dyn Fn(TwinProgress<'_>) + Sync),
) -> Result<Twin, TwinError> {
    let started = Instant::now();
    let effects = estimate_effects(inputs, progress)?;
    let (scene_text, scene) = make_scene(inputs, &effects, options.seed, scene_path)?;
    let estimate = started.elapsed().as_secs_f64();

    progress(TwinProgress::Stage(
        "rendering, detecting and calibrating the twins",
    ));
    let t_runs = Instant::now();
    let renderer = Renderer::new(&scene)?;
    let names: Vec<String> = inputs.views.iter().map(|v| v.image.clone()).collect();
    let calibration = calibration_options(&inputs.camera);
    let setup = RunSetup {
        names: &names,
        board: inputs.board,
        square: inputs.square,
        options: &calibration,
    };
    let seeds = run_seeds(options.seed, options.runs);
    let outcomes = run_twins(&renderer, &setup, &seeds, &|o, done| {
        progress(TwinProgress::Run {
            outcome: o,
            done,
            total: seeds.len(),
        });
    });
    let runs_seconds = t_runs.elapsed().as_secs_f64();

    progress(TwinProgress::Stage(
        "re-calibrating the photos' corners and summing up",
    ));
    let t_summary = Instant::now();
    let reference = recalibrate(inputs)?;
    let reference_difference_px = match (calibrated_camera(&reference), inputs.camera.image_size) {
        (Ok(c), size) => {
            projection_difference(&inputs.lens, &c, size, Alignment::AsIs)
                .errors
                .rms
        }
        (Err(_), _) => f64::NAN,
    };
    let cals: Vec<&Calibration> = outcomes
        .iter()
        .filter_map(|o| o.result.as_ref().ok())
        .collect();
    if cals.is_empty() {
        let first = outcomes
            .iter()
            .find_map(|o| o.result.as_ref().err().cloned())
            .unwrap_or_default();
        return Err(TwinError::AllRunsFailed {
            runs: outcomes.len(),
            first,
        });
    }
    let truth_raw = inputs.intrinsics();
    let sigma: Option<Vec<f64>> = inputs
        .camera
        .stddev
        .as_ref()
        .map(|(p, d)| p.iter().chain(d).copied().collect());
    let parameters = summary::parameter_stats(&reference, &truth_raw, sigma.as_deref(), &cals);
    let truth = truth_state(truth_raw, &scene);
    let projection = summary::projection_stats(&reference, &truth, &names, inputs.square, &cals)?;
    let verdict = summary::verdict(&projection);
    let residuals = summary::residual_check(reference.rms_px, &cals);
    let summary_seconds = t_summary.elapsed().as_secs_f64();
    Ok(Twin {
        inputs: inputs.clone(),
        effects,
        scene_text,
        scene,
        reference,
        reference_difference_px,
        outcomes,
        parameters,
        projection,
        residuals,
        verdict,
        seconds: TwinSeconds {
            estimate,
            runs: runs_seconds,
            summary: summary_seconds,
            total: started.elapsed().as_secs_f64(),
        },
    })
}

/// The reference calibration agrees with the camera file ([`REFERENCE_AGREEMENT_PX`]).
#[must_use]
pub fn reference_agrees(twin: &Twin) -> bool {
    twin.reference_difference_px < REFERENCE_AGREEMENT_PX
}

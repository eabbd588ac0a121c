//! `obscura demo`: the whole job on a scene with known truth — render every view through the
//! core, detect the board in each image, calibrate from the detected corners, and compare the
//! recovered camera with the true one.
//!
//! ```text
//! scene.toml ──► render (Renderer) ──► detect (Detector) ──► calibrate ──► compare with truth
//!                 images in memory       corners vs truth       Calibration   parameters ± σ,
//!                                                                             pixels over image
//! ```
//!
//! Nothing is written to disk unless asked (see [`crate::cli::demo`]); every stage is timed
//! with the wall clock (one measurement: a demonstration, not a benchmark — the benchmarks are
//! `cargo bench -p obscura`).

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::calibrate::{CalibrateError, Calibration, CalibrationOptions, Observations, calibrate};
use crate::compare::{
    Alignment, ParameterComparison, ProjectionDifference, calibrated_camera, compare_parameters,
    projection_difference,
};
use crate::detect::{BoardSize, Detector, DetectorSettings};
use crate::formats::corners_json::{CornersFile, ImageEntry};
use crate::formats::truth_json::{TruthFile, build};
use crate::render::{RenderError, Renderer};
use crate::scene::{Scene, SceneError, parse_scene};

/// Where the bundled default scene lives in the repository (its name in messages).
pub const DEFAULT_SCENE_PATH: &str = "calib-data/scenes/default.toml";

/// The bundled default scene, built into the binary so `obscura demo` runs from any directory.
pub const DEFAULT_SCENE_TOML: &str = include_str!("../../../calib-data/scenes/default.toml");

/// The bundled default scene.
///
/// # Errors
/// Never for the bundled file (a test parses it); a [`SceneError`] otherwise.
pub fn default_scene() -> Result<Scene, SceneError> {
    parse_scene(DEFAULT_SCENE_TOML, Path::new(DEFAULT_SCENE_PATH))
}

/// What the demo runs.
#[derive(Clone, Debug, PartialEq)]
pub struct DemoOptions {
    /// The calibration options; the model defaults to the scene's own lens model.
    pub calibration: CalibrationOptions,
    /// Use every `view_step`-th view only (1: all views).
    pub view_step: usize,
}

impl DemoOptions {
    /// Calibrate with the scene's own model, from every view, with the default options.
    #[must_use]
    pub fn for_scene(scene: &Scene) -> Self {
        Self {
            calibration: CalibrationOptions {
                model: scene.camera.camera.model(),
                ..CalibrationOptions::default()
            },
            view_step: 1,
        }
    }
}

/// A stage of the demo, reported as it happens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DemoProgress {
    /// View `done` of `total` rendered.
    Rendered {
        /// Views rendered so far.
        done: usize,
        /// Views to render.
        total: usize,
    },
    /// Image `done` of `total` searched.
    Detected {
        /// Images searched so far.
        done: usize,
        /// Images to search.
        total: usize,
    },
    /// The solver starts.
    Calibrating,
}

/// Wall-clock time of each stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DemoTimings {
    /// Preparing the renderer (ray maps) and rendering every view.
    pub render: Duration,
    /// Detection of every image (on all worker threads).
    pub detect: Duration,
    /// Mean detection time of one image on one thread.
    pub detect_per_image: Duration,
    /// The calibration solve (from corners to the camera and its uncertainty).
    pub calibrate: Duration,
}

/// The detector's corners against the rendered truth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DetectionAccuracy {
    /// Corners compared (visible in the truth and found).
    pub corners: usize,
    /// RMS distance (px).
    pub rms_px: f64,
    /// Largest distance (px).
    pub max_px: f64,
}

/// Everything the demo measured.
#[derive(Clone, Debug)]
pub struct DemoResult {
    /// The scene's file name.
    pub scene: String,
    /// The effect plan's one-line label.
    pub plan: String,
    /// `[width, height]`.
    pub image_size: [usize; 2],
    /// The views rendered (indices into the scene's views).
    pub views: Vec<usize>,
    /// Per rendered view: the detector's outcome.
    pub detections: Vec<ImageEntry>,
    /// The ground truth of the rendered views.
    pub truth: TruthFile,
    /// The detector against the truth.
    pub detection: DetectionAccuracy,
    /// The calibration.
    pub calibration: Calibration,
    /// Each parameter against the truth ([`compare_parameters`]; empty for a calibrated model
    /// of another family than the scene's).
    pub parameters: Vec<ParameterComparison>,
    /// The recovered camera against the true one over the whole image, as is.
    pub projection: ProjectionDifference,
    /// The same after the best rotation of the camera frame ([`Alignment::BestRotation`]).
    pub projection_aligned: ProjectionDifference,
    /// Stage times.
    pub timings: DemoTimings,
}

/// Why the demo failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DemoError {
    /// The scene could not be rendered.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The calibration failed (too few boards found, degenerate views, …).
    #[error(transparent)]
    Calibrate(#[from] CalibrateError),
    /// The options do not fit the scene.
    #[error("{0}")]
    Options(String),
    /// The recovered camera is not a valid camera.
    #[error("the recovered camera is invalid: {0}")]
    Camera(obscura_core::Error),
}

/// Runs the demo on `scene`, reporting each stage to `progress` (from worker threads).
///
/// # Errors
/// [`DemoError`] naming the stage that failed.
pub fn run(
    scene: &Scene,
    options: &DemoOptions,
    progress: &(dyn Fn(DemoProgress) + Sync),
) -> Result<DemoResult, DemoError> {
    if options.view_step == 0 {
        return Err(DemoError::Options(
            "the view step must be at least 1".into(),
        ));
    }
    let board = BoardSize::new(scene.board.cols, scene.board.rows)
        .map_err(|e| DemoError::Options(format!("the scene's board cannot be detected: {e}")))?;
    let views: Vec<usize> = (0..scene.views.len()).step_by(options.view_step).collect();
    let names: Vec<String> = views.iter().map(|k| format!("view_{k:03}")).collect();
    let image_size = [scene.camera.width, scene.camera.height];

    // Render (each view in parallel bands) and detect (the images in parallel).
    let t0 = Instant::now();
    let renderer = Renderer::new(scene)?;
    let mut images = Vec::with_capacity(views.len());
    for (i, &k) in views.iter().enumerate() {
        images.push(renderer.render_view(k, &|_| {})?.to_grey());
        progress(DemoProgress::Rendered {
            done: i + 1,
            total: views.len(),
        });
    }
    let render = t0.elapsed();
    let all = build(scene, renderer.plan(), &[])?;
    let truth = TruthFile {
        views: views
            .iter()
            .zip(&names)
            .filter_map(|(&k, name)| {
                all.views.get(k).cloned().map(|mut v| {
                    v.image.clone_from(name);
                    v
                })
            })
            .collect(),
        ..all
    };

    let t1 = Instant::now();
    let done = AtomicUsize::new(0);
    let busy_ns = AtomicUsize::new(0);
    let detections: Vec<ImageEntry> = images
        .par_iter()
        .zip(&names)
        .map_init(
            || Detector::new(DetectorSettings::default()),
            |det, (img, name)| {
                let t = Instant::now();
                let outcome = det.detect(img, board);
                let ns = usize::try_from(t.elapsed().as_nanos()).unwrap_or(usize::MAX);
                busy_ns.fetch_add(ns, Ordering::Relaxed);
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                progress(DemoProgress::Detected {
                    done: d,
                    total: names.len(),
                });
                ImageEntry {
                    image: name.clone(),
                    image_size: Some(image_size),
                    outcome,
                }
            },
        )
        .collect();
    let detect = t1.elapsed();
    let per_image = u64::try_from(busy_ns.into_inner() / images.len().max(1)).unwrap_or(u64::MAX);
    let detection = detection_accuracy(&detections, &truth);

    progress(DemoProgress::Calibrating);
    let t2 = Instant::now();
    let file = CornersFile {
        board,
        images: detections.clone(),
    };
    let (obs, _skipped) = Observations::from_corners_file(&file, scene.board.square)?;
    let calibration = calibrate(&obs, &options.calibration)?;
    let calibrate_time = t2.elapsed();

    let true_camera = scene.camera.camera;
    let recovered = calibrated_camera(&calibration).map_err(DemoError::Camera)?;
    // Empty when the calibrated model is of another family than the scene's (kb4 against
    // OpenCV): the pixels are still compared.
    let parameters =
        compare_parameters(&recovered, Some(&calibration.stddev), &true_camera).unwrap_or_default();
    Ok(DemoResult {
        scene: scene.source.display().to_string(),
        plan: renderer.plan().label(),
        image_size,
        views,
        parameters,
        projection: projection_difference(&true_camera, &recovered, image_size, Alignment::AsIs),
        projection_aligned: projection_difference(
            &true_camera,
            &recovered,
            image_size,
            Alignment::BestRotation,
        ),
        detections,
        truth,
        detection,
        calibration,
        timings: DemoTimings {
            render,
            detect,
            detect_per_image: Duration::from_nanos(per_image),
            calibrate: calibrate_time,
        },
    })
}

/// The found corners against the truth's visible corners, view by view (same order).
#[must_use]
pub fn detection_accuracy(detections: &[ImageEntry], truth: &TruthFile) -> DetectionAccuracy {
    let (mut n, mut sum2, mut max) = (0usize, 0.0f64, 0.0f64);
    for (entry, view) in detections.iter().zip(&truth.views) {
        let Ok(found) = &entry.outcome else { continue };
        // Each corner against the truth of its board index (a partial board lists fewer).
        for (k, c) in found.iter() {
            if let Some(Some(t)) = view.corners.get(k.linear(found.board)) {
                let d = (c.position[0] - t[0]).hypot(c.position[1] - t[1]);
                n += 1;
                sum2 += d * d;
                max = max.max(d);
            }
        }
    }
    DetectionAccuracy {
        corners: n,
        rms_px: if n > 0 {
            (sum2 / n as f64).sqrt()
        } else {
            f64::NAN
        },
        max_px: max,
    }
}

//! `obscura report`: what accuracy costs in time — every knob that trades one for the other,
//! measured on the same work with fixed seeds, tabulated, plotted and written as JSON.
//!
//! One module per knob, each returning [`table::Knob`] tables (rows of setting, cost, error and
//! extra columns) and its raw measurements:
//! * [`backends`] — scalar type and math backend × distortion model (projection and
//!   undistortion error over the image, host ns/point, firmware instructions);
//! * [`undistort`] — undistortion iteration cap and tolerance;
//! * [`models`] — distortion model order on each bundled scene (render → detect → calibrate);
//! * [`refine`] — corner refinement window and iterations;
//! * [`detection`] — detection on the hard scenes of issue 12 (boards found, recall, RMS,
//!   wrong indices vs truth; Obscura only, the report does not run OpenCV);
//! * [`views_noise`] — number of views and corner noise;
//! * [`lm_tolerance`] — Levenberg–Marquardt stopping;
//! * [`render_rate`] — renderer Mpixel/s per effect plan;
//! * [`twin_coverage`] — not a knob: whether `obscura twin`'s 95 % intervals cover the actual
//!   error of calibrations of rendered scenes over photo seeds (and what σ covers), and its cost;
//! * [`chip_remap`] — lens correction on the chip: compact-map step against the exact path
//!   (instructions per pixel under QEMU, read from `calib-data/firmware/remap.json`).
//!
//! Shared parts: [`pareto`] (the front), [`table`] (rows, sweet spot), [`timing`] (median of
//! repeated runs), [`crate::stats`], [`mod@capture`] (render + detect a scene once), [`firmware`]
//! (`costs.json`), [`plots`] (SVG), [`markdown`] (report.md).
//!
//! Output in the chosen directory: `report.md`, `report.json`, `pareto-<knob>.svg`,
//! `residuals.svg`, `distortion-<model>.svg`, and `uncertainty-<scene>.svg` for every scene the
//! model knob calibrates (every bundled scene; `--quick`: the default scene): the linearised
//! projection uncertainty of its calibration with the corners drawn over it
//! ([`models::UncertaintyMap`]).

pub mod backends;
pub mod capture;
pub mod chip_remap;
pub mod detection;
pub mod firmware;
pub mod lm_tolerance;
pub mod markdown;
pub mod models;
pub mod pareto;
pub mod plots;
pub mod refine;
pub mod render_rate;
pub mod table;
pub mod timing;
pub mod twin_coverage;
pub mod undistort;
pub mod views_noise;

use crate::atomic_write::{OutputSet, Overwrite, StagingDir, WriteError, check_writable};
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use capture::{Capture, capture};
use firmware::FirmwareCosts;
use table::Knob;

/// What can go wrong while writing the report.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A file could not be written or a directory created.
    #[error("{0}: {1}")]
    Io(String, std::io::Error),
    /// A bundled scene could not be loaded.
    #[error("scene {0}: {1}")]
    Scene(String, String),
    /// A bundled scene could not be rendered.
    #[error("rendering scene {0}: {1}")]
    Render(String, String),
    /// A plot could not be drawn.
    #[error("plot {0}: {1}")]
    Plot(String, String),
    /// The JSON could not be serialised.
    #[error("report.json: {0}")]
    Json(#[from] serde_json::Error),
    /// The scene directory has no scenes.
    #[error("no scenes (*.toml) in {0}")]
    NoScenes(String),
    /// An output exists (without `--force`) or could not be published.
    #[error(transparent)]
    Output(WriteError),
}

/// A failed atomic write as a report error.
fn write_error(e: WriteError) -> ReportError {
    match e {
        WriteError::Io { path, source } => ReportError::Io(path.display().to_string(), source),
        other => ReportError::Output(other),
    }
}

/// Options of a report run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReportOptions {
    /// Few points, few repetitions, one scene (module docs of [`Settings::quick`]).
    pub quick: bool,
    /// Output directory (created).
    pub out: PathBuf,
    /// The `calib-data` directory (scenes and firmware costs).
    pub calib_data: PathBuf,
    /// Whether an existing report in `out` is replaced (`--force`) or refused.
    pub overwrite: Overwrite,
}

/// The sizes of every measurement: [`Settings::quick`] or [`Settings::full`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Settings {
    /// Grid (columns, rows) of the backend and undistortion knobs.
    pub grid: [usize; 2],
    /// Timing repetitions of per-point measurements.
    pub point_repeats: usize,
    /// Timing repetitions of solves and detections.
    pub solve_repeats: usize,
    /// Scenes of the model knob (`None`: all bundled scenes).
    pub model_scenes: Option<Vec<String>>,
    /// Views rendered per scene (`None`: all).
    pub model_views: Option<Vec<usize>>,
    /// Scenes of the refinement knob.
    pub refine_scenes: Vec<String>,
    /// Views of the refinement knob (`None`: the captured ones).
    pub refine_views: Option<usize>,
    /// View counts of the views/noise knob.
    pub views: Vec<usize>,
    /// Noise levels (px) of the views/noise knob.
    pub noises: Vec<f64>,
    /// Seeds per (views, noise) setting.
    pub seeds: usize,
    /// The twin-coverage measurement.
    pub twin: twin_coverage::CoverageSettings,
}

impl Settings {
    /// `--quick` (≈ 10 s in release on 2 cores, < 1 min required): 48×36 grids, 9 timing
    /// passes; the model knob on the default scene only, 8 of its 20 views (6 training + 2 held
    /// back), 3 solves each; the refinement knob on 3 default-scene views; the detection knob
    /// on every 4th view of the hard scenes; views 5/10/20 × noise 0.1/0.5 px × 2 seeds; the
    /// other scenes rendered once (one view) for the render rates; the twin coverage on one
    /// photo set of noisy-lowlight (6 views, 4 twins, 2–6 s: it shows the section works, its
    /// fractions of 9 parameters and one seed say little).
    #[must_use]
    pub fn quick() -> Self {
        Self {
            grid: [48, 36],
            point_repeats: 9,
            solve_repeats: 3,
            model_scenes: Some(vec!["default".into()]),
            model_views: Some(vec![0, 2, 5, 7, 10, 12, 15, 17]),
            refine_scenes: vec!["default".into()],
            refine_views: Some(3),
            views: vec![5, 10, 20],
            noises: vec![0.1, 0.5],
            seeds: 2,
            twin: twin_coverage::CoverageSettings {
                scenes: vec!["noisy-lowlight".into()],
                views: 6,
                seeds: 1,
                runs: 4,
            },
        }
    }

    /// The full report: 128×96 grids, 15 timing passes, every bundled scene with all its views
    /// (5 solves each), refinement on the default and noisy-lowlight scenes, views 4…40 ×
    /// noise 0.05…1 px × 8 seeds; the twin coverage on noisy-lowlight and defocus (given
    /// noisy-lowlight's sensor), 8 views, 5 photo seeds × 5 twins each (≈ 60 s on 2 idle
    /// cores, the defocus sets ≈ 3× the others: the blur is the renderer's costly effect).
    #[must_use]
    pub fn full() -> Self {
        Self {
            grid: [128, 96],
            point_repeats: 15,
            solve_repeats: 5,
            model_scenes: None,
            model_views: None,
            refine_scenes: vec!["default".into(), "noisy-lowlight".into()],
            refine_views: None,
            views: vec![4, 6, 10, 20, 40],
            noises: vec![0.05, 0.2, 0.5, 1.0],
            seeds: 8,
            twin: twin_coverage::CoverageSettings {
                scenes: vec!["noisy-lowlight".into(), "defocus".into()],
                views: 8,
                seeds: 5,
                runs: 5,
            },
        }
    }
}

/// Raw measurements of every knob.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Raw {
    /// Scalar/backend points.
    pub backends: Vec<backends::BackendPoint>,
    /// Undistortion cap/tolerance points.
    pub undistort: Vec<undistort::UndistortPoint>,
    /// Model points.
    pub models: Vec<models::ModelPoint>,
    /// Refinement points.
    pub refine: Vec<refine::RefinePoint>,
    /// Detection on the hard scenes.
    pub detection: Vec<detection::DetectionPoint>,
    /// Views/noise points.
    pub views_noise: Vec<views_noise::ViewsNoisePoint>,
    /// LM stopping points.
    pub lm: Vec<lm_tolerance::LmPoint>,
    /// Render rates.
    pub render: Vec<render_rate::RenderPoint>,
}

/// The whole report (what `report.json` holds).
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Format version of report.json.
    pub version: u32,
    /// Whether `--quick`.
    pub quick: bool,
    /// The command that regenerates it.
    pub command: String,
    /// CPU model and core count.
    pub machine: String,
    /// The `obscura` version.
    pub obscura_version: String,
    /// Where the firmware counts came from.
    pub firmware_source: String,
    /// The measurement sizes.
    pub settings: Settings,
    /// Wall time of the whole run (s).
    pub total_seconds: f64,
    /// The tables.
    pub knobs: Vec<Knob>,
    /// The raw numbers.
    pub raw: Raw,
    /// Residual arrows of the figure.
    pub residuals: Vec<models::Residual>,
    /// Distortion maps of the figures.
    pub distortion_maps: Vec<models::DistortionMap>,
    /// Projection-uncertainty maps, one per calibrated scene.
    pub uncertainty_maps: Vec<models::UncertaintyMap>,
    /// The twin's coverage of the actual error.
    pub twin_coverage: twin_coverage::TwinCoverage,
    /// Figure files written (relative to the output directory).
    pub figures: Vec<String>,
}

/// Version of the report.json layout.
pub const REPORT_VERSION: u32 = 1;

/// CPU model and core count.
#[must_use]
pub fn machine_description() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, std::num::NonZero::get);
    // The load when the report started: other jobs on a shared machine inflate the times.
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_string))
        .map_or_else(String::new, |l| format!(", load average {l} at the start"));
    format!(
        "{cpu}, {cores} logical cores, {}{load}",
        std::env::consts::OS
    )
}

/// The bundled scenes (`calib-data/scenes/*.toml`) sorted by name, `default` first.
fn scene_paths(calib_data: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let dir = calib_data.join("scenes");
    let entries =
        std::fs::read_dir(&dir).map_err(|e| ReportError::Io(dir.display().to_string(), e))?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort_by_key(|p| (p.file_stem().is_none_or(|s| s != "default"), p.clone()));
    if paths.is_empty() {
        return Err(ReportError::NoScenes(dir.display().to_string()));
    }
    Ok(paths)
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned())
}

/// Runs every measurement and writes the report into `options.out`; `progress` receives one
/// line per step.
///
/// # Errors
/// [`ReportError`] naming the file, scene or plot that failed.
pub fn run(options: &ReportOptions, mut progress: impl FnMut(&str)) -> Result<Report, ReportError> {
    let started = Instant::now();
    let settings = if options.quick {
        Settings::quick()
    } else {
        Settings::full()
    };
    let mut step = |what: &str| {
        progress(&format!(
            "[{:6.1} s] {what}",
            started.elapsed().as_secs_f64()
        ));
    };
    // An existing report is refused before anything is measured (without --force).
    for file in ["report.md", "report.json"] {
        check_writable(&options.out.join(file), options.overwrite).map_err(write_error)?;
    }
    std::fs::create_dir_all(&options.out)
        .map_err(|e| ReportError::Io(options.out.display().to_string(), e))?;
    let mut firmware = FirmwareCosts::load(&options.calib_data.join("firmware/costs.json"));
    // Name the file as the repository does, not by this machine's absolute path.
    firmware.source = firmware
        .source
        .replace(&options.calib_data.display().to_string(), "calib-data");
    let [cols, rows] = settings.grid;
    let mut raw = Raw::default();
    let mut knobs = Vec::new();

    step("scalar types and math backends × distortion models");
    raw.backends = backends::measure_all(cols, rows, settings.point_repeats, &firmware);
    knobs.extend(backends::knobs(&raw.backends, cols, rows));

    step("undistortion iteration cap and tolerance");
    raw.undistort = undistort::measure_all(cols, rows, settings.point_repeats);
    knobs.extend(undistort::knobs(&raw.undistort, cols, rows));

    let scenes = scene_paths(&options.calib_data)?;
    let mut captures: Vec<Capture> = Vec::new();
    let (mut residuals, mut maps) = (Vec::new(), Vec::new());
    let mut uncertainty_maps = Vec::new();
    let quick_note = if options.quick {
        " `--quick`: the default scene only, 8 of its views (6 training, 2 held back)."
    } else {
        ""
    };
    for path in &scenes {
        let name = stem(path);
        let in_models = settings
            .model_scenes
            .as_ref()
            .is_none_or(|s| s.contains(&name));
        let in_refine = settings.refine_scenes.contains(&name);
        let views: Option<Vec<usize>> = if in_models {
            settings.model_views.clone()
        } else if in_refine {
            None
        } else {
            Some(vec![0])
        };
        step(&format!(
            "scene {name}: render{}",
            if in_models || in_refine {
                " + detect"
            } else {
                " (rate only)"
            }
        ));
        let cap = capture(path, views.as_deref(), in_refine, in_models || in_refine)?;
        if in_models {
            step(&format!("scene {name}: calibrate each distortion model"));
            let result = models::measure_scene(&cap, settings.solve_repeats, name == "default");
            raw.models.extend(result.points);
            uncertainty_maps.extend(result.uncertainty);
            if name == "default" {
                residuals = result.residuals;
                maps = result.maps;
            }
        }
        if in_refine {
            step(&format!(
                "scene {name}: corner refinement window × iterations"
            ));
            let mut sub = Capture {
                images: Vec::new(),
                truth: Vec::new(),
                ..capture_clone_header(&cap)
            };
            let n = settings.refine_views.unwrap_or(cap.images.len());
            sub.images = cap.images.iter().take(n).cloned().collect();
            sub.truth = cap.truth.iter().take(n).cloned().collect();
            raw.refine
                .extend(refine::measure(&sub, settings.solve_repeats.max(1)));
        }
        captures.push(Capture {
            images: Vec::new(),
            ..cap
        });
    }
    knobs.push(models::knob(&raw.models, quick_note));
    knobs.push(refine::knob(&raw.refine));

    step("detection on the hard scenes");
    raw.detection = detection::measure(&options.calib_data, options.quick, settings.solve_repeats)?;
    knobs.push(detection::knob(&raw.detection, options.quick));

    step("number of views × corner noise (synthetic)");
    raw.views_noise = views_noise::measure(
        &settings.views,
        &settings.noises,
        settings.seeds,
        settings.solve_repeats,
    );
    knobs.push(views_noise::knob(&raw.views_noise));

    step("Levenberg–Marquardt stopping tolerance (synthetic)");
    raw.lm = lm_tolerance::measure(settings.solve_repeats).unwrap_or_default();
    knobs.push(lm_tolerance::knob(&raw.lm));

    let twin_coverage =
        twin_coverage::measure(&options.calib_data, &settings.twin, &options.out, &mut step)?;

    raw.render = render_rate::measure(&captures.iter().collect::<Vec<_>>());
    knobs.push(render_rate::knob(&raw.render));

    // Measured under QEMU by the firmware tables' generator; read, not re-run.
    knobs.push(chip_remap::knob(&chip_remap::ChipRemap::load(
        &options.calib_data.join("firmware/remap.json"),
    )));

    step("plots");
    // The plots are drawn into a staging directory inside the output directory and published
    // with report.md and report.json, all together: a failure (a full disk) leaves none of the
    // new files, and an interrupt removes the staging directory.
    let staging = StagingDir::new(&options.out, "report").map_err(write_error)?;
    let mut figures = Vec::new();
    for k in knobs.iter().filter(|k| k.has_error()) {
        let file = format!("pareto-{}.svg", k.id);
        plots::pareto_svg(k, &staging.path().join(&file))?;
        figures.push(file);
    }
    if !residuals.is_empty() {
        let size = captures.first().map_or([1280, 960], |c| {
            [c.scene.camera.width, c.scene.camera.height]
        });
        let file = "residuals.svg".to_string();
        plots::residual_field_svg(
            &residuals,
            size,
            "Residuals of the opencv5 calibration, scene default",
            &staging.path().join(&file),
        )?;
        figures.push(file);
    }
    for m in &maps {
        let slug: String = m
            .label
            .split(": ")
            .nth(1)
            .unwrap_or(&m.label)
            .replace(" fit", "")
            .replace(' ', "-");
        let file = format!("distortion-{slug}.svg");
        plots::distortion_map_svg(m, &staging.path().join(&file))?;
        figures.push(file);
    }
    for u in &uncertainty_maps {
        let file = uncertainty_file(&u.scene);
        plots::uncertainty_map_svg(u, &staging.path().join(&file))?;
        figures.push(file);
    }

    let report = Report {
        version: REPORT_VERSION,
        quick: options.quick,
        command: format!(
            "cargo run --release -p obscura -- report{} --out {}",
            if options.quick { " --quick" } else { "" },
            options.out.display()
        ),
        machine: machine_description(),
        obscura_version: env!("CARGO_PKG_VERSION").into(),
        firmware_source: firmware.source.clone(),
        settings,
        total_seconds: started.elapsed().as_secs_f64(),
        knobs,
        raw,
        residuals,
        distortion_maps: maps,
        uncertainty_maps,
        twin_coverage,
        figures,
    };
    step("report.md and report.json");
    let md = markdown::render(&report);
    let json = serde_json::to_string_pretty(&report)?;
    // All files or none; an existing one is replaced only with --force.
    let outputs = OutputSet::new(options.overwrite);
    outputs
        .stage(&options.out.join("report.md"), md.as_bytes())
        .map_err(write_error)?;
    outputs
        .stage(&options.out.join("report.json"), json.as_bytes())
        .map_err(write_error)?;
    for file in &report.figures {
        outputs
            .adopt(&staging.path().join(file), &options.out.join(file))
            .map_err(write_error)?;
    }
    outputs.commit().map_err(write_error)?;
    drop(staging);
    step("done");
    Ok(report)
}

/// The file of a scene's projection-uncertainty heat map.
#[must_use]
pub fn uncertainty_file(scene: &str) -> String {
    format!("uncertainty-{scene}.svg")
}

/// A capture's header fields without its per-view data (for sub-selections).
fn capture_clone_header(c: &Capture) -> Capture {
    Capture {
        name: c.name.clone(),
        scene: c.scene.clone(),
        board: c.board,
        plan: c.plan.clone(),
        views: c.views.clone(),
        truth: Vec::new(),
        detected: Vec::new(),
        images: Vec::new(),
        render_seconds: c.render_seconds,
    }
}

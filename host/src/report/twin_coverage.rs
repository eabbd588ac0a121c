//! Does `obscura twin` tell the truth? Its coverage over more photo seeds than its test
//! (`host/tests/twin.rs`), on bundled scenes whose truth is known (issue 16 part 2, check (a)).
//!
//! For every scene and photo seed: the scene's first views are rendered with that noise seed
//! and treated as photos — written as PNGs, detected with the default detector, calibrated
//! with the defaults in the scene's lens model — and the twin made of that calibration (its
//! camera and poses) and those photos ([`crate::twin::run`], the runs' noise seeds from
//! photo seed + 1). The twin never sees the scene; the check compares what it predicts with
//! the calibration's actual error against the scene's truth:
//! * **parameters**: the actual error (estimate − true value) of each free parameter inside
//!   the twin's 95 % prediction interval (bias ± t·spread·√(1 + 1/R),
//!   [`crate::twin::summary`]); beside it, inside the calibration's own ±1.96σ;
//! * **projection**: at every pixel of the twin's comparison grid (64 columns), the actual
//!   projection error (points at infinity, through the boards' frames: the scene's camera and
//!   poses against the calibration's, [`crate::twin::summary::pixel_errors`]) inside the 95 %
//!   prediction ellipse of the twins' errors at that pixel
//!   ([`crate::twin::summary::inside_prediction_ellipse`]); beside it, inside the 95 % ellipse
//!   of the calibration's linearised covariance (d² ≤ χ²₂(0.95) = 5.99). The pixels of one
//!   seed are strongly correlated (a handful of parameters move them all): the per-seed
//!   fractions say more than the pooled one;
//! * **cost**: the wall time of each seed (photos, detection, calibration, twin) and in all.
//!
//! A scene without sensor noise gets the sensor (full well, read noise, shot noise) of
//! [`NOISE_SCENE`]: without noise, twins that differ only in their noise seed do not differ
//! and there is no spread to predict. The twins render what the renderer models — no JPEG
//! compression and no demosaicing, which these photos do not have either.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use crate::calibrate::uncertainty::pixel_covariances;
use crate::calibrate::{Calibration, CalibrationOptions, Observations, calibrate};
use crate::compare::{ComparisonGrid, raw_parameters};
use crate::detect::{BoardSize, Detector, DetectorSettings};
use crate::formats::camera_json::{CalibrationPoses, CameraFile};
use crate::formats::corners_json::{CornersFile, ImageEntry};
use crate::render::Renderer;
use crate::scene::{Scene, load_scene};
use crate::twin::inputs::TwinInputs;
use crate::twin::summary::{Z95, inside_prediction_ellipse, pixel_errors};
use crate::twin::{TwinOptions, truth_state};

use super::ReportError;

/// The scene whose sensor a noiseless scene borrows.
pub const NOISE_SCENE: &str = "noisy-lowlight";
/// The first photo seed; seed k (0-based) is `PHOTO_SEED · (k + 1)` (101, 202, … as the test).
pub const PHOTO_SEED: u64 = 101;
/// χ²₂(0.95) = 2 ln 20: the squared radius of a 95 % ellipse of a known 2-D Gaussian.
pub const CHI2_2_95: f64 = 5.991_464_547_107_979;

/// What to measure.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct CoverageSettings {
    /// Bundled scenes (file stems).
    pub scenes: Vec<String>,
    /// Views of each scene used (its first N).
    pub views: usize,
    /// Photo seeds per scene.
    pub seeds: usize,
    /// Twins per photo set.
    pub runs: usize,
}

/// One parameter of one seed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParameterCoverage {
    /// Its name.
    pub name: String,
    /// The calibration's estimate minus the scene's true value.
    pub actual: f64,
    /// The twin's 95 % prediction interval of that error.
    pub interval95: [f64; 2],
    /// Whether `actual` lies inside it.
    pub inside: bool,
    /// The calibration's σ.
    pub sigma: Option<f64>,
    /// Whether |actual| ≤ 1.96σ.
    pub inside_sigma: Option<bool>,
}

/// One (scene, photo seed).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CoveragePoint {
    /// The scene.
    pub scene: String,
    /// The photos' noise seed.
    pub seed: u64,
    /// Boards found in the photos, of the views.
    pub boards: [usize; 2],
    /// Twins rendered and calibrated.
    pub runs: [usize; 2],
    /// Every free parameter.
    pub parameters: Vec<ParameterCoverage>,
    /// Grid pixels with an actual error and a twin ellipse.
    pub pixels: usize,
    /// … of which inside the twins' 95 % prediction ellipse.
    pub pixels_inside: usize,
    /// Grid pixels with an actual error and a linearised covariance.
    pub sigma_pixels: usize,
    /// … of which inside its 95 % ellipse.
    pub sigma_pixels_inside: usize,
    /// RMS over the grid of the actual projection error (px).
    pub actual_rms_px: f64,
    /// The twin's projection error, RMS over runs and the grid (px).
    pub twin_rms_px: f64,
    /// The twin's linearised 1σ (RMS over the grid of √tr Cov, px).
    pub linearised_rms_px: f64,
    /// The twin's verdict.
    pub verdict: String,
    /// Wall time of this seed (s).
    pub seconds: f64,
    /// Why it could not be measured, if so.
    pub failure: Option<String>,
}

/// The whole measurement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TwinCoverage {
    /// What was measured.
    pub settings: CoverageSettings,
    /// One point per (scene, seed).
    pub points: Vec<CoveragePoint>,
    /// Wall time (s).
    pub seconds: f64,
}

/// Inside count and total of a set of checks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Count {
    /// Inside.
    pub inside: usize,
    /// Checked.
    pub total: usize,
}

impl Count {
    /// inside / total (NaN when nothing was checked).
    #[must_use]
    pub fn fraction(&self) -> f64 {
        if self.total == 0 {
            f64::NAN
        } else {
            self.inside as f64 / self.total as f64
        }
    }

    fn add(&mut self, inside: bool) {
        self.inside += usize::from(inside);
        self.total += 1;
    }
}

impl TwinCoverage {
    /// The parameters' names in the order first met.
    #[must_use]
    pub fn parameter_names(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for p in self.points.iter().flat_map(|p| &p.parameters) {
            if !names.contains(&p.name) {
                names.push(p.name.clone());
            }
        }
        names
    }

    /// The (twin, ±1.96σ) coverage of parameter `name` over the seeds of `scene` (`None`: every
    /// scene).
    #[must_use]
    pub fn parameter_coverage(&self, name: Option<&str>, scene: Option<&str>) -> [Count; 2] {
        let mut c = [Count::default(); 2];
        for point in self.points_of(scene) {
            for p in point
                .parameters
                .iter()
                .filter(|p| name.is_none_or(|n| p.name == n))
            {
                c[0].add(p.inside);
                if let Some(s) = p.inside_sigma {
                    c[1].add(s);
                }
            }
        }
        c
    }

    /// The (twin, linearised) pixel coverage over the seeds of `scene` (`None`: every scene).
    #[must_use]
    pub fn pixel_coverage(&self, scene: Option<&str>) -> [Count; 2] {
        let mut c = [Count::default(); 2];
        for p in self.points_of(scene) {
            c[0].inside += p.pixels_inside;
            c[0].total += p.pixels;
            c[1].inside += p.sigma_pixels_inside;
            c[1].total += p.sigma_pixels;
        }
        c
    }

    fn points_of<'a>(&'a self, scene: Option<&'a str>) -> impl Iterator<Item = &'a CoveragePoint> {
        self.points
            .iter()
            .filter(move |p| p.failure.is_none() && scene.is_none_or(|s| p.scene == s))
    }
}

/// The first `n` photo seeds ([`PHOTO_SEED`]).
fn photo_seeds(n: usize) -> impl Iterator<Item = u64> {
    (1..=n as u64).map(|k| PHOTO_SEED * k)
}

/// The bundled scene `name`, its first `views` views, with [`NOISE_SCENE`]'s sensor if it has
/// no noise of its own.
fn coverage_scene(calib_data: &Path, name: &str, views: usize) -> Result<Scene, ReportError> {
    let load = |n: &str| {
        let path = calib_data.join(format!("scenes/{n}.toml"));
        load_scene(&path).map_err(|e| ReportError::Scene(n.to_owned(), e.to_string()))
    };
    let mut scene = load(name)?;
    scene.views.truncate(views);
    if scene.sensor.is_noiseless() {
        let noisy = load(NOISE_SCENE)?;
        scene.sensor = noisy.sensor;
    }
    Ok(scene)
}

/// The photos of `scene` with noise `seed` written into `dir`, detected and calibrated.
fn photos(scene: &Scene, seed: u64, dir: &Path) -> Result<(CornersFile, Calibration), String> {
    let renderer = Renderer::new(scene)
        .map_err(|e| e.to_string())?
        .with_noise_seed(seed);
    let board = BoardSize::new(scene.board.cols, scene.board.rows).map_err(|e| e.to_string())?;
    let mut detector = Detector::new(DetectorSettings::default());
    let mut images = Vec::new();
    for k in 0..scene.views.len() {
        let view = renderer
            .render_view(k, &|_| {})
            .map_err(|e| e.to_string())?;
        let path = dir.join(format!("photo_{k:03}.png"));
        view.save_png(&path).map_err(|e| e.to_string())?;
        images.push(ImageEntry {
            image: path.display().to_string(),
            image_size: Some([scene.camera.width, scene.camera.height]),
            outcome: detector.detect(&view.to_grey(), board),
        });
    }
    let corners = CornersFile { board, images };
    let (obs, _) =
        Observations::from_corners_file(&corners, scene.board.square).map_err(|e| e.to_string())?;
    let options = CalibrationOptions {
        model: scene.camera.camera.model(),
        ..CalibrationOptions::default()
    };
    let cal = calibrate(&obs, &options).map_err(|e| e.to_string())?;
    Ok((corners, cal))
}

/// One (scene, seed): photos, calibration, twin, and the checks (module docs).
fn measure_seed(
    scene_name: &str,
    scene: &Scene,
    seed: u64,
    runs: usize,
    dir: &Path,
) -> Result<CoveragePoint, String> {
    let started = Instant::now();
    let (corners, cal) = photos(scene, seed, dir)?;
    let camera = CameraFile::from_calibration(&cal);
    let board = corners.board;
    let poses = CalibrationPoses::from_calibration(&cal, board, scene.board.square);
    let inputs = TwinInputs::new(camera, Some(poses), &corners).map_err(|e| e.to_string())?;
    let photo_paths = inputs
        .views
        .iter()
        .map(|v| Some(std::path::PathBuf::from(&v.image)))
        .collect();
    let inputs = inputs.with_photos(photo_paths);
    let options = TwinOptions {
        runs,
        seed: seed + 1,
    };
    let twin = crate::twin::run(&inputs, &options, &dir.join("twin.toml"), &|_| {})
        .map_err(|e| e.to_string())?;

    let truth = raw_parameters(&scene.camera.camera);
    let parameters = twin
        .parameters
        .iter()
        .filter_map(|p| {
            let i = twin.reference.names.iter().position(|n| *n == p.name)?;
            let actual = cal.value_of(p.name)? - truth.get(i)?;
            let sigma = cal.stddev_of(p.name).filter(|s| *s > 0.0);
            Some(ParameterCoverage {
                name: p.name.to_owned(),
                actual,
                interval95: p.interval95,
                inside: p.interval95[0] <= actual && actual <= p.interval95[1],
                sigma,
                inside_sigma: sigma.map(|s| actual.abs() <= Z95 * s),
            })
        })
        .collect();

    // The actual error at each grid pixel: the scene's camera and poses against the
    // calibration's; the twins' errors: the twin's truth against each run.
    let grid = ComparisonGrid::for_image(cal.image_size);
    let pixels: Vec<[f64; 2]> = grid.pixels().map(|p| [p.x, p.y]).collect();
    let photo_names: Vec<String> = corners.images.iter().map(|e| e.image.clone()).collect();
    let scene_truth = truth_state(truth, scene);
    let (actual, _) = pixel_errors(
        &scene_truth,
        &photo_names,
        scene.board.square,
        &cal,
        &pixels,
    )
    .map_err(|e| e.to_string())?;
    let twin_truth = twin.truth();
    let names: Vec<String> = twin.inputs.views.iter().map(|v| v.image.clone()).collect();
    let mut per_run = Vec::new();
    for run in twin.calibrations() {
        let (e, _) = pixel_errors(&twin_truth, &names, twin.inputs.square, run, &pixels)
            .map_err(|e| e.to_string())?;
        per_run.push(e);
    }
    let covariances = pixel_covariances(&cal, &pixels, None).map_err(|e| e.to_string())?;
    let (mut pixels_checked, mut pixels_inside) = (0, 0);
    let (mut sigma_pixels, mut sigma_inside) = (0, 0);
    let (mut actual2, mut actual_n) = (0.0, 0usize);
    for (i, a) in actual.iter().enumerate() {
        let Some(a) = a else { continue };
        actual2 += a[0] * a[0] + a[1] * a[1];
        actual_n += 1;
        let draws: Vec<[f64; 2]> = per_run.iter().filter_map(|e| e[i]).collect();
        if let Some(inside) = inside_prediction_ellipse(&draws, *a) {
            pixels_checked += 1;
            pixels_inside += usize::from(inside);
        }
        if let Some(c) = covariances[i]
            && let Some(ci) = c.try_inverse()
        {
            let d2 = a[0] * (ci[(0, 0)] * a[0] + ci[(0, 1)] * a[1])
                + a[1] * (ci[(1, 0)] * a[0] + ci[(1, 1)] * a[1]);
            sigma_pixels += 1;
            sigma_inside += usize::from(d2 <= CHI2_2_95);
        }
    }
    let found = corners.images.iter().filter(|e| e.outcome.is_ok()).count();
    Ok(CoveragePoint {
        scene: scene_name.to_owned(),
        seed,
        boards: [found, scene.views.len()],
        runs: [twin.outcomes.len(), twin.calibrations().len()],
        parameters,
        pixels: pixels_checked,
        pixels_inside,
        sigma_pixels,
        sigma_pixels_inside: sigma_inside,
        actual_rms_px: (actual2 / actual_n.max(1) as f64).sqrt(),
        twin_rms_px: twin.projection.rms,
        linearised_rms_px: twin.projection.linearised_rms,
        verdict: twin.verdict,
        seconds: started.elapsed().as_secs_f64(),
        failure: None,
    })
}

/// Measures every (scene, seed) of `settings` (module docs), writing the photos into a
/// directory made inside `work` (removed afterwards); `progress` gets a line per scene.
///
/// # Errors
/// [`ReportError::Scene`] when a scene cannot be loaded, [`ReportError::Io`] when the photos'
/// directory cannot be made. A seed that fails is recorded with its reason.
pub fn measure(
    calib_data: &Path,
    settings: &CoverageSettings,
    work: &Path,
    mut progress: impl FnMut(&str),
) -> Result<TwinCoverage, ReportError> {
    let started = Instant::now();
    let staging =
        crate::atomic_write::StagingDir::new(work, "twin-photos").map_err(super::write_error)?;
    let mut points = Vec::new();
    for name in &settings.scenes {
        progress(&format!(
            "twin coverage: {name}, {} seeds × {} twins",
            settings.seeds, settings.runs
        ));
        let scene = coverage_scene(calib_data, name, settings.views)?;
        for seed in photo_seeds(settings.seeds) {
            let dir = staging.path().join(format!("{name}-{seed}"));
            std::fs::create_dir_all(&dir)
                .map_err(|e| ReportError::Io(dir.display().to_string(), e))?;
            let seed_started = Instant::now();
            let point =
                measure_seed(name, &scene, seed, settings.runs, &dir).unwrap_or_else(|failure| {
                    CoveragePoint {
                        scene: name.clone(),
                        seed,
                        boards: [0, scene.views.len()],
                        runs: [settings.runs, 0],
                        parameters: Vec::new(),
                        pixels: 0,
                        pixels_inside: 0,
                        sigma_pixels: 0,
                        sigma_pixels_inside: 0,
                        actual_rms_px: f64::NAN,
                        twin_rms_px: f64::NAN,
                        linearised_rms_px: f64::NAN,
                        verdict: String::new(),
                        seconds: seed_started.elapsed().as_secs_f64(),
                        failure: Some(failure),
                    }
                });
            points.push(point);
        }
    }
    drop(staging);
    Ok(TwinCoverage {
        settings: settings.clone(),
        points,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// A fraction as "inside/total = percent" ("—" when nothing was checked).
fn coverage_cell(c: Count) -> String {
    if c.total == 0 {
        "—".to_owned()
    } else {
        format!("{}/{} = {:.1} %", c.inside, c.total, 100.0 * c.fraction())
    }
}

/// The report's section: the method, the coverage table per parameter and scene, the
/// projection coverage, and each seed's figures and cost.
#[must_use]
pub fn markdown(t: &TwinCoverage) -> String {
    use std::fmt::Write as _;
    let s_ = &t.settings;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<a id=\"twin-coverage\"></a>\n## Twin coverage: does `obscura twin` predict the actual error?\n\n\
         Each bundled scene below ({} views, a scene without sensor noise given {NOISE_SCENE}'s \
         sensor) rendered with the photo seeds {} and treated as photos: \
         detected, calibrated in the scene's model, and the twin of that calibration made with \
         {} twins (`obscura::twin`). The twin never sees the scene. A parameter is covered when \
         its actual error against the scene's truth lies in the twin's 95 % prediction \
         interval (bias ± t·spread·√(1 + 1/R)); a grid pixel ({}-column comparison grid, points \
         at infinity, through the boards' frames) when its actual projection error lies in the \
         95 % prediction ellipse of the twins' errors there. Beside each, the coverage of the \
         calibration's own σ (±1.96σ; the 95 % ellipse of the linearised covariance): what a \
         user who trusts σ gets. 95 % is the target of both; the pixels of one seed move \
         together, so the per-seed rows say more than the pooled fraction. The photos are \
         rendered, so they have neither JPEG compression nor demosaicing — which the twin does \
         not model either (README, `obscura twin`).\n",
        s_.views,
        photo_seeds(s_.seeds)
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        s_.runs,
        crate::compare::GRID_COLS
    );
    let _ = write!(s, "| parameter |");
    for scene in &s_.scenes {
        let _ = write!(s, " twin covers, {scene} |");
    }
    let _ = writeln!(s, " twin covers, all | ±1.96σ covers, all |");
    let _ = write!(s, "|---|");
    for _ in &s_.scenes {
        let _ = write!(s, "---:|");
    }
    let _ = writeln!(s, "---:|---:|");
    let mut row = |label: &str, counts: &dyn Fn(Option<&str>) -> [Count; 2]| {
        let _ = write!(s, "| {label} |");
        for scene in &s_.scenes {
            let _ = write!(s, " {} |", coverage_cell(counts(Some(scene))[0]));
        }
        let all = counts(None);
        let _ = writeln!(
            s,
            " {} | {} |",
            coverage_cell(all[0]),
            coverage_cell(all[1])
        );
    };
    for name in t.parameter_names() {
        row(&name, &|scene| t.parameter_coverage(Some(&name), scene));
    }
    row("**every parameter**", &|scene| {
        t.parameter_coverage(None, scene)
    });
    row("**projection (grid pixels)**", &|scene| {
        t.pixel_coverage(scene)
    });
    let _ = writeln!(
        s,
        "\n| scene | seed | boards | twins | params covered | pixels covered | pixels in σ's ellipse | actual RMS px | twins' RMS px | linearised σ RMS px | verdict | s |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|"
    );
    let fmt = super::table::format_number;
    for p in &t.points {
        if let Some(f) = &p.failure {
            let _ = writeln!(
                s,
                "| {} | {} | — | — | — | — | — | — | — | — | failed: {f} | {} |",
                p.scene,
                p.seed,
                fmt(p.seconds)
            );
            continue;
        }
        let params = Count {
            inside: p.parameters.iter().filter(|q| q.inside).count(),
            total: p.parameters.len(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {}/{} | {}/{} | {} | {} | {} | {} | {} | {} | {} | {} |",
            p.scene,
            p.seed,
            p.boards[0],
            p.boards[1],
            p.runs[1],
            p.runs[0],
            coverage_cell(params),
            coverage_cell(Count {
                inside: p.pixels_inside,
                total: p.pixels
            }),
            coverage_cell(Count {
                inside: p.sigma_pixels_inside,
                total: p.sigma_pixels
            }),
            fmt(p.actual_rms_px),
            fmt(p.twin_rms_px),
            fmt(p.linearised_rms_px),
            p.verdict,
            fmt(p.seconds)
        );
    }
    let _ = writeln!(
        s,
        "\nCost: {:.1} s for {} photo sets × {} twins ({:.1} s per set).\n",
        t.seconds,
        t.points.len(),
        s_.runs,
        t.seconds / t.points.len().max(1) as f64
    );
    s
}

//! `obscura twin` against a world whose truth is known (issue 16 part 2, check (a)): a bundled
//! scene is rendered with a noise seed and its images treated as photos — detected, calibrated
//! (opencv5, the scene's model), the calibration's camera.json with its poses written — and the
//! twin made of that calibration and those photos. The twin renders the *calibration's* world,
//! not the scene's; what it predicts is the distribution of a calibration's error under the
//! photos' conditions. The check: the calibration's actual error against the scene's real
//! truth lies inside the twin's 95 % prediction interval (bias ± t·spread·√(1 + 1/R)) for at
//! least 90 % of the (parameter, photo seed) pairs. Photos from 3 seeds × 9 free parameters:
//! 27 pairs, at most 2 outside.
//!
//! The scene is `noisy-lowlight` (shot and read noise, a directional light: the noise is what
//! moves the calibration, so the twin has something to predict), its first 8 views (to keep
//! the test at ≈ 30 s in the dev profile on 2 cores); 6 twins per photo set.
//!
//! Also: the verdict's "σ underestimates it by Z×" has Z = the twins' projection error over
//! the linearised 1σ of the photos' own calibration (recomputed here from its covariance), and
//! the parameters' σ is that calibration's; the twin's scene file reads back as the scene
//! rendered, its effects list what the photos show (noise rendered, the board grey), and the
//! `--json` document has the fields the CLI promises.

use std::path::{Path, PathBuf};

use obscura::calibrate::uncertainty::pixel_covariances;
use obscura::calibrate::{Calibration, CalibrationOptions, Observations, calibrate};
use obscura::compare::ComparisonGrid;
use obscura::detect::{Detector, DetectorSettings};
use obscura::formats::camera_json::{CalibrationPoses, CameraFile};
use obscura::formats::corners_json::{CornersFile, ImageEntry};
use obscura::render::Renderer;
use obscura::scene::{Scene, load_scene};
use obscura::twin::inputs::{TwinInputs, match_photos};
use obscura::twin::summary::RESIDUAL_MISMATCH;
use obscura::twin::{TwinOptions, run};

/// The bundled scene treated as photos.
const SCENE: &str = "noisy-lowlight";
/// Its views used (the first N).
const VIEWS: usize = 8;
/// Noise seeds of the "photos".
const PHOTO_SEEDS: [u64; 3] = [101, 202, 303];
/// Twins per photo set.
const RUNS: usize = 6;
/// Least fraction of (parameter, seed) pairs whose actual error the twin's 95 % interval
/// covers.
const MIN_COVERAGE: f64 = 0.90;

fn scene() -> Scene {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../calib-data/scenes/{SCENE}.toml"));
    let mut s = load_scene(&path).expect("bundled scene");
    s.views.truncate(VIEWS);
    s
}

/// The scene's true raw intrinsics `[fx, fy, cx, cy, skew, d…]`.
fn truth(s: &Scene) -> Vec<f64> {
    let p = &s.camera.camera.pinhole;
    let mut v = vec![p.fx(), p.fy(), p.cx(), p.cy(), p.skew()];
    v.extend(s.camera.camera.coefficients());
    v
}

/// Renders the scene with `seed` into `dir` as PNGs, detects and calibrates: the photos'
/// corners, the calibration's camera file with its poses, and the calibration.
fn photos(
    s: &Scene,
    seed: u64,
    dir: &Path,
) -> (CornersFile, CameraFile, CalibrationPoses, Calibration) {
    let renderer = Renderer::new(s).expect("renderer").with_noise_seed(seed);
    let mut detector = Detector::new(DetectorSettings::default());
    let board = obscura::detect::BoardSize::new(s.board.cols, s.board.rows).expect("board");
    let mut images = Vec::new();
    for k in 0..s.views.len() {
        let view = renderer.render_view(k, &|_| {}).expect("render");
        let path: PathBuf = dir.join(format!("photo_{k:03}.png"));
        view.save_png(&path).expect("png");
        let grey = view.to_grey();
        images.push(ImageEntry {
            image: path.display().to_string(),
            image_size: Some([s.camera.width, s.camera.height]),
            outcome: detector.detect(&grey, board),
        });
    }
    let corners = CornersFile { board, images };
    let (obs, _) = Observations::from_corners_file(&corners, s.board.square).expect("obs");
    let cal = calibrate(&obs, &CalibrationOptions::default()).expect("calibration");
    let camera = CameraFile::from_calibration(&cal);
    let poses = CalibrationPoses::from_calibration(&cal, board, s.board.square);
    (corners, camera, poses, cal)
}

/// The linearised 1σ of `cal` over the twin's comparison grid, computed here from its own
/// covariance: RMS over the grid of √tr Cov(q) (px), the RMS length of the 2-D error σ
/// predicts.
fn linearised_rms(cal: &Calibration) -> f64 {
    let grid = ComparisonGrid::for_image(cal.image_size);
    let pixels: Vec<[f64; 2]> = grid.pixels().map(|p| [p.x, p.y]).collect();
    let covs = pixel_covariances(cal, &pixels, None).expect("covariances");
    let traces: Vec<f64> = covs
        .iter()
        .flatten()
        .map(|c| c[(0, 0)] + c[(1, 1)])
        .collect();
    assert_eq!(
        traces.len(),
        pixels.len(),
        "every grid pixel has a covariance"
    );
    (traces.iter().sum::<f64>() / traces.len() as f64).sqrt()
}

/// The ratio a verdict prints: `(true, Z)` for "…; σ underestimates it by Z×", `(false, 1/Z)`
/// for "…; σ overestimates it by 1/Z×".
fn verdict_ratio(verdict: &str) -> (bool, f64) {
    let number = |after: &str| -> Option<f64> {
        let rest = verdict.split(after).nth(1)?;
        rest.strip_suffix('×')?.parse().ok()
    };
    number("σ underestimates it by ")
        .map(|v| (true, v))
        .or_else(|| number("σ overestimates it by ").map(|v| (false, v)))
        .unwrap_or_else(|| panic!("no ratio in {verdict}"))
}

#[test]
fn the_twins_interval_covers_the_actual_error() {
    let s = scene();
    let truth = truth(&s);
    let names = ["fx", "fy", "cx", "cy", "skew", "k1", "k2", "p1", "p2", "k3"];
    let (mut inside, mut total) = (0usize, 0usize);
    let mut lines = Vec::new();
    for seed in PHOTO_SEEDS {
        let dir = tempfile::tempdir().expect("tempdir");
        let (corners, camera, poses, cal) = photos(&s, seed, dir.path());
        let inputs = TwinInputs::new(camera.clone(), Some(poses), &corners).expect("inputs");
        let (found, unmatched) = match_photos(&inputs.views, &[], dir.path());
        assert!(unmatched.is_empty() && found.iter().all(Option::is_some));
        let inputs = inputs.with_photos(found);
        let options = TwinOptions {
            runs: RUNS,
            seed: seed + 1,
        };
        let scene_path = dir.path().join("twin.toml");
        let twin = run(&inputs, &options, &scene_path, &|_| {}).expect("twin");

        // What the photos show: noise, a grey board; the scene file is what was rendered.
        let e = &twin.effects.photometric;
        assert!(e.noise.rendered, "noise not rendered: {:?}", e.noise);
        assert!(!e.colour.rendered_rgb);
        let reread = obscura::scene::parse_scene(&twin.scene_text, &scene_path).expect("reread");
        assert_eq!(reread.views.len(), VIEWS);
        assert_eq!(reread.camera.camera, twin.scene.camera.camera);
        assert_eq!(twin.calibrations().len(), RUNS, "every twin calibrates");
        // The twin of a rendered world renders everything that world has: its corners fit as
        // well as the "photos'" (no warning).
        let r = &twin.residuals;
        assert!(
            r.warning.is_none() && r.ratio > 1.0 / RESIDUAL_MISMATCH,
            "{r:?}"
        );

        // Every free parameter of the calibration is summed up, and its actual error checked.
        let cal_raw: Vec<f64> = camera
            .pinhole
            .iter()
            .chain(&camera.distortion)
            .copied()
            .collect();
        assert_eq!(twin.parameters.len(), 9, "{:?}", twin.parameters);
        for p in &twin.parameters {
            let i = names.iter().position(|n| *n == p.name).expect("known name");
            let actual = cal_raw[i] - truth[i];
            let covered = p.interval95[0] <= actual && actual <= p.interval95[1];
            inside += usize::from(covered);
            total += 1;
            assert!(p.spread > 0.0 && p.spread.is_finite(), "{}: {p:?}", p.name);
            lines.push(format!(
                "seed {seed} {:<3} actual {actual:+.3e} in [{:+.3e}, {:+.3e}]{} (σ {:.2e}, spread {:.2e})",
                p.name,
                p.interval95[0],
                p.interval95[1],
                if covered { "" } else { "  OUTSIDE" },
                p.sigma.unwrap_or(f64::NAN),
                p.spread
            ));
        }

        // The projection error and the linearised uncertainty are finite and positive; the
        // verdict says both.
        let pr = &twin.projection;
        assert!(
            pr.rms > 0.0 && pr.worst >= pr.rms && pr.linearised_rms > 0.0,
            "{pr:?}"
        );
        assert!(
            twin.verdict.starts_with("your calibration is good to "),
            "{}",
            twin.verdict
        );
        // The verdict's σ is the original calibration's: its Z is the twins' projection error
        // (RMS over runs and the grid) over the linearised 1σ of the photos' own calibration,
        // computed here from that calibration's covariance — not the twins' spread over
        // itself, nor the re-calibration's unless it is the same calibration.
        let original = linearised_rms(&cal);
        assert!(
            (pr.linearised_rms - original).abs() <= 1e-3 * original,
            "linearised {} px, the calibration's own {original} px",
            pr.linearised_rms
        );
        let expected = pr.rms / original;
        let (under, printed) = verdict_ratio(&twin.verdict);
        assert_eq!(under, expected >= 1.0, "{expected}: {}", twin.verdict);
        let expected_printed = if under { expected } else { 1.0 / expected };
        // Two decimals, and the 1e-3 the linearised values may differ by.
        assert!(
            (printed - expected_printed).abs() <= 0.005 + 2e-3 * expected_printed,
            "verdict {printed}, twins' RMS / the calibration's σ = {expected}: {}",
            twin.verdict
        );
        // The parameters' σ is the calibration's too.
        for p in &twin.parameters {
            let sigma = cal.stddev_of(p.name).expect("σ of a free parameter");
            let reported = p.sigma.expect("σ reported");
            assert!(
                (reported - sigma).abs() <= 1e-9 * sigma,
                "{}: σ {reported} reported, the calibration's {sigma}",
                p.name
            );
        }
        let json: serde_json::Value =
            serde_json::from_str(&obscura::twin::output::to_json(&twin, None)).expect("json");
        assert_eq!(json["runs"], RUNS);
        for key in ["bias", "spread", "sigma"] {
            assert!(
                json["parameters"]["fx"][key].is_number(),
                "{key}: {}",
                json["parameters"]
            );
        }
        assert!(json["projection_error_px"]["rms"].is_number());
        assert!(json["projection_error_px"]["worst"].is_number());
        assert!(json["effects"].is_object() && json["verdict"].is_string());
        lines.push(format!("seed {seed}: {}", twin.verdict));
    }
    let coverage = inside as f64 / total as f64;
    eprintln!(
        "{}\ncoverage {inside}/{total} = {coverage:.3}",
        lines.join("\n")
    );
    assert!(
        coverage >= MIN_COVERAGE,
        "the twin's 95 % interval covers {inside} of {total} actual errors:\n{}",
        lines.join("\n")
    );
}

/// Runs the `obscura` binary in `dir` with `args`: (exit code, standard error).
fn obscura(dir: &Path, args: &[&str]) -> (i32, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_obscura"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("obscura runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The CLI's refusals, each before any work, with the exit codes of `obscura::exit_code`.
#[test]
fn bad_twin_arguments_and_inputs_exit_with_their_codes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let corners =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../calib-data/calibrate/right_corners.json");
    let corners = corners.to_str().expect("utf-8 path");
    // A camera whose view is not in the corners.
    let camera = r#"{ "format": "obscura-camera", "version": 1, "model": "opencv5",
        "image_size": [640, 480], "fx": 537.8, "fy": 537.2, "cx": 327.2, "cy": 249.1,
        "skew": 0.0, "distortion": [-0.296, 0.143, -5.9e-4, 4.5e-4, -0.06],
        "board": { "inner_corners": [9, 6], "square_size": 1.0 },
        "views": [ { "image": "missing.jpg", "rvec": [0.1, 0.2, 0.3], "tvec": [-4.0, -3.0, 15.0] } ] }"#;
    std::fs::write(d.join("camera.json"), camera).expect("camera");
    let base = [
        "twin",
        "--camera",
        "camera.json",
        "--corners",
        corners,
        "--out",
        "out",
    ];

    let (code, err) = obscura(d, &[&base[..], &["--runs", "1"]].concat());
    assert_eq!(code, 2, "{err}");
    let (code, err) = obscura(
        d,
        &[
            "twin",
            "--camera",
            "nope.json",
            "--corners",
            corners,
            "--out",
            "out",
        ],
    );
    assert_eq!(code, 3, "{err}");
    let (code, err) = obscura(d, &base);
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("missing.jpg") && err.contains("no board in corners.json"),
        "{err}"
    );
    // An existing scene file is not replaced without --force, and nothing runs.
    std::fs::create_dir(d.join("out")).expect("out");
    std::fs::write(d.join("out/twin.toml"), "mine").expect("existing");
    let (code, err) = obscura(d, &base);
    assert_eq!(code, 6, "{err}");
    assert_eq!(
        std::fs::read_to_string(d.join("out/twin.toml")).expect("kept"),
        "mine"
    );
}

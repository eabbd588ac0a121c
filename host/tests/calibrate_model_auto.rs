//! `--model auto` (obscura::calibrate::model_choice): the lens model chosen by held-out-view
//! error, on data whose lens is known.
//!
//! Expectations checked:
//! * synthetic barrel data from an OpenCV model (opencv5 truth) → an OpenCV model, and on
//!   opencv4 truth (no k3, nothing beyond) → opencv4: the over-fit guard keeps the simplest
//!   model that predicts held-out views as well as the best;
//! * synthetic fisheye data (KB4 truth, ≈ 118° across) → kb4;
//! * the bundled photos' corners (calib-data/calibrate/right_corners.json, a pinhole-like
//!   640×480 lens) → an OpenCV model;
//! * the chosen model's held-out RMS is within the over-fit margin of the lowest, and no
//!   model with fewer parameters is;
//! * on the bundled scenes (rendered, detected, calibrated through the binary): the default
//!   scene (opencv5 barrel) → an OpenCV model, wide-fisheye (KB4) → kb4.

mod calibrate_common;

use std::process::Command;

use calibrate_common::{observations_f32, workspace};
use obscura::calibrate::model_choice::{ModelSelection, OVERFIT_MARGIN, select_model, to_text};
use obscura::calibrate::synthetic::{Scene, SceneOptions};
use obscura::calibrate::{CalibrationOptions, Observations};
use obscura_core::camera::distortion::LensModel;

const OPENCV: [&str; 4] = ["opencv4", "opencv5", "opencv8", "opencv12"];

fn select(obs: &Observations) -> ModelSelection {
    let s = select_model(obs, &CalibrationOptions::default(), &|line| {
        eprintln!("{line}")
    })
    .expect("model auto");
    eprint!("{}", to_text(&s));
    check_rule(&s);
    s
}

/// The chosen candidate is within the margin of the best, and no simpler eligible one is.
fn check_rule(s: &ModelSelection) {
    let best = s
        .candidates
        .iter()
        .filter_map(|c| c.held_out_rms_px)
        .fold(f64::INFINITY, f64::min);
    let chosen: Vec<_> = s.candidates.iter().filter(|c| c.chosen).collect();
    assert_eq!(chosen.len(), 1);
    let c = chosen[0];
    assert_eq!(c.model, s.chosen);
    assert_eq!(s.calibration.model.name(), s.chosen);
    let e = c.held_out_rms_px.expect("chosen is scored");
    assert!(e <= best * (1.0 + OVERFIT_MARGIN));
    for o in s.candidates.iter().filter(|o| o.n_params < c.n_params) {
        if let Some(x) = o.held_out_rms_px {
            assert!(
                x > best * (1.0 + OVERFIT_MARGIN),
                "{} should have won",
                o.model
            );
        }
    }
}

#[test]
fn opencv_barrel_data_picks_an_opencv_model() {
    let scene = Scene::generate(&SceneOptions {
        views: 20,
        noise_px: 0.2,
        seed: 11,
        ..SceneOptions::default()
    })
    .unwrap();
    let s = select(&scene.observations);
    assert!(OPENCV.contains(&s.chosen), "{}", s.chosen);
    // The chosen camera is the truth within its σ (fx, cx).
    for (i, name) in [(0, "fx"), (2, "cx")] {
        let (v, sd) = (s.calibration.intrinsics[i], s.calibration.stddev[i]);
        assert!(
            (v - scene.intrinsics[i]).abs() < 4.0 * sd,
            "{name}: {v} ± {sd}"
        );
    }
}

#[test]
fn opencv4_truth_is_not_overfitted() {
    let scene = Scene::generate(&SceneOptions {
        model: LensModel::OpenCv4,
        views: 20,
        noise_px: 0.3,
        seed: 12,
        ..SceneOptions::default()
    })
    .unwrap();
    let s = select(&scene.observations);
    assert_eq!(s.chosen, "opencv4");
    // Training RMS falls with every parameter added; held-out RMS does not.
    let rms = |m: &str| {
        let c = s.candidates.iter().find(|c| c.model == m).unwrap();
        (c.training_rms_px.unwrap(), c.held_out_rms_px.unwrap())
    };
    assert!(rms("opencv12").0 < rms("opencv4").0);
    assert!(rms("opencv12").1 > rms("opencv4").1 * (1.0 - OVERFIT_MARGIN));
}

#[test]
fn kb4_fisheye_data_picks_kb4() {
    let scene = Scene::generate(&SceneOptions {
        model: LensModel::KannalaBrandt4,
        intrinsics: Some(vec![
            380.0, 381.0, 641.3, 478.6, 0.0, 0.02, -0.004, 0.001, -1e-4,
        ]),
        views: 24,
        noise_px: 0.2,
        seed: 3,
        distance: [0.3, 0.6],
        ..SceneOptions::default()
    })
    .unwrap();
    let s = select(&scene.observations);
    assert_eq!(s.chosen, "kannala_brandt4");
    let kb = s
        .candidates
        .iter()
        .find(|c| c.model == "kannala_brandt4")
        .unwrap();
    // Held out, the true model leaves the noise: √2·0.2·√((2·54 − 6)/(2·54)) ≈ 0.275 px.
    let e = kb.held_out_rms_px.unwrap();
    assert!((0.25..0.32).contains(&e), "{e}");
}

#[test]
fn bundled_photos_pick_an_opencv_model() {
    let obs = observations_f32("calib-data/calibrate/right_corners.json");
    let s = select(&obs);
    assert!(OPENCV.contains(&s.chosen), "{}", s.chosen);
    assert_eq!(s.fold_rule, "leave-one-out");
    assert_eq!(s.compared_views, 13);
}

fn obscura() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_obscura"));
    c.current_dir(workspace());
    c
}

/// Renders a bundled scene, detects its boards and runs `calibrate --model auto --json`.
fn auto_on_scene(scene: &str, square: &str) -> serde_json::Value {
    let dir =
        std::env::temp_dir().join(format!("obscura-model-auto-{}-{scene}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let images = dir.join("images");
    let run = |c: &mut Command| {
        let out = c.output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        out
    };
    run(obscura()
        .arg("render")
        .arg(format!("calib-data/scenes/{scene}.toml"))
        .arg("--out")
        .arg(&images));
    let mut pngs: Vec<_> = std::fs::read_dir(&images)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "png"))
        .collect();
    pngs.sort();
    let corners = dir.join("corners.json");
    run(obscura()
        .arg("detect")
        .args(&pngs)
        .args(["--board", "9x6", "--quiet", "--out"])
        .arg(&corners));
    let out = run(obscura()
        .args(["calibrate", "--corners"])
        .arg(&corners)
        .args(["--square", square, "--model", "auto", "--json", "--quiet"]));
    let _ = std::fs::remove_dir_all(&dir);
    serde_json::from_slice(&out.stdout).unwrap()
}

fn candidate_table(doc: &serde_json::Value) -> String {
    doc["model_selection"]["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| format!("{} {} {}", c["model"], c["held_out_rms_px"], c["chosen"]))
        .collect::<Vec<_>>()
        .join("; ")
}

#[test]
fn bundled_default_scene_picks_an_opencv_model() {
    let doc = auto_on_scene("default", "0.035");
    let chosen = doc["model_selection"]["chosen"].as_str().unwrap();
    eprintln!("default: chose {chosen}: {}", candidate_table(&doc));
    assert!(OPENCV.contains(&chosen), "{chosen}");
    assert_eq!(doc["model"].as_str().unwrap(), chosen);
    // The scene's truth: fx = fy = 800.
    assert!((doc["fx"].as_f64().unwrap() - 800.0).abs() < 0.5);
}

#[test]
fn bundled_wide_fisheye_scene_picks_kb4() {
    let doc = auto_on_scene("wide-fisheye", "0.03");
    let chosen = doc["model_selection"]["chosen"].as_str().unwrap();
    eprintln!("wide-fisheye: chose {chosen}: {}", candidate_table(&doc));
    assert_eq!(chosen, "kannala_brandt4");
    assert_eq!(doc["model"].as_str().unwrap(), "kannala_brandt4");
    // The scene's truth: fx = 470.
    assert!((doc["fx"].as_f64().unwrap() - 470.0).abs() < 0.5);
}

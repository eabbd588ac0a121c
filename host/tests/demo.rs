//! `obscura demo` end to end on the bundled default scene: the rendered truth is recovered by
//! the detector and the calibrator (ground truth is the scene file's camera), and the command
//! line writes files the rest of the tool reads back.

use std::process::Command;

use obscura::demo::{self, DemoOptions, DemoProgress};
use obscura::formats::camera_json::parse_camera;
use obscura::formats::corners_json::read_corners;
use obscura::formats::truth_json::read_truth;

/// The detector's target on the clean default scene (issue: ≤ 0.03 px RMS).
const DETECTION_RMS_PX: f64 = 0.03;

#[test]
fn demo_recovers_the_default_camera_within_its_own_uncertainty() {
    let scene = demo::default_scene().expect("bundled scene");
    let mut options = DemoOptions::for_scene(&scene);
    options.view_step = 2; // 10 of 20 views: this test runs in an unoptimised build
    let stages = std::sync::Mutex::new(Vec::new());
    let r = demo::run(&scene, &options, &|p| {
        if let Ok(mut s) = stages.lock() {
            s.push(p);
        }
    })
    .expect("demo");
    let stages = stages.into_inner().expect("progress");
    assert_eq!(
        stages
            .iter()
            .filter(|p| matches!(p, DemoProgress::Rendered { .. }))
            .count(),
        10
    );
    assert!(stages.contains(&DemoProgress::Calibrating));

    assert_eq!(r.views.len(), 10);
    assert!(
        r.detections.iter().all(|e| e.outcome.is_ok()),
        "a board was not found"
    );
    assert_eq!(r.detection.corners, 10 * 54);
    assert!(r.detection.rms_px <= DETECTION_RMS_PX, "{:?}", r.detection);

    // The truth column is the scene file's camera.
    let truth = scene.camera.camera;
    let fx = r.parameters.iter().find(|p| p.name == "fx").expect("fx");
    assert_eq!(fx.reference, truth.pinhole.fx());
    for p in &r.parameters {
        if let Some(z) = p.difference_in_sigma() {
            eprintln!("{}: error {:+.3e} = {z:+.2} σ", p.name, p.difference());
            if ["fx", "fy", "cx", "cy"].contains(&p.name) {
                assert!(z.abs() <= 3.0, "{} is {z:.2} σ off", p.name);
            }
        }
    }
    // Over the whole image (corners included, where no board was seen) the recovered camera
    // puts every true ray within a fraction of a pixel.
    assert_eq!(r.projection.skipped(), 0);
    assert!(r.projection.errors.max < 0.5, "{:?}", r.projection);
    // Removing the frame rotation can only lower the least-squares figure.
    assert!(
        r.projection_aligned.errors.rms <= r.projection.errors.rms + 1e-12,
        "{:?}",
        r.projection_aligned
    );
    assert!(r.calibration.rms_px < 0.05, "{}", r.calibration.rms_px);
}

#[test]
fn demo_command_prints_the_comparison_and_writes_readable_files() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = Command::new(env!("CARGO_BIN_EXE_obscura"))
        .args(["demo", "--view-step", "4", "--out"])
        .arg(dir.path())
        .current_dir(dir.path()) // the default scene is built in: any directory works
        .output()
        .expect("run obscura");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    for needle in [
        "render",
        "detect",
        "calibrate",
        "fx",
        "k1",
        "error/σ",
        "whole image",
    ] {
        assert!(stdout.contains(needle), "no {needle:?} in\n{stdout}");
    }
    assert!(stderr.contains("calibrating"), "no progress in\n{stderr}");
    let truth = read_truth(&dir.path().join("truth.json")).expect("truth.json");
    assert_eq!(truth.views.len(), 5);
    let corners = read_corners(&dir.path().join("corners.json")).expect("corners.json");
    assert_eq!(corners.images.len(), 5);
    let text = std::fs::read_to_string(dir.path().join("camera.json")).expect("camera.json");
    let camera = parse_camera(&text).expect("camera.json parses");
    let fx = camera.pinhole().expect("pinhole").fx();
    assert!((fx - 800.0).abs() < 1.0, "{fx}");

    // A second run refuses to replace the files (exit 6) unless --force is given.
    let again = |force: bool| {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_obscura"));
        cmd.args(["demo", "--view-step", "6", "--quiet", "--out"])
            .arg(dir.path());
        if force {
            cmd.arg("--force");
        }
        cmd.output().expect("run obscura")
    };
    let refused = again(false);
    assert_eq!(
        refused.status.code(),
        Some(6),
        "{}",
        String::from_utf8_lossy(&refused.stderr)
    );
    assert_eq!(
        read_truth(&dir.path().join("truth.json"))
            .expect("kept")
            .views
            .len(),
        5
    );
    let forced = again(true);
    assert!(
        forced.status.success(),
        "{}",
        String::from_utf8_lossy(&forced.stderr)
    );
    assert_eq!(
        read_truth(&dir.path().join("truth.json"))
            .expect("replaced")
            .views
            .len(),
        4
    );
}

#[test]
fn demo_rejects_bad_options_with_a_message() {
    let out = Command::new(env!("CARGO_BIN_EXE_obscura"))
        .args(["demo", "--model", "opencv7", "--quiet"])
        .output()
        .expect("run obscura");
    assert_eq!(out.status.code(), Some(2), "usage error");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("opencv7"), "{stderr}");
    let out = Command::new(env!("CARGO_BIN_EXE_obscura"))
        .args(["demo", "--view-step", "0", "--quiet"])
        .output()
        .expect("run obscura");
    assert_eq!(out.status.code(), Some(2), "usage error");
    assert!(String::from_utf8_lossy(&out.stderr).contains("view step"));
}

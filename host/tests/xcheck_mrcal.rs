//! Obscura against mrcal (`mrcal-calibrate-cameras`, Debian's mrcal and python3-mrcal; built
//! with the test gate `mrcal`, see host/Cargo.toml). Like-for-like (regularisation, board warp and outlier rejection
//! off), the two solves put the pixels within 1e-4 px of each other across the image, on the
//! bundled photos and on the default scene. The tests fail, saying how to install it, when
//! mrcal is missing.

mod calibrate_common;

use calibrate_common::workspace;
use obscura::calibrate::lens::parse_model;
use obscura::calibrate::{CalibrationOptions, Observations, calibrate};
use obscura::formats::camera_json::CameraFile;
use obscura::formats::corners_json::read_corners;
use obscura::xcheck::compare::projection_difference;
use obscura::xcheck::mrcal::{MRCAL_INSTALL, MrcalMode, mrcal_available, run_mrcal};
use obscura::xcheck::run::plain_options;
use obscura::xcheck::scene::render_and_detect;

/// Like-for-like agreement required over the image (px).
const LIKE_FOR_LIKE_TOLERANCE_PX: f64 = 1e-4;

fn require_mrcal() {
    assert!(
        mrcal_available(),
        "mrcal-calibrate-cameras is needed for these tests: {MRCAL_INSTALL}"
    );
}

fn photo_observations() -> Observations {
    let file = read_corners(&workspace().join("calib-data/calibrate/right_corners.json"))
        .expect("corners");
    Observations::from_corners_file(&file, 1.0)
        .expect("observations")
        .0
}

/// Obscura's plain solve against mrcal like-for-like: (projection difference max px, RMS
/// relative difference).
fn like_for_like(obs: &Observations, model: &str, dir: &std::path::Path) -> (f64, f64) {
    let options = plain_options(&CalibrationOptions {
        model: parse_model(model).unwrap(),
        ..CalibrationOptions::default()
    });
    let ours = calibrate(obs, &options).expect("obscura");
    let run = run_mrcal(
        obs,
        options.model,
        ours.solver.zhang.pinhole[0],
        MrcalMode::LikeForLike,
        dir,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let d = projection_difference(&CameraFile::from_calibration(&ours), &run.camera, "mrcal")
        .expect("difference");
    let rms_rel = ((ours.rms_px - run.rms_px) / run.rms_px).abs();
    eprintln!(
        "{model}: Obscura RMS {:.12} px, mrcal {:.12} px; projection difference max {:.3e} px \
         (RMS {:.3e}) over {} grid pixels; mrcal {:.2} s",
        ours.rms_px,
        run.rms_px,
        d.errors.max,
        d.errors.rms,
        d.compared(),
        run.seconds
    );
    assert!(
        d.compared() > 700 && d.skipped() == 0,
        "{model}: grid {d:?}"
    );
    (d.errors.max, rms_rel)
}

#[test]
fn like_for_like_on_the_photos() {
    require_mrcal();
    let dir = tempfile::tempdir().expect("tempdir");
    let obs = photo_observations();
    for model in ["opencv5", "opencv4", "opencv8"] {
        let (gap, rms_rel) = like_for_like(&obs, model, &dir.path().join(model));
        assert!(gap <= LIKE_FOR_LIKE_TOLERANCE_PX, "{model}: {gap:.3e} px");
        // mrcal prints its RMS with 17 digits: the same cost.
        assert!(rms_rel < 1e-9, "{model}: RMS differs by {rms_rel:.1e}");
    }
}

#[test]
fn like_for_like_on_the_default_scene() {
    require_mrcal();
    let scene = render_and_detect(&workspace().join("calib-data/scenes/default.toml"), |_| {})
        .expect("scene");
    let (obs, _) =
        Observations::from_corners_file(&scene.corners, scene.square).expect("observations");
    let dir = tempfile::tempdir().expect("tempdir");
    let (gap, rms_rel) = like_for_like(&obs, "opencv5", dir.path());
    assert!(gap <= LIKE_FOR_LIKE_TOLERANCE_PX, "{gap:.3e} px");
    assert!(rms_rel < 1e-9, "RMS differs by {rms_rel:.1e}");
}

#[test]
fn xcheck_mrcal_end_to_end_and_obscuras_cameramodel_loads_in_mrcal() {
    require_mrcal();
    let dir = tempfile::tempdir().expect("tempdir");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_obscura"))
        .current_dir(workspace())
        .args([
            "xcheck",
            "--corners",
            "calib-data/calibrate/right_corners.json",
            "--mrcal",
            "--json",
            "--quiet",
            "--work-dir",
        ])
        .arg(dir.path())
        .output()
        .expect("run obscura");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let titles: Vec<&str> = v["comparisons"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["title"].as_str().unwrap())
        .collect();
    assert_eq!(titles, ["mrcal like-for-like", "mrcal best-practice"]);
    let max = v["comparisons"][0]["projection"]["max_px"]
        .as_f64()
        .unwrap();
    assert!(max <= LIKE_FOR_LIKE_TOLERANCE_PX, "{max}");
    assert!(dir.path().join("like-for-like/corners.vnl").is_file());
    // mrcal's own tool reads back Obscura's camera beside its own.
    let ours = dir.path().join("obscura.cameramodel");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_obscura"))
        .current_dir(workspace())
        .args([
            "calibrate",
            "--corners",
            "calib-data/calibrate/right_corners.json",
            "--square",
            "1",
            "--quiet",
            "--keep-outliers",
            "--keep-unobservable",
            "--mrcal",
        ])
        .arg(&ours)
        .output()
        .expect("run obscura calibrate");
    assert!(status.status.success());
    let py = std::process::Command::new("/usr/bin/python3")
        .args([
            "-c",
            "import sys, mrcal, numpy as np\n\
             a = mrcal.cameramodel(sys.argv[1]); b = mrcal.cameramodel(sys.argv[2])\n\
             q = np.array([[0.0, 0.0], [639.0, 479.0], [320.0, 240.0]])\n\
             d = mrcal.project(mrcal.unproject(q, *a.intrinsics()), *b.intrinsics()) - q\n\
             print(float(np.max(np.abs(d))))",
        ])
        .arg(&ours)
        .arg(dir.path().join("like-for-like/camera-0.cameramodel"))
        .output()
        .expect("python3");
    assert!(
        py.status.success(),
        "{}",
        String::from_utf8_lossy(&py.stderr)
    );
    let gap: f64 = String::from_utf8_lossy(&py.stdout)
        .trim()
        .parse()
        .expect("number");
    eprintln!("mrcal.project/unproject between Obscura's and mrcal's .cameramodel: {gap:.3e} px");
    assert!(gap <= LIKE_FOR_LIKE_TOLERANCE_PX, "{gap}");
}

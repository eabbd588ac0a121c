//! Obscura against OpenCV in process (feature `opencv`; this file is only built with it,
//! `required-features` in host/Cargo.toml): projection through the core against
//! `cv::projectPoints` for every shared model, the calibration optimum against
//! `calibrateCamera` / `fisheye::calibrate` on the same corners (the bundled photos and the
//! default scene), undistortion, and `obscura xcheck --opencv` end to end.

mod calibrate_common;

use calibrate_common::workspace;
use obscura::calibrate::lens::parse_model;
use obscura::calibrate::synthetic::{Scene, SceneOptions, default_intrinsics};
use obscura::calibrate::{Observations, calibrate};
use obscura::formats::camera_json::CameraFile;
use obscura::formats::corners_json::read_corners;
use obscura::xcheck::compare::projection_difference;
use obscura::xcheck::opencv as cv;
use obscura::xcheck::opencv_checks::{projection_check, undistortion_check};
use obscura::xcheck::run::{plain_options, round_to_f32};
use obscura::xcheck::scene::render_and_detect;
use obscura_core::camera::distortion::{
    Distortion, KannalaBrandt4, LensModel, OpenCv4, OpenCv5, OpenCv8, OpenCv12,
};
use obscura_core::linalg::{Point3, Vector3};
use obscura_core::{Camera, Pinhole, Rigid3};

/// Projection agreement required in f64 (px).
const PROJECTION_TOLERANCE_PX: f64 = 1e-9;
/// Calibration agreement required over the image (px).
const OPTIMUM_TOLERANCE_PX: f64 = 1e-4;

/// Largest distance between the core's typed camera and `cv::projectPoints` over every board
/// point of a synthetic scene of `model` (its true camera and poses).
fn projection_gap<D: Distortion<f64, N>, const N: usize>(
    model: LensModel,
    make: impl Fn([f64; N]) -> D,
) -> (f64, usize) {
    let scene = Scene::generate(&SceneOptions {
        model,
        views: 12,
        noise_px: 0.0,
        ..SceneOptions::default()
    })
    .expect("scene");
    let intr = default_intrinsics(model);
    let mut k = [0.0; N];
    k.copy_from_slice(&intr[5..5 + N]);
    let camera = Camera::new(
        Pinhole::try_new(intr[0], intr[1], intr[2], intr[3], intr[4]).expect("pinhole"),
        make(k),
    );
    let file = CameraFile {
        model,
        image_size: [1280, 960],
        pinhole: [intr[0], intr[1], intr[2], intr[3], intr[4]],
        distortion: intr[5..].to_vec(),
        stddev: None,
        rms_px: None,
    };
    let (mut worst, mut n) = (0.0_f64, 0usize);
    for (pose, view) in scene.poses.iter().zip(&scene.observations.views) {
        let r = pose.rvec();
        let t = pose.translation;
        let (rvec, tvec) = ([r.x, r.y, r.z], [t.x, t.y, t.z]);
        let rigid = Rigid3::from_rvec_tvec(&Vector3::new(r.x, r.y, r.z), &t);
        let pts: Vec<[f64; 3]> = view
            .corners
            .iter()
            .map(|c| [c.board_point.x, c.board_point.y, c.board_point.z])
            .collect();
        let theirs = cv::project_points(&file, rvec, tvec, &pts).expect("projectPoints");
        for (p, q) in pts.iter().zip(&theirs) {
            let ours = camera
                .project_world(&rigid, &Point3::new(p[0], p[1], p[2]))
                .expect("core projection");
            worst = worst.max((ours.x - q[0]).hypot(ours.y - q[1]));
            n += 1;
        }
    }
    (worst, n)
}

#[test]
fn projection_matches_project_points_for_every_shared_model() {
    let cases = [
        (
            "opencv4",
            projection_gap(LensModel::OpenCv4, |k| OpenCv4::try_new(k).unwrap()),
        ),
        (
            "opencv5",
            projection_gap(LensModel::OpenCv5, |k| OpenCv5::try_new(k).unwrap()),
        ),
        (
            "opencv8",
            projection_gap(LensModel::OpenCv8, |k| OpenCv8::try_new(k).unwrap()),
        ),
        (
            "opencv12",
            projection_gap(LensModel::OpenCv12, |k| OpenCv12::try_new(k).unwrap()),
        ),
        (
            "kb4 (cv::fisheye)",
            projection_gap(LensModel::KannalaBrandt4, |k| {
                KannalaBrandt4::try_new(k).unwrap()
            }),
        ),
    ];
    for (name, (gap, n)) in cases {
        eprintln!(
            "{name}: core vs OpenCV {} projection: max {gap:.3e} px over {n} points",
            cv::version()
        );
        assert!(n > 500, "{name}: only {n} points");
        assert!(gap <= PROJECTION_TOLERANCE_PX, "{name}: {gap:.3e} px");
    }
}

/// The bundled photos' corners (Obscura's detector), square 1.
fn photo_observations() -> Observations {
    let file = read_corners(&workspace().join("calib-data/calibrate/right_corners.json"))
        .expect("corners");
    Observations::from_corners_file(&file, 1.0)
        .expect("observations")
        .0
}

/// Obscura's plain solve and OpenCV's on the same f32 corners: the projection difference over
/// the image, the two RMS values.
fn optimum_gap(obs: &Observations, model: &str) -> (f64, f64, f64) {
    let obs32 = round_to_f32(obs);
    let options = plain_options(&obscura::calibrate::CalibrationOptions {
        model: parse_model(model).unwrap(),
        ..Default::default()
    });
    let ours = calibrate(&obs32, &options).expect("obscura");
    let theirs = cv::calibrate(&obs32, &options).expect("opencv");
    let d = projection_difference(
        &CameraFile::from_calibration(&ours),
        &theirs.camera,
        "opencv",
    )
    .expect("difference");
    eprintln!(
        "{model}: Obscura RMS {:.12} px, OpenCV {:.12} px; projection difference max {:.3e} px \
         (RMS {:.3e}) over {} grid pixels",
        ours.rms_px,
        theirs.rms_px,
        d.errors.max,
        d.errors.rms,
        d.compared()
    );
    assert!(
        d.compared() > 700 && d.skipped() == 0,
        "{model}: grid {d:?}"
    );
    (d.errors.max, ours.rms_px, theirs.rms_px)
}

#[test]
fn calibration_reaches_opencvs_optimum_on_the_photos() {
    // opencv5 is the case; opencv4 and opencv8 (over-parameterised on 13 photos:
    // projections, not coefficients) and the fisheye with the same flags as the fixtures.
    for model in ["opencv5", "opencv4", "opencv8", "kb4"] {
        let (gap, ours, theirs) = optimum_gap(&photo_observations(), model);
        assert!(gap <= OPTIMUM_TOLERANCE_PX, "{model}: {gap:.3e} px");
        assert!(
            ours <= theirs * (1.0 + 1e-9),
            "{model}: Obscura's cost is higher"
        );
    }
}

#[test]
fn calibration_reaches_opencvs_optimum_on_the_default_scene() {
    let scene = render_and_detect(&workspace().join("calib-data/scenes/default.toml"), |_| {})
        .expect("scene");
    let (obs, _) =
        Observations::from_corners_file(&scene.corners, scene.square).expect("observations");
    let (gap, _, _) = optimum_gap(&obs, "opencv5");
    assert!(gap <= OPTIMUM_TOLERANCE_PX, "{gap:.3e} px");
}

#[test]
fn projection_and_undistortion_of_opencvs_solution() {
    let obs = round_to_f32(&photo_observations());
    let options = plain_options(&Default::default());
    let theirs = cv::calibrate(&obs, &options).expect("opencv");
    let (proj, n) =
        projection_check(&obs, &theirs.camera, &theirs.rvecs, &theirs.tvecs).expect("projection");
    let (und, residual, m) = undistortion_check(&obs, &theirs.camera).expect("undistortion");
    eprintln!(
        "OpenCV's solution: projection core vs projectPoints {proj:.3e} px ({n} points); \
         undistortion core vs undistortPoints {und:.3e} px ({m} pixels, OpenCV's residual \
         {residual:.3e} px)"
    );
    assert!(proj <= PROJECTION_TOLERANCE_PX, "{proj:.3e}");
    assert!(und <= 1e-9, "{und:.3e}");
}

#[test]
fn xcheck_opencv_on_the_photos_end_to_end() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_obscura"))
        .current_dir(workspace())
        .args([
            "xcheck",
            "--corners",
            "calib-data/calibrate/right_corners.json",
            "--opencv",
            "--json",
            "--quiet",
        ])
        .output()
        .expect("run obscura");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let c = &v["comparisons"][0];
    assert!(c["title"].as_str().unwrap().starts_with("OpenCV"));
    let max = c["projection"]["max_px"].as_f64().unwrap();
    assert!(max <= OPTIMUM_TOLERANCE_PX, "{max}");
    for p in c["parameters"].as_array().unwrap() {
        let ds = p["difference_sigma"].as_f64().unwrap();
        assert!(ds.abs() < 1e-4, "{p}");
    }
    let checks = v["checks"].as_array().unwrap();
    let rms = checks
        .iter()
        .find(|c| c["name"] == "OpenCV corners vs Obscura corners, RMS")
        .expect("detector check");
    // The two detectors on real photos: within a fraction of a pixel of each other.
    assert!(rms["value"].as_f64().unwrap() < 0.25, "{rms}");
}

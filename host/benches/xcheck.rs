//! `cargo bench -p obscura --features opencv --bench xcheck`: Obscura beside OpenCV (in
//! process, `cv::setNumThreads(1)`) and mrcal, on the same data, in one run, one thread each.
//!
//! | case | Obscura | reference |
//! |------|---------|-----------|
//! | projection, 10⁶ points | `Camera<OpenCv5>::project_world` | `cv::projectPoints` (one call) |
//! | undistortion, 10⁵ pixels | the core's Newton, tolerance [`UNDISTORT_TOL_PX`] | `cv::undistortPoints`, EPS [`UNDISTORT_TOL_PX`] px |
//! | calibration solve, 20 views 9×6 / 100 views 10×10 | plain least squares (σ included) | `calibrateCamera`, default termination |
//! | corner detection, the 13 photos | `Detector::detect` | `findChessboardCorners` + `cornerSubPix` |
//! | whole tool, the photos' corners | `obscura calibrate --corners` | `mrcal-calibrate-cameras` like-for-like |
//!
//! Times are medians over `OBSCURA_BENCH_REPS` (default 5) repetitions of wall-clock time,
//! in ms; the undistortion row also reports the accuracy each reached (largest distance to a
//! tight f64 reference, px). Results are printed and written to
//! `$CARGO_TARGET_DIR/bench-results/xcheck.{json,md}` (default `target/`).

use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

use obscura::calibrate::synthetic::{Scene, SceneOptions, default_intrinsics};
use obscura::calibrate::{CalibrationOptions, Observations, calibrate};
use obscura::detect::{BoardSize, Detector};
use obscura::formats::camera_json::CameraFile;
use obscura::formats::corners_json::read_corners;
use obscura::stats::{ErrorStats, median};
use obscura::xcheck::mrcal::{MrcalMode, run_mrcal};
use obscura::xcheck::opencv as cv;
use obscura::xcheck::run::{plain_options, round_to_f32};
use obscura_core::camera::distortion::{LensModel, OpenCv5, UndistortOptions};
use obscura_core::linalg::{Point2, Point3, Vector3};
use obscura_core::{Camera, Pinhole, Rigid3};
use opencv::core::{Point2d, Vector};

/// Points projected.
const N_PROJECT: usize = 1_000_000;
/// Pixels undistorted.
const N_UNDISTORT: usize = 100_000;
/// Matched undistortion accuracy (px): the core's forward-residual tolerance and OpenCV's EPS.
const UNDISTORT_TOL_PX: f64 = 1e-6;
/// OpenCV's undistortion iteration cap (enough to reach the tolerance everywhere here).
const UNDISTORT_MAX_ITERATIONS: i32 = 1000;

/// Median wall time of `f` in ms.
fn time_ms(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut t = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t0 = Instant::now();
        f();
        t.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    median(&mut t)
}

struct Row {
    case: String,
    obscura_ms: f64,
    reference: &'static str,
    reference_ms: f64,
    note: String,
}

/// The default synthetic camera as the core's typed camera and as a camera file.
fn camera() -> (Camera<f64, OpenCv5<f64>>, CameraFile) {
    let i = default_intrinsics(LensModel::OpenCv5);
    let cam = Camera::new(
        Pinhole::try_new(i[0], i[1], i[2], i[3], i[4]).expect("pinhole"),
        OpenCv5::try_new([i[5], i[6], i[7], i[8], i[9]]).expect("lens"),
    );
    let file = CameraFile {
        model: LensModel::OpenCv5,
        image_size: [1280, 960],
        pinhole: [i[0], i[1], i[2], i[3], i[4]],
        distortion: i[5..].to_vec(),
        stddev: None,
        rms_px: None,
    };
    (cam, file)
}

/// `n` points on a slanted plane filling the image, board frame, and the pose.
fn scene_points(n: usize) -> (Vec<[f64; 3]>, [f64; 3], [f64; 3]) {
    let side = (n as f64).sqrt().ceil() as usize;
    let pts = (0..n)
        .map(|k| {
            let (i, j) = ((k / side) as f64, (k % side) as f64);
            let s = 1.0 / side as f64;
            [-0.55 + 1.1 * j * s, -0.4 + 0.8 * i * s, 0.1 * j * s]
        })
        .collect();
    (pts, [0.05, -0.1, 0.02], [0.0, 0.0, 1.0])
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let reps: usize = std::env::var("OBSCURA_BENCH_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5)
        .max(1);
    cv::single_threaded().expect("setNumThreads");
    let mut rows = Vec::new();
    let (cam, file) = camera();
    let cvcam = cv::CvCamera::new(&file).expect("OpenCV camera");

    // Projection.
    let (pts, r, t) = scene_points(N_PROJECT);
    let pose = Rigid3::from_rvec_tvec(
        &Vector3::new(r[0], r[1], r[2]),
        &Vector3::new(t[0], t[1], t[2]),
    );
    let core_pts: Vec<Point3<f64>> = pts.iter().map(|p| Point3::new(p[0], p[1], p[2])).collect();
    let mut ours = vec![[0.0; 2]; N_PROJECT];
    let obscura_ms = time_ms(reps, || {
        for (o, p) in ours.iter_mut().zip(&core_pts) {
            let u = cam
                .project_world(&pose, std::hint::black_box(p))
                .unwrap_or(Point2::new(f64::NAN, f64::NAN));
            *o = [u.x, u.y];
        }
    });
    let cv_pts = cv::points3(&pts);
    let mut theirs = Vector::<Point2d>::new();
    let reference_ms = time_ms(reps, || {
        cvcam
            .project_into(&cv_pts, r, t, &mut theirs)
            .expect("projectPoints");
    });
    let gap = ErrorStats::of(
        ours.iter()
            .zip(theirs.iter())
            .map(|(a, b)| (a[0] - b.x).hypot(a[1] - b.y)),
    )
    .max;
    rows.push(Row {
        case: format!("projection, {N_PROJECT} points (opencv5)"),
        obscura_ms,
        reference: "cv::projectPoints",
        reference_ms,
        note: format!("max difference {gap:.1e} px"),
    });

    // Undistortion at matched accuracy.
    let pixels: Vec<[f64; 2]> = ours
        .iter()
        .step_by(N_PROJECT / N_UNDISTORT)
        .take(N_UNDISTORT)
        .copied()
        .collect();
    let truth: Vec<[f64; 2]> = pts
        .iter()
        .step_by(N_PROJECT / N_UNDISTORT)
        .take(N_UNDISTORT)
        .map(|p| {
            let q = pose.transform_point(&Point3::new(p[0], p[1], p[2]));
            [q.x / q.z, q.y / q.z]
        })
        .collect();
    let opts =
        UndistortOptions::from_pixels(UNDISTORT_TOL_PX, file.pinhole[0].max(file.pinhole[1]))
            .expect("options");
    let mut und = vec![[0.0; 2]; pixels.len()];
    let obscura_ms = time_ms(reps, || {
        for (o, u) in und.iter_mut().zip(&pixels) {
            let x = cam
                .undistort_pixel(&Point2::new(u[0], u[1]), &opts)
                .map_or([f64::NAN; 2], |x| [x.point.x, x.point.y]);
            *o = x;
        }
    });
    let cv_pixels = cv::points2(&pixels);
    let crit = cv::criteria(UNDISTORT_MAX_ITERATIONS, UNDISTORT_TOL_PX).expect("criteria");
    let mut cv_und = Vector::<Point2d>::new();
    let reference_ms = time_ms(reps, || {
        cvcam
            .undistort_into(&cv_pixels, crit, &mut cv_und)
            .expect("undistortPoints");
    });
    let fx = file.pinhole[0];
    let err_ours = ErrorStats::of(
        und.iter()
            .zip(&truth)
            .map(|(a, b)| fx * (a[0] - b[0]).hypot(a[1] - b[1])),
    )
    .max;
    let err_cv = ErrorStats::of(
        cv_und
            .iter()
            .zip(&truth)
            .map(|(a, b)| fx * (a.x - b[0]).hypot(a.y - b[1])),
    )
    .max;
    rows.push(Row {
        case: format!("undistortion, {N_UNDISTORT} pixels, tolerance {UNDISTORT_TOL_PX:e} px"),
        obscura_ms,
        reference: "cv::undistortPoints",
        reference_ms,
        note: format!("error vs the true rays: Obscura {err_ours:.1e} px, OpenCV {err_cv:.1e} px"),
    });

    // Calibration solves.
    for (views, board) in [(20, [9, 6]), (100, [10, 10])] {
        let scene = Scene::generate(&SceneOptions {
            views,
            board,
            ..SceneOptions::default()
        })
        .expect("scene");
        let obs = round_to_f32(&scene.observations);
        let plain = plain_options(&CalibrationOptions::default());
        let mut ours_rms = 0.0;
        let obscura_ms = time_ms(reps, || {
            ours_rms = calibrate(std::hint::black_box(&obs), &plain)
                .expect("calibrate")
                .rms_px;
        });
        let crit = cv::default_calibration_criteria().expect("criteria");
        let mut cv_rms = 0.0;
        let reference_ms = time_ms(reps, || {
            cv_rms = cv::calibrate_with(&obs, &plain, crit, false)
                .expect("calibrateCamera")
                .rms_px;
        });
        rows.push(Row {
            case: format!(
                "calibration solve, {views} views of {}×{} (opencv5)",
                board[0], board[1]
            ),
            obscura_ms,
            reference: "cv::calibrateCamera",
            reference_ms,
            note: format!(
                "RMS Obscura {ours_rms:.6} px, OpenCV {cv_rms:.6} px; Obscura includes σ"
            ),
        });
    }

    // Corner detection on the photos.
    let photos: Vec<PathBuf> = (1..=14)
        .map(|k| root.join(format!("calib-data/photos/opencv-right/right{k:02}.jpg")))
        .filter(|p| p.is_file())
        .collect();
    let board = BoardSize::new(9, 6).expect("board");
    let greys: Vec<_> = photos
        .iter()
        .map(|p| obscura::imageio::load_grey(p).expect("photo").image)
        .collect();
    let mats: Vec<_> = photos
        .iter()
        .map(|p| cv::read_grey(p).expect("photo"))
        .collect();
    let mut det = Detector::default();
    let mut found_ours = 0;
    let obscura_ms = time_ms(reps, || {
        found_ours = greys
            .iter()
            .filter(|g| det.detect(g, board).is_ok())
            .count();
    }) / photos.len() as f64;
    let mut found_cv = 0;
    let reference_ms = time_ms(reps, || {
        found_cv = mats
            .iter()
            .filter(|m| matches!(cv::find_corners(m, board), Ok(Some(_))))
            .count();
    }) / photos.len() as f64;
    rows.push(Row {
        case: format!(
            "corner detection, per 640×480 photo ({} photos)",
            photos.len()
        ),
        obscura_ms,
        reference: "findChessboardCorners + cornerSubPix",
        reference_ms,
        note: format!("found: Obscura {found_ours}, OpenCV {found_cv}"),
    });

    // Whole tools on the photos' corners.
    let corners = root.join("calib-data/calibrate/right_corners.json");
    let obscura_ms = time_ms(reps, || {
        let out = Command::new(env!("CARGO_BIN_EXE_obscura"))
            .args(["calibrate", "--corners"])
            .arg(&corners)
            .args([
                "--square",
                "1",
                "--quiet",
                "--keep-outliers",
                "--keep-unobservable",
            ])
            .output()
            .expect("obscura calibrate");
        assert!(out.status.success());
    });
    let file_c = read_corners(&corners).expect("corners");
    let (obs, _) = Observations::from_corners_file(&file_c, 1.0).expect("observations");
    let dir = std::env::temp_dir().join(format!("obscura-bench-xcheck-{}", std::process::id()));
    let mut mrcal_note = String::new();
    let reference_ms = time_ms(reps, || {
        match run_mrcal(
            &obs,
            LensModel::OpenCv5,
            540.0,
            MrcalMode::LikeForLike,
            &dir,
        ) {
            Ok(run) => mrcal_note = format!("mrcal RMS {:.6} px", run.rms_px),
            Err(e) => mrcal_note = format!("mrcal failed: {e}"),
        }
    });
    let _ = std::fs::remove_dir_all(&dir);
    rows.push(Row {
        case: "whole tool, 13 photos' corners (opencv5, like-for-like)".into(),
        obscura_ms,
        reference: "mrcal-calibrate-cameras",
        reference_ms,
        note: mrcal_note,
    });

    // Report.
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let header = format!(
        "Obscura vs OpenCV {} and mrcal, one thread each, median of {reps} runs; {cpu}, {threads} hardware threads",
        cv::version()
    );
    let mut md = format!(
        "{header}\n\n| case | Obscura (ms) | reference | reference (ms) | reference / Obscura | note |\n|---|---:|---|---:|---:|---|\n"
    );
    let mut json_rows = Vec::new();
    println!("{header}");
    for r in &rows {
        let ratio = r.reference_ms / r.obscura_ms;
        println!(
            "{:<60} obscura {:>10.3} ms   {:<38} {:>10.3} ms   ratio {:>7.2}×   {}",
            r.case, r.obscura_ms, r.reference, r.reference_ms, ratio, r.note
        );
        md.push_str(&format!(
            "| {} | {:.3} | {} | {:.3} | {:.2}× | {} |\n",
            r.case, r.obscura_ms, r.reference, r.reference_ms, ratio, r.note
        ));
        json_rows.push(serde_json::json!({
            "case": r.case, "obscura_ms": r.obscura_ms, "reference": r.reference,
            "reference_ms": r.reference_ms, "ratio_reference_over_obscura": ratio, "note": r.note,
        }));
    }
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let out = target.join("bench-results");
    if std::fs::create_dir_all(&out).is_ok() {
        let doc = serde_json::json!({"machine": cpu, "threads": threads, "opencv": cv::version(), "reps": reps, "rows": json_rows});
        let _ = std::fs::write(
            out.join("xcheck.json"),
            serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n",
        );
        let _ = std::fs::write(out.join("xcheck.md"), md);
        println!("written: {}", out.join("xcheck.{json,md}").display());
    }
}

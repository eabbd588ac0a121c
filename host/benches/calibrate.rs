//! `cargo bench -p obscura --bench calibrate`: the calibration solve beside OpenCV's
//! `calibrateCamera` on the same corners, single-threaded, in one run.
//!
//! Cases: 20 synthetic views of a 9×6 board (1280×960, f ≈ 800, barrel distortion, 0.2 px
//! noise; `obscura::calibrate::synthetic`) and the 13 OpenCV photos (corners of
//! calib-data/calibrate/right_corners.json), both with the 5-coefficient model. Obscura's time
//! is the whole solve from corners (homographies, Zhang, Levenberg–Marquardt, outlier check,
//! covariance, diagnostics; I/O excluded): the mean CPU time of the thread over
//! `OBSCURA_BENCH_REPS` (default 50) runs (/proc/thread-self/schedstat, read around the batch)
//! and the median wall-clock time, for the full solve and for plain least squares (no outlier
//! check, nothing fixed automatically: what calibrateCamera does);
//! OpenCV's is the median CPU time (time.process_time, cv2.setNumThreads(1)) reported by
//! calib-data/calibrate/opencv_calibrate.py over a fifth as many runs, for calibrateCamera
//! with OpenCV's default termination (30 iterations) and with the tight one the accuracy
//! comparison uses (200 iterations, ε 1e-15), and calibrateCameraExtended (standard
//! deviations, as Obscura always computes). The target: ≤ 10 ms for the 20-view case.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use obscura::calibrate::synthetic::{Scene, SceneOptions};
use obscura::calibrate::{CalibrationOptions, Observations, calibrate};
use obscura::detect::{BoardCorners, Corner, NotFound, RefineStatus};
use obscura::formats::corners_json::{CornersFile, ImageEntry, read_corners, to_json};
use obscura::stats::median;
use obscura_core::camera::distortion::LensModel;

/// The 10 ms target for 20 views.
const TARGET_MS: f64 = 10.0;

/// This thread's CPU time in ns (Linux: the first field of /proc/thread-self/schedstat), so
/// that a loaded machine does not inflate the numbers; `None` elsewhere. It advances in
/// scheduler ticks, so it is read around the whole batch of solves, not each one.
fn thread_cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Milliseconds per solve: (mean CPU time over the batch, or NaN without schedstat; median
/// wall-clock time) and the RMS.
fn time_ours(obs: &Observations, options: &CalibrationOptions, reps: usize) -> (f64, f64, f64) {
    let mut wall = Vec::with_capacity(reps);
    let mut rms = f64::NAN;
    let c0 = thread_cpu_ns();
    for _ in 0..reps {
        let t0 = Instant::now();
        let cal = calibrate(std::hint::black_box(obs), options).expect("calibrate");
        wall.push(t0.elapsed().as_secs_f64() * 1e3);
        rms = std::hint::black_box(cal).rms_px;
    }
    let cpu = match (c0, thread_cpu_ns()) {
        (Some(a), Some(b)) => b.saturating_sub(a) as f64 * 1e-6 / reps as f64,
        _ => f64::NAN,
    };
    (cpu, median(&mut wall), rms)
}

/// corners.json of synthetic observations (for the Python side).
fn corners_file(obs: &Observations) -> CornersFile {
    CornersFile {
        board: obs.board,
        images: obs
            .views
            .iter()
            .map(|v| ImageEntry {
                image: v.image.clone(),
                image_size: Some(obs.image_size),
                outcome: BoardCorners::full(
                    obs.board,
                    v.corners
                        .iter()
                        .map(|c| Corner {
                            position: c.pixel,
                            sigma: 0.0,
                            residual: 0.0,
                            status: RefineStatus::Converged,
                        })
                        .collect(),
                )
                .map_err(|e| NotFound::Unreadable(e.to_string())),
            })
            .collect(),
    }
}

/// OpenCV's median CPU time (ms) and its version.
fn opencv_ms(root: &Path, corners: &Path, reps: usize, extra: &[&str]) -> Option<(f64, String)> {
    let out = Command::new("/usr/bin/python3")
        .arg(root.join("calib-data/calibrate/opencv_calibrate.py"))
        .arg("--corners")
        .arg(corners)
        .args(["--model", "opencv5", "--reps", &reps.to_string()])
        .args(extra)
        .output()
        .ok()?;
    if !out.status.success() {
        eprintln!(
            "opencv_calibrate.py: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        return None;
    }
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).ok()?;
    Some((v["cpu_ms"].as_f64()?, v["cv2_version"].as_str()?.to_owned()))
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let reps: usize = std::env::var("OBSCURA_BENCH_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(50)
        .max(1);
    let cv_reps = (reps / 5).max(3);
    let dir = std::env::temp_dir().join(format!("obscura-bench-calibrate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");

    let scene = Scene::generate(&SceneOptions::default()).expect("scene");
    let synth_path = dir.join("synthetic_corners.json");
    std::fs::write(&synth_path, to_json(&corners_file(&scene.observations))).expect("write");
    let photos_path = root.join("calib-data/calibrate/right_corners.json");
    let photos =
        Observations::from_corners_file(&read_corners(&photos_path).expect("corners"), 1.0)
            .expect("observations")
            .0;

    let full = CalibrationOptions::default();
    let plain = CalibrationOptions::plain_least_squares(LensModel::OpenCv5);
    println!(
        "calibrate, opencv5, one thread; Obscura: {reps} solves (mean CPU time, median wall \
         time); OpenCV (cv2 via /usr/bin/python3): median CPU time of {cv_reps} calls"
    );
    println!(
        "{:<20} {:>10} {:>10} {:>10} {:>13} {:>11} {:>14} {:>7}",
        "case", "obscura", "(wall)", "plain LS", "cv default", "cv tight", "cv extended", "ratio"
    );
    println!(
        "{:<20} {:>10} {:>10} {:>10} {:>13} {:>11} {:>14}",
        "", "CPU ms", "ms", "CPU ms", "CPU ms", "CPU ms", "CPU ms"
    );
    for (name, obs, path) in [
        (
            "synthetic 20 × 9×6",
            &scene.observations,
            synth_path.as_path(),
        ),
        ("photos 13 × 9×6", &photos, photos_path.as_path()),
    ] {
        let (ours, ours_wall, rms) = time_ours(obs, &full, reps);
        let (ours_plain, _, _) = time_ours(obs, &plain, reps);
        let ours = if ours.is_finite() { ours } else { ours_wall };
        let cv_default = opencv_ms(&root, path, cv_reps, &["--plain", "--criteria", "default"]);
        if let Some((_, version)) = &cv_default
            && name.starts_with("synthetic")
        {
            println!("  (cv2 {version})");
        }
        let cv_default = cv_default.map(|(ms, _)| ms);
        let cv_tight = opencv_ms(&root, path, cv_reps, &["--plain"]).map(|(ms, _)| ms);
        let cv_ext = opencv_ms(&root, path, cv_reps, &[]).map(|(ms, _)| ms);
        let f = |v: Option<f64>| v.map_or_else(|| "n/a".to_owned(), |x| format!("{x:.2}"));
        let ratio = cv_default.map_or_else(|| "n/a".to_owned(), |c| format!("{:.1}×", c / ours));
        println!(
            "{name:<20} {ours:>10.3} {ours_wall:>10.3} {ours_plain:>10.3} {:>13} {:>11} {:>14} {ratio:>7}",
            f(cv_default),
            f(cv_tight),
            f(cv_ext)
        );
        if name.starts_with("synthetic") {
            println!(
                "  (RMS {rms:.4} px; target ≤ {TARGET_MS} ms: {})",
                if ours <= TARGET_MS { "met" } else { "NOT met" }
            );
        }
    }
    println!("ratio = OpenCV calibrateCamera (default termination) / Obscura (full solve)");
    let _ = std::fs::remove_dir_all(&dir);
}

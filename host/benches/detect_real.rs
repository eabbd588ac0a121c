//! `cargo bench -p obscura --bench detect_real`: on real photos, in one run, boards found whole
//! and ms per image by Obscura's detector, OpenCV's classic `findChessboardCorners` (+
//! `cornerSubPix`) and OpenCV's `findChessboardCornersSB` (issue 12's acceptance).
//!
//! Sets: the bundled `calib-data/photos/opencv-right` (13 × 640×480, 9×6),
//! `../shared/datasets/ros-fisheye-800` (24 × 800×503, 8×6) and
//! `../shared/datasets/udacity-carnd-1280` (20 × 1280×720, 9×6). OpenCV runs through
//! `calib-data/opencv/detect_both.py`, timed inside the script (time.perf_counter per image and
//! detector, cv2.setNumThreads(1)); Obscura is timed here on one thread. Times are the median
//! of the repetitions per image, averaged over the set; decoding is excluded for all three.
//! The ratio columns are OpenCV's ms over Obscura's (> 1: Obscura faster). The acceptance line
//! checks Obscura ≥ [`SPEED_RATIO_REQUIRED`]× OpenCV classic on the bundled 640×480 photos.
//!
//! Environment: `OBSCURA_BENCH_REPS` (default 7) repetitions per image for Obscura,
//! `OBSCURA_BENCH_CV_REPS` (default 3) for each OpenCV detector (SB takes ~0.3–1 s per image).
//! A shared set that is absent is reported in one line and the run exits with status 1 after
//! measuring the others.

#[path = "../tests/support/datasets.rs"]
#[allow(missing_docs)]
mod datasets;
#[path = "../tests/support/opencv.rs"]
#[allow(missing_docs)]
mod opencv;

use std::path::{Path, PathBuf};
use std::time::Instant;

use obscura::detect::{BoardSize, Detector};
use obscura::imageio::load_grey;
use obscura::stats::{mean, median};

/// Issue 12: detection on the bundled 640×480 photos stays at least this many times faster
/// than OpenCV's classic detector in the same run.
const SPEED_RATIO_REQUIRED: f64 = 3.0;

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
        .max(1)
}

/// One set's figures.
struct SetResult {
    name: String,
    images: usize,
    full: [usize; 3],
    ms: [f64; 3],
    missed_vs_opencv: Vec<String>,
}

fn measure(
    root: &Path,
    name: &str,
    images: &[PathBuf],
    cols: usize,
    rows: usize,
    reps: usize,
    cv_reps: usize,
) -> SetResult {
    let board = BoardSize::new(cols, rows).expect("board");
    eprintln!(
        "{name}: OpenCV on {} images ({cv_reps} runs each) …",
        images.len()
    );
    let (cv, version) = opencv::run(root, images, cols, rows, cv_reps);
    eprintln!("{name}: OpenCV {version} done; Obscura ({reps} runs each) …");
    let mut detector = Detector::default();
    let (mut ours_ms, mut full) = (Vec::new(), [0usize; 3]);
    let mut missed = Vec::new();
    for (path, c) in images.iter().zip(&cv) {
        let img = load_grey(path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .image;
        let mut times = Vec::with_capacity(reps);
        let mut found_full = false;
        for _ in 0..reps {
            let t = Instant::now();
            let r = detector.detect(&img, board);
            times.push(1e3 * t.elapsed().as_secs_f64());
            found_full = r.is_ok_and(|b| b.is_full());
        }
        ours_ms.push(median(&mut times));
        full[0] += usize::from(found_full);
        full[1] += usize::from(c.classic.found);
        full[2] += usize::from(c.sb.found);
        if (c.classic.found || c.sb.found) && !found_full {
            missed.push(
                path.file_name()
                    .map_or_else(String::new, |s| s.to_string_lossy().into_owned()),
            );
        }
    }
    let classic_ms: Vec<f64> = cv.iter().map(|c| c.classic.ms).collect();
    let sb_ms: Vec<f64> = cv.iter().map(|c| c.sb.ms).collect();
    SetResult {
        name: name.to_string(),
        images: images.len(),
        full,
        ms: [mean(&ours_ms), mean(&classic_ms), mean(&sb_ms)],
        missed_vs_opencv: missed,
    }
}

fn main() {
    // `cargo bench` passes `--bench`; any other argument is ignored.
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let reps = env_usize("OBSCURA_BENCH_REPS", 7);
    let cv_reps = env_usize("OBSCURA_BENCH_CV_REPS", 3);
    let mut results = Vec::new();
    let mut absent = Vec::new();

    let mut photos: Vec<PathBuf> = std::fs::read_dir(root.join("calib-data/photos/opencv-right"))
        .expect("bundled photos")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "jpg"))
        .collect();
    photos.sort();
    results.push(measure(
        &root,
        "opencv-right 640x480 (bundled)",
        &photos,
        9,
        6,
        reps,
        cv_reps,
    ));
    for (set, cols, rows) in [
        (datasets::ROS_FISHEYE_800, 8, 6),
        (datasets::UDACITY_CARND_1280, 9, 6),
    ] {
        let dir = datasets::root().join(set);
        if !dir.is_dir() {
            eprintln!(
                "detect_real: {} is absent (set OBSCURA_DATASETS): {set} not measured",
                dir.display()
            );
            absent.push(set);
            continue;
        }
        let images = datasets::images(&dir);
        results.push(measure(&root, set, &images, cols, rows, reps, cv_reps));
    }

    println!(
        "\nBoards found whole and ms per image (one thread; median of {reps} Obscura / {cv_reps} \
         OpenCV runs per image, mean over the set; ratio = OpenCV ms / Obscura ms)\n"
    );
    println!(
        "| set | images | full: Obscura | full: OpenCV classic | full: OpenCV SB | ms Obscura | ms classic | ms SB | speed vs classic | speed vs SB |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in &results {
        println!(
            "| {} | {} | {} | {} | {} | {:.2} | {:.2} | {:.1} | {:.1}× | {:.1}× |",
            r.name,
            r.images,
            r.full[0],
            r.full[1],
            r.full[2],
            r.ms[0],
            r.ms[1],
            r.ms[2],
            r.ms[1] / r.ms[0],
            r.ms[2] / r.ms[0]
        );
    }
    println!();
    for r in &results {
        if r.missed_vs_opencv.is_empty() {
            println!(
                "{}: every board OpenCV finds whole, Obscura finds whole",
                r.name
            );
        } else {
            println!(
                "{}: OpenCV finds whole but Obscura does not: {}",
                r.name,
                r.missed_vs_opencv.join(", ")
            );
        }
    }
    let bundled = &results[0];
    let ratio = bundled.ms[1] / bundled.ms[0];
    println!(
        "acceptance: bundled 640x480 photos: Obscura {ratio:.1}× faster than OpenCV classic \
         (need ≥ {SPEED_RATIO_REQUIRED}×): {}",
        if ratio >= SPEED_RATIO_REQUIRED {
            "PASS"
        } else {
            "FAIL"
        }
    );
    if !absent.is_empty() {
        eprintln!("detect_real: not measured (absent): {}", absent.join(", "));
        std::process::exit(1);
    }
}

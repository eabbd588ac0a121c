//! OpenCV's two checkerboard detectors run live through `calib-data/opencv/detect_both.py`
//! (classic `findChessboardCorners` + `cornerSubPix`, and `findChessboardCornersSB`), and the
//! comparison of their corners with Obscura's up to the board's symmetries.
#![allow(dead_code, unreachable_pub)]

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

/// The interpreter with cv2: the report's ([`obscura::report::detection::python`]).
#[must_use]
pub fn python() -> String {
    obscura::report::detection::python()
}

/// One detector's result on one image.
#[derive(Clone, Debug, Default)]
pub struct CvResult {
    /// Whether the full board was found.
    pub found: bool,
    /// W·H corners in OpenCV's order (empty when not found).
    pub corners: Vec<[f64; 2]>,
    /// Median ms per image (one thread).
    pub ms: f64,
}

/// Both detectors on one image.
#[derive(Clone, Debug)]
pub struct CvImage {
    /// The image path.
    pub image: PathBuf,
    /// `[w, h]`.
    pub size: [usize; 2],
    /// `findChessboardCorners` (ADAPTIVE_THRESH | NORMALIZE_IMAGE) + `cornerSubPix`.
    pub classic: CvResult,
    /// `findChessboardCornersSB` (NORMALIZE_IMAGE | EXHAUSTIVE | ACCURACY).
    pub sb: CvResult,
}

fn result(v: &Value) -> CvResult {
    CvResult {
        found: v["found"].as_bool().unwrap_or(false),
        corners: v["corners"]
            .as_array()
            .map(|a| {
                a.iter()
                    .map(|p| {
                        [
                            p[0].as_f64().unwrap_or(f64::NAN),
                            p[1].as_f64().unwrap_or(f64::NAN),
                        ]
                    })
                    .collect()
            })
            .unwrap_or_default(),
        ms: v["ms"].as_f64().unwrap_or(f64::NAN),
    }
}

/// Runs the script on `images` for a `cols × rows` board with `reps` timing runs, and returns
/// one entry per image (in order) and the cv2 version.
///
/// # Panics
/// With a one-line message when python or cv2 is missing or the script fails.
#[must_use]
pub fn run(
    workspace: &Path,
    images: &[PathBuf],
    cols: usize,
    rows: usize,
    reps: usize,
) -> (Vec<CvImage>, String) {
    let script = workspace.join("calib-data/opencv/detect_both.py");
    let py = python();
    let out = Command::new(&py)
        .arg(&script)
        .arg("--board")
        .arg(format!("{cols}x{rows}"))
        .arg("--reps")
        .arg(reps.to_string())
        .args(images)
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "cannot run {py} (install python3 and python3-opencv, or set OBSCURA_PYTHON): {e}"
            )
        });
    assert!(
        out.status.success(),
        "{} failed ({}): {} — OpenCV's detectors are required: install python3-opencv \
         (Debian: apt-get install python3-opencv) or set OBSCURA_PYTHON",
        script.display(),
        out.status,
        String::from_utf8_lossy(&out.stderr).trim()
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("detect_both.py output is JSON");
    let version = v["cv2_version"].as_str().unwrap_or("?").to_string();
    let entries = v["images"].as_array().expect("images array");
    assert_eq!(entries.len(), images.len(), "one entry per image");
    let list = entries
        .iter()
        .zip(images)
        .map(|(e, p)| {
            assert!(
                e.get("error").is_none(),
                "OpenCV cannot read {}: {}",
                p.display(),
                e["error"]
            );
            CvImage {
                image: p.clone(),
                size: [
                    e["image_size"][0].as_u64().unwrap_or(0) as usize,
                    e["image_size"][1].as_u64().unwrap_or(0) as usize,
                ],
                classic: result(&e["classic"]),
                sb: result(&e["sb"]),
            }
        })
        .collect();
    (list, version)
}

/// The row-major index of corner (row, col) read in one of the grid's four symmetries of a
/// W×H rectangle: 0 identity, 1 half turn, 2 rows reversed, 3 columns reversed. OpenCV's
/// order starts at any of the four outer corners and runs along the W side, so its listing is
/// one of these relative to Obscura's; the mirrors are accepted because OpenCV's order does
/// not fix the board's handedness (Obscura's is checked against the truth in
/// detect_hard_scenes.rs).
#[must_use]
pub fn symmetric_index(sym: usize, row: usize, col: usize, cols: usize, rows: usize) -> usize {
    let (r, c) = match sym {
        0 => (row, col),
        1 => (rows - 1 - row, cols - 1 - col),
        2 => (rows - 1 - row, col),
        _ => (row, cols - 1 - col),
    };
    r * cols + c
}

/// The smallest RMS distance (px) between Obscura's full-board corners `ours` (row-major) and
/// OpenCV's `theirs` over the four symmetries, and the symmetry that gives it.
#[must_use]
pub fn best_agreement(
    ours: &[[f64; 2]],
    theirs: &[[f64; 2]],
    cols: usize,
    rows: usize,
) -> (f64, usize) {
    let n = cols * rows;
    if ours.len() != n || theirs.len() != n {
        return (f64::INFINITY, 0);
    }
    (0..4)
        .map(|sym| {
            let mut sum = 0.0;
            for row in 0..rows {
                for col in 0..cols {
                    let a = ours[row * cols + col];
                    let b = theirs[symmetric_index(sym, row, col, cols, rows)];
                    sum += (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
                }
            }
            ((sum / n as f64).sqrt(), sym)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap_or((f64::INFINITY, 0))
}

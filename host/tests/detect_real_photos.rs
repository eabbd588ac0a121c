//! Real photos: Obscura's detector beside OpenCV's two detectors, run live, image by image
//! (issue 12's acceptance).
//!
//! Sets: `../shared/datasets/ros-fisheye-800` (24 fisheye photos, 8×6 board),
//! `../shared/datasets/udacity-carnd-1280` (20 car-camera photos, 9×6) — located by
//! `support::datasets`, which fails in one clear line when the folder is absent (never a silent
//! pass) — and the bundled `calib-data/photos/opencv-right` (13 photos, 9×6). OpenCV runs
//! through `calib-data/opencv/detect_both.py` (classic `findChessboardCorners` with
//! ADAPTIVE_THRESH | NORMALIZE_IMAGE + `cornerSubPix`, and `findChessboardCornersSB` with
//! NORMALIZE_IMAGE | EXHAUSTIVE | ACCURACY); without python3-opencv the test fails saying so.
//!
//! Per image:
//! * if either OpenCV detector finds the full board, Obscura finds it full, every corner;
//! * where Obscura and OpenCV have the full board, the corners agree to < [`AGREE_RMS_PX`] RMS
//!   in one of the board's symmetric readings (OpenCV's order starts at any outer corner),
//!   against the closer of OpenCV's two detectors — a wrong row order, a shifted or a
//!   transposed grid is several pixels off;
//!
//! and per set: enough images contribute corners (Obscura finds a board, full or partial,
//! with at least `min_corners` corners): fisheye-800 all 24, udacity at least 18 of 20
//! (the two 1281×721 images may be refused for their size), every bundled photo.
//!
//! Built with the test gates `python-opencv` and `real-photos` (host/Cargo.toml).
//! `cargo test -p obscura --features python-opencv,real-photos --test detect_real_photos --
//! --nocapture` prints a per-image table.

mod support;

use std::path::{Path, PathBuf};

use obscura::detect::{BoardSize, Detector};
use obscura::imageio::load_grey;
use support::datasets;
use support::opencv::{self, CvImage, best_agreement};

/// Largest RMS difference (px) between Obscura's and OpenCV's corners of the same full board:
/// the two sub-pixel refiners differ by ~0.05–0.15 px on these photos (JPEG, blur, fisheye
/// compression of the squares), while the smallest mislabelling moves corners by a whole
/// square (≥ 15 px here).
const AGREE_RMS_PX: f64 = 0.3;

/// One image's row of the table.
struct Row {
    name: String,
    size: [usize; 2],
    classic: bool,
    sb: bool,
    ours: String,
    ours_full: bool,
    contributes: bool,
    vs_classic: Option<(f64, usize)>,
    vs_sb: Option<(f64, usize)>,
}

/// Runs the three detectors on `images` and checks them; `need_contributing` is the least
/// number of images that must contribute corners.
fn check_set(set: &str, images: &[PathBuf], cols: usize, rows: usize, need_contributing: usize) {
    assert!(!images.is_empty(), "{set}: no images");
    let board = BoardSize::new(cols, rows).expect("board");
    let (cv, version) = opencv::run(&support::workspace(), images, cols, rows, 1);
    let mut detector = Detector::default();
    let min_corners = detector.settings().min_corners;
    let mut table: Vec<Row> = Vec::new();
    let mut failures: Vec<String> = Vec::new();
    for CvImage {
        image,
        size,
        classic,
        sb,
        ..
    } in &cv
    {
        let name = image
            .file_name()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let loaded = load_grey(image).unwrap_or_else(|e| panic!("{set}/{name}: {e}"));
        let result = detector.detect(&loaded.image, board);
        let (ours, ours_full, contributes, positions) = match &result {
            Ok(b) if b.is_full() => (
                format!("full {}", b.corners.len()),
                true,
                true,
                b.corners.iter().map(|c| c.position).collect::<Vec<_>>(),
            ),
            Ok(b) => (
                format!("partial {}/{}", b.corners.len(), board.corner_count()),
                false,
                b.corners.len() >= min_corners,
                Vec::new(),
            ),
            Err(e) => (format!("not found: {e}"), false, false, Vec::new()),
        };
        if (classic.found || sb.found) && !ours_full {
            failures.push(format!(
                "{set}/{name}: OpenCV finds the full board ({}) but Obscura reports {ours}",
                match (classic.found, sb.found) {
                    (true, true) => "classic and SB",
                    (true, false) => "classic",
                    _ => "SB",
                }
            ));
        }
        // Against each OpenCV detector that has the full board; the better one decides (the
        // two disagree with each other by up to ~1.2 px on the fisheye photos, where the
        // classic cornerSubPix window straddles compressed squares).
        let vs = |r: &opencv::CvResult| {
            (ours_full && r.found).then(|| best_agreement(&positions, &r.corners, cols, rows))
        };
        let (vs_classic, vs_sb) = (vs(classic), vs(sb));
        let agreement = [vs_classic, vs_sb]
            .into_iter()
            .flatten()
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((rms, _)) = agreement
            && (rms.is_nan() || rms >= AGREE_RMS_PX)
        {
            failures.push(format!(
                "{set}/{name}: Obscura's full board differs from OpenCV's by {rms:.3} px RMS \
                 in the best symmetric reading against the closer of OpenCV's detectors \
                 (≥ {AGREE_RMS_PX} px: wrong ordering?)"
            ));
        }
        table.push(Row {
            name,
            size: *size,
            classic: classic.found,
            sb: sb.found,
            ours,
            ours_full,
            contributes,
            vs_classic,
            vs_sb,
        });
    }
    let yes = |b: bool| if b { "full" } else { "-" };
    eprintln!("\n{set} ({cols}x{rows}, OpenCV {version}, min_corners {min_corners}):");
    eprintln!(
        "{:<22} {:>9} {:>8} {:>8} {:<40} {:>13} {:>13}",
        "image", "size", "classic", "SB", "Obscura", "vs classic px", "vs SB px"
    );
    let px = |a: Option<(f64, usize)>| {
        a.map_or_else(|| "-".into(), |(rms, sym)| format!("{rms:.3} (s{sym})"))
    };
    for r in &table {
        eprintln!(
            "{:<22} {:>9} {:>8} {:>8} {:<40} {:>13} {:>13}",
            r.name,
            format!("{}x{}", r.size[0], r.size[1]),
            yes(r.classic),
            yes(r.sb),
            r.ours,
            px(r.vs_classic),
            px(r.vs_sb)
        );
    }
    let count = |f: &dyn Fn(&Row) -> bool| table.iter().filter(|r| f(r)).count();
    let contributing = count(&|r| r.contributes);
    eprintln!(
        "{set}: full boards: OpenCV classic {}, SB {}, Obscura {}; images contributing corners \
         (Obscura) {contributing} of {} (need {need_contributing})",
        count(&|r| r.classic),
        count(&|r| r.sb),
        count(&|r| r.ours_full),
        table.len()
    );
    assert!(
        count(&|r| r.classic || r.sb) > 0,
        "{set}: OpenCV found no board at all — the comparison would be vacuous"
    );
    if contributing < need_contributing {
        failures.push(format!(
            "{set}: {contributing} of {} images contribute corners, need {need_contributing}",
            table.len()
        ));
    }
    for f in &failures {
        eprintln!("  FAIL {f}");
    }
    assert!(
        failures.is_empty(),
        "{set}: {} problems:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

fn set_images(dir: &Path) -> Vec<PathBuf> {
    datasets::images(dir)
}

#[test]
fn ros_fisheye_800_every_board_opencv_finds() {
    let dir = datasets::require(datasets::ROS_FISHEYE_800);
    let images = set_images(&dir);
    // All 24 photos show the whole board (OpenCV's classic detector finds all 24).
    check_set("ros-fisheye-800", &images, 8, 6, images.len());
}

#[test]
fn udacity_carnd_1280_every_board_opencv_finds() {
    let dir = datasets::require(datasets::UDACITY_CARND_1280);
    let images = set_images(&dir);
    // Issue 12: at least 18 of 20 contribute (the two 1281×721 images may be refused).
    const UDACITY_NEEDED: usize = 18;
    check_set("udacity-carnd-1280", &images, 9, 6, UDACITY_NEEDED);
}

#[test]
fn bundled_opencv_photos_every_board_opencv_finds() {
    let images = support::photos();
    check_set("opencv-right", &images, 9, 6, images.len());
}

/// The agreement check on OpenCV's own corners of a bundled photo: every symmetric reading of
/// the same corners agrees exactly, and the orderings a detector can get wrong — two rows
/// swapped, one row reversed, the grid shifted by one column — are far beyond the bound.
#[test]
fn agreement_check_catches_wrong_orderings() {
    let (cols, rows) = (9, 6);
    let images = support::photos();
    let (cv, _) = opencv::run(&support::workspace(), &images[..1], cols, rows, 1);
    let c = &cv[0].classic;
    assert!(c.found, "OpenCV finds the board in {}", images[0].display());
    let ours = c.corners.clone();
    for sym in 0..4 {
        let read: Vec<[f64; 2]> = (0..rows * cols)
            .map(|i| ours[opencv::symmetric_index(sym, i / cols, i % cols, cols, rows)])
            .collect();
        let (rms, best) = best_agreement(&ours, &read, cols, rows);
        assert!(
            rms < 1e-12 && best == sym,
            "symmetry {sym}: {rms} via {best}"
        );
    }
    let mut swapped = ours.clone();
    for col in 0..cols {
        swapped.swap(col, cols + col);
    }
    let mut reversed = ours.clone();
    reversed[..cols].reverse();
    let shifted: Vec<[f64; 2]> = (0..rows * cols)
        .map(|i| ours[(i / cols) * cols + (i % cols + 1) % cols])
        .collect();
    for (what, wrong) in [
        ("rows swapped", swapped),
        ("one row reversed", reversed),
        ("shifted", shifted),
    ] {
        let (rms, _) = best_agreement(&ours, &wrong, cols, rows);
        assert!(rms >= AGREE_RMS_PX, "{what}: {rms} px");
    }
}

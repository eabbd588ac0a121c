//! The 13 OpenCV sample photos (640×480, 9×6 inner corners): all found, consistently
//! ordered, and within a small distance of OpenCV's corners.
//!
//! Reference: `calib-data/detect/opencv_right_corners.json`, made once by
//! `calib-data/detect/opencv_detect.py` (its header has the command; OpenCV 4.6.0,
//! `findChessboardCorners` + `cornerSubPix` with a window of 0.3 × the corner spacing).
//! Tolerance: 0.15 px RMS and 0.4 px max per image. Neither detector is the truth on real
//! photos; on synthetic images with known truth (`detect_synthetic.rs`, the `detect` bench)
//! Obscura's error is several times smaller than OpenCV's, so the tolerance covers OpenCV's
//! own error (≈ 0.05–0.1 px on sharp edges) plus JPEG-decoder differences.

mod support;

use obscura::detect::{BoardCorners, BoardSize, Detector, RefineStatus};
use obscura::imageio::{ImageF32, load_grey};
use support::synth::{error_stats, match_errors};

const RMS_TOLERANCE: f64 = 0.15;
const MAX_TOLERANCE: f64 = 0.4;

fn board() -> BoardSize {
    BoardSize::new(9, 6).unwrap()
}

fn detect_all() -> Vec<(String, ImageF32, BoardCorners)> {
    let mut det = Detector::default();
    support::photos()
        .into_iter()
        .map(|p| {
            let img = load_grey(&p).unwrap().image;
            let found = det
                .detect(&img, board())
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, img, found)
        })
        .collect()
}

fn positions(b: &BoardCorners) -> Vec<[f64; 2]> {
    b.corners.iter().map(|c| c.position).collect()
}

#[test]
fn all_thirteen_found_with_54_refined_corners() {
    let all = detect_all();
    assert_eq!(all.len(), 13);
    for (name, img, b) in &all {
        assert_eq!(b.corners.len(), 54, "{name}");
        for c in &b.corners {
            assert_eq!(c.status, RefineStatus::Converged, "{name}: {c:?}");
            let [x, y] = c.position;
            assert!(
                x >= -0.5
                    && y >= -0.5
                    && x <= img.width() as f64 - 0.5
                    && y <= img.height() as f64 - 0.5
            );
        }
    }
}

#[test]
fn close_to_opencv() {
    let text = std::fs::read_to_string(
        support::workspace().join("calib-data/detect/opencv_right_corners.json"),
    )
    .unwrap();
    let fixture: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(fixture["cv2_version"], "4.6.0");
    let all = detect_all();
    let mut worst = 0.0f64;
    for (name, _, b) in &all {
        let entry = fixture["images"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["image"].as_str().unwrap().ends_with(name.as_str()))
            .unwrap_or_else(|| panic!("{name} not in the fixture"));
        assert_eq!(entry["found"], true, "{name}");
        let cv: Vec<[f64; 2]> = entry["corners"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
            .collect();
        assert_eq!(cv.len(), 54);
        let errs =
            match_errors(&positions(b), &cv).unwrap_or_else(|| panic!("{name}: not one-to-one"));
        let (rms, _, max, _) = error_stats(&errs);
        println!("{name}: rms {rms:.3} max {max:.3} px from OpenCV");
        assert!(
            rms <= RMS_TOLERANCE && max <= MAX_TOLERANCE,
            "{name}: rms {rms} max {max}"
        );
        worst = worst.max(rms);
    }
    println!("worst RMS difference {worst:.3} px");
}

/// Mean of the raw image over a small disc (radius 3 px) around `p`.
fn disc_mean(img: &ImageF32, p: [f64; 2]) -> f64 {
    let (mut s, mut n) = (0.0, 0.0);
    for dy in -3i64..=3 {
        for dx in -3i64..=3 {
            if dx * dx + dy * dy > 9 {
                continue;
            }
            let (x, y) = (p[0].round() as i64 + dx, p[1].round() as i64 + dy);
            if let Some(v) = img.get(x as usize, y as usize) {
                s += f64::from(v);
                n += 1.0;
            }
        }
    }
    s / n
}

/// Centre of the cell whose top-left corner is (row r, col c).
fn cell_centre(p: &[[f64; 2]], r: usize, c: usize) -> [f64; 2] {
    let k = r * 9 + c;
    let q = [p[k], p[k + 1], p[k + 9], p[k + 10]];
    [
        q.iter().map(|v| v[0]).sum::<f64>() / 4.0,
        q.iter().map(|v| v[1]).sum::<f64>() / 4.0,
    ]
}

/// The documented order, checked on the raw pixels: rows of 9 (corner 8 ends row 0: the
/// distance 0→8 spans 8 squares, 0→45 only 5), not mirrored, the first cell dark and the last
/// light (9 + 6 is odd), so corner 0 is the same physical corner of the board in all images.
#[test]
fn ordering_is_the_documented_one_in_every_photo() {
    for (name, img, b) in detect_all() {
        let p = positions(&b);
        let d = |a: usize, c: usize| (p[a][0] - p[c][0]).hypot(p[a][1] - p[c][1]);
        assert!(d(0, 8) > d(0, 45), "{name}: rows are not the long side");
        let (ec, er) = (
            [p[1][0] - p[0][0], p[1][1] - p[0][1]],
            [p[9][0] - p[0][0], p[9][1] - p[0][1]],
        );
        assert!(ec[0] * er[1] - ec[1] * er[0] > 0.0, "{name}: mirrored");
        let first = disc_mean(&img, cell_centre(&p, 0, 0));
        let second = disc_mean(&img, cell_centre(&p, 0, 1));
        let last = disc_mean(&img, cell_centre(&p, 4, 7));
        assert!(
            first + 0.2 < second,
            "{name}: first cell is not dark ({first} vs {second})"
        );
        assert!(last > first + 0.2, "{name}: last cell is not light");
    }
}

/// Rotating the image by 180° maps corner k to (w − 1 − x, h − 1 − y) with the same index.
#[test]
fn order_and_positions_invariant_under_180_degree_rotation() {
    let mut det = Detector::default();
    for (name, img, b) in detect_all() {
        let mut data = img.data().to_vec();
        data.reverse();
        let rotated = ImageF32::new(img.width(), img.height(), data).unwrap();
        let rb = det
            .detect(&rotated, board())
            .unwrap_or_else(|e| panic!("{name} rotated: {e}"));
        let (w, h) = (img.width() as f64 - 1.0, img.height() as f64 - 1.0);
        for (k, (c, r)) in b.corners.iter().zip(&rb.corners).enumerate() {
            let back = [w - r.position[0], h - r.position[1]];
            let e = (back[0] - c.position[0]).hypot(back[1] - c.position[1]);
            assert!(
                e < 0.01,
                "{name}: corner {k} differs by {e} px after rotation"
            );
        }
    }
}

/// The photos halved (2×2 box, squares ≈ 10–16 px): still found, in the same order, within
/// 0.25 px (of the half-size image) of the full-size corners mapped down. At this size the
/// board's dark frame beyond its thin white margin makes the outer squares' edge points look
/// like X-junctions; the grid must not take them for a row.
#[test]
fn half_size_photos_found_in_the_same_order() {
    let mut det = Detector::default();
    for (name, img, full) in detect_all() {
        let (w, h) = (img.width() / 2, img.height() / 2);
        let px = |x: usize, y: usize| img.get(x, y).unwrap();
        let half = ImageF32::from_fn(w, h, |x, y| {
            0.25 * (px(2 * x, 2 * y)
                + px(2 * x + 1, 2 * y)
                + px(2 * x, 2 * y + 1)
                + px(2 * x + 1, 2 * y + 1))
        });
        let b = det
            .detect(&half, board())
            .unwrap_or_else(|e| panic!("{name} halved: {e}"));
        for (k, (c, f)) in b.corners.iter().zip(&full.corners).enumerate() {
            // Half-size pixel x covers full-size 2x, 2x + 1: centre 2x + 0.5.
            let down = [(f.position[0] - 0.5) / 2.0, (f.position[1] - 0.5) / 2.0];
            let e = (c.position[0] - down[0]).hypot(c.position[1] - down[1]);
            assert!(e < 0.25, "{name} halved: corner {k} off by {e} px");
        }
    }
}

/// Asking for a board one row or column smaller than the one in view is a wrong size, not a
/// subset of it.
#[test]
fn one_line_smaller_board_is_wrong_size() {
    let mut det = Detector::default();
    for (name, img, _) in detect_all() {
        for (w, h) in [(8, 6), (9, 5)] {
            let r = det.detect(&img, BoardSize::new(w, h).unwrap());
            assert!(
                matches!(r, Err(obscura::detect::NotFound::WrongBoardSize { .. })),
                "{name} as {w}x{h}: {r:?}"
            );
        }
    }
}

//! Knob: detection on the hard bundled scenes of issue 12 — `fisheye-closeup`, `steep-tilt`,
//! `partial-border`, `fisheye-twin` — against their exact truth, with the default detector.
//!
//! Per scene (every view in the full report, every [`QUICK_VIEW_STEP`]-th with `--quick`):
//! * **boards found**: views whose board has at least `min_corners` detectable corners (visible
//!   in the truth and more than [`BORDER_MARGIN_PX`] inside the image) and for which the
//!   detector reports a board (full, or partial with its board indices);
//! * **corners recalled**: detectable corners of those views on which a reported corner lies
//!   (within [`MATCH_RADIUS_PX`]);
//! * **error**: RMS distance of the reported corners to the true corners they lie on;
//! * **wrong index**: reported corners whose board index disagrees with the view's best rigid
//!   relabelling of the grid (a k·90° turn plus an integer shift, never a mirror — any such
//!   labelling is valid for a partial board, see `obscura::detect`), plus reported corners on no
//!   true corner;
//! * **cost**: median ms per image over the repetitions, one thread.
//!
//! Beside it, **OpenCV** on the same rendered images when Debian's `python3-opencv` is there
//! (`/usr/bin/python3`, or `$OBSCURA_PYTHON`): `calib-data/opencv/detect_both.py` runs the
//! classic `findChessboardCorners` + `cornerSubPix` and `findChessboardCornersSB` on one
//! thread; the row gives how many required boards each finds (OpenCV returns full boards
//! only) and the classic detector's median ms per image. Without cv2 the columns say so.

use std::collections::HashMap;
use std::path::Path;

use serde::Serialize;

use crate::detect::{BoardCorners, BoardSize, Detector};
use crate::formats::truth_json::{TruthView, build};
use crate::imageio::ImageF32;
use crate::render::Renderer;
use crate::scene::load_scene;

use super::ReportError;
use super::table::{Cell, Knob, Row};
use crate::stats::median;

/// The scenes of the knob (`calib-data/scenes/<name>.toml`).
pub const HARD_SCENES: [&str; 4] = [
    "fisheye-closeup",
    "steep-tilt",
    "partial-border",
    "fisheye-twin",
];
/// `--quick`: every 4th view (3–6 views per scene, ≈ 1 s in all).
pub const QUICK_VIEW_STEP: usize = 4;
/// Corners this close to the border (px) are not required (the refinement window would leave
/// the image).
pub const BORDER_MARGIN_PX: f64 = crate::detect::BORDER_REACH_PX;
/// A reported corner lies on a true corner within this distance (far below any square).
pub const MATCH_RADIUS_PX: f64 = 0.5;

/// One scene's detection figures.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct DetectionPoint {
    /// Scene name.
    pub scene: String,
    /// Image size.
    pub image_size: [usize; 2],
    /// Views detected.
    pub views: usize,
    /// Views whose board is required (≥ min_corners detectable corners).
    pub required: usize,
    /// Of those, views where a board was reported.
    pub found: usize,
    /// Of those, views reported whole (every corner of the board).
    pub found_full: usize,
    /// Detectable corners of the required views.
    pub detectable: usize,
    /// Of those, corners recalled.
    pub recalled: usize,
    /// RMS (px) of the reported corners against the truth.
    pub rms_px: f64,
    /// Reported corners with a wrong index or on no true corner.
    pub wrong: usize,
    /// Median ms per image.
    pub ms_per_image: f64,
    /// OpenCV on the same images, when python3 with cv2 could be run.
    pub opencv: Option<OpenCvPoint>,
}

/// OpenCV's detectors on one scene's images (required views only).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct OpenCvPoint {
    /// cv2 version.
    pub version: String,
    /// Required boards found (whole) by `findChessboardCorners`.
    pub classic_found: usize,
    /// Required boards found (whole) by `findChessboardCornersSB`.
    pub sb_found: usize,
    /// Median ms per image of the classic detector with `cornerSubPix`.
    pub classic_ms: f64,
    /// Median ms per image of `findChessboardCornersSB`.
    pub sb_ms: f64,
}

/// The interpreter that has cv2 (Debian's `python3-opencv` installs it for
/// `/usr/bin/python3`; a `python3` first on PATH may lack it); `OBSCURA_PYTHON` overrides.
#[must_use]
pub fn python() -> String {
    std::env::var("OBSCURA_PYTHON").unwrap_or_else(|_| "/usr/bin/python3".into())
}

/// Runs `calib-data/opencv/detect_both.py` on `images` (written as 8-bit PNGs to a temporary
/// folder); `required[k]` says whether image k counts. `None` when python3/cv2 cannot be run
/// or its output cannot be read (the report then says OpenCV was not run).
fn opencv_on(
    calib_data: &Path,
    board: BoardSize,
    images: &[ImageF32],
    required: &[bool],
) -> Option<OpenCvPoint> {
    let script = calib_data.join("opencv").join("detect_both.py");
    if !script.is_file() {
        return None;
    }
    let dir = std::env::temp_dir().join(format!(
        "obscura-report-opencv-{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    ));
    std::fs::create_dir_all(&dir).ok()?;
    let result = (|| {
        let mut paths = Vec::with_capacity(images.len());
        for (k, img) in images.iter().enumerate() {
            let p = dir.join(format!("view_{k:03}.png"));
            crate::imageio::save_png(&p, img, crate::imageio::PngDepth::Eight).ok()?;
            paths.push(p);
        }
        let out = std::process::Command::new(python())
            .arg(&script)
            .arg("--board")
            .arg(board.to_string())
            .args(["--reps", "1"])
            .args(&paths)
            .output()
            .ok()?;
        if !out.status.success() {
            return None;
        }
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).ok()?;
        let list = v.get("images")?.as_array()?;
        let mut p = OpenCvPoint {
            version: v.get("cv2_version")?.as_str()?.to_owned(),
            ..OpenCvPoint::default()
        };
        let (mut cms, mut sms) = (Vec::new(), Vec::new());
        for (e, &req) in list.iter().zip(required) {
            let found = |d: &str| {
                e.get(d)
                    .and_then(|x| x.get("found"))
                    .and_then(serde_json::Value::as_bool)
                    .unwrap_or(false)
            };
            let ms = |d: &str| {
                e.get(d)
                    .and_then(|x| x.get("ms"))
                    .and_then(serde_json::Value::as_f64)
            };
            if req {
                p.classic_found += usize::from(found("classic"));
                p.sb_found += usize::from(found("sb"));
            }
            cms.extend(ms("classic"));
            sms.extend(ms("sb"));
        }
        p.classic_ms = median(&mut cms);
        p.sb_ms = median(&mut sms);
        Some(p)
    })();
    let _ = std::fs::remove_dir_all(&dir);
    result
}

/// Quarter turn k of a grid index (never a mirror).
fn turn(k: usize, (r, c): (i64, i64)) -> (i64, i64) {
    match k % 4 {
        0 => (r, c),
        1 => (c, -r),
        2 => (-r, -c),
        _ => (-c, r),
    }
}

/// One view's (recalled, sum of squared errors, matched corners, wrong corners).
fn score(
    view: &TruthView,
    cols: usize,
    found: &BoardCorners,
    detectable: &[bool],
) -> (usize, f64, usize, usize) {
    let mut on_true = vec![false; view.corners.len()];
    let (mut sum2, mut matched, mut stray) = (0.0, 0usize, 0usize);
    let mut pairs = Vec::new();
    for (idx, c) in found.iter() {
        let nearest = view
            .corners
            .iter()
            .enumerate()
            .filter_map(|(i, t)| {
                t.map(|[x, y]| (i, (c.position[0] - x).powi(2) + (c.position[1] - y).powi(2)))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match nearest {
            Some((i, d2)) if d2.sqrt() <= MATCH_RADIUS_PX => {
                on_true[i] = true;
                sum2 += d2;
                matched += 1;
                pairs.push((
                    (idx.row as i64, idx.col as i64),
                    ((i / cols) as i64, (i % cols) as i64),
                ));
            }
            _ => stray += 1,
        }
    }
    let recalled = detectable
        .iter()
        .zip(&on_true)
        .filter(|&(&d, &o)| d && o)
        .count();
    let agree = (0..4)
        .map(|k| {
            let mut votes: HashMap<(i64, i64), usize> = HashMap::new();
            for &(d, t) in &pairs {
                let r = turn(k, d);
                *votes.entry((t.0 - r.0, t.1 - r.1)).or_default() += 1;
            }
            votes.values().copied().max().unwrap_or(0)
        })
        .max()
        .unwrap_or(0);
    (recalled, sum2, matched, stray + pairs.len() - agree)
}

fn detectable(view: &TruthView, size: [usize; 2]) -> Vec<bool> {
    let [w, h] = size.map(|v| v as f64);
    let m = BORDER_MARGIN_PX;
    view.corners
        .iter()
        .zip(&view.visible)
        .map(|(c, &vis)| {
            vis && c.is_some_and(|[x, y]| {
                x >= -0.5 + m && x <= w - 0.5 - m && y >= -0.5 + m && y <= h - 0.5 - m
            })
        })
        .collect()
}

/// Measures every hard scene present in `calib_data/scenes` (a missing one is an error).
///
/// # Errors
/// [`ReportError::Scene`] or [`ReportError::Render`] naming the scene.
pub fn measure(
    calib_data: &Path,
    quick: bool,
    repeats: usize,
) -> Result<Vec<DetectionPoint>, ReportError> {
    let step = if quick { QUICK_VIEW_STEP } else { 1 };
    let mut out = Vec::new();
    for name in HARD_SCENES {
        let path = calib_data.join("scenes").join(format!("{name}.toml"));
        let err = |e: String| ReportError::Scene(name.into(), e);
        let scene = load_scene(&path).map_err(|e| err(e.to_string()))?;
        let renderer =
            Renderer::new(&scene).map_err(|e| ReportError::Render(name.into(), e.to_string()))?;
        let truth = build(&scene, renderer.plan(), &[])
            .map_err(|e| ReportError::Render(name.into(), e.to_string()))?;
        let board =
            BoardSize::new(scene.board.cols, scene.board.rows).map_err(|e| err(e.to_string()))?;
        let size = truth.camera.image_size;
        let mut detector = Detector::default();
        let min_corners = detector.settings().min_corners;
        let mut p = DetectionPoint {
            scene: name.into(),
            image_size: size,
            ..DetectionPoint::default()
        };
        let (mut sum2, mut matched) = (0.0, 0usize);
        let mut images: Vec<ImageF32> = Vec::new();
        let mut required_views: Vec<bool> = Vec::new();
        for k in (0..scene.views.len()).step_by(step) {
            let img = renderer
                .render_view(k, &|_| {})
                .map_err(|e| ReportError::Render(name.into(), e.to_string()))?
                .to_grey();
            let view = &truth.views[k];
            let det = detectable(view, size);
            let n_det = det.iter().filter(|&&d| d).count();
            let required = n_det >= min_corners;
            p.views += 1;
            if required {
                p.required += 1;
                p.detectable += n_det;
            }
            if let Ok(found) = detector.detect(&img, board) {
                let (recalled, s2, m, wrong) = score(view, board.cols(), &found, &det);
                sum2 += s2;
                matched += m;
                p.wrong += wrong;
                if required {
                    p.found += 1;
                    p.found_full += usize::from(found.is_full());
                    p.recalled += recalled;
                }
            }
            images.push(img);
            required_views.push(required);
        }
        p.rms_px = if matched > 0 {
            (sum2 / matched as f64).sqrt()
        } else {
            f64::NAN
        };
        let mut times = Vec::with_capacity(repeats.max(1));
        for _ in 0..repeats.max(1) {
            let start = std::time::Instant::now();
            for img in &images {
                let _ = detector.detect(img, board);
            }
            times.push(start.elapsed().as_secs_f64());
        }
        p.ms_per_image = 1e3 * median(&mut times) / images.len().max(1) as f64;
        p.opencv = opencv_on(calib_data, board, &images, &required_views);
        out.push(p);
    }
    Ok(out)
}

/// The knob table: one row per scene (its own group).
#[must_use]
pub fn knob(points: &[DetectionPoint], quick: bool) -> Knob {
    let rows = points
        .iter()
        .map(|p| Row {
            group: p.scene.clone(),
            label: "default detector".into(),
            cost: p.ms_per_image,
            error: p.rms_px,
            extra: vec![
                Cell::Text(format!("{}×{}", p.image_size[0], p.image_size[1])),
                Cell::Text(format!("{}/{}", p.found, p.required)),
                Cell::from(p.found_full),
                Cell::Text(format!("{}/{}", p.recalled, p.detectable)),
                Cell::from(p.wrong),
                Cell::Text(p.opencv.as_ref().map_or_else(
                    || "not run".to_owned(),
                    |o| format!("{}/{}", o.classic_found, p.required),
                )),
                Cell::Text(p.opencv.as_ref().map_or_else(
                    || "not run".to_owned(),
                    |o| format!("{}/{}", o.sb_found, p.required),
                )),
                Cell::Text(
                    p.opencv
                        .as_ref()
                        .map_or_else(|| "—".to_owned(), |o| format!("{:.1}", o.classic_ms)),
                ),
            ],
        })
        .collect();
    let views = if quick {
        format!(" `--quick`: every {QUICK_VIEW_STEP}th view.")
    } else {
        String::new()
    };
    Knob::new(
        "detect-hard",
        "Detection on the hard scenes (fisheye close-ups, steep tilts, boards cut by the border)",
        format!(
            "The scenes `calib-data/scenes/{{fisheye-closeup,steep-tilt,partial-border,fisheye-twin}}.toml` \
             (issue 12) rendered and detected with the default detector, one thread.{views} A board \
             is required when at least min_corners of its corners are visible and more than \
             {BORDER_MARGIN_PX} px inside the image; found = required boards reported (full or \
             partial); recalled = required corners a reported corner lies on (≤ {MATCH_RADIUS_PX} px); \
             error = RMS of the reported corners vs truth.json; wrong = reported corners whose \
             index disagrees with the view's best rigid relabelling of the grid (k·90° turn + \
             shift, no mirror) or that lie on no true corner. OpenCV columns: required boards \
             found whole by `findChessboardCorners` (+ `cornerSubPix`) and by \
             `findChessboardCornersSB` on the same images, and the classic detector's ms/image, \
             run through `calib-data/opencv/detect_both.py` when python3 with cv2 is installed \
             (\"not run\" otherwise; OpenCV returns full boards only; real photos: `cargo bench \
             -p obscura --bench detect_real`)."
        ),
        "ms/image",
        "corner RMS px",
        &[
            "image",
            "boards found",
            "found whole",
            "corners recalled",
            "wrong index",
            "OpenCV classic found",
            "OpenCV SB found",
            "OpenCV classic ms/image",
        ],
        rows,
        0.03,
    )
}

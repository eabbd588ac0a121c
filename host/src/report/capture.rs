//! A bundled scene rendered and detected once, shared by the knobs that need images: the
//! distortion-model knob (calibration), the corner-refinement knob (detection) and the
//! renderer knob (Mpixel/s per effect plan).

use std::path::Path;
use std::time::Instant;

use crate::detect::{BoardCorners, BoardSize, Detector};
use crate::formats::truth_json::build;
use crate::imageio::ImageF32;
use crate::render::Renderer;
use crate::scene::{Scene, load_scene};

use super::ReportError;
use crate::stats::median;

/// One scene's rendered views with their truth and detected corners.
#[derive(Debug)]
pub struct Capture {
    /// Scene name (file stem).
    pub name: String,
    /// The scene.
    pub scene: Scene,
    /// The board.
    pub board: BoardSize,
    /// The effect plan's label.
    pub plan: String,
    /// The rendered view indices.
    pub views: Vec<usize>,
    /// True corner pixels per rendered view (board order; `None` where not visible).
    pub truth: Vec<Vec<Option<[f64; 2]>>>,
    /// Detected corners per rendered view, all W·H in board order (`None`: not found, or only
    /// a partial board — the report's measurements compare full boards, corner by corner).
    pub detected: Vec<Option<Vec<[f64; 2]>>>,
    /// The grey images, if kept.
    pub images: Vec<ImageF32>,
    /// Median render time per view (s), radiance to quantised codes (one thread pool, all
    /// cores).
    pub render_seconds: f64,
}

/// Renders views `views` of the scene at `path` (all views if `None`), detects the board in
/// each, and keeps the images if `keep_images`.
///
/// # Errors
/// [`ReportError::Scene`] or [`ReportError::Render`] naming the scene.
pub fn capture(
    path: &Path,
    views: Option<&[usize]>,
    keep_images: bool,
    detect: bool,
) -> Result<Capture, ReportError> {
    let name = path.file_stem().map_or_else(
        || path.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    );
    let scene = load_scene(path).map_err(|e| ReportError::Scene(name.clone(), e.to_string()))?;
    let renderer =
        Renderer::new(&scene).map_err(|e| ReportError::Render(name.clone(), e.to_string()))?;
    let truth_file = build(&scene, renderer.plan(), &[])
        .map_err(|e| ReportError::Render(name.clone(), e.to_string()))?;
    let board = BoardSize::new(scene.board.cols, scene.board.rows)
        .map_err(|e| ReportError::Scene(name.clone(), e.to_string()))?;
    let views: Vec<usize> = match views {
        Some(v) => v
            .iter()
            .copied()
            .filter(|&k| k < scene.views.len())
            .collect(),
        None => (0..scene.views.len()).collect(),
    };
    let mut detector = Detector::default();
    let (mut truth, mut detected, mut images, mut times) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for &k in &views {
        let start = Instant::now();
        let view = renderer
            .render_view(k, &|_| {})
            .map_err(|e| ReportError::Render(name.clone(), e.to_string()))?;
        times.push(start.elapsed().as_secs_f64());
        let grey = view.to_grey();
        let found = if detect {
            // Full boards only: the knobs zip these with the truth in board order and
            // calibrate them as full views (a partial board carries indices they ignore).
            detector
                .detect(&grey, board)
                .ok()
                .filter(BoardCorners::is_full)
                .map(|b| b.corners.iter().map(|c| c.position).collect())
        } else {
            None
        };
        detected.push(found);
        truth.push(
            truth_file
                .views
                .get(k)
                .map(|v| v.corners.clone())
                .unwrap_or_default(),
        );
        if keep_images {
            images.push(grey);
        }
    }
    Ok(Capture {
        name,
        plan: renderer.plan().label(),
        scene,
        board,
        views,
        truth,
        detected,
        images,
        render_seconds: median(&mut times),
    })
}

/// RMS distance (px) between `found` and the true corners (those visible), and their count.
#[must_use]
pub fn corner_rms(found: &[[f64; 2]], truth: &[Option<[f64; 2]>]) -> (f64, usize) {
    rms_of_pairs(found.iter().zip(truth))
}

/// [`corner_rms`] of a found board, full or partial: each corner against the truth of its
/// own board index.
#[must_use]
pub fn board_rms(found: &BoardCorners, truth: &[Option<[f64; 2]>]) -> (f64, usize) {
    let board = found.board;
    rms_of_pairs(
        found
            .iter()
            .filter_map(|(k, c)| truth.get(k.linear(board)).map(|t| (&c.position, t))),
    )
}

/// RMS distance over the pairs whose truth is visible, and their number.
fn rms_of_pairs<'a>(
    pairs: impl Iterator<Item = (&'a [f64; 2], &'a Option<[f64; 2]>)>,
) -> (f64, usize) {
    let (mut sum, mut n) = (0.0, 0usize);
    for (c, t) in pairs {
        if let Some(t) = t {
            sum += (c[0] - t[0]).powi(2) + (c[1] - t[1]).powi(2);
            n += 1;
        }
    }
    (
        if n > 0 {
            (sum / n as f64).sqrt()
        } else {
            f64::NAN
        },
        n,
    )
}

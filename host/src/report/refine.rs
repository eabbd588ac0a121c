//! Knob: corner refinement settings — the refinement window (largest half-window) and the
//! Gauss–Newton iteration cap — corner RMS error against the renderer's truth vs time.
//!
//! Two measurements per setting (everything else at the detector's defaults), one thread:
//! * **refinement alone** ([`refine_corner`]): every true corner of the captured views, started
//!   from its true position rounded to the nearest pixel (≤ 0.71 px off, as a detection-scale
//!   saddle is), with the local corner spacing from the truth; error = RMS distance of the
//!   results to the truth, a corner that does not converge counting at its start; cost =
//!   median µs per corner;
//! * **whole detection** ([`Detector::detect`]): the boards found (a cap too low leaves corners
//!   unconverged, and the detector then reports the image as low-quality rather than return
//!   them), their RMS error, and the median ms per image.

use serde::Serialize;

use crate::detect::{
    Detector, DetectorSettings, MAX_ITERATIONS, RefineSettings, RefineStatus, refine_corner,
};

use super::capture::{Capture, board_rms};
use super::table::{Cell, Knob, Row};
use super::timing::median_seconds;

/// Largest half-windows swept (px); the default is 9.
pub const HALF_WINDOWS: [usize; 5] = [3, 5, 7, 9, 12];
/// Iteration caps swept; the default is [`MAX_ITERATIONS`] (30).
pub const ITERATION_CAPS: [usize; 6] = [3, 5, 10, 15, 20, MAX_ITERATIONS];

/// One setting on one scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RefinePoint {
    /// Scene name.
    pub scene: String,
    /// Largest half-window (px).
    pub max_half_window: usize,
    /// Iteration cap.
    pub max_iterations: usize,
    /// RMS corner error against the truth over the found images (px).
    pub rms_px: f64,
    /// Images where the board was found / images.
    pub found: usize,
    /// Images tried.
    pub images: usize,
    /// Median ms per image (detection and refinement).
    pub ms_per_image: f64,
    /// Refinement alone: RMS error (px) over all true corners, unconverged ones at their start.
    pub refine_rms_px: f64,
    /// Refinement alone: fraction of corners converged.
    pub refine_converged: f64,
    /// Refinement alone: median µs per corner.
    pub refine_us_per_corner: f64,
}

/// A corner to refine: its start, its local spacing and its true position.
struct Job {
    start: [f64; 2],
    spacing: f64,
    truth: [f64; 2],
    image: usize,
}

/// The refinement jobs of a capture: every visible true corner with a visible neighbour.
fn jobs(cap: &Capture) -> Vec<Job> {
    let (w, h) = (cap.board.cols(), cap.board.rows());
    let mut out = Vec::new();
    for (image, truth) in cap.truth.iter().enumerate().take(cap.images.len()) {
        for r in 0..h {
            for c in 0..w {
                let Some(Some(t)) = truth.get(r * w + c) else {
                    continue;
                };
                let mut spacing = f64::INFINITY;
                for (dr, dc) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                    let (rr, cc) = (r as i64 + dr, c as i64 + dc);
                    if rr < 0 || cc < 0 || rr >= h as i64 || cc >= w as i64 {
                        continue;
                    }
                    if let Some(Some(q)) = truth.get(rr as usize * w + cc as usize) {
                        spacing = spacing.min((q[0] - t[0]).hypot(q[1] - t[1]));
                    }
                }
                if spacing.is_finite() {
                    out.push(Job {
                        start: [t[0].round(), t[1].round()],
                        spacing,
                        truth: *t,
                        image,
                    });
                }
            }
        }
    }
    out
}

/// Sweeps the settings over the captured images of `cap`.
#[must_use]
pub fn measure(cap: &Capture, repeats: usize) -> Vec<RefinePoint> {
    let mut out = Vec::new();
    let work = jobs(cap);
    for &max_iterations in &ITERATION_CAPS {
        for &max_half_window in &HALF_WINDOWS {
            let settings = DetectorSettings {
                refine: RefineSettings {
                    max_half_window,
                    max_iterations,
                    ..RefineSettings::default()
                },
                ..DetectorSettings::default()
            };
            let mut detector = Detector::new(settings);
            let (mut sum2, mut n, mut found) = (0.0, 0usize, 0usize);
            for (img, truth) in cap.images.iter().zip(&cap.truth) {
                if let Ok(b) = detector.detect(img, cap.board) {
                    let (rms, k) = board_rms(&b, truth);
                    if k > 0 {
                        sum2 += rms * rms * k as f64;
                        n += k;
                    }
                    found += 1;
                }
            }
            let seconds = median_seconds(repeats, || {
                for img in &cap.images {
                    let _ = detector.detect(img, cap.board);
                }
            });
            let refine = settings.refine;
            let (mut sum2r, mut converged) = (0.0, 0usize);
            for j in &work {
                let c = refine_corner(&cap.images[j.image], j.start, j.spacing, &refine);
                let at = if c.status == RefineStatus::Converged {
                    converged += 1;
                    c.position
                } else {
                    j.start
                };
                sum2r += (at[0] - j.truth[0]).powi(2) + (at[1] - j.truth[1]).powi(2);
            }
            let refine_seconds = median_seconds(repeats, || {
                for j in &work {
                    let _ = refine_corner(&cap.images[j.image], j.start, j.spacing, &refine);
                }
            });
            let n_jobs = work.len().max(1) as f64;
            out.push(RefinePoint {
                scene: cap.name.clone(),
                max_half_window,
                max_iterations,
                rms_px: if n > 0 {
                    (sum2 / n as f64).sqrt()
                } else {
                    f64::NAN
                },
                found,
                images: cap.images.len(),
                ms_per_image: 1e3 * seconds / cap.images.len().max(1) as f64,
                refine_rms_px: (sum2r / n_jobs).sqrt(),
                refine_converged: converged as f64 / n_jobs,
                refine_us_per_corner: 1e6 * refine_seconds / n_jobs,
            });
        }
    }
    out
}

/// The knob table, grouped by scene.
#[must_use]
pub fn knob(points: &[RefinePoint]) -> Knob {
    let defaults = RefineSettings::default();
    let rows = points
        .iter()
        .map(|p| Row {
            group: p.scene.clone(),
            label: format!(
                "half-window ≤ {} px, ≤ {} iterations{}",
                p.max_half_window,
                p.max_iterations,
                if p.max_half_window == defaults.max_half_window
                    && p.max_iterations == defaults.max_iterations
                {
                    " (default)"
                } else {
                    ""
                }
            ),
            cost: p.refine_us_per_corner,
            error: p.refine_rms_px,
            extra: vec![
                Cell::Text(format!("{:.1} %", 100.0 * p.refine_converged)),
                Cell::Num(p.ms_per_image),
                Cell::Text(format!("{}/{}", p.found, p.images)),
                Cell::Num(p.rms_px),
            ],
        })
        .collect();
    Knob::new(
        "refine",
        "Corner refinement window and iterations",
        "Each (largest half-window, iteration cap), other settings at their defaults, one \
         thread. Refinement alone: every true corner of the scene's captured views refined from \
         its true position rounded to the nearest pixel; error = RMS distance to truth.json (an \
         unconverged corner counts at its start); cost = median µs per corner. Whole detection \
         of the same 1280×960 views: ms per image, boards found, and their corner RMS (module \
         docs of `host/src/report/refine.rs`)."
            .into(),
        "refine µs/corner",
        "corner RMS px",
        &[
            "converged",
            "detect ms/image",
            "boards found",
            "detected corner RMS px",
        ],
        rows,
        CORNER_GOOD_ENOUGH,
    )
}

/// A corner RMS below this (px) is at the detector's target on clean scenes.
pub const CORNER_GOOD_ENOUGH: f64 = 0.01;

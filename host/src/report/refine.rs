//! Knob: corner refinement settings — the refinement window (largest half-window) and the
//! Gauss–Newton iteration cap — corner RMS error against the renderer's truth vs ms/image.
//!
//! The captured views of a scene are detected with each setting (everything else at the
//! detector's defaults); the error is the RMS distance of the found corners to `truth.json`'s
//! over the images where the board was found, and the detection rate is reported beside it (a
//! cap too low leaves corners unconverged, and the detector then reports the image as
//! low-quality rather than return them). Time: median over repetitions of detecting all the
//! images, per image, one thread.

use serde::Serialize;

use crate::detect::{Detector, DetectorSettings, MAX_ITERATIONS, RefineSettings};

use super::capture::{Capture, corner_rms};
use super::table::{Cell, Knob, Row};
use super::timing::median_seconds;

/// Largest half-windows swept (px); the default is 9.
pub const HALF_WINDOWS: [usize; 5] = [3, 5, 7, 9, 12];
/// Iteration caps swept; the default is [`MAX_ITERATIONS`] (30).
pub const ITERATION_CAPS: [usize; 5] = [5, 10, 15, 20, MAX_ITERATIONS];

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
}

/// Sweeps the settings over the captured images of `cap`.
#[must_use]
pub fn measure(cap: &Capture, repeats: usize) -> Vec<RefinePoint> {
    let mut out = Vec::new();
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
                    let pos: Vec<[f64; 2]> = b.corners.iter().map(|c| c.position).collect();
                    let (rms, k) = corner_rms(&pos, truth);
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
            out.push(RefinePoint {
                scene: cap.name.clone(),
                max_half_window,
                max_iterations,
                rms_px: if n > 0 { (sum2 / n as f64).sqrt() } else { f64::NAN },
                found,
                images: cap.images.len(),
                ms_per_image: 1e3 * seconds / cap.images.len().max(1) as f64,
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
            cost: p.ms_per_image,
            // A setting that loses an image has no error to offer over the whole set.
            error: if p.found == p.images { p.rms_px } else { f64::NAN },
            extra: vec![
                Cell::Num(p.rms_px),
                Cell::Text(format!("{}/{}", p.found, p.images)),
            ],
        })
        .collect();
    Knob::new(
        "refine",
        "Corner refinement window and iterations",
        "The rendered views of each scene detected with each (largest half-window, iteration \
         cap), other settings at their defaults; error = RMS corner distance to truth.json when \
         the board was found in every image (a setting that loses an image has no error and is \
         off the front; the found-images RMS is beside it); time = median ms per 1280×960 \
         image (detection and refinement), one thread."
            .into(),
        "ms/image",
        "corner RMS px",
        &["corner RMS px (found images)", "boards found"],
        rows,
        CORNER_GOOD_ENOUGH,
    )
}

/// A corner RMS below this (px) is at the detector's target on clean scenes.
pub const CORNER_GOOD_ENOUGH: f64 = 0.01;

//! Knob: number of views and corner noise — parameter error and the solver's reported standard
//! deviation vs solve time, on seeded synthetic scenes (`calibrate::synthetic`: 1280×960,
//! f ≈ 800, opencv5 barrel lens, 9×6 board, Gaussian corner noise) so the truth is exact.

use serde::Serialize;

use crate::calibrate::synthetic::{Scene, SceneOptions};
use crate::calibrate::{CalibrationOptions, calibrate};

use super::table::{Cell, Knob, Row};
use super::timing::median_seconds;

/// Seed of every synthetic scene of this knob.
pub const SEED: u64 = 8;
/// Names of the pinhole parameters compared.
const PARAMS: [&str; 4] = ["fx", "fy", "cx", "cy"];

/// One (views, noise) setting.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViewsNoisePoint {
    /// Views.
    pub views: usize,
    /// Per-coordinate corner noise σ (px).
    pub noise_px: f64,
    /// Seeds that calibrated.
    pub seeds: usize,
    /// |estimate − truth| of fx, fy, cx, cy (px), root-mean-squared over the seeds.
    pub abs_error: [f64; 4],
    /// Reported σ of fx, fy, cx, cy (px), mean over the seeds.
    pub stddev: [f64; 4],
    /// RMS of the four errors (px).
    pub rms_error_px: f64,
    /// Largest |error|/σ over the four and the seeds.
    pub max_z: f64,
    /// Median solve time (ms).
    pub solve_ms: f64,
    /// Why it failed, if it did.
    pub failure: Option<String>,
}

/// Sweeps views × noise, each setting over `seeds` scenes (seeds [`SEED`], [`SEED`] + 1, …):
/// errors are root-mean-squared over the seeds, σ averaged, |Δ|/σ the largest, and the solve
/// time is that of the first seed's scene.
#[must_use]
pub fn measure(
    views: &[usize],
    noises: &[f64],
    seeds: usize,
    repeats: usize,
) -> Vec<ViewsNoisePoint> {
    let mut out = Vec::new();
    for &noise_px in noises {
        for &n in views {
            let mut p = ViewsNoisePoint {
                views: n,
                noise_px,
                seeds: 0,
                abs_error: [0.0; 4],
                stddev: [0.0; 4],
                rms_error_px: f64::NAN,
                max_z: 0.0,
                solve_ms: f64::NAN,
                failure: None,
            };
            for seed in SEED..SEED + seeds.max(1) as u64 {
                let scene = match Scene::generate(&SceneOptions {
                    views: n,
                    noise_px,
                    seed,
                    ..SceneOptions::default()
                }) {
                    Ok(s) => s,
                    Err(e) => {
                        p.failure = Some(e.to_string());
                        continue;
                    }
                };
                let options = CalibrationOptions::default();
                match calibrate(&scene.observations, &options) {
                    Ok(cal) => {
                        for (k, name) in PARAMS.iter().enumerate() {
                            let est = cal.value_of(name).unwrap_or(f64::NAN);
                            let e = (est - scene.intrinsics[k]).abs();
                            let sd = cal.stddev_of(name).unwrap_or(f64::NAN);
                            p.abs_error[k] += e * e;
                            p.stddev[k] += sd;
                            p.max_z = p.max_z.max(e / sd);
                        }
                        if p.seeds == 0 {
                            p.solve_ms = 1e3
                                * median_seconds(repeats, || {
                                    calibrate(&scene.observations, &options).ok()
                                });
                        }
                        p.seeds += 1;
                    }
                    Err(e) => p.failure = Some(e.to_string()),
                }
            }
            if p.seeds > 0 {
                let m = p.seeds as f64;
                for k in 0..4 {
                    p.abs_error[k] = (p.abs_error[k] / m).sqrt();
                    p.stddev[k] /= m;
                }
                p.rms_error_px = (p.abs_error.iter().map(|e| e * e).sum::<f64>() / 4.0).sqrt();
            } else {
                p.abs_error = [f64::NAN; 4];
                p.stddev = [f64::NAN; 4];
                p.max_z = f64::NAN;
            }
            out.push(p);
        }
    }
    out
}

/// The knob table.
#[must_use]
pub fn knob(points: &[ViewsNoisePoint]) -> Knob {
    let seeds = points.iter().map(|p| p.seeds).max().unwrap_or(0);
    let rows = points
        .iter()
        .map(|p| Row {
            group: format!("σ = {} px", p.noise_px),
            label: format!("{} views", p.views),
            cost: p.solve_ms,
            error: p.rms_error_px,
            extra: vec![
                Cell::Num(p.abs_error[0]),
                Cell::Num(p.stddev[0]),
                Cell::Num(p.abs_error[2]),
                Cell::Num(p.stddev[2]),
                Cell::Num(p.max_z),
                Cell::Text(p.failure.clone().unwrap_or_default()),
            ],
        })
        .collect();
    Knob::new(
        "views-noise",
        "Number of views and corner noise",
        format!(
            "Synthetic scenes (`calibrate::synthetic`, {seeds} seeds from {SEED}: 1280×960, f ≈ 800 px, opencv5 \
             barrel lens, 9×6 board, Gaussian corner noise σ), calibrated with the defaults; error \
             = RMS of |Δfx|, |Δfy|, |Δcx|, |Δcy| against the exact truth over the seeds; σ = the \
             solver's reported standard deviation (mean); max |Δ|/σ over the four should stay ≲ 3. Noise is set by the \
             capture, not chosen: compare rows of equal σ to choose the number of views."
        ),
        "solve ms",
        "RMS px of fx fy cx cy",
        &[
            "|Δfx| px",
            "σ fx px",
            "|Δcx| px",
            "σ cx px",
            "max |Δ|/σ",
            "failure",
        ],
        rows,
        VIEWS_GOOD_ENOUGH,
    )
}

/// A focal/principal-point error below this (px) is negligible for most uses.
pub const VIEWS_GOOD_ENOUGH: f64 = 0.1;

//! Knob: Levenberg–Marquardt stopping — the tolerances of the SmallDecrease and SmallStep tests
//! (and, for contrast, a hard iteration cap) — final cost and parameter error vs iterations and
//! time.
//!
//! One seeded synthetic scene (20 views, σ = 0.2 px), plain least squares (no outlier stage:
//! a single LM run). The reference is the run at the default tolerances; a looser setting
//! stops earlier, and its parameters' distance from the reference is measured in the
//! reference's standard deviations (max over the intrinsics and distortion) — the unit that says
//! whether stopping early matters: well below 1σ it does not.

use serde::Serialize;

use crate::calibrate::lm::{COST_TOLERANCE, LmOptions, STEP_TOLERANCE};
use crate::calibrate::synthetic::{Scene, SceneOptions};
use crate::calibrate::{Calibration, CalibrationOptions, calibrate};

use super::table::{Cell, Knob, Row};
use super::timing::median_seconds;

/// Seed of the synthetic scene.
pub const SEED: u64 = 11;
/// Cost tolerances swept (the step tolerance is scaled with it, keeping the defaults' ratio).
pub const COST_TOLERANCES: [f64; 6] = [1e-2, 1e-4, 1e-6, 1e-8, 1e-10, COST_TOLERANCE];
/// Iteration caps at the default tolerances.
pub const CAPS: [usize; 4] = [1, 2, 3, 5];

/// One stopping setting.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LmPoint {
    /// Label of the setting.
    pub setting: String,
    /// Cost tolerance.
    pub cost_tolerance: f64,
    /// Step tolerance.
    pub step_tolerance: f64,
    /// Iteration cap.
    pub max_iterations: usize,
    /// Final cost Σ‖e‖² (px²).
    pub final_cost: f64,
    /// (final − reference)/reference cost.
    pub excess_cost: f64,
    /// max_k |p_k − p_ref,k| / σ_ref,k over the free intrinsics.
    pub max_sigma_from_reference: f64,
    /// |fx − fx_true| (px).
    pub fx_error_px: f64,
    /// LM iterations.
    pub iterations: usize,
    /// Stop reason.
    pub status: String,
    /// Median solve time (ms).
    pub solve_ms: f64,
}

fn options(cost_tolerance: f64, max_iterations: usize) -> CalibrationOptions {
    let mut o = CalibrationOptions::plain_least_squares(
        obscura_core::camera::distortion::LensModel::OpenCv5,
    );
    o.lm = LmOptions {
        max_iterations,
        cost_tolerance,
        step_tolerance: cost_tolerance * (STEP_TOLERANCE / COST_TOLERANCE),
        ..LmOptions::default()
    };
    o
}

fn distance(cal: &Calibration, reference: &Calibration) -> f64 {
    cal.intrinsics
        .iter()
        .zip(&reference.intrinsics)
        .zip(&reference.stddev)
        .filter(|(_, s)| **s > 0.0 && s.is_finite())
        .map(|((a, b), s)| (a - b).abs() / s)
        .fold(0.0, f64::max)
}

/// Sweeps the settings; `None` if the synthetic scene or the reference fails.
#[must_use]
pub fn measure(repeats: usize) -> Option<Vec<LmPoint>> {
    let scene = Scene::generate(&SceneOptions {
        seed: SEED,
        ..SceneOptions::default()
    })
    .ok()?;
    let default_cap = LmOptions::default().max_iterations;
    let reference = calibrate(&scene.observations, &options(COST_TOLERANCE, default_cap)).ok()?;
    let mut settings: Vec<(String, f64, usize)> = COST_TOLERANCES
        .iter()
        .map(|&t| {
            let default = if t.to_bits() == COST_TOLERANCE.to_bits() {
                " (default)"
            } else {
                ""
            };
            (format!("tolerance {t:e}{default}"), t, default_cap)
        })
        .collect();
    settings.extend(
        CAPS.iter()
            .map(|&c| (format!("cap {c} iterations"), COST_TOLERANCE, c)),
    );
    let mut out = Vec::new();
    for (setting, tol, cap) in settings {
        let o = options(tol, cap);
        let Ok(cal) = calibrate(&scene.observations, &o) else {
            continue;
        };
        let final_cost = cal.solver.lm.final_cost;
        out.push(LmPoint {
            setting,
            cost_tolerance: tol,
            step_tolerance: o.lm.step_tolerance,
            max_iterations: cap,
            final_cost,
            excess_cost: (final_cost - reference.solver.lm.final_cost)
                / reference.solver.lm.final_cost,
            max_sigma_from_reference: distance(&cal, &reference),
            fx_error_px: (cal.fx() - scene.intrinsics[0]).abs(),
            iterations: cal.solver.total_iterations,
            status: cal.solver.lm.status.as_str().into(),
            solve_ms: 1e3 * median_seconds(repeats, || calibrate(&scene.observations, &o).ok()),
        });
    }
    Some(out)
}

/// The knob table.
#[must_use]
pub fn knob(points: &[LmPoint]) -> Knob {
    let rows = points
        .iter()
        .map(|p| Row {
            group: if p.setting.starts_with("cap") {
                "iteration cap".into()
            } else {
                "tolerance".into()
            },
            label: p.setting.clone(),
            cost: p.solve_ms,
            error: p.max_sigma_from_reference,
            extra: vec![
                Cell::Num(p.final_cost),
                Cell::Num(p.excess_cost),
                Cell::Num(p.fx_error_px),
                Cell::from(p.iterations),
                Cell::Text(p.status.clone()),
            ],
        })
        .collect();
    Knob::new(
        "lm-tolerance",
        "Levenberg–Marquardt stopping tolerance",
        format!(
            "Synthetic scene (seed {SEED}, 20 views, σ = 0.2 px, opencv5), plain least squares; \
             cost tolerance t (predicted decrease ≤ t·F) with the step tolerance 100·t, and \
             iteration caps at the defaults; error = largest distance of a parameter from the \
             default-tolerance solution in its σ."
        ),
        "solve ms",
        "max |Δp|/σ from converged",
        &[
            "final cost px²",
            "excess cost (rel.)",
            "|Δfx| vs truth px",
            "iterations",
            "stop",
        ],
        rows,
        LM_GOOD_ENOUGH,
    )
}

/// Parameters within this many σ of the minimum are converged for every practical purpose.
pub const LM_GOOD_ENOUGH: f64 = 0.01;

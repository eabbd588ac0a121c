//! `--model auto`: the lens model chosen by how well it predicts views it was not fitted to.
//!
//! **Candidates** ([`CANDIDATES`]): opencv4 (k1 k2 p1 p2: opencv5 without k3), kb4, opencv5,
//! opencv8, opencv12 — every model the calibrator fits.
//!
//! **Held-out error.** Training RMS always falls as parameters are added, so it cannot choose.
//! Each candidate is instead fitted with views held out — leave-one-out when the set has at
//! most [`super::cross_validation::LEAVE_ONE_OUT_MAX_VIEWS`] views, otherwise [`AUTO_FOLDS`]
//! folds by views (seeded) — and each held-out view is evaluated with the camera fixed and
//! only its pose fitted ([`super::held_out`]). A candidate's score is the pooled RMS
//! √(Σ‖e‖²/ΣN) over the held-out views that **every** eligible candidate could evaluate, so
//! all are scored on the same corners.
//!
//! **Eligibility.** The fit on all views must succeed, and the candidate must evaluate at least
//! 1 − [`MAX_MISSING_VIEWS`] of the held-out views that the best-covering candidate
//! evaluates: a view is lost when its fold's fit fails (or converges to a poor minimum,
//! [`super::cross_validation::POOR_FIT_RMS_FACTOR`]) or when the model cannot project it (a
//! pinhole model beyond its valid region on fisheye data). A model that cannot predict the
//! views another model predicts is not scored on the easy rest; the failures are reported
//! with their reasons.
//!
//! **Over-fit guard.** Candidates are ordered by nominal complexity, [`CANDIDATES`]' order
//! (the model's own coefficient count, opencv4 before kb4 at four; a coefficient the data left
//! unobservable and that was fixed does not make a model simpler). With E* the lowest held-out RMS, the chosen model is the simplest
//! whose held-out RMS is ≤ (1 + [`OVERFIT_MARGIN`])·E*: a more complex model must lower the
//! held-out error by more than the margin to be preferred (the "one standard error" rule of
//! model selection, with the margin standing in for the standard error).

use std::time::Instant;

use obscura_core::camera::distortion::LensModel;
use serde::Serialize;

use super::cross_validation::{
    LEAVE_ONE_OUT_MAX_VIEWS, Subset, SubsetFit, fit_subsets, k_folds, leave_one_out,
    mark_poor_minima,
};
use super::error::CalibrateError;
use super::observations::Observations;
use super::result::Calibration;
use super::solve::{CalibrationOptions, calibrate};

/// The candidates, simplest first.
pub const CANDIDATES: [LensModel; 5] = [
    LensModel::OpenCv4,
    LensModel::KannalaBrandt4,
    LensModel::OpenCv5,
    LensModel::OpenCv8,
    LensModel::OpenCv12,
];

/// A more complex model is chosen only if its held-out RMS is more than 5 % below that of the
/// simplest model within the margin (dimensionless, relative to the lowest held-out RMS).
/// Measured: coefficients that only fit noise change the held-out RMS by 0.1–0.5 % (opencv4 →
/// opencv12 on synthetic OpenCV scenes) and by ≤ 0.3 % on the bundled photos, while a model
/// that does not fit the lens costs ≥ 5 % (kb4 on synthetic barrel data: +5.5 %) up to 5×
/// (opencv4 on fisheye-800). 5 % sits above the first and at the bottom of the second; an
/// improvement that small is not worth the extra coefficients' variance away from the views.
pub const OVERFIT_MARGIN: f64 = 0.05;
/// Folds when the set is too large for leave-one-out.
pub const AUTO_FOLDS: usize = 10;
/// Seed of the folds (any fixed value: it makes the choice reproducible).
pub const AUTO_SEED: u64 = 13;
/// A candidate that cannot evaluate more than 10 % of the held-out views the best-covering
/// candidate evaluates is not eligible (module docs): more than an occasional failed subset
/// (2 of 24 leave-one-out fits is 8 %).
pub const MAX_MISSING_VIEWS: f64 = 0.1;

/// One candidate's row of the decision table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Candidate {
    /// The model (CLI name).
    pub model: &'static str,
    /// Free intrinsics of the fit on all views (n params).
    pub n_params: usize,
    /// Training RMS of the fit on all views (px; null when it failed).
    pub training_rms_px: Option<f64>,
    /// Pooled held-out RMS over the views common to all eligible candidates (px).
    pub held_out_rms_px: Option<f64>,
    /// The same over every view this candidate could evaluate (px; shown in brackets for an
    /// ineligible candidate).
    pub held_out_rms_all_px: Option<f64>,
    /// Folds whose fit failed.
    pub failed_folds: usize,
    /// Held-out views it evaluated.
    pub evaluated_views: usize,
    /// Folds.
    pub folds: usize,
    /// The first fold failure's reason, or the full fit's error.
    pub failure: String,
    /// Whether it took part in the choice.
    pub eligible: bool,
    /// Whether it was chosen.
    pub chosen: bool,
    /// Mean wall time per fold fit (ms, held-out evaluation included).
    pub ms_per_fit: f64,
}

/// The decision.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelSelection {
    /// `leave-one-out` or `10-fold`.
    pub fold_rule: String,
    /// [`OVERFIT_MARGIN`].
    pub margin: f64,
    /// Views of the set.
    pub views: usize,
    /// Views compared (held out and evaluated by every eligible candidate).
    pub compared_views: usize,
    /// Most held-out views any candidate evaluated.
    pub max_evaluated: usize,
    /// The table, in [`CANDIDATES`] order.
    pub candidates: Vec<Candidate>,
    /// The chosen model (CLI name).
    pub chosen: &'static str,
    /// Why, in one line.
    pub reason: String,
    /// Wall time of the whole selection (ms).
    pub wall_ms: f64,
    /// The chosen model's fit on all views (the calibration output).
    #[serde(skip)]
    pub calibration: Calibration,
}

struct Fitted {
    model: LensModel,
    full: Result<Calibration, CalibrateError>,
    folds: Vec<SubsetFit>,
}

/// Chooses the lens model for `obs` (module docs). `base` gives everything but the model;
/// `progress` receives one line per stage.
///
/// # Errors
/// When no candidate can be fitted on all views: the error of opencv5's fit (the default
/// model), or of the first candidate.
pub fn select_model(
    obs: &Observations,
    base: &CalibrationOptions,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<ModelSelection, CalibrateError> {
    let start = Instant::now();
    let n = obs.views.len();
    let (fold_rule, subsets): (String, Vec<Subset>) = if n <= LEAVE_ONE_OUT_MAX_VIEWS {
        ("leave-one-out".into(), leave_one_out(n))
    } else {
        (
            format!("{AUTO_FOLDS}-fold"),
            k_folds(n, AUTO_FOLDS, AUTO_SEED),
        )
    };
    let mut fitted = Vec::with_capacity(CANDIDATES.len());
    for model in CANDIDATES {
        let options = CalibrationOptions {
            model,
            ..base.clone()
        };
        let t = Instant::now();
        let full = calibrate(obs, &options);
        let mut folds = if full.is_ok() {
            fit_subsets(obs, &options, &subsets, &|_| {})
        } else {
            Vec::new()
        };
        mark_poor_minima(&mut folds);
        let failed = folds.iter().filter(|f| f.outcome.is_err()).count();
        progress(&format!(
            "model auto: {} — {}, {} {fold_rule} fits ({failed} failed) in {:.0} ms",
            model.name(),
            match &full {
                Ok(c) => format!("training RMS {:.4} px", c.rms_px),
                Err(e) => format!("fit on all views failed: {e}"),
            },
            folds.len(),
            t.elapsed().as_secs_f64() * 1e3
        ));
        fitted.push(Fitted { model, full, folds });
    }
    decide(obs, fitted, fold_rule, start)
}

/// Per view: (Σ‖e‖², N) of the fold that held it out, if evaluated.
fn per_view(folds: &[SubsetFit], n: usize) -> Vec<Option<(f64, usize)>> {
    let mut out = vec![None; n];
    for f in folds {
        if let Ok(t) = &f.outcome {
            for (v, r) in &t.held_out {
                if let (Ok(h), Some(slot)) = (r, out.get_mut(*v)) {
                    *slot = Some((h.cost_px2, h.n_corners));
                }
            }
        }
    }
    out
}

fn pooled(e: &[Option<(f64, usize)>], keep: impl Fn(usize) -> bool) -> Option<f64> {
    let (c, n) = e
        .iter()
        .enumerate()
        .filter(|(i, _)| keep(*i))
        .filter_map(|(_, x)| *x)
        .fold((0.0, 0usize), |(c, n), (ci, ni)| (c + ci, n + ni));
    (n > 0).then(|| (c / n as f64).sqrt())
}

#[allow(clippy::needless_pass_by_value)]
fn decide(
    obs: &Observations,
    fitted: Vec<Fitted>,
    fold_rule: String,
    start: Instant,
) -> Result<ModelSelection, CalibrateError> {
    let n = obs.views.len();
    let errors: Vec<Vec<Option<(f64, usize)>>> =
        fitted.iter().map(|f| per_view(&f.folds, n)).collect();
    let evaluated: Vec<usize> = errors
        .iter()
        .map(|e| e.iter().filter(|x| x.is_some()).count())
        .collect();
    let max_evaluated = evaluated.iter().copied().max().unwrap_or(0);
    let eligible: Vec<bool> = fitted
        .iter()
        .zip(&evaluated)
        .map(|(f, &k)| {
            f.full.is_ok()
                && k > 0
                && (k as f64) >= (1.0 - MAX_MISSING_VIEWS) * max_evaluated as f64
        })
        .collect();
    // Views every eligible candidate evaluated.
    let common: Vec<bool> = (0..n)
        .map(|v| {
            errors
                .iter()
                .zip(&eligible)
                .filter(|(_, e)| **e)
                .all(|(x, _)| x.get(v).is_some_and(Option::is_some))
        })
        .collect();
    let compared_views = common.iter().filter(|c| **c).count();
    let mut candidates: Vec<Candidate> = fitted
        .iter()
        .zip(&errors)
        .zip(&eligible)
        .zip(&evaluated)
        .map(|(((f, e), &ok), &k)| {
            let failed: Vec<&SubsetFit> = f.folds.iter().filter(|x| x.outcome.is_err()).collect();
            let failure = match &f.full {
                Err(err) => err.to_string(),
                Ok(_) => failed
                    .first()
                    .and_then(|x| x.outcome.as_ref().err().cloned())
                    .or_else(|| {
                        f.folds.iter().find_map(|x| {
                            x.outcome.as_ref().ok().and_then(|t| {
                                t.held_out.iter().find_map(|(v, r)| {
                                    r.as_ref().err().map(|e| format!("held-out view {v}: {e}"))
                                })
                            })
                        })
                    })
                    .unwrap_or_default(),
            };
            let ms = if f.folds.is_empty() {
                f64::NAN
            } else {
                f.folds.iter().map(|x| x.ms).sum::<f64>() / f.folds.len() as f64
            };
            Candidate {
                model: f.model.name(),
                n_params: f.full.as_ref().map_or(0, |c| c.free.len()),
                training_rms_px: f.full.as_ref().ok().map(|c| c.rms_px),
                held_out_rms_px: if ok && compared_views > 0 {
                    pooled(e, |v| common.get(v).copied().unwrap_or(false))
                } else {
                    None
                },
                held_out_rms_all_px: pooled(e, |_| true),
                failed_folds: failed.len(),
                evaluated_views: k,
                folds: f.folds.len(),
                failure,
                eligible: ok,
                chosen: false,
                ms_per_fit: ms,
            }
        })
        .collect();
    let best = candidates
        .iter()
        .filter(|c| c.eligible)
        .filter_map(|c| c.held_out_rms_px)
        .fold(f64::INFINITY, f64::min);
    let mut order: Vec<usize> = (0..candidates.len())
        .filter(|&i| candidates[i].eligible && candidates[i].held_out_rms_px.is_some())
        .collect();
    // Nominal complexity: the candidates' order (simplest first). The free count of a fit is
    // not used: a coefficient the data could not observe and that was fixed does not make a
    // model simpler (kb4 with k4 fixed would otherwise beat opencv4 on a telephoto lens).
    order.sort_unstable();
    let limit = best * (1.0 + OVERFIT_MARGIN);
    let chosen = order
        .iter()
        .copied()
        .find(|&i| candidates[i].held_out_rms_px.is_some_and(|e| e <= limit));
    let Some(chosen) = chosen else {
        // No candidate could be scored: fall back to the default model's fit on all views, or
        // report why none could be fitted.
        let mut fitted = fitted;
        let default = fitted
            .iter()
            .position(|f| f.model == LensModel::OpenCv5)
            .unwrap_or(0);
        if fitted.get(default).is_none() {
            return Err(CalibrateError::InvalidOption(
                "model auto: no candidates".into(),
            ));
        }
        let f = fitted.swap_remove(default);
        return match f.full {
            Err(e) => Err(e),
            Ok(cal) => {
                if let Some(c) = candidates.get_mut(default) {
                    c.chosen = true;
                }
                Ok(ModelSelection {
                    fold_rule,
                    margin: OVERFIT_MARGIN,
                    views: n,
                    compared_views,
                    max_evaluated,
                    chosen: f.model.name(),
                    reason: "no candidate could be scored on held-out views (too few views, or \
                             every subset fit failed): the default opencv5 is kept"
                        .into(),
                    candidates,
                    wall_ms: start.elapsed().as_secs_f64() * 1e3,
                    calibration: cal,
                })
            }
        };
    };
    if let Some(c) = candidates.get_mut(chosen) {
        c.chosen = true;
    }
    let (best_model, best_params) = candidates
        .iter()
        .find(|c| c.eligible && c.held_out_rms_px == Some(best))
        .map_or(("-", 0), |c| (c.model, c.n_params));
    let chosen_c = &candidates[chosen];
    let reason = if chosen_c.model == best_model {
        format!(
            "{} has the lowest held-out RMS ({:.4} px over {compared_views} views) and no simpler \
             model is within {:.0} % of it",
            chosen_c.model,
            best,
            100.0 * OVERFIT_MARGIN
        )
    } else {
        format!(
            "{} ({:.4} px held out, {} parameters) is within {:.0} % of the lowest, {best_model}'s \
             {best:.4} px with {best_params} parameters: the more complex model does not predict \
             held-out views meaningfully better",
            chosen_c.model,
            chosen_c.held_out_rms_px.unwrap_or(f64::NAN),
            chosen_c.n_params,
            100.0 * OVERFIT_MARGIN,
        )
    };
    let mut fitted = fitted;
    let f = fitted.swap_remove(chosen);
    let calibration = f.full?;
    Ok(ModelSelection {
        fold_rule,
        margin: OVERFIT_MARGIN,
        views: n,
        compared_views,
        max_evaluated,
        candidates,
        chosen: f.model.name(),
        reason,
        wall_ms: start.elapsed().as_secs_f64() * 1e3,
        calibration,
    })
}

/// Held-out views of the set (as many as views: every view is held out once).
fn s_views(s: &ModelSelection) -> usize {
    s.views
}

/// The decision table as text.
#[must_use]
pub fn to_text(s: &ModelSelection) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "model selection ({}, scored on {} held-out views, over-fit margin {:.0} %, {:.0} ms):",
        s.fold_rule,
        s.compared_views,
        100.0 * s.margin,
        s.wall_ms
    );
    let _ = writeln!(
        out,
        "  {:<9} {:>12} {:>12} {:>7} {:>13} {:>10} {:>8}  chosen",
        "model", "training px", "held-out px", "params", "failed folds", "evaluated", "ms/fit"
    );
    let fmt = |v: Option<f64>| v.map_or_else(|| "-".to_owned(), |x| format!("{x:.4}"));
    for c in &s.candidates {
        // An ineligible candidate's held-out RMS over the views it could evaluate, in brackets.
        let held = match (c.held_out_rms_px, c.held_out_rms_all_px) {
            (Some(e), _) => format!("{e:.4}"),
            (None, Some(e)) => format!("({e:.4})"),
            (None, None) => "-".to_owned(),
        };
        let _ = writeln!(
            out,
            "  {:<9} {:>12} {:>12} {:>7} {:>13} {:>10} {:>8.1}  {}",
            c.model,
            fmt(c.training_rms_px),
            held,
            c.n_params,
            format!("{}/{}", c.failed_folds, c.folds),
            format!("{}/{}", c.evaluated_views, s_views(s)),
            c.ms_per_fit,
            if c.chosen { "✓" } else { "" }
        );
        if !c.eligible && c.training_rms_px.is_some() {
            let _ = writeln!(
                out,
                "            not eligible: evaluates {} of the {} views another candidate evaluates \
                 (at most {:.0} % may be missing)",
                c.evaluated_views,
                s.max_evaluated,
                100.0 * MAX_MISSING_VIEWS
            );
        }
        if !c.failure.is_empty() {
            let _ = writeln!(out, "            first failure: {}", c.failure);
        }
    }
    let _ = writeln!(out, "  chosen: {} — {}", s.chosen, s.reason);
    out
}

/// The `"model_selection"` JSON object.
#[must_use]
pub fn to_json_value(s: &ModelSelection) -> serde_json::Value {
    serde_json::to_value(s).unwrap_or(serde_json::Value::Null)
}

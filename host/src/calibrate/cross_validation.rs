//! Stability as a measured property: the camera is fitted again on subsets of the views and
//! the fits are compared with each other and with the views they did not see
//! (`obscura calibrate --cross-validate K`).
//!
//! Two schemes, both by **views** (a view's corners share a pose and, on real photos,
//! correlated detection errors, so the view is the unit that is independent):
//! * **leave-one-out** — n fits, each on n − 1 views; run when n ≤
//!   [`LEAVE_ONE_OUT_MAX_VIEWS`] (the cost grows as n², and beyond that the halves already
//!   measure the spread);
//! * **random halves** — K fits, each on ⌊n/2⌋ views drawn by a seeded SplitMix64 shuffle
//!   ([`crate::random::SplitMix64`]), the other ⌈n/2⌉ held out (or on m views each with
//!   [`CrossValidationOptions::subset_views`], e.g. to check 8-view calibrations).
//!
//! **Held-out error.** Each view a fit did not use is evaluated with the camera fixed and
//! only its pose fitted ([`super::held_out`]); the report gives √(Σ‖e‖²/ΣN) over all held-out
//! corners (the pooled RMS) and the worst view.
//!
//! **Spread against σ.** For each free intrinsic the spread s is the sample standard
//! deviation of the estimates over the successful fits, and σ̄ the mean of the standard
//! deviations the fits report. The fits share data, so their spread is smaller than σ̄ even
//! when σ is right: for fits on m of n views, each view contributing an independent error
//! to the estimate, drawing the m views without replacement gives
//!
//! ```text
//! E[s²] = σ̄²·(n − m)/(n − 1)          (finite-population correction; m = n − 1 gives the
//! s_σ = σ̄·√((n − m)/(n − 1))           jackknife: s/s_σ = σ_jackknife/σ)
//! ratio = s / s_σ                      ≈ 1 when σ describes the errors, ≫ 1 when it does not
//! ```
//!
//! for n ≥ 2 views and 1 ≤ m < n (s needs at least two successful fits; otherwise NaN,
//! written as null in the JSON).
//!
//! A ratio above [`SPREAD_EXCESS_RATIO`] is reported as "the uncertainty is dominated by
//! something σ does not model": σ comes from the residuals alone and assumes independent
//! corner errors and a lens model that fits, so correlated corner errors or a model misfit
//! (both of which move the estimate with the choice of views) show up here and not in σ.
//!
//! A fit that fails (too few views, an initialisation failure, …) or converges to a poor
//! minimum ([`POOR_FIT_RMS_FACTOR`]) is counted with its reason and left out of the
//! statistics; it never aborts the cross-validation.

use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use super::held_out::{HeldOutError, HeldOutView, held_out_view};
use super::observations::Observations;
use super::result::Calibration;
use super::solve::{CalibrationOptions, calibrate};
use crate::random::SplitMix64;

/// Leave-one-out runs when the set has at most this many views: 40 fits of 39 views cost
/// ≈ 40× one calibration (≈ 0.2–1 s for 9×6 boards); beyond it the cost grows as n².
pub const LEAVE_ONE_OUT_MAX_VIEWS: usize = 40;
/// Default number of random halves.
pub const DEFAULT_HALVES: usize = 10;
/// Default seed of the random halves (any fixed value: it makes runs reproducible).
pub const DEFAULT_SEED: u64 = 13;
/// A spread above 2× what σ predicts is reported as excess: with K ≈ 10 overlapping fits the
/// spread itself is uncertain by ≈ ±1/√(2(K − 1)) ≈ ±25 %, so ratios up to ≈ 1.5 arise from
/// chance alone; 2 leaves a margin for the fits' overlap.
pub const SPREAD_EXCESS_RATIO: f64 = 2.0;
/// A fit whose training RMS exceeds 3× the median of the scheme's fits converged to a poor
/// local minimum (a start the solver could not recover from): subsets of one data set differ
/// in training RMS by a few per cent to tens of per cent (their views differ), never by 3×.
pub const POOR_FIT_RMS_FACTOR: f64 = 3.0;
/// Fewest converged fits for a median of the training RMS.
const MIN_FITS_FOR_MEDIAN: usize = 3;
/// The message for a spread above [`SPREAD_EXCESS_RATIO`]·σ.
pub const EXCESS_MESSAGE: &str = "the uncertainty is dominated by something σ does not model: \
                                  correlated corner errors or a lens model that does not fit";

/// What to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CrossValidationOptions {
    /// Number of random halves K (0: none).
    pub halves: usize,
    /// Seed of the halves.
    pub seed: u64,
    /// Training views per random subset; `None` for halves (⌊n/2⌋).
    pub subset_views: Option<usize>,
    /// Leave-one-out when the set has at most this many views (0: never).
    pub leave_one_out_max_views: usize,
}

impl Default for CrossValidationOptions {
    fn default() -> Self {
        Self {
            halves: DEFAULT_HALVES,
            seed: DEFAULT_SEED,
            subset_views: None,
            leave_one_out_max_views: LEAVE_ONE_OUT_MAX_VIEWS,
        }
    }
}

/// A subset of the views: indices into [`Observations::views`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Subset {
    /// Views fitted.
    pub training: Vec<usize>,
    /// Views evaluated with the fitted camera.
    pub held_out: Vec<usize>,
}

/// n subsets, subset i leaving out view i.
#[must_use]
pub fn leave_one_out(n: usize) -> Vec<Subset> {
    (0..n)
        .map(|i| Subset {
            training: (0..n).filter(|&j| j != i).collect(),
            held_out: vec![i],
        })
        .collect()
}

/// A seeded Fisher–Yates permutation of 0..n.
fn permutation(n: usize, rng: &mut SplitMix64) -> Vec<usize> {
    let mut p: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        // j uniform in 0..=i (the modulo bias is below 2⁻⁵⁰ for any realistic n).
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        p.swap(i, j);
    }
    p
}

/// `k` random halves of n views: ⌊n/2⌋ training views each, drawn by a seeded shuffle
/// (deterministic for a seed).
///
/// ```
/// use obscura::calibrate::cross_validation::random_halves;
/// let h = random_halves(9, 3, 7);
/// assert_eq!(h, random_halves(9, 3, 7));
/// assert!(h.iter().all(|s| s.training.len() == 4 && s.held_out.len() == 5));
/// ```
#[must_use]
pub fn random_halves(n: usize, k: usize, seed: u64) -> Vec<Subset> {
    random_subsets(n, k, n / 2, seed)
}

/// `k` random subsets of `m` of n views (`m` clamped to n − 1, so a view is always held out),
/// the rest held out, drawn by a seeded shuffle.
#[must_use]
pub fn random_subsets(n: usize, k: usize, m: usize, seed: u64) -> Vec<Subset> {
    let mut rng = SplitMix64::new(seed);
    (0..k)
        .map(|_| {
            let p = permutation(n, &mut rng);
            let (a, b) = p.split_at(m.min(n.saturating_sub(1)));
            let (mut training, mut held_out) = (a.to_vec(), b.to_vec());
            training.sort_unstable();
            held_out.sort_unstable();
            Subset { training, held_out }
        })
        .collect()
}

/// `k` folds of n views (a seeded shuffle dealt round-robin): every view is held out exactly
/// once. `k` is clamped to [2, n].
#[must_use]
pub fn k_folds(n: usize, k: usize, seed: u64) -> Vec<Subset> {
    let k = k.clamp(2, n.max(2));
    let p = permutation(n, &mut SplitMix64::new(seed));
    (0..k)
        .map(|f| {
            let mut held_out: Vec<usize> = p.iter().skip(f).step_by(k).copied().collect();
            held_out.sort_unstable();
            let training = (0..n).filter(|i| !held_out.contains(i)).collect();
            Subset { training, held_out }
        })
        .collect()
}

/// What one fit on a subset found.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainedFit {
    /// The raw intrinsics.
    pub intrinsics: Vec<f64>,
    /// Their standard deviations (0 for fixed ones).
    pub stddev: Vec<f64>,
    /// Names of the raw parameters.
    pub names: Vec<&'static str>,
    /// Names of the estimated ones.
    pub free: Vec<&'static str>,
    /// Training RMS (px).
    pub rms_px: f64,
    /// Per held-out view (index into the full set): its error, or why it has none.
    pub held_out: Vec<(usize, Result<HeldOutView, HeldOutError>)>,
}

/// One subset and its fit.
#[derive(Clone, Debug, PartialEq)]
pub struct SubsetFit {
    /// The subset.
    pub subset: Subset,
    /// The fit, or why it failed (the calibrator's error).
    pub outcome: Result<TrainedFit, String>,
    /// Wall time of the fit and its held-out evaluation (ms, on one thread of the pool).
    pub ms: f64,
}

impl SubsetFit {
    /// Pooled held-out Σ‖e‖² and corner count of the views evaluated.
    #[must_use]
    pub fn held_out_totals(&self) -> (f64, usize) {
        self.outcome.as_ref().map_or((0.0, 0), |f| {
            f.held_out
                .iter()
                .filter_map(|(_, r)| r.as_ref().ok())
                .fold((0.0, 0), |(c, n), h| (c + h.cost_px2, n + h.n_corners))
        })
    }
}

/// The observations restricted to `views` (in that order).
#[must_use]
pub fn restrict(obs: &Observations, views: &[usize]) -> Observations {
    let mut o = obs.clone();
    o.views = views
        .iter()
        .filter_map(|&i| obs.views.get(i).cloned())
        .collect();
    o
}

/// Fits one subset and evaluates its held-out views.
#[must_use]
pub fn fit_subset(obs: &Observations, options: &CalibrationOptions, subset: &Subset) -> SubsetFit {
    let start = Instant::now();
    let training = restrict(obs, &subset.training);
    let outcome = calibrate(&training, options)
        .map(|cal| {
            let held_out = subset
                .held_out
                .iter()
                .filter_map(|&i| obs.views.get(i).map(|v| (i, v)))
                .map(|(i, v)| (i, held_out_view(cal.model, &cal.intrinsics, obs, v)))
                .collect();
            TrainedFit {
                intrinsics: cal.intrinsics,
                stddev: cal.stddev,
                names: cal.names,
                free: cal.free,
                rms_px: cal.rms_px,
                held_out,
            }
        })
        .map_err(|e| e.to_string());
    SubsetFit {
        subset: subset.clone(),
        outcome,
        ms: start.elapsed().as_secs_f64() * 1e3,
    }
}

/// Fits every subset in parallel (rayon's pool), results in subset order; `done(k)` is called
/// after each fit with the number finished so far (from the worker threads).
#[must_use]
pub fn fit_subsets(
    obs: &Observations,
    options: &CalibrationOptions,
    subsets: &[Subset],
    done: &(dyn Fn(usize) + Sync),
) -> Vec<SubsetFit> {
    let count = std::sync::atomic::AtomicUsize::new(0);
    subsets
        .par_iter()
        .map(|s| {
            let f = fit_subset(obs, options, s);
            done(count.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
            f
        })
        .collect()
}

/// The spread of one intrinsic parameter across the fits (module docs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParameterSpread {
    /// The parameter.
    pub name: &'static str,
    /// Its value in the fit on all views.
    pub value: f64,
    /// Its σ in the fit on all views.
    pub sigma: f64,
    /// Mean of the estimates over the fits.
    pub mean: f64,
    /// Mean σ the fits report (σ̄).
    pub mean_sigma: f64,
    /// Sample standard deviation of the estimates (s).
    pub spread: f64,
    /// The spread σ predicts for this scheme, s_σ = σ̄·√((n − m)/(n − 1)).
    pub expected_spread: f64,
    /// s / s_σ.
    pub ratio: f64,
}

/// Failed fits with one reason.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FailureCount {
    /// The calibrator's error (the first of its kind: reasons that differ only in numbers
    /// are one kind).
    pub reason: String,
    /// How many fits failed with it.
    pub count: usize,
    /// Which subsets (indices in the scheme's order).
    pub subsets: Vec<usize>,
}

/// The worst held-out view.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorstView {
    /// The image.
    pub image: String,
    /// Its held-out RMS (px).
    pub rms_px: f64,
}

/// One fit, as reported in the JSON.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FitRecord {
    /// Views fitted.
    pub training_views: usize,
    /// Indices of the held-out views.
    pub held_out_views: Vec<usize>,
    /// `ok` or `failed`.
    pub status: &'static str,
    /// Why it failed (empty when it did not).
    pub reason: String,
    /// Training RMS (px; null when failed).
    pub training_rms_px: Option<f64>,
    /// Pooled held-out RMS (px; null when failed or nothing evaluated).
    pub held_out_rms_px: Option<f64>,
    /// The raw intrinsics (empty when failed).
    pub intrinsics: Vec<f64>,
    /// Wall time (ms).
    pub ms: f64,
}

/// The report of one scheme.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SchemeReport {
    /// `leave-one-out`, `random-halves` or `random-subsets` (m views each).
    pub scheme: &'static str,
    /// Fits attempted.
    pub fits: usize,
    /// Fits that converged.
    pub succeeded: usize,
    /// The failures by reason.
    pub failures: Vec<FailureCount>,
    /// Training views per fit (mean over the fits).
    pub training_views: f64,
    /// Per free intrinsic of the full fit.
    pub parameters: Vec<ParameterSpread>,
    /// Mean training RMS of the fits (px).
    pub training_rms_px: f64,
    /// √(Σ‖e‖²/ΣN) over all held-out corners (px).
    pub held_out_rms_px: f64,
    /// Held-out views evaluated (over all fits).
    pub held_out_views: usize,
    /// Held-out views that could not be evaluated, with the reasons.
    pub held_out_failures: Vec<FailureCount>,
    /// The worst held-out view.
    pub worst_view: Option<WorstView>,
    /// Mean wall time per fit, held-out evaluation included (ms, one thread).
    pub ms_per_fit: f64,
    /// Wall time of the scheme (ms, all threads).
    pub wall_ms: f64,
    /// Parameters whose spread exceeds [`SPREAD_EXCESS_RATIO`] × what σ predicts.
    pub excess: Vec<&'static str>,
    /// Every fit.
    pub fit_records: Vec<FitRecord>,
}

/// The whole cross-validation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CrossValidation {
    /// The model (CLI name).
    pub model: &'static str,
    /// Views of the full set.
    pub views: usize,
    /// Seed of the halves.
    pub seed: u64,
    /// Threads of the pool.
    pub threads: usize,
    /// Leave-one-out, if run.
    pub leave_one_out: Option<SchemeReport>,
    /// Why leave-one-out was not run (empty when it was).
    pub leave_one_out_note: String,
    /// The random halves (or subsets of m views), if any were asked for.
    pub random_halves: Option<SchemeReport>,
    /// One line: whether the spread is what σ predicts.
    pub verdict: String,
}

/// Failures grouped by kind: reasons equal once their numbers (corner, view, RMS) are
/// masked; each group keeps its first reason as the example.
fn group_failures<'a>(items: impl Iterator<Item = (usize, &'a str)>) -> Vec<FailureCount> {
    let kind = |r: &str| -> String {
        r.chars()
            .map(|c| if c.is_ascii_digit() { '#' } else { c })
            .collect()
    };
    let mut keys: Vec<String> = Vec::new();
    let mut out: Vec<FailureCount> = Vec::new();
    for (i, reason) in items {
        let k = kind(reason);
        match keys.iter().position(|x| *x == k) {
            Some(j) => {
                if let Some(f) = out.get_mut(j) {
                    f.count += 1;
                    f.subsets.push(i);
                }
            }
            None => {
                keys.push(k);
                out.push(FailureCount {
                    reason: reason.to_owned(),
                    count: 1,
                    subsets: vec![i],
                });
            }
        }
    }
    out
}

/// Mean and sample standard deviation (n − 1); NaN below two values.
fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mean = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (mean, f64::NAN);
    }
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// Turns fits that converged to a poor minimum ([`POOR_FIT_RMS_FACTOR`]) into failures with
/// the measured reason, so that they are counted and left out of the statistics.
pub fn mark_poor_minima(fits: &mut [SubsetFit]) {
    let mut rms: Vec<f64> = fits
        .iter()
        .filter_map(|f| f.outcome.as_ref().ok().map(|t| t.rms_px))
        .collect();
    if rms.len() < MIN_FITS_FOR_MEDIAN {
        return;
    }
    rms.sort_by(f64::total_cmp);
    let median = rms[rms.len() / 2];
    for f in fits.iter_mut() {
        if let Ok(t) = &f.outcome
            && t.rms_px > POOR_FIT_RMS_FACTOR * median
        {
            f.outcome = Err(format!(
                "converged to a poor minimum: training RMS {:.3} px, > {POOR_FIT_RMS_FACTOR}× the \
                 median {:.3} px of the fits",
                t.rms_px, median
            ));
        }
    }
}

/// Summarises the fits of one scheme against the full fit `full` of `obs` (module docs).
#[must_use]
pub fn summarize(
    scheme: &'static str,
    obs: &Observations,
    full: &Calibration,
    fits: &[SubsetFit],
    wall_ms: f64,
) -> SchemeReport {
    let n = obs.views.len() as f64;
    let ok: Vec<&TrainedFit> = fits
        .iter()
        .filter_map(|f| f.outcome.as_ref().ok())
        .collect();
    let failures = group_failures(
        fits.iter()
            .enumerate()
            .filter_map(|(i, f)| f.outcome.as_ref().err().map(|e| (i, e.as_str()))),
    );
    let m = if fits.is_empty() {
        f64::NAN
    } else {
        fits.iter()
            .map(|f| f.subset.training.len() as f64)
            .sum::<f64>()
            / fits.len() as f64
    };
    let factor = ((n - m) / (n - 1.0)).max(0.0).sqrt();
    let parameters: Vec<ParameterSpread> = full
        .names
        .iter()
        .enumerate()
        .filter(|(_, name)| full.free.contains(name))
        .map(|(i, &name)| {
            let values: Vec<f64> = ok
                .iter()
                .filter_map(|f| f.intrinsics.get(i).copied())
                .collect();
            let sigmas: Vec<f64> = ok
                .iter()
                .filter(|f| f.free.contains(&name))
                .filter_map(|f| f.stddev.get(i).copied())
                .filter(|s| s.is_finite() && *s > 0.0)
                .collect();
            let (mean, spread) = mean_std(&values);
            let (mean_sigma, _) = mean_std(&sigmas);
            let expected_spread = mean_sigma * factor;
            ParameterSpread {
                name,
                value: full.intrinsics.get(i).copied().unwrap_or(f64::NAN),
                sigma: full.stddev.get(i).copied().unwrap_or(f64::NAN),
                mean,
                mean_sigma,
                spread,
                expected_spread,
                ratio: spread / expected_spread,
            }
        })
        .collect();
    let excess = parameters
        .iter()
        .filter(|p| p.ratio > SPREAD_EXCESS_RATIO)
        .map(|p| p.name)
        .collect();
    let (mut cost, mut corners, mut views) = (0.0, 0usize, 0usize);
    let mut worst: Option<WorstView> = None;
    let mut held_failures = Vec::new();
    for (k, f) in fits.iter().enumerate() {
        let Ok(t) = &f.outcome else { continue };
        for (v, r) in &t.held_out {
            match r {
                Ok(h) => {
                    cost += h.cost_px2;
                    corners += h.n_corners;
                    views += 1;
                    if worst.as_ref().is_none_or(|w| h.rms_px > w.rms_px) {
                        worst = Some(WorstView {
                            image: obs
                                .views
                                .get(*v)
                                .map_or_else(String::new, |x| x.image.clone()),
                            rms_px: h.rms_px,
                        });
                    }
                }
                Err(e) => held_failures.push((k, e.to_string())),
            }
        }
    }
    let held_out_failures = group_failures(held_failures.iter().map(|(k, e)| (*k, e.as_str())));
    let fit_records = fits
        .iter()
        .map(|f| {
            let (c, nc) = f.held_out_totals();
            FitRecord {
                training_views: f.subset.training.len(),
                held_out_views: f.subset.held_out.clone(),
                status: if f.outcome.is_ok() { "ok" } else { "failed" },
                reason: f.outcome.as_ref().err().cloned().unwrap_or_default(),
                training_rms_px: f.outcome.as_ref().ok().map(|t| t.rms_px),
                held_out_rms_px: (nc > 0).then(|| (c / nc as f64).sqrt()),
                intrinsics: f
                    .outcome
                    .as_ref()
                    .map(|t| t.intrinsics.clone())
                    .unwrap_or_default(),
                ms: f.ms,
            }
        })
        .collect();
    SchemeReport {
        scheme,
        fits: fits.len(),
        succeeded: ok.len(),
        failures,
        training_views: m,
        parameters,
        training_rms_px: mean_std(&ok.iter().map(|f| f.rms_px).collect::<Vec<_>>()).0,
        held_out_rms_px: if corners > 0 {
            (cost / corners as f64).sqrt()
        } else {
            f64::NAN
        },
        held_out_views: views,
        held_out_failures,
        worst_view: worst,
        ms_per_fit: mean_std(&fits.iter().map(|f| f.ms).collect::<Vec<_>>()).0,
        wall_ms,
        excess,
        fit_records,
    }
}

/// Cross-validates the calibration `full` of `obs` (module docs); `progress` receives one line
/// per stage and per fit.
#[must_use]
pub fn cross_validate(
    obs: &Observations,
    options: &CalibrationOptions,
    full: &Calibration,
    cv: &CrossValidationOptions,
    progress: &(dyn Fn(&str) + Sync),
) -> CrossValidation {
    let n = obs.views.len();
    let run = |scheme: &'static str, subsets: Vec<Subset>| {
        let total = subsets.len();
        progress(&format!("{scheme}: {total} fits of {}", full.model.name()));
        let start = Instant::now();
        let mut fits = fit_subsets(obs, options, &subsets, &|k| {
            progress(&format!("{scheme}: fit {k}/{total} done"));
        });
        mark_poor_minima(&mut fits);
        summarize(
            scheme,
            obs,
            full,
            &fits,
            start.elapsed().as_secs_f64() * 1e3,
        )
    };
    let (leave_one_out, leave_one_out_note) = if n <= cv.leave_one_out_max_views {
        (Some(run("leave-one-out", leave_one_out(n))), String::new())
    } else {
        (
            None,
            format!(
                "not run: {n} views > {} (its cost grows as n²; the halves measure the spread)",
                cv.leave_one_out_max_views
            ),
        )
    };
    let random_halves = (cv.halves > 0).then(|| match cv.subset_views {
        Some(m) => run("random-subsets", random_subsets(n, cv.halves, m, cv.seed)),
        None => run("random-halves", random_halves(n, cv.halves, cv.seed)),
    });
    let verdict = verdict(leave_one_out.as_ref(), random_halves.as_ref());
    CrossValidation {
        model: full.model.name(),
        views: n,
        seed: cv.seed,
        threads: rayon::current_num_threads(),
        leave_one_out,
        leave_one_out_note,
        random_halves,
        verdict,
    }
}

fn verdict(loo: Option<&SchemeReport>, halves: Option<&SchemeReport>) -> String {
    let mut excess: Vec<String> = Vec::new();
    for r in [loo, halves].into_iter().flatten() {
        for p in r
            .parameters
            .iter()
            .filter(|p| p.ratio > SPREAD_EXCESS_RATIO)
        {
            excess.push(format!("{} ×{:.1} ({})", p.name, p.ratio, r.scheme));
        }
    }
    if excess.is_empty() {
        format!(
            "the spread across subsets is within {SPREAD_EXCESS_RATIO}× what σ predicts for \
             every parameter: σ describes the uncertainty"
        )
    } else {
        format!(
            "the spread exceeds {SPREAD_EXCESS_RATIO}× what σ predicts for {}: {EXCESS_MESSAGE}",
            excess.join(", ")
        )
    }
}

fn scheme_text(s: &mut String, r: &SchemeReport, views: usize) {
    use std::fmt::Write as _;
    let _ = writeln!(
        s,
        "  {}: {} of {} fits converged ({:.1} of {views} views each), {:.1} ms per fit, {:.0} ms \
         in all",
        r.scheme, r.succeeded, r.fits, r.training_views, r.ms_per_fit, r.wall_ms
    );
    for f in &r.failures {
        let _ = writeln!(
            s,
            "    {} failed: {}{}",
            f.count,
            if f.count > 1 { "e.g. " } else { "" },
            f.reason
        );
    }
    let _ = writeln!(
        s,
        "    {:>6} {:>14} {:>10} {:>10} {:>10} {:>10} {:>8}",
        "param", "value", "σ", "σ̄ fits", "spread", "σ-spread", "ratio"
    );
    for p in &r.parameters {
        let _ = writeln!(
            s,
            "    {:>6} {:>14.6} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>7.2}{}",
            p.name,
            p.value,
            p.sigma,
            p.mean_sigma,
            p.spread,
            p.expected_spread,
            p.ratio,
            if p.ratio > SPREAD_EXCESS_RATIO {
                " !"
            } else {
                ""
            }
        );
    }
    let worst = r.worst_view.as_ref().map_or_else(
        || "-".to_owned(),
        |w| format!("{:.4} px ({})", w.rms_px, w.image),
    );
    let _ = writeln!(
        s,
        "    held-out RMS {:.4} px over {} views (training RMS {:.4} px), worst view {worst}",
        r.held_out_rms_px, r.held_out_views, r.training_rms_px
    );
    for f in &r.held_out_failures {
        let _ = writeln!(
            s,
            "    {} held-out views not evaluated: {}",
            f.count, f.reason
        );
    }
}

/// The human-readable report.
#[must_use]
pub fn to_text(cv: &CrossValidation) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "cross-validation ({}, {} views, seed {}, {} threads; ratio = spread / σ-spread, \
         σ-spread = σ̄·√((n − m)/(n − 1)) for fits on m of n views):",
        cv.model, cv.views, cv.seed, cv.threads
    );
    match &cv.leave_one_out {
        Some(r) => scheme_text(&mut s, r, cv.views),
        None => {
            let _ = writeln!(s, "  leave-one-out: {}", cv.leave_one_out_note);
        }
    }
    if let Some(r) = &cv.random_halves {
        scheme_text(&mut s, r, cv.views);
    }
    let _ = writeln!(s, "  verdict: {}", cv.verdict);
    s
}

/// The `"cross_validation"` JSON object.
#[must_use]
pub fn to_json_value(cv: &CrossValidation) -> serde_json::Value {
    serde_json::to_value(cv).unwrap_or(serde_json::Value::Null)
}

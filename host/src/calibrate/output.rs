//! The report of a calibration: the `--json` document and the human-readable text.
//!
//! # The `--json` document
//! ```text
//! {
//!   "format": "obscura-calibration", "version": 1,
//!   "model": "opencv5",                       the core's model name
//!   "image_size": [w, h],
//!   "fx", "fy", "cx", "cy", "skew": numbers (px),
//!   "distortion": [ … ],                      OpenCV coefficient order
//!   "distortion_names": [ "k1", … ],
//!   "stddev": { "fx", "fy", "cx", "cy", "skew", "distortion": [ … ] },   0 for fixed ones
//!   "fixed": [ names ], "free": [ names ],
//!   "rms_px": …,                              √(Σ‖e‖²/N), OpenCV's convention
//!   "sigma_px": …,                            √(Σ‖e‖²/(2N − p)), per coordinate
//!   "n_corners": N, "n_parameters": p,
//!   "views": [ { "image", "rms_px", "rvec": [3], "tvec": [3], "n_corners", "n_outliers",
//!                "stddev_rvec": [3], "stddev_tvec": [3] } ],
//!   "outliers": [ { "view", "image", "corner", "row", "col", "residual_px" } ],
//!   "outlier_threshold_px": … or null,
//!   "skipped": [ { "image", "reason" } ],
//!   "warnings": [ strings ],
//!   "correlation": { "max_abs_fx_tz": …, "names": [ free names ], "matrix": [[…]] },
//!   "coverage": { "fraction", "cols", "rows", "counts": [[…]], "empty_zones": [ … ] },
//!   "solver": { "status", "iterations", "total_iterations", "runs", "rejected_steps",
//!               "initial_cost_px2", "final_cost_px2", "lambda",
//!               "zhang": { "fx", "fy", "cx", "cy", "skew", "inverse_condition" },
//!               "normal_spread_deg", "max_tilt_deg" }
//! }
//! ```
//! Non-finite numbers (none are produced) would be written as `null`.

use std::fmt::Write as _;

use serde_json::{Value, json};

use super::lens::coefficient_names;
use super::params::N_PINHOLE;
use super::result::Calibration;

/// The format name of the document.
pub const FORMAT: &str = "obscura-calibration";

/// The `--json` document (module docs).
#[must_use]
pub fn to_json_value(c: &Calibration) -> Value {
    let names = coefficient_names(c.model);
    let fixed: Vec<&str> = c
        .names
        .iter()
        .filter(|n| !c.free.contains(n))
        .copied()
        .collect();
    let std = |i: usize| c.stddev.get(i).copied().unwrap_or(f64::NAN);
    let views: Vec<Value> = c
        .views
        .iter()
        .map(|v| {
            json!({
                "image": v.image,
                "rms_px": v.rms_px,
                "rvec": v.rvec,
                "tvec": v.tvec,
                "n_corners": v.n_corners,
                "n_outliers": v.n_outliers,
                "stddev_rvec": &v.stddev[..3],
                "stddev_tvec": &v.stddev[3..],
            })
        })
        .collect();
    let outliers: Vec<Value> = c
        .outliers
        .iter()
        .map(|o| {
            json!({
                "view": o.view, "image": o.image, "corner": o.corner,
                "row": o.row, "col": o.col, "residual_px": o.residual_px,
            })
        })
        .collect();
    let skipped: Vec<Value> = c
        .skipped
        .iter()
        .map(|s| json!({ "image": s.image, "reason": s.reason }))
        .collect();
    let corr = c.covariance.intrinsic_correlation();
    let corr_rows: Vec<Vec<f64>> = (0..corr.nrows())
        .map(|i| (0..corr.ncols()).map(|j| corr[(i, j)]).collect())
        .collect();
    let counts: Vec<Vec<usize>> = c
        .coverage
        .counts
        .chunks(c.coverage.cols.max(1))
        .map(<[usize]>::to_vec)
        .collect();
    let lm = &c.solver.lm;
    let z = &c.solver.zhang;
    json!({
        "format": FORMAT,
        "version": 1,
        "model": c.model.name(),
        "image_size": c.image_size,
        "fx": c.fx(), "fy": c.fy(), "cx": c.cx(), "cy": c.cy(), "skew": c.skew(),
        "distortion": c.distortion(),
        "distortion_names": names,
        "stddev": {
            "fx": std(0), "fy": std(1), "cx": std(2), "cy": std(3), "skew": std(4),
            "distortion": c.distortion_stddev(),
        },
        "fixed": fixed,
        "free": c.free,
        "rms_px": c.rms_px,
        "sigma_px": c.sigma_px,
        "n_corners": c.n_corners,
        "n_parameters": c.n_parameters,
        "views": views,
        "outliers": outliers,
        "outlier_threshold_px": c.solver.outlier_threshold_px,
        "skipped": skipped,
        "warnings": c.warnings,
        "correlation": {
            "max_abs_fx_tz": c.max_corr_fx_tz,
            "names": c.free,
            "matrix": corr_rows,
        },
        "coverage": {
            "fraction": c.coverage.fraction,
            "cols": c.coverage.cols,
            "rows": c.coverage.rows,
            "counts": counts,
            "empty_zones": c.coverage.empty_zones,
        },
        "solver": {
            "status": lm.status.as_str(),
            "iterations": lm.iterations,
            "total_iterations": c.solver.total_iterations,
            "runs": c.solver.runs,
            "rejected_steps": lm.rejected,
            "initial_cost_px2": lm.initial_cost,
            "final_cost_px2": lm.final_cost,
            "lambda": lm.lambda,
            "zhang": {
                "fx": z.pinhole[0], "fy": z.pinhole[1], "cx": z.pinhole[2],
                "cy": z.pinhole[3], "skew": z.pinhole[4],
                "inverse_condition": z.inverse_condition,
            },
            "normal_spread_deg": c.solver.normal_spread.max_pairwise_deg,
            "max_tilt_deg": c.solver.normal_spread.max_tilt_deg,
        },
    })
}

/// The `--json` document as text.
#[must_use]
pub fn to_json(c: &Calibration) -> String {
    let mut s = serde_json::to_string_pretty(&to_json_value(c)).unwrap_or_default();
    s.push('\n');
    s
}

/// The human-readable report.
#[must_use]
pub fn to_text(c: &Calibration) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "camera: {} {}×{}, {} views, {} corners, RMS {:.4} px (σ {:.4} px per coordinate)",
        c.model,
        c.image_size[0],
        c.image_size[1],
        c.views.len(),
        c.n_corners,
        c.rms_px,
        c.sigma_px
    );
    for (i, name) in c.names.iter().enumerate() {
        let v = c.intrinsics.get(i).copied().unwrap_or(f64::NAN);
        let fixed = !c.free.contains(name);
        let unit = if i < N_PINHOLE { " px" } else { "" };
        if fixed {
            let _ = writeln!(s, "  {name:>5} = {v:>14.8}{unit}  (fixed)");
        } else {
            let sd = c.stddev.get(i).copied().unwrap_or(f64::NAN);
            let _ = writeln!(s, "  {name:>5} = {v:>14.8}{unit}  ± {sd:.3e}");
        }
    }
    let _ = writeln!(
        s,
        "  solver: {} after {} iterations ({} runs), cost {:.6e} → {:.6e} px²",
        c.solver.lm.status.as_str(),
        c.solver.total_iterations,
        c.solver.runs,
        c.solver.lm.initial_cost,
        c.solver.lm.final_cost
    );
    let _ = writeln!(s, "  |corr(fx, t_z)| max {:.6}", c.max_corr_fx_tz);
    let _ = writeln!(s, "views:");
    for v in &c.views {
        let _ = writeln!(
            s,
            "  {}: RMS {:.4} px, {} corners{}, rvec [{:.6}, {:.6}, {:.6}], tvec [{:.6}, {:.6}, {:.6}]",
            v.image,
            v.rms_px,
            v.n_corners,
            if v.n_outliers > 0 {
                format!(" ({} outliers)", v.n_outliers)
            } else {
                String::new()
            },
            v.rvec[0],
            v.rvec[1],
            v.rvec[2],
            v.tvec[0],
            v.tvec[1],
            v.tvec[2]
        );
    }
    if !c.outliers.is_empty() {
        let _ = writeln!(s, "outliers:");
        for o in &c.outliers {
            let _ = writeln!(
                s,
                "  {} corner {} (row {}, col {}): {:.3} px",
                o.image, o.corner, o.row, o.col, o.residual_px
            );
        }
    }
    for w in &c.warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    s
}

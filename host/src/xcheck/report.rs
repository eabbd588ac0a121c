//! The cross-check's result ([`XcheckReport`]) as a text table and as JSON.
//!
//! Each [`Comparison`] is one Obscura solve beside one reference: per parameter Obscura's
//! value and σ, the reference's value, the difference and the difference in units of σ, the
//! two RMS reprojection errors, and the largest projection difference over the image
//! ([`crate::compare`]). [`Check`]s are single figures (projection of the same points through
//! the core and `cv::projectPoints`, undistortion, corner detection).

use std::fmt::Write as _;

use serde_json::{Value, json};

use crate::compare::{ParameterComparison, ProjectionDifference};

/// One Obscura solve beside one reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// What is compared, e.g. `OpenCV calibrateCamera, like-for-like`.
    pub title: String,
    /// The Obscura solve, e.g. `plain least squares on f32 corners`.
    pub obscura: String,
    /// The reference's name (a column heading).
    pub reference: String,
    /// The parameters.
    pub rows: Vec<ParameterComparison>,
    /// Obscura's RMS reprojection error (px, OpenCV's convention).
    pub obscura_rms_px: f64,
    /// The reference's, when it has one.
    pub reference_rms_px: Option<f64>,
    /// The projection difference over the image.
    pub projection: ProjectionDifference,
    /// Notes (flags used, what differs by design).
    pub notes: Vec<String>,
}

/// A single figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// What was measured.
    pub name: String,
    /// The figure.
    pub value: f64,
    /// Its unit.
    pub unit: &'static str,
    /// Over what, and how.
    pub detail: String,
}

/// Everything a cross-check found.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct XcheckReport {
    /// The input (images, corners file or scene).
    pub input: String,
    /// The model's command-line name.
    pub model: String,
    /// `[w, h]`.
    pub image_size: [usize; 2],
    /// Views used.
    pub views: usize,
    /// Corners used.
    pub corners: usize,
    /// The comparisons.
    pub comparisons: Vec<Comparison>,
    /// The single figures.
    pub checks: Vec<Check>,
    /// What was not compared, and why.
    pub notes: Vec<String>,
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_owned(), |x| format!("{x:+.2e}"))
}

/// The report as text: one table per comparison, then the checks and the notes.
#[must_use]
pub fn to_text(r: &XcheckReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "xcheck: {} — model {}, {}×{}, {} views, {} corners",
        r.input, r.model, r.image_size[0], r.image_size[1], r.views, r.corners
    );
    for c in &r.comparisons {
        let _ = writeln!(s, "\n== {} ==", c.title);
        let _ = writeln!(s, "Obscura: {}; reference: {}", c.obscura, c.reference);
        let _ = writeln!(
            s,
            "{:<6} {:>20} {:>10} {:>20} {:>11} {:>10}",
            "param", "obscura", "σ", "reference", "difference", "diff/σ"
        );
        for row in &c.rows {
            let _ = writeln!(
                s,
                "{:<6} {:>20.12e} {:>10.2e} {:>20.12e} {:>+11.2e} {:>10}",
                row.name,
                row.value,
                row.sigma.unwrap_or(0.0),
                row.reference,
                row.difference(),
                opt(row.difference_in_sigma())
            );
        }
        let _ = writeln!(
            s,
            "RMS    {:>20.12} px {:>29}",
            c.obscura_rms_px,
            c.reference_rms_px
                .map_or_else(|| "—".to_owned(), |v| format!("{v:.12} px"))
        );
        let p = &c.projection;
        let _ = writeln!(
            s,
            "projection difference over the image ({}×{} grid, {} pixels{}{}): \
             max {:.3e} px, RMS {:.3e} px",
            p.grid.cols,
            p.grid.rows,
            p.compared(),
            if p.no_reference_ray > 0 {
                format!(
                    ", {} outside the reference's valid region",
                    p.no_reference_ray
                )
            } else {
                String::new()
            },
            if p.unprojectable > 0 {
                format!(", {} outside Obscura's", p.unprojectable)
            } else {
                String::new()
            },
            p.errors.max,
            p.errors.rms
        );
        for n in &c.notes {
            let _ = writeln!(s, "  note: {n}");
        }
    }
    if !r.checks.is_empty() {
        let _ = writeln!(s, "\n== checks ==");
        for c in &r.checks {
            let _ = writeln!(s, "{}: {:.3e} {} ({})", c.name, c.value, c.unit, c.detail);
        }
    }
    for n in &r.notes {
        let _ = writeln!(s, "note: {n}");
    }
    s
}

fn num(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

/// The report as a JSON document:
/// `{"input", "model", "image_size", "views", "corners", "comparisons": [{"title", "obscura",
/// "reference", "parameters": [{"name", "obscura", "sigma", "reference", "difference",
/// "difference_sigma"}], "obscura_rms_px", "reference_rms_px", "projection": {"max_px",
/// "rms_px", "compared", "skipped", "grid"}, "notes"}], "checks": [{"name", "value", "unit",
/// "detail"}], "notes"}`.
#[must_use]
pub fn to_json(r: &XcheckReport) -> String {
    let comparisons: Vec<Value> = r
        .comparisons
        .iter()
        .map(|c| {
            json!({
                "title": c.title,
                "obscura": c.obscura,
                "reference": c.reference,
                "parameters": c.rows.iter().map(|p| json!({
                    "name": p.name,
                    "obscura": num(p.value),
                    "sigma": num(p.sigma.unwrap_or(0.0)),
                    "reference": num(p.reference),
                    "difference": num(p.difference()),
                    "difference_sigma": p.difference_in_sigma().map_or(Value::Null, num),
                })).collect::<Vec<_>>(),
                "obscura_rms_px": num(c.obscura_rms_px),
                "reference_rms_px": c.reference_rms_px.map_or(Value::Null, num),
                "projection": {
                    "max_px": num(c.projection.errors.max),
                    "rms_px": num(c.projection.errors.rms),
                    "compared": c.projection.compared(),
                    "skipped": c.projection.skipped(),
                    "grid": [c.projection.grid.cols, c.projection.grid.rows],
                },
                "notes": c.notes,
            })
        })
        .collect();
    let checks: Vec<Value> = r
        .checks
        .iter()
        .map(|c| json!({"name": c.name, "value": num(c.value), "unit": c.unit, "detail": c.detail}))
        .collect();
    let doc = json!({
        "input": r.input,
        "model": r.model,
        "image_size": r.image_size,
        "views": r.views,
        "corners": r.corners,
        "comparisons": comparisons,
        "checks": checks,
        "notes": r.notes,
    });
    let mut text = serde_json::to_string_pretty(&doc).unwrap_or_default();
    text.push('\n');
    text
}

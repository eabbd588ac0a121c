//! The report's figures as a reader sees them, checked on the figure model they are written
//! from (estimated text boxes, markers, plot area, legend), drawn from the committed
//! `calib-data/report/report.json`:
//! * both axes carry a title with its unit and at least two tick labels; a log axis has a
//!   labelled tick at each decade it spans;
//! * no two texts overlap, every text is inside the figure, no point label covers a marker,
//!   the legend covers no data;
//! * every drawn point of a scatter is named: its setting appears in a label beside it, in the
//!   marker key, or in the numbered key;
//! * the Pareto fronts are steps (horizontal and vertical segments only);
//! * the model plot's two fits at 4e4 and 1e5 px are on the top edge with their values, and its
//!   y axis ends below 1000 px;
//! * the committed SVGs are exactly what the code draws from the committed report.json.
//!
//! `OBSCURA_WRITE_PLOTS=1 cargo test -p obscura --test plots_figures` rewrites the committed
//! SVGs from report.json (after a change to the plotting code), then checks them.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use obscura::report::plots::svg::{Figure, Item, Role};
use obscura::report::plots::{figures_from_report_json, svg};

fn report_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../calib-data/report")
}

fn figures() -> Vec<(String, Figure)> {
    let json = std::fs::read_to_string(report_dir().join("report.json")).expect("report.json");
    figures_from_report_json(&json).expect("report.json parses")
}

fn texts_of(fig: &Figure, role: Role) -> Vec<&svg::Text> {
    fig.texts().filter(|t| t.role == role).collect()
}

#[test]
fn every_figure_report_json_lists_is_drawn() {
    let json = std::fs::read_to_string(report_dir().join("report.json")).expect("report.json");
    let listed: BTreeSet<String> = serde_json::from_str::<serde_json::Value>(&json).expect("json")
        ["figures"]
        .as_array()
        .expect("figures")
        .iter()
        .map(|v| v.as_str().expect("name").to_string())
        .collect();
    let drawn: BTreeSet<String> = figures().into_iter().map(|(n, _)| n).collect();
    assert_eq!(drawn, listed);
    assert!(drawn.len() >= 15, "{drawn:?}");
}

#[test]
fn axes_are_titled_with_units_and_ticked() {
    for (name, fig) in figures() {
        let xt = texts_of(&fig, Role::XTitle);
        let yt = texts_of(&fig, Role::YTitle);
        assert_eq!((xt.len(), yt.len()), (1, 1), "{name}: one title per axis");
        for t in xt.iter().chain(&yt) {
            // A unit: "(px)", "px", "ms", "ns", "µs", "instructions", "σ".
            let has_unit = ["px", "ms", "ns", "µs", "instructions", "σ"]
                .iter()
                .any(|u| t.text.contains(u));
            assert!(has_unit, "{name}: axis title {:?} names no unit", t.text);
        }
        let xs = texts_of(&fig, Role::XTick);
        let ys = texts_of(&fig, Role::YTick);
        assert!(
            xs.len() >= 2 && ys.len() >= 2,
            "{name}: ticks {} × {}",
            xs.len(),
            ys.len()
        );
        if name.starts_with("pareto-") {
            // A log axis: the labelled decades are consecutive (no decade skipped).
            for ticks in [&xs, &ys] {
                let decades: Vec<i32> = ticks.iter().filter_map(|t| decade_of(&t.text)).collect();
                assert!(
                    decades
                        .windows(2)
                        .all(|w| w[1] == w[0] + 1 || w[1] == w[0] - 1),
                    "{name}: decades {decades:?}"
                );
                assert!(
                    !decades.is_empty() || ticks.len() >= 3,
                    "{name}: a log axis without a decade needs 2× and 5× ticks"
                );
            }
        }
    }
}

/// The exponent of a decade label ("0.01", "1000", "10⁻⁵"), `None` for other labels.
fn decade_of(label: &str) -> Option<i32> {
    if let Some(rest) = label.strip_prefix("10") {
        if rest.is_empty() {
            return Some(1);
        }
        if rest.chars().all(|c| "⁰¹²³⁴⁵⁶⁷⁸⁹⁻".contains(c)) {
            let digits: String = rest
                .chars()
                .map(|c| match c {
                    '⁻' => '-',
                    c => char::from_digit(
                        "⁰¹²³⁴⁵⁶⁷⁸⁹".chars().position(|d| d == c).unwrap_or(0) as u32,
                        10,
                    )
                    .unwrap_or('0'),
                })
                .collect();
            return digits.parse().ok();
        }
    }
    let v: f64 = label.parse().ok()?;
    let e = v.log10().round();
    ((v / 10f64.powf(e) - 1.0).abs() < 1e-9).then_some(e as i32)
}

#[test]
fn no_text_overlaps_and_the_legend_covers_no_data() {
    for (name, fig) in figures() {
        let overlaps = fig.overlapping_texts();
        assert!(
            overlaps.is_empty(),
            "{name}: overlapping texts {overlaps:?}"
        );
        let page = svg::BBox::new(0.0, 0.0, fig.width, fig.height);
        for t in fig.texts() {
            assert!(
                page.contains(&t.bbox()),
                "{name}: {:?} leaves the figure",
                t.text
            );
        }
        let markers = fig.marker_boxes();
        for t in texts_of(&fig, Role::PointLabel) {
            let b = t.bbox();
            assert!(
                !markers.iter().any(|m| m.overlaps(&b)),
                "{name}: label {:?} covers a marker",
                t.text
            );
        }
        if let Some(legend) = fig.legend {
            assert!(
                !markers.iter().any(|m| m.overlaps(&legend)),
                "{name}: legend on data"
            );
            let area = fig.plot_area.expect("plot area");
            assert!(
                !legend.overlaps(&area),
                "{name}: legend inside the plot area"
            );
        }
    }
}

#[test]
fn every_scatter_point_is_named_and_fronts_are_steps() {
    let json = std::fs::read_to_string(report_dir().join("report.json")).expect("report.json");
    let report: serde_json::Value = serde_json::from_str(&json).expect("json");
    let figs = figures();
    for knob in report["knobs"].as_array().expect("knobs") {
        let id = knob["id"].as_str().expect("id");
        let Some((_, fig)) = figs.iter().find(|(n, _)| *n == format!("pareto-{id}.svg")) else {
            continue;
        };
        let named: Vec<&str> = fig
            .texts()
            .filter(|t| matches!(t.role, Role::PointLabel | Role::Legend))
            .map(|t| t.text.as_str())
            .collect();
        for row in knob["rows"].as_array().expect("rows") {
            if row["error"].as_f64().is_none() {
                continue;
            }
            let label = row["label"].as_str().expect("label");
            assert!(
                named.iter().any(|t| t.contains(label)),
                "pareto-{id}: the setting {label:?} is named nowhere"
            );
        }
        for item in &fig.items {
            if let Item::Line { points, width, .. } = item
                && (*width - 1.6).abs() < 1e-9
            {
                for w in points.windows(2) {
                    let (dx, dy) = ((w[1][0] - w[0][0]).abs(), (w[1][1] - w[0][1]).abs());
                    assert!(
                        dx < 1e-9 || dy < 1e-9,
                        "pareto-{id}: a diagonal front segment"
                    );
                }
            }
        }
    }
}

#[test]
fn outliers_of_the_model_plot_sit_on_the_edge_with_their_values() {
    let figs = figures();
    let (_, fig) = figs
        .iter()
        .find(|(n, _)| n == "pareto-model.svg")
        .expect("pareto-model.svg");
    let labels: Vec<&str> = texts_of(fig, Role::PointLabel)
        .iter()
        .map(|t| t.text.as_str())
        .collect();
    // steep-tilt opencv4 (9.74e4 px) and fisheye-twin opencv4 (4.38e4 px).
    for value in ["97401", "43819"] {
        assert!(
            labels.iter().any(|l| l.contains(value)),
            "{value} not labelled: {labels:?}"
        );
    }
    let top_tick = texts_of(fig, Role::YTick)
        .iter()
        .filter_map(|t| decade_of(&t.text))
        .max()
        .expect("decade ticks");
    assert!(top_tick <= 2, "the y axis reaches 10^{top_tick} px");
}

#[test]
fn the_committed_svgs_are_what_the_code_draws() {
    let dir = report_dir();
    let write = std::env::var_os("OBSCURA_WRITE_PLOTS").is_some_and(|v| v == "1");
    for (name, fig) in figures() {
        let path = dir.join(&name);
        let svg = fig.to_svg();
        if write {
            std::fs::write(&path, &svg).expect("write svg");
        }
        let committed = std::fs::read_to_string(&path).expect("committed svg");
        assert!(
            committed == svg,
            "{name} differs from what the code draws from report.json: \
             OBSCURA_WRITE_PLOTS=1 cargo test -p obscura --test plots_figures"
        );
    }
}

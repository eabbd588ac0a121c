//! The report's figures as SVG (plotters' SVG backend): an accuracy–time scatter with the
//! Pareto front per knob, the residual vector field of a calibration, and a distortion map per
//! model.

use std::path::Path;

use plotters::prelude::*;

use super::ReportError;
use super::models::{DistortionMap, Residual};
use super::table::{Knob, format_number};

/// Labels per axis (plotters picks round values on the log axes).
const AXIS_LABELS: usize = 8;

/// Figure size (px).
const SIZE: (u32, u32) = (860, 600);
/// Font of all labels.
const FONT: &str = "sans-serif";

fn plot_error(path: &Path, e: impl std::fmt::Display) -> ReportError {
    ReportError::Plot(path.display().to_string(), e.to_string())
}

/// Log-axis range covering `values` (positive ones), widened by a factor of 2 each side.
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (1e-3, 1.0);
    }
    if hi <= lo {
        hi = lo * 10.0;
    }
    (lo / 2.0, hi * 2.0)
}

/// Colours of the groups, cycled.
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];
/// Groups up to this many get text labels on their front points (more would overlap).
const LABELLED_GROUPS: usize = 2;

/// Accuracy–time scatter of `knob`, log–log, with each group's Pareto front as a line in the
/// group's colour and its sweet spot ringed. Errors of exactly 0 (the f64 reference itself) are
/// drawn at the bottom of the axis.
///
/// # Errors
/// [`ReportError::Plot`] if the file cannot be written.
pub fn pareto_svg(knob: &Knob, path: &Path) -> Result<(), ReportError> {
    let points = knob.points();
    let (x0, x1) = log_range(points.iter().map(|p| p.0));
    let (y0, y1) = log_range(points.iter().map(|p| p.1));
    let floor = |e: f64| if e > 0.0 { e } else { y0 };
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(&knob.title, (FONT, 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(|e| plot_error(path, e))?;
    chart
        .configure_mesh()
        .x_desc(knob.cost_name.as_str())
        .y_desc(knob.error_name.as_str())
        .x_labels(AXIS_LABELS)
        .y_labels(AXIS_LABELS)
        .max_light_lines(1)
        .x_label_formatter(&|v| format_number(*v))
        .y_label_formatter(&|v| format_number(*v))
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .draw()
        .map_err(|e| plot_error(path, e))?;
    let label_fronts = knob.fronts.len() <= LABELLED_GROUPS;
    for (g, front) in knob.fronts.iter().enumerate() {
        let colour = PALETTE[g % PALETTE.len()];
        let members: Vec<(f64, f64)> = knob
            .rows
            .iter()
            .filter(|r| r.group == front.group && r.cost.is_finite() && r.cost > 0.0)
            .filter(|r| r.error.is_finite())
            .map(|r| (r.cost, floor(r.error)))
            .collect();
        let name = if front.group.is_empty() {
            "setting".to_string()
        } else {
            front.group.clone()
        };
        chart
            .draw_series(
                members
                    .iter()
                    .map(|&p| Circle::new(p, 4, colour.mix(0.5).filled())),
            )
            .map_err(|e| plot_error(path, e))?
            .label(name)
            .legend(move |(x, y)| Circle::new((x, y), 4, colour.filled()));
        let line: Vec<(f64, f64)> = front
            .indices
            .iter()
            .map(|&i| (knob.rows[i].cost, floor(knob.rows[i].error)))
            .collect();
        chart
            .draw_series(LineSeries::new(line.clone(), colour.stroke_width(2)))
            .map_err(|e| plot_error(path, e))?;
        if label_fronts {
            chart
                .draw_series(
                    front
                        .indices
                        .iter()
                        .zip(&line)
                        .map(|(&i, &p)| Text::new(knob.rows[i].label.clone(), p, (FONT, 11))),
                )
                .map_err(|e| plot_error(path, e))?;
        }
        if let Some(i) = front.sweet_spot {
            let p = (knob.rows[i].cost, floor(knob.rows[i].error));
            chart
                .draw_series(std::iter::once(Circle::new(p, 9, BLACK.stroke_width(2))))
                .map_err(|e| plot_error(path, e))?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| plot_error(path, e))?;
    root.present().map_err(|e| plot_error(path, e))
}

/// The residual vector field: an arrow from each corner along its residual, scaled so that the
/// largest is 6 % of the image width (the scale is in the caption).
///
/// # Errors
/// [`ReportError::Plot`] if the file cannot be written.
pub fn residual_field_svg(
    residuals: &[Residual],
    size: [usize; 2],
    title: &str,
    path: &Path,
) -> Result<(), ReportError> {
    let (w, h) = (size[0] as f64, size[1] as f64);
    let largest = residuals
        .iter()
        .map(|r| r.residual[0].hypot(r.residual[1]))
        .fold(0.0, f64::max);
    let scale = if largest > 0.0 {
        0.06 * w / largest
    } else {
        1.0
    };
    let root = SVGBackend::new(path, (860, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("{title} — arrows ×{scale:.0} (largest {largest:.3} px)"),
            (FONT, 18),
        )
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(50)
        .build_cartesian_2d(-0.5..w - 0.5, h - 0.5..-0.5)
        .map_err(|e| plot_error(path, e))?;
    chart
        .configure_mesh()
        .x_desc("x (px)")
        .y_desc("y (px)")
        .draw()
        .map_err(|e| plot_error(path, e))?;
    chart
        .draw_series(residuals.iter().map(|r| {
            PathElement::new(
                vec![
                    (r.at[0], r.at[1]),
                    (
                        r.at[0] + scale * r.residual[0],
                        r.at[1] + scale * r.residual[1],
                    ),
                ],
                RED.stroke_width(1),
            )
        }))
        .map_err(|e| plot_error(path, e))?;
    chart
        .draw_series(
            residuals
                .iter()
                .map(|r| Circle::new((r.at[0], r.at[1]), 1, BLACK.filled())),
        )
        .map_err(|e| plot_error(path, e))?;
    root.present().map_err(|e| plot_error(path, e))
}

/// A colour for `t` ∈ [0, 1]: blue (0) through green to red (1).
fn heat(t: f64) -> HSLColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    HSLColor((1.0 - t) * 0.66, 0.85, 0.5)
}

/// The distortion map: each grid cell coloured by how far its pixel moves (px), with a colour
/// bar.
///
/// # Errors
/// [`ReportError::Plot`] if the file cannot be written.
pub fn distortion_map_svg(map: &DistortionMap, path: &Path) -> Result<(), ReportError> {
    let (w, h) = (map.image_size[0] as f64, map.image_size[1] as f64);
    let largest = map
        .displacement_px
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let root = SVGBackend::new(path, (860, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let (main, bar) = root.split_horizontally(740);
    let mut chart = ChartBuilder::on(&main)
        .caption(
            format!("{} — |p − K·undistort(p)|, max {largest:.1} px", map.label),
            (FONT, 17),
        )
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(50)
        .build_cartesian_2d(-0.5..w - 0.5, h - 0.5..-0.5)
        .map_err(|e| plot_error(path, e))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (px)")
        .y_desc("y (px)")
        .draw()
        .map_err(|e| plot_error(path, e))?;
    let (cw, ch) = (w / map.cols as f64, h / map.rows as f64);
    chart
        .draw_series(map.displacement_px.iter().enumerate().map(|(i, &d)| {
            let (r, c) = (i / map.cols, i % map.cols);
            let (x, y) = (c as f64 * cw - 0.5, r as f64 * ch - 0.5);
            let style = if d.is_finite() {
                heat(d / largest.max(f64::MIN_POSITIVE)).filled()
            } else {
                BLACK.mix(0.2).filled()
            };
            Rectangle::new([(x, y), (x + cw, y + ch)], style)
        }))
        .map_err(|e| plot_error(path, e))?;
    // Colour bar: 0 at the bottom, the largest displacement at the top.
    let mut bar_chart = ChartBuilder::on(&bar)
        .margin_top(50)
        .margin_bottom(50)
        .margin_right(30)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, 0.0..largest.max(1e-12))
        .map_err(|e| plot_error(path, e))?;
    bar_chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc("px")
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(|e| plot_error(path, e))?;
    let steps = 50;
    bar_chart
        .draw_series((0..steps).map(|k| {
            let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
            Rectangle::new([(0.0, a * largest), (1.0, b * largest)], heat(a).filled())
        }))
        .map_err(|e| plot_error(path, e))?;
    root.present().map_err(|e| plot_error(path, e))
}

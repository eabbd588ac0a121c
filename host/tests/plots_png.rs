//! The report's figures rendered to PNG by `rsvg-convert` (librsvg, as a browser or an image
//! viewer draws them), checked as a reader would see them:
//! * each figure renders at the size its model has, and is not blank;
//! * every axis title, tick label and point label has ink where the figure model says it is
//!   (the text is drawn, and drawn in its box);
//! * the estimated text boxes the overlap checks of `plots_figures.rs` rely on are conservative:
//!   every distinct text of the figures, rendered alone, inks only inside its estimated box.
//!
//! Needs `rsvg-convert` (Debian: librsvg2-bin) and the DejaVu fonts (fonts-dejavu-core):
//! feature `rsvg`; without the tool every test fails naming it.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use image::GrayImage;
use obscura::report::plots::figures_from_report_json;
use obscura::report::plots::svg::{Anchor, Figure, Role, Text};

fn report_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../calib-data/report")
}

fn figures() -> Vec<(String, Figure)> {
    let json = std::fs::read_to_string(report_dir().join("report.json")).expect("report.json");
    figures_from_report_json(&json).expect("report.json parses")
}

/// `svg` rendered to a grey PNG on white by rsvg-convert.
fn render(svg: &str, dir: &Path, name: &str) -> GrayImage {
    let svg_path = dir.join(format!("{name}.svg"));
    let png_path = dir.join(format!("{name}.png"));
    std::fs::write(&svg_path, svg).expect("write svg");
    let status = Command::new("rsvg-convert")
        .args(["-b", "white", "-o"])
        .arg(&png_path)
        .arg(&svg_path)
        .status()
        .unwrap_or_else(|e| {
            panic!("rsvg-convert (Debian: librsvg2-bin) cannot be run: {e}; tests/run-all.sh installs it")
        });
    assert!(status.success(), "rsvg-convert failed on {name}");
    image::open(&png_path).expect("png").to_luma8()
}

/// Pixels darker than this (0–255) are ink.
const INK: u8 = 160;

/// Ink pixels inside `[x0, x1) × [y0, y1)` (clipped to the image).
fn ink_in(img: &GrayImage, x0: f64, y0: f64, x1: f64, y1: f64) -> usize {
    let clip = |v: f64, n: u32| (v.max(0.0) as u32).min(n);
    let (xa, xb) = (clip(x0.floor(), img.width()), clip(x1.ceil(), img.width()));
    let (ya, yb) = (
        clip(y0.floor(), img.height()),
        clip(y1.ceil(), img.height()),
    );
    let mut n = 0;
    for y in ya..yb {
        for x in xa..xb {
            if img.get_pixel(x, y).0[0] < INK {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn every_figure_renders_with_its_texts_where_the_model_puts_them() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (name, fig) in figures() {
        let img = render(&fig.to_svg(), dir.path(), name.trim_end_matches(".svg"));
        assert_eq!(
            (img.width(), img.height()),
            (fig.width.ceil() as u32, fig.height.ceil() as u32),
            "{name}: size"
        );
        let dark = img.pixels().filter(|p| p.0[0] < INK).count();
        assert!(dark > 1000, "{name}: almost blank ({dark} dark pixels)");
        for t in fig.texts().filter(|t| {
            matches!(
                t.role,
                Role::XTitle
                    | Role::YTitle
                    | Role::XTick
                    | Role::YTick
                    | Role::PointLabel
                    | Role::Title
            )
        }) {
            let b = t.bbox();
            assert!(
                ink_in(&img, b.x0, b.y0, b.x1, b.y1) > 0,
                "{name}: no ink where {:?} should be",
                t.text
            );
        }
    }
}

#[test]
fn estimated_text_boxes_hold_the_rendered_ink() {
    let mut texts: BTreeSet<(String, u64)> = BTreeSet::new();
    for (_, fig) in figures() {
        for t in fig.texts() {
            texts.insert((t.text.clone(), t.size.to_bits()));
        }
    }
    // Each text alone on a row, anchored at its start, in one SVG.
    let pitch = 30.0;
    let mut sheet = Figure::new(1400.0, pitch * (texts.len() as f64 + 1.0));
    let mut placed = Vec::new();
    for (k, (text, size)) in texts.iter().enumerate() {
        let t = Text::new(
            [20.0, pitch * (k as f64 + 1.0)],
            f64::from_bits(*size),
            Anchor::Start,
            text.clone(),
            Role::Note,
        );
        placed.push(t.clone());
        sheet.text(t);
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let img = render(&sheet.to_svg(), dir.path(), "texts");
    let mut checked = 0;
    for t in &placed {
        let b = t.bbox();
        // The row's band, and the ink within it outside the estimated box (1 px of anti-aliasing).
        let (y0, y1) = (t.at[1] - pitch * 0.6, t.at[1] + pitch * 0.4);
        let total = ink_in(&img, 0.0, y0, sheet.width, y1);
        let inside = ink_in(&img, b.x0 - 1.0, b.y0 - 1.0, b.x1 + 1.0, b.y1 + 1.0);
        if t.text.trim().is_empty() {
            continue;
        }
        assert!(total > 0, "{:?} drew no ink (is a font installed?)", t.text);
        assert_eq!(total, inside, "{:?} inks outside its estimated box", t.text);
        checked += 1;
    }
    assert!(checked > 100, "only {checked} texts");
}

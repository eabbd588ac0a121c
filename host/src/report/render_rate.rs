//! Knob: renderer effects — Mpixel/s for each effect plan, from the bundled scenes (each scene
//! calls for a different set of effects; the plan is decided once per scene, and an effect the
//! scene does not call for is not computed).

use serde::Serialize;

use super::capture::Capture;
use super::table::{Cell, Knob, Row};

/// One scene's render rate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RenderPoint {
    /// Scene name.
    pub scene: String,
    /// The effect plan's label.
    pub plan: String,
    /// Image size.
    pub image_size: [usize; 2],
    /// Views rendered (the median is over them).
    pub views: usize,
    /// Median ms per view.
    pub ms_per_view: f64,
    /// Megapixels per second.
    pub mpixel_per_s: f64,
}

/// The render rates of the captures.
#[must_use]
pub fn measure(captures: &[&Capture]) -> Vec<RenderPoint> {
    captures
        .iter()
        .map(|c| {
            let (w, h) = (c.scene.camera.width, c.scene.camera.height);
            RenderPoint {
                scene: c.name.clone(),
                plan: c.plan.clone(),
                image_size: [w, h],
                views: c.views.len(),
                ms_per_view: 1e3 * c.render_seconds,
                mpixel_per_s: (w * h) as f64 / c.render_seconds / 1e6,
            }
        })
        .collect()
}

/// The knob table (cost only: the renderer's accuracy is checked by its own tests).
#[must_use]
pub fn knob(points: &[RenderPoint]) -> Knob {
    let rows = points
        .iter()
        .map(|p| Row {
            group: String::new(),
            label: p.scene.clone(),
            cost: p.ms_per_view,
            error: f64::NAN,
            extra: vec![
                Cell::Num(p.mpixel_per_s),
                Cell::Text(format!("`{}`", p.plan)),
                Cell::Text(format!("{}×{}", p.image_size[0], p.image_size[1])),
                Cell::from(p.views),
            ],
        })
        .collect();
    Knob::new(
        "render",
        "Renderer effects: Mpixel/s per effect plan",
        "Each bundled scene rendered (radiance to quantised codes, PNG encoding excluded) on the \
         default rayon pool (all cores); median time per view over the rendered views. The \
         plan is the one `obscura render --explain` prints."
            .into(),
        "ms/view",
        "—",
        &["Mpixel/s", "effect plan", "image", "views"],
        rows,
        0.0,
    )
}

//! The project's own detector (`obscura::detect`) on rendered scenes: it reads the corners in
//! the truth's order (the renderer's dark square at corner 0 agrees with the detector's rule 3)
//! and at the truth's positions. The detector's own target on the clean default scene is
//! ≤ 0.03 px RMS; the full 20-view run measured 0.0098 px (release build).

mod render_support;

use obscura::detect::{BoardSize, Detector};
use obscura::formats::truth_json::build;
use obscura::render::Renderer;
use obscura::scene::load_scene;
use render_support::bundled;

/// RMS of the detector against the truth over every `step`-th view of a bundled scene.
fn detector_rms(name: &str, step: usize) -> (f64, usize) {
    let scene = load_scene(&bundled(name)).expect("scene");
    let r = Renderer::new(&scene).expect("renderer");
    let truth = build(&scene, r.plan(), &[]).expect("truth");
    let board = BoardSize::new(scene.board.cols, scene.board.rows).expect("board");
    let mut det = Detector::default();
    let (mut sum, mut n, mut views) = (0.0, 0usize, 0usize);
    for k in (0..scene.views.len()).step_by(step) {
        let img = r.render_view(k, &|_| {}).expect("render").to_grey();
        let found = det
            .detect(&img, board)
            .unwrap_or_else(|e| panic!("{name} view {k}: not found: {e}"));
        for (c, t) in found.corners.iter().zip(&truth.views[k].corners) {
            let t = t.expect("truth corner");
            let d2 = (c.position[0] - t[0]).powi(2) + (c.position[1] - t[1]).powi(2);
            assert!(
                d2 < 0.25,
                "{name} view {k}: a corner {} px off (wrong order?)",
                d2.sqrt()
            );
            sum += d2;
            n += 1;
        }
        views += 1;
    }
    ((sum / n as f64).sqrt(), views)
}

#[test]
fn detector_on_the_default_scene() {
    let (rms, views) = detector_rms("default", 4);
    eprintln!("obscura::detect on default: {rms:.4} px RMS over {views} views");
    assert!(rms <= 0.03, "{rms}");
}

#[test]
fn detector_on_glare_and_fisheye() {
    let (glare, v1) = detector_rms("glare", 4);
    let (fisheye, v2) = detector_rms("wide-fisheye", 5);
    eprintln!(
        "obscura::detect on glare: {glare:.4} px RMS ({v1} views); wide-fisheye: {fisheye:.4} px ({v2} views)"
    );
    assert!(glare <= 0.05 && fisheye <= 0.05, "{glare} {fisheye}");
}

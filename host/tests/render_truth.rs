//! truth.json: its corners are exactly the core's projection of the board corners, it reads back
//! bit for bit, the reader rejects malformed files naming the field, and generated views spread
//! the board over the whole image.

mod render_support;

use std::path::Path;

use obscura::formats::truth_json::{TruthFile, build, parse_truth, to_json};
use obscura::render::EffectPlan;
use obscura::scene::{Scene, load_scene};
use obscura_core::linalg::Point3;
use obscura_core::{AnyDistortion, Camera, Rigid3};
use render_support::{BUNDLED, bundled};

fn truth_of(scene: &Scene) -> TruthFile {
    // The truth needs the plan, not the ray maps.
    let plan = EffectPlan::new(scene);
    let names: Vec<String> = (0..scene.views.len())
        .map(|k| format!("view_{k:03}.png"))
        .collect();
    build(scene, &plan, &names).expect("truth")
}

/// `Camera::project_world` of the concrete model (the test's own dispatch).
fn core_project(scene: &Scene, pose: &Rigid3<f64>, p: &Point3<f64>) -> Option<[f64; 2]> {
    let k = scene.camera.camera.pinhole;
    let r = match scene.camera.camera.distortion {
        AnyDistortion::Pinhole(d) => Camera::new(k, d).project_world(pose, p),
        AnyDistortion::OpenCv4(d) => Camera::new(k, d).project_world(pose, p),
        AnyDistortion::OpenCv5(d) => Camera::new(k, d).project_world(pose, p),
        AnyDistortion::OpenCv8(d) => Camera::new(k, d).project_world(pose, p),
        AnyDistortion::OpenCv12(d) => Camera::new(k, d).project_world(pose, p),
        AnyDistortion::KannalaBrandt4(d) => Camera::new(k, d).project_world(pose, p),
    };
    r.ok().map(|px| [px.x, px.y])
}

#[test]
fn truth_corners_are_the_cores_projection() {
    for name in BUNDLED {
        let scene = load_scene(&bundled(name)).expect("scene");
        let truth = truth_of(&scene);
        assert_eq!(truth.views.len(), scene.views.len());
        let points = truth.board_points();
        assert_eq!(points, scene.board.corners());
        for (k, (view, pose)) in truth.views.iter().zip(&scene.views).enumerate() {
            for (i, (c, p)) in view.corners.iter().zip(&points).enumerate() {
                // Every bundled corner is in front of the camera, where project_world applies.
                assert!(pose.transform_point(p).z > 0.0);
                assert_eq!(
                    *c,
                    core_project(&scene, pose, p),
                    "{name} view {k} corner {i}"
                );
            }
            assert_eq!(
                view.visible_count,
                scene.board.cols * scene.board.rows,
                "{name} view {k}"
            );
            // The stored rvec/tvec give the same pose to rounding.
            let back = view.camera_from_board();
            let d = (back.rotation.matrix() - pose.rotation.matrix()).amax();
            assert!(
                d < 1e-14 && (back.translation - pose.translation).amax() < 1e-15,
                "{d}"
            );
        }
    }
}

#[test]
fn truth_reads_back_bit_for_bit() {
    for name in ["default", "defocus"] {
        let scene = load_scene(&bundled(name)).expect("scene");
        let truth = truth_of(&scene);
        let text = to_json(&truth);
        let back = parse_truth(&text, Path::new("truth.json")).expect("parses");
        assert_eq!(back, truth);
        // Compact: arrays of numbers on one line (a corner per line, not four).
        let per_view = scene.board.cols * scene.board.rows + 20;
        assert!(
            text.lines().count() < 100 + per_view * truth.views.len(),
            "{} lines",
            text.lines().count()
        );
        assert!(text.contains("\"tvec\": [") && !text.contains("\"tvec\": [\n"));
    }
}

#[test]
fn the_reader_names_what_is_wrong() {
    let scene = load_scene(&bundled("default")).expect("scene");
    let good = to_json(&truth_of(&scene));
    let cases: &[(&str, &str, &str)] = &[
        (
            "\"format\": \"obscura-truth\"",
            "\"format\": \"other\"",
            "format: expected \"obscura-truth\"",
        ),
        ("\"version\": 1", "\"version\": 7", "version: expected 1"),
        (
            "\"model\": \"opencv5\"",
            "\"model\": \"opencv7\"",
            "camera.model: unknown lens model",
        ),
        ("\"bit_depth\": 8", "\"bit_depth\": 12", "camera.bit_depth"),
        (
            "\"distortion\": [-0.28, 0.07, 0.0005, -0.0003, 0.0]",
            "\"distortion\": [-0.28]",
            "camera.distortion",
        ),
        (
            "\"visible_count\": 54",
            "\"visible_count\": 53",
            "views[0].visible_count",
        ),
        (
            "\"skew\": 0.0",
            "\"skew\": 0.0, \"extra\": 1",
            "unknown field `extra`",
        ),
        (
            "\"intrinsics\": [800.0, 800.0, 639.5, 479.5]",
            "\"intrinsics\": [800.0, 800.0, 639.5]",
            "camera.intrinsics",
        ),
        (
            "\"intrinsics\": [800.0, 800.0, 639.5, 479.5]",
            "\"intrinsics\": [800.0, 800.0, 639.5, 479.5, 1.0]",
            "camera.intrinsics",
        ),
    ];
    for &(from, to, needle) in cases {
        assert!(good.contains(from), "{from}");
        let bad = good.replacen(from, to, 1);
        let e = parse_truth(&bad, Path::new("t.json")).expect_err(needle);
        let msg = e.to_string();
        assert!(
            msg.starts_with("t.json: ") && msg.contains(needle),
            "{msg:?} lacks {needle:?}"
        );
    }
    // A corner list of the wrong length.
    let mut t = parse_truth(&good, Path::new("t.json")).expect("good");
    t.views[3].corners.pop();
    let e = parse_truth(&to_json(&t), Path::new("t.json")).expect_err("short");
    assert!(
        e.to_string()
            .contains("views[3].corners: 53 corners, expected 54"),
        "{e}"
    );
    assert!(parse_truth("{", Path::new("t.json")).is_err());
    assert!(parse_truth(&format!("{good} x"), Path::new("t.json")).is_err());
}

#[test]
fn generated_views_cover_the_whole_image_corners_and_edges_included() {
    for name in ["default", "wide-fisheye", "telephoto"] {
        let scene = load_scene(&bundled(name)).expect("scene");
        let truth = truth_of(&scene);
        let (w, h) = (scene.camera.width as f64, scene.camera.height as f64);
        let corners: Vec<[f64; 2]> = truth
            .views
            .iter()
            .flat_map(|v| v.corners.iter().flatten().copied())
            .collect();
        // Reaches every border to within 8 % of the image size (the outer squares and the
        // edge margin lie beyond the outermost inner corners) ...
        let minx = corners.iter().map(|c| c[0]).fold(f64::INFINITY, f64::min);
        let maxx = corners
            .iter()
            .map(|c| c[0])
            .fold(f64::NEG_INFINITY, f64::max);
        let miny = corners.iter().map(|c| c[1]).fold(f64::INFINITY, f64::min);
        let maxy = corners
            .iter()
            .map(|c| c[1])
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            minx < 0.08 * w && maxx > 0.92 * w && miny < 0.08 * h && maxy > 0.92 * h,
            "{name}: [{minx}, {maxx}] x [{miny}, {maxy}]"
        );
        // ... into each of the four corners, and into each cell of a 4×4 grid.
        let diag = w.hypot(h);
        for (cx, cy) in [(0.0, 0.0), (w, 0.0), (0.0, h), (w, h)] {
            let d = corners
                .iter()
                .map(|c| (c[0] - cx).hypot(c[1] - cy))
                .fold(f64::INFINITY, f64::min);
            assert!(
                d < 0.12 * diag,
                "{name}: nearest corner {d} px from image corner ({cx}, {cy})"
            );
        }
        for gy in 0..4 {
            for gx in 0..4 {
                let inside = corners.iter().any(|c| {
                    (c[0] / w * 4.0).floor() as i32 == gx && (c[1] / h * 4.0).floor() as i32 == gy
                });
                assert!(inside, "{name}: no corner in grid cell ({gx}, {gy})");
            }
        }
    }
}

#[test]
fn generated_views_are_deterministic_and_seeded() {
    let text = std::fs::read_to_string(bundled("default")).expect("default");
    let a = obscura::scene::parse_scene(&text, Path::new("a.toml")).expect("a");
    let b = obscura::scene::parse_scene(&text, Path::new("a.toml")).expect("b");
    assert_eq!(a.views, b.views);
    let c = obscura::scene::parse_scene(&text.replace("seed = 1", "seed = 2"), Path::new("a.toml"))
        .expect("c");
    assert_ne!(a.views, c.views);
}

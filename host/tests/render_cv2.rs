//! Rendered corners agree with truth.json, checked by an independent detector: OpenCV's
//! `findChessboardCorners` + `cornerSubPix` through `/usr/bin/python3` and cv2
//! (`calib-data/render/cv2_check.py`). On the clean, sharp bundled scenes its corners must be
//! within 0.1 px RMS of the truth — which also pins the pixel-centre convention (a half-pixel
//! slip would be ≈ 0.7 px). The other bundled scenes are checked where cv2 is reliable (blur
//! and noise) and reported where it is not (saturated glare defeats its thresholding).
//!
//! Python and cv2 are required (the suite is built with the test gate `python-opencv`, see
//! host/Cargo.toml): the test fails, loudly, if they are missing.
//!
//! Every fourth view is rendered (the renderer is slow in unoptimised test builds); the whole
//! set is checked by `cargo run --release -p obscura -- render …` followed by the script.

mod render_support;

use std::path::Path;
use std::process::Command;

use obscura::cli::render::image_name;
use obscura::formats::truth_json::{build, to_json};
use obscura::render::Renderer;
use obscura::scene::load_scene;
use render_support::{bundled, workspace};

/// The interpreter with cv2 4.6 (Debian's python3-opencv).
const PYTHON: &str = "/usr/bin/python3";

/// RMS bound for the clean, sharp scenes (the requirement).
const CLEAN_RMS_PX: f64 = 0.1;

struct Cv2Result {
    found: usize,
    total: usize,
    rms: f64,
}

/// Renders every `step`-th view of a bundled scene into a temporary directory with its
/// truth.json and runs the cv2 check on it.
fn check(name: &str, step: usize) -> Cv2Result {
    let scene = load_scene(&bundled(name)).expect("bundled scene");
    let renderer = Renderer::new(&scene).expect("renderer");
    let dir = tempfile::tempdir().expect("temp dir");
    let names: Vec<String> = (0..scene.views.len()).map(image_name).collect();
    let mut truth = build(&scene, renderer.plan(), &names).expect("truth");
    let selected: Vec<usize> = (0..scene.views.len()).step_by(step).collect();
    for &k in &selected {
        let view = renderer.render_view(k, &|_| {}).expect("render");
        view.save_png(&dir.path().join(&names[k])).expect("png");
    }
    truth.views = selected.iter().map(|&k| truth.views[k].clone()).collect();
    let truth_path = dir.path().join("truth.json");
    std::fs::write(&truth_path, to_json(&truth)).expect("write truth");
    run_script(&truth_path)
}

fn run_script(truth: &Path) -> Cv2Result {
    let script = workspace().join("calib-data/render/cv2_check.py");
    let out = Command::new(PYTHON)
        .arg(&script)
        .arg(truth)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {PYTHON} (python3 with cv2 is required): {e}"));
    assert!(
        out.status.success(),
        "{} failed (is python3-opencv installed?):\n{}",
        script.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("script output is JSON");
    Cv2Result {
        found: v["found"].as_u64().expect("found") as usize,
        total: v["total"].as_u64().expect("total") as usize,
        rms: v["rms"].as_f64().unwrap_or(f64::INFINITY),
    }
}

fn report(name: &str, r: &Cv2Result) {
    eprintln!(
        "cv2 on {name}: found {}/{} boards, {:.4} px RMS vs truth.json",
        r.found, r.total, r.rms
    );
}

#[test]
fn default_scene_corners_match_cv2() {
    let r = check("default", 4);
    report("default", &r);
    assert_eq!(
        r.found, r.total,
        "cv2 finds every board of the clean default scene"
    );
    assert!(r.rms <= CLEAN_RMS_PX, "default: {} px RMS", r.rms);
}

#[test]
fn wide_fisheye_corners_match_cv2() {
    let r = check("wide-fisheye", 4);
    report("wide-fisheye", &r);
    assert!(
        r.found * 4 >= r.total * 3,
        "cv2 finds ≥ 3/4 of the fisheye boards"
    );
    assert!(r.rms <= CLEAN_RMS_PX, "wide-fisheye: {} px RMS", r.rms);
}

#[test]
fn telephoto_corners_match_cv2() {
    let r = check("telephoto", 4);
    report("telephoto", &r);
    assert_eq!(r.found, r.total);
    assert!(r.rms <= CLEAN_RMS_PX, "telephoto: {} px RMS", r.rms);
}

#[test]
fn degraded_scenes_against_cv2() {
    // Blur and noise: cv2 still finds the boards; its corners are within 0.1 px of the truth
    // on the blurred board too (a symmetric blur moves no corner) and within 0.15 px under
    // noise (cornerSubPix's own noise). Glare: saturated highlights defeat cv2's adaptive
    // threshold in most views; the result is only reported (the project's detector, which
    // does not threshold, is checked on it in render_detect.rs).
    let defocus = check("defocus", 4);
    report("defocus", &defocus);
    assert_eq!(defocus.found, defocus.total);
    assert!(
        defocus.rms <= CLEAN_RMS_PX,
        "defocus: {} px RMS",
        defocus.rms
    );
    let noisy = check("noisy-lowlight", 4);
    report("noisy-lowlight", &noisy);
    assert_eq!(noisy.found, noisy.total);
    assert!(noisy.rms <= 0.15, "noisy-lowlight: {} px RMS", noisy.rms);
    let glare = check("glare", 4);
    report("glare", &glare);
}

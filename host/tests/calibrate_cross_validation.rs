//! Cross-validation of `calibrate` (obscura::calibrate::cross_validation) on synthetic scenes
//! with known truth (obscura::calibrate::synthetic).
//!
//! Expectations checked:
//! * pure noise: the spread of the estimates across subsets is what σ predicts —
//!   spread / σ-spread within [0.5, 2] for fx, fy, cx, cy under leave-one-out and random
//!   halves; the held-out RMS is the noise's: √2·noise·√((2N − 6)/2N) for N corners per view
//!   (the pose absorbs 6 of the 2N coordinates), plus the intrinsics' error, within 10 %;
//! * model mismatch (opencv4 fitted to a kb4 fisheye): the spread exceeds σ (ratio > 2, the
//!   verdict says so) and the held-out RMS is several times the noise;
//! * a subset that cannot be fitted is counted with its reason, and the rest still run;
//! * the same seed gives the same report, another seed other halves.

use obscura::calibrate::cross_validation::{
    CrossValidation, CrossValidationOptions, EXCESS_MESSAGE, SchemeReport, cross_validate,
    random_halves,
};
use obscura::calibrate::held_out::held_out_view;
use obscura::calibrate::synthetic::{Scene, SceneOptions};
use obscura::calibrate::{CalibrationOptions, calibrate};
use obscura_core::camera::distortion::LensModel;

fn run(scene: &Scene, model: LensModel, halves: usize, seed: u64) -> CrossValidation {
    let options = CalibrationOptions {
        model,
        ..CalibrationOptions::default()
    };
    let full = calibrate(&scene.observations, &options).expect("full fit");
    let cv = CrossValidationOptions {
        halves,
        seed,
        ..CrossValidationOptions::default()
    };
    let report = cross_validate(&scene.observations, &options, &full, &cv, &|_| {});
    eprint!("{}", obscura::calibrate::cross_validation::to_text(&report));
    report
}

fn ratio(r: &SchemeReport, name: &str) -> f64 {
    r.parameters
        .iter()
        .find(|p| p.name == name)
        .map_or(f64::NAN, |p| p.ratio)
}

#[test]
fn pure_noise_spread_matches_sigma() {
    let noise = 0.3;
    let scene = Scene::generate(&SceneOptions {
        views: 24,
        noise_px: noise,
        seed: 5,
        ..SceneOptions::default()
    })
    .unwrap();
    let cv = run(&scene, LensModel::OpenCv5, 20, 1);
    let loo = cv
        .leave_one_out
        .as_ref()
        .expect("leave-one-out runs for 24 views");
    let halves = cv.random_halves.as_ref().expect("halves");
    // Every fit converges but for an occasional half that the closed-form start cannot
    // initialise (reported as a failure, not counted in the spread).
    assert_eq!(loo.succeeded, 24);
    assert!(halves.succeeded >= 18, "{}", halves.succeeded);
    assert_eq!(
        halves.succeeded + halves.failures.iter().map(|f| f.count).sum::<usize>(),
        20
    );
    for r in [loo, halves] {
        for name in ["fx", "fy", "cx", "cy"] {
            let q = ratio(r, name);
            assert!((0.5..=2.0).contains(&q), "{} {name}: ratio {q}", r.scheme);
        }
    }
    assert!(!cv.verdict.contains(EXCESS_MESSAGE), "{}", cv.verdict);
    // Held-out RMS against the noise level of the truth.
    let n: f64 = 54.0;
    let expected = noise * 2f64.sqrt() * ((2.0 * n - 6.0) / (2.0 * n)).sqrt();
    for r in [loo, halves] {
        let q = r.held_out_rms_px / expected;
        eprintln!("{}: held-out RMS / noise level = {q:.4}", r.scheme);
        assert!((0.95..1.10).contains(&q), "{}: {q}", r.scheme);
    }
}

#[test]
fn held_out_pose_fit_with_the_true_camera_gives_the_noise() {
    let noise = 0.25;
    let scene = Scene::generate(&SceneOptions {
        views: 12,
        noise_px: noise,
        seed: 9,
        ..SceneOptions::default()
    })
    .unwrap();
    let obs = &scene.observations;
    let (mut cost, mut corners) = (0.0, 0usize);
    for (k, v) in obs.views.iter().enumerate() {
        let h = held_out_view(LensModel::OpenCv5, &scene.intrinsics, obs, v).unwrap();
        // The pose is the truth's within the noise: 0.25 px at f = 800 is 3e-4 rad.
        assert!(h.pose.rotation.angle_to(&scene.poses[k].rotation) < 3e-3);
        cost += h.cost_px2;
        corners += h.n_corners;
    }
    let rms = (cost / corners as f64).sqrt();
    let expected = noise * 2f64.sqrt() * ((2.0 * 54.0 - 6.0_f64) / (2.0 * 54.0)).sqrt();
    eprintln!("held-out RMS {rms:.5} px, expected {expected:.5} px");
    assert!((rms / expected - 1.0).abs() < 0.06, "{rms} vs {expected}");
}

/// A fisheye (KB4, f = 380 px on 1280×960: ≈ 118° across the width) fitted with opencv4.
fn fisheye_scene(seed: u64, noise: f64) -> Scene {
    Scene::generate(&SceneOptions {
        model: LensModel::KannalaBrandt4,
        intrinsics: Some(vec![
            380.0, 381.0, 641.3, 478.6, 0.0, 0.02, -0.004, 0.001, -1e-4,
        ]),
        views: 24,
        noise_px: noise,
        seed,
        distance: [0.3, 0.6],
        ..SceneOptions::default()
    })
    .unwrap()
}

#[test]
fn held_out_pose_fit_starts_fisheye_views_far_off_axis() {
    // Boards near the edge of a 118° fisheye: a pinhole homography of their rays (normalised
    // by d_z) would be ill-conditioned; the virtual camera along the mean ray is not.
    let noise = 0.2;
    let scene = fisheye_scene(3, noise);
    let obs = &scene.observations;
    let mut worst_angle = 0.0_f64;
    let (mut cost, mut corners) = (0.0, 0usize);
    for (k, v) in obs.views.iter().enumerate() {
        let h = held_out_view(LensModel::KannalaBrandt4, &scene.intrinsics, obs, v)
            .unwrap_or_else(|e| panic!("view {k}: {e}"));
        worst_angle = worst_angle.max(h.pose.rotation.angle_to(&scene.poses[k].rotation));
        cost += h.cost_px2;
        corners += h.n_corners;
    }
    let rms = (cost / corners as f64).sqrt();
    let expected = noise * 2f64.sqrt() * ((2.0 * 54.0 - 6.0_f64) / (2.0 * 54.0)).sqrt();
    eprintln!(
        "fisheye held-out RMS {rms:.5} px (expected {expected:.5}), worst rotation error {worst_angle:.2e} rad"
    );
    assert!((rms / expected - 1.0).abs() < 0.06, "{rms} vs {expected}");
    assert!(worst_angle < 5e-3);
}

#[test]
fn model_mismatch_spread_exceeds_sigma() {
    let noise = 0.2;
    let scene = fisheye_scene(3, noise);
    let cv = run(&scene, LensModel::OpenCv4, 10, 1);
    let loo = cv.leave_one_out.as_ref().unwrap();
    let halves = cv.random_halves.as_ref().unwrap();
    let worst = |r: &SchemeReport| {
        ["fx", "fy", "cx", "cy", "k1", "k2"]
            .iter()
            .map(|n| ratio(r, n))
            .fold(0.0, f64::max)
    };
    eprintln!(
        "max ratio: loo {:.2}, halves {:.2}",
        worst(loo),
        worst(halves)
    );
    assert!(worst(loo) > 3.0 && worst(halves) > 3.0);
    assert!(cv.verdict.contains(EXCESS_MESSAGE), "{}", cv.verdict);
    assert!(loo.held_out_rms_px > 3.0 * noise, "{}", loo.held_out_rms_px);
    // The same data with the true model: no excess.
    let right = run(&scene, LensModel::KannalaBrandt4, 10, 1);
    let r = right.leave_one_out.as_ref().unwrap();
    assert!(worst(r) < 2.0, "{}", worst(r));
    assert!(r.held_out_rms_px < 0.5 * loo.held_out_rms_px);
}

#[test]
fn failed_subsets_are_counted_not_fatal() {
    // 5 views: a half has 2 views, fewer than a calibration needs (3); leave-one-out fits 4.
    let scene = Scene::generate(&SceneOptions {
        views: 5,
        seed: 3,
        ..SceneOptions::default()
    })
    .unwrap();
    let cv = run(&scene, LensModel::OpenCv5, 4, 1);
    let halves = cv.random_halves.as_ref().unwrap();
    assert_eq!((halves.fits, halves.succeeded), (4, 0));
    assert_eq!(halves.failures.len(), 1);
    assert_eq!(halves.failures[0].count, 4);
    assert!(
        halves.failures[0].reason.contains("views"),
        "{}",
        halves.failures[0].reason
    );
    assert!(halves.held_out_rms_px.is_nan() && halves.worst_view.is_none());
    // Leave-one-out fits 4 views each: each fit either converges or is counted as failed.
    let loo = cv.leave_one_out.as_ref().unwrap();
    let failed: usize = loo.failures.iter().map(|f| f.count).sum();
    assert_eq!((loo.fits, loo.succeeded + failed), (5, 5));
    assert!(loo.succeeded >= 3, "{}", loo.succeeded);
    let text = obscura::calibrate::cross_validation::to_text(&cv);
    assert!(text.contains("0 of 4 fits converged"), "{text}");
    assert!(
        text.contains("4 failed: e.g. too few usable views"),
        "{text}"
    );
}

#[test]
fn deterministic_for_a_seed() {
    let scene = Scene::generate(&SceneOptions {
        views: 10,
        seed: 4,
        ..SceneOptions::default()
    })
    .unwrap();
    let a = run(&scene, LensModel::OpenCv5, 4, 77);
    let b = run(&scene, LensModel::OpenCv5, 4, 77);
    let strip = |c: &CrossValidation| {
        let mut v = obscura::calibrate::cross_validation::to_json_value(c);
        // Timings differ between runs; everything else must not.
        for s in ["leave_one_out", "random_halves"] {
            v[s]["ms_per_fit"] = serde_json::Value::Null;
            v[s]["wall_ms"] = serde_json::Value::Null;
            for f in v[s]["fit_records"].as_array_mut().unwrap() {
                f["ms"] = serde_json::Value::Null;
            }
        }
        v
    };
    assert_eq!(strip(&a), strip(&b));
    assert_ne!(random_halves(10, 4, 77), random_halves(10, 4, 78));
    for s in random_halves(10, 4, 77) {
        let mut all: Vec<usize> = s.training.iter().chain(&s.held_out).copied().collect();
        all.sort_unstable();
        assert_eq!(all, (0..10).collect::<Vec<_>>());
    }
}

fn obscura() -> std::process::Command {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_obscura"));
    c.current_dir(std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(".."));
    c
}

const CORNERS: &str = "calib-data/calibrate/right_corners.json";

#[test]
fn cli_cross_validate_json_and_text() {
    let out = obscura()
        .args(["calibrate", "--corners", CORNERS, "--square", "25"])
        .args(["--cross-validate", "6", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // The calibration document is unchanged, the object follows it.
    assert_eq!(doc["format"], "obscura-calibration");
    assert!(doc.get("model_selection").is_none());
    let cv = &doc["cross_validation"];
    assert_eq!(cv["model"], "opencv5");
    assert_eq!(cv["views"], 13);
    let halves = &cv["random_halves"];
    assert_eq!(halves["fits"], 6);
    assert_eq!(halves["fit_records"].as_array().unwrap().len(), 6);
    assert_eq!(halves["training_views"], 6.0);
    let loo = &cv["leave_one_out"];
    assert_eq!(loo["fits"], 13);
    let names: Vec<&str> = loo["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"]
    );
    // The value column is the full fit's.
    assert_eq!(loo["parameters"][0]["value"], doc["fx"]);
    assert_eq!(loo["parameters"][0]["sigma"], doc["stddev"]["fx"]);
    let held = loo["held_out_rms_px"].as_f64().unwrap();
    let train = doc["rms_px"].as_f64().unwrap();
    // Held-out views are predicted a little worse than the fitted ones, never better by much.
    assert!(
        held > 0.9 * train && held < 2.0 * train,
        "{held} vs {train}"
    );
    assert!(loo["ms_per_fit"].as_f64().unwrap() > 0.0);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("random-halves: 6 fits"), "{stderr}");

    let text = obscura()
        .args(["calibrate", "--corners", CORNERS, "--square", "25"])
        .args(["--cross-validate", "3", "--quiet"])
        .output()
        .unwrap();
    assert!(text.status.success());
    let t = String::from_utf8_lossy(&text.stdout);
    for needle in [
        "cross-validation (opencv5, 13 views",
        "leave-one-out: 13 of 13 fits converged",
        "random-halves: ",
        "ms per fit",
        "ratio",
        "held-out RMS",
        "verdict: ",
    ] {
        assert!(t.contains(needle), "missing {needle:?} in\n{t}");
    }
}

#[test]
fn cli_model_auto_json() {
    let out = obscura()
        .args(["calibrate", "--corners", CORNERS, "--square", "25"])
        .args([
            "--model",
            "auto",
            "--cross-validate",
            "2",
            "--json",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let sel = &doc["model_selection"];
    let candidates = sel["candidates"].as_array().unwrap();
    let models: Vec<&str> = candidates
        .iter()
        .map(|c| c["model"].as_str().unwrap())
        .collect();
    assert_eq!(
        models,
        [
            "opencv4",
            "kannala_brandt4",
            "opencv5",
            "opencv8",
            "opencv12"
        ]
    );
    let chosen: Vec<&serde_json::Value> =
        candidates.iter().filter(|c| c["chosen"] == true).collect();
    assert_eq!(chosen.len(), 1);
    assert_eq!(chosen[0]["model"], sel["chosen"]);
    assert_eq!(sel["fold_rule"], "leave-one-out");
    // The calibration output is the chosen model's fit on all views.
    let model = obscura::calibrate::lens::parse_model(sel["chosen"].as_str().unwrap()).unwrap();
    assert_eq!(doc["model"], model.name());
    assert_eq!(doc["rms_px"], chosen[0]["training_rms_px"]);
    assert_eq!(doc["cross_validation"]["model"], sel["chosen"]);
}

#[test]
fn cli_random_subsets_of_m_views() {
    let out = obscura()
        .args(["calibrate", "--corners", CORNERS, "--square", "25"])
        .args([
            "--cross-validate",
            "5",
            "--cv-views",
            "8",
            "--json",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = &doc["cross_validation"]["random_halves"];
    assert_eq!(r["scheme"], "random-subsets");
    for f in r["fit_records"].as_array().unwrap() {
        assert_eq!(f["training_views"], 8);
        assert_eq!(f["held_out_views"].as_array().unwrap().len(), 5);
    }
    // Fewer views than a calibration needs is a usage error.
    let bad = obscura()
        .args(["calibrate", "--corners", CORNERS, "--square", "25"])
        .args(["--cross-validate", "5", "--cv-views", "2"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn cli_rejects_fewer_than_two_halves() {
    let out = obscura()
        .args(["calibrate", "--corners", CORNERS, "--square", "25"])
        .args(["--cross-validate", "1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("at least 2 halves"), "{e}");
}

//! `calibrate --model auto --cross-validate` on real photos, through the binary: the fisheye
//! set `../shared/datasets/ros-fisheye-800` (24 photos of an 8×6 board; with the feature
//! `real-photos`, the test fails with one line when the folder is absent; without it, the test
//! is listed as ignored) and the bundled OpenCV photos
//! (calib-data/photos/opencv-right, 9×6, a pinhole-like lens).
//!
//! Expectations checked (no ground truth exists for photos; what is measured is which model
//! predicts held-out views best):
//! * fisheye-800 → kb4, with a held-out RMS several times lower than opencv4's and no
//!   leave-one-out fit of kb4 failing; the cross-validation reports every fit (converged or
//!   failed with a reason) and its spread against σ;
//! * opencv-right → an OpenCV model.

mod support;

use std::process::Command;

use serde_json::Value;

fn calibrate_auto(images: &[std::path::PathBuf], board: &str) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_obscura"))
        .current_dir(support::workspace())
        .arg("calibrate")
        .args(images)
        .args(["--board", board, "--square", "1", "--model", "auto"])
        .args(["--cross-validate", "10", "--json", "--quiet"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn held_out(doc: &Value, model: &str) -> Option<f64> {
    doc["model_selection"]["candidates"]
        .as_array()?
        .iter()
        .find(|c| c["model"] == model)?["held_out_rms_px"]
        .as_f64()
}

fn print_tables(name: &str, doc: &Value) {
    for c in doc["model_selection"]["candidates"].as_array().unwrap() {
        eprintln!(
            "{name}: {:<9} training {} held-out {} params {} failed folds {} chosen {}",
            c["model"].as_str().unwrap(),
            c["training_rms_px"],
            c["held_out_rms_px"],
            c["n_params"],
            c["failed_folds"],
            c["chosen"]
        );
    }
    let cv = &doc["cross_validation"];
    for scheme in ["leave_one_out", "random_halves"] {
        let r = &cv[scheme];
        for p in r["parameters"].as_array().unwrap() {
            eprintln!(
                "{name} {scheme}: {} value {} σ {} spread {} ratio {}",
                p["name"], p["value"], p["sigma"], p["spread"], p["ratio"]
            );
        }
        eprintln!(
            "{name} {scheme}: {} of {} converged, held-out RMS {}, {} ms per fit",
            r["succeeded"], r["fits"], r["held_out_rms_px"], r["ms_per_fit"]
        );
    }
    eprintln!("{name}: {}", cv["verdict"]);
}

#[test]
#[cfg_attr(
    not(feature = "real-photos"),
    ignore = "needs ../shared/datasets/ros-fisheye-800 (or OBSCURA_DATASETS): tests/run-all.sh runs this test (feature real-photos)"
)]
fn fisheye_800_picks_kb4() {
    let dir = support::datasets::require(support::datasets::ROS_FISHEYE_800);
    let doc = calibrate_auto(&support::datasets::images(&dir), "8x6");
    print_tables("fisheye-800", &doc);
    assert_eq!(doc["model_selection"]["chosen"], "kannala_brandt4");
    assert_eq!(doc["model"], "kannala_brandt4");
    let (kb, cv4) = (
        held_out(&doc, "kannala_brandt4").unwrap(),
        held_out(&doc, "opencv4").unwrap(),
    );
    assert!(kb < 0.5 * cv4, "kb4 {kb} px, opencv4 {cv4} px");
    let kb_row = doc["model_selection"]["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["model"] == "kannala_brandt4")
        .unwrap();
    assert_eq!(kb_row["failed_folds"], 0);
    let cv = &doc["cross_validation"];
    for scheme in ["leave_one_out", "random_halves"] {
        let r = &cv[scheme];
        let failed: u64 = r["failures"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["count"].as_u64().unwrap())
            .sum();
        assert_eq!(
            r["succeeded"].as_u64().unwrap() + failed,
            r["fits"].as_u64().unwrap()
        );
        assert_eq!(
            r["fit_records"].as_array().unwrap().len() as u64,
            r["fits"].as_u64().unwrap()
        );
    }
}

#[test]
fn opencv_photos_pick_an_opencv_model() {
    let doc = calibrate_auto(&support::photos(), "9x6");
    print_tables("opencv-right", &doc);
    let chosen = doc["model_selection"]["chosen"].as_str().unwrap();
    assert!(
        ["opencv4", "opencv5", "opencv8", "opencv12"].contains(&chosen),
        "{chosen}"
    );
}

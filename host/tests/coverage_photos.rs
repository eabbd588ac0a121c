//! The coverage warning on the bundled photos (calib-data/photos/opencv-right, 13 views of a
//! 9×6 board, 640×480): their corners reach x ≈ 460 px, so the right ≈ 28 % of the image has no
//! corner although each 3×3 zone holds one. `calibrate --json` must say so in `warnings` and
//! list the band in `coverage.empty_zones`; the band's start is checked against the corners
//! `detect` writes (an independent read of the same photos).

mod support;

use std::process::Command;

use serde_json::Value;

fn run(args: &[&str], images: &[std::path::PathBuf]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_obscura"))
        .current_dir(support::workspace())
        .args(args)
        .args(images)
        .output()
        .expect("obscura runs")
}

#[test]
fn the_empty_right_band_of_the_bundled_photos_is_warned_about() {
    let photos = support::photos();
    assert_eq!(photos.len(), 13);
    let dir = tempfile::tempdir().expect("tempdir");
    let corners = dir.path().join("corners.json");
    let out = run(
        &[
            "detect",
            "--board",
            "9x6",
            "--out",
            corners.to_str().expect("utf-8"),
        ],
        &photos,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let detected: Value =
        serde_json::from_str(&std::fs::read_to_string(&corners).expect("corners.json"))
            .expect("json");
    let max_x = detected["images"]
        .as_array()
        .expect("images")
        .iter()
        .flat_map(|i| i["corners"].as_array().cloned().unwrap_or_default())
        .filter_map(|c| c[0].as_f64())
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        (400.0..500.0).contains(&max_x),
        "rightmost corner at x = {max_x}"
    );

    let out = run(
        &[
            "calibrate",
            "--board",
            "9x6",
            "--square",
            "1",
            "--json",
            "--quiet",
        ],
        &photos,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).expect("json");
    let zones: Vec<&str> = doc["coverage"]["empty_zones"]
        .as_array()
        .expect("empty_zones")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert!(zones.contains(&"right edge"), "empty_zones {zones:?}");
    let percent = 100.0 * (639.5 - max_x) / 640.0;
    let expected = format!("right {percent:.0} % of the image (x > {max_x:.0} px)");
    let warnings: Vec<&str> = doc["warnings"]
        .as_array()
        .expect("warnings")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert!(
        warnings.iter().any(|w| w.contains(&expected)),
        "no warning with {expected:?}: {warnings:?}"
    );
}

//! Shared helpers of the calibrate tests.
#![allow(dead_code, unreachable_pub)]

use std::path::PathBuf;

use obscura::calibrate::Observations;
use obscura::formats::corners_json::read_corners;
use serde_json::Value;

/// The workspace root (host/..).
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A file under calib-data/calibrate/.
pub fn fixture(name: &str) -> PathBuf {
    workspace().join("calib-data/calibrate").join(name)
}

/// A JSON fixture.
pub fn json(name: &str) -> Value {
    let text = std::fs::read_to_string(fixture(name)).expect("fixture");
    serde_json::from_str(&text).expect("fixture JSON")
}

/// The observations of a corners.json (relative to the workspace), every corner rounded to
/// f32 as OpenCV's calibrateCamera stores them, square 1.
///
/// Reads corners.json, or the JSON of calib-data/detect/opencv_detect.py (OpenCV's corners,
/// in the same order on these photos).
pub fn observations_f32(path: &str) -> Observations {
    let full = workspace().join(path);
    let root: Value =
        serde_json::from_str(&std::fs::read_to_string(&full).expect("corners")).expect("JSON");
    let mut obs = if root["format"] == "obscura-corners" {
        let file = read_corners(&full).expect("corners");
        let (obs, skipped) = Observations::from_corners_file(&file, 1.0).expect("observations");
        assert!(skipped.is_empty());
        obs
    } else {
        let b = floats(&root["board"]);
        let board = obscura::detect::BoardSize::new(b[0] as usize, b[1] as usize).unwrap();
        let images = root["images"].as_array().expect("images");
        let size = floats(&images[0]["image_size"]);
        let mut obs = Observations::new(board, 1.0, [size[0] as usize, size[1] as usize]).unwrap();
        for e in images.iter().filter(|e| e["found"] == true) {
            let px: Vec<[f64; 2]> = e["corners"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| {
                    let q = floats(p);
                    [q[0], q[1]]
                })
                .collect();
            obs.push_full_view(e["image"].as_str().unwrap(), &px)
                .unwrap();
        }
        obs
    };
    for v in &mut obs.views {
        for c in &mut v.corners {
            c.pixel = c.pixel.map(|x| f64::from(x as f32));
        }
    }
    obs
}

/// f64 array of a JSON array.
pub fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// |a − b| / |b| (absolute when b = 0).
pub fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        a.abs()
    } else {
        ((a - b) / b).abs()
    }
}

/// Whether /usr/bin/python3 has a module.
pub fn python_has(module: &str) -> bool {
    std::process::Command::new("/usr/bin/python3")
        .args(["-c", &format!("import {module}")])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

//! Shared helpers of the detector tests.
#![allow(dead_code, unreachable_pub)]

pub mod datasets;
pub mod opencv;
pub mod synth;

use std::path::PathBuf;

/// The workspace root (host/..).
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The 13 OpenCV photos, sorted.
pub fn photos() -> Vec<PathBuf> {
    let dir = workspace().join("calib-data/photos/opencv-right");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("photo directory")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "jpg"))
        .collect();
    v.sort();
    v
}

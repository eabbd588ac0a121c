//! The real photo sets of `../shared/datasets/` (relative to the workspace root), read in
//! place and never copied into the repository.
//!
//! `OBSCURA_DATASETS` overrides the folder. When it is absent, [`require`] fails the calling
//! test with one line that names the folder: a real-photo suite never passes silently.
#![allow(dead_code, unreachable_pub)]

use std::path::{Path, PathBuf};

/// The fisheye set: 24 grey 800×503 PNGs of an 8×6 board.
pub const ROS_FISHEYE_800: &str = "ros-fisheye-800";
/// The car-camera set: 20 colour JPEGs (1280×720, two 1281×721) of a 9×6 board.
pub const UDACITY_CARND_1280: &str = "udacity-carnd-1280";

/// The datasets folder: `$OBSCURA_DATASETS`, or `../shared/datasets` beside the workspace.
#[must_use]
pub fn root() -> PathBuf {
    std::env::var_os("OBSCURA_DATASETS").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/datasets"),
        PathBuf::from,
    )
}

/// The folder of `set`, or a panic with one clear line when it is absent.
///
/// # Panics
/// When the folder does not exist (a clone without `../shared/datasets`).
#[must_use]
pub fn require(set: &str) -> PathBuf {
    let dir = root().join(set);
    assert!(
        dir.is_dir(),
        "real-photo suite: {} is absent (set OBSCURA_DATASETS or place the shared datasets beside \
         the workspace); this suite cannot run without it",
        dir.display()
    );
    dir
}

/// The images of a set (by extension), sorted by name.
#[must_use]
pub fn images(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    v.retain(|p| {
        p.extension()
            .and_then(|x| x.to_str())
            .is_some_and(|x| matches!(x.to_ascii_lowercase().as_str(), "png" | "jpg" | "jpeg"))
    });
    v.sort();
    v
}

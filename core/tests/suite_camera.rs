//! Integration suites of `obscura-core`: projection, lens distortion and undistortion, pinhole and thin-lens optics, field of view, the batch kernels and remap tables.
//!
//! Each `core/tests/NAME.rs` listed here is a module of this binary
//! (`cargo test -p obscura-core --test suite_camera NAME::` runs one). The 43 suites are three
//! binaries, not 43 (`autotests = false` in core/Cargo.toml): the core's generic code and
//! proptest's strategies are instantiated, optimised and linked once per group instead of once
//! per file, and three groups of similar size still compile side by side on two cores (one
//! binary for all 43 compiled last, mostly on one core). The files keep their paths (docs and
//! proptest's `*.proptest-regressions` name them); `every_suite_file_is_compiled` in
//! suite_numerics.rs fails on a file of core/tests that no group declares.

// The shared helpers, one copy each (the suites `use crate::support_*`).
mod support_dist;
mod support_optics;
mod support_total;

#[path = "batch_atan.rs"]
mod batch_atan;
#[path = "batch_projection.rs"]
mod batch_projection;
#[path = "batch_widths.rs"]
mod batch_widths;
#[path = "camera_model.rs"]
mod camera_model;
#[path = "camera_world_projection.rs"]
mod camera_world_projection;
#[path = "distortion_f32_budget.rs"]
mod distortion_f32_budget;
#[path = "distortion_opencv_golden.rs"]
mod distortion_opencv_golden;
#[path = "distortion_suite.rs"]
mod distortion_suite;
#[path = "fov_props.rs"]
mod fov_props;
#[path = "pinhole_props.rs"]
mod pinhole_props;
#[path = "remap.rs"]
mod remap;
#[path = "thin_lens_props.rs"]
mod thin_lens_props;
#[path = "total_batch.rs"]
mod total_batch;
#[path = "total_camera.rs"]
mod total_camera;
#[path = "total_lens_models.rs"]
mod total_lens_models;
#[path = "total_remap.rs"]
mod total_remap;

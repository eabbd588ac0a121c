//! Every integration suite of `obscura-core`, compiled as ONE test binary.
//!
//! Each `core/tests/NAME.rs` is a module here (`cargo test -p obscura-core --test suite NAME::`
//! runs one suite). One binary instead of one per file: the core's generic code and proptest's
//! strategies are instantiated, optimised and linked once rather than 43 times, which cut the
//! compile of the core's tests from 526 to 378 CPU-seconds (dev profile, measured). The files
//! keep their paths (docs and proptest's `*.proptest-regressions` files name them), and
//! `every_suite_file_is_compiled` fails if a file in `core/tests/` is missing from the list
//! below, so a new suite cannot be left out silently (`autotests = false` in core/Cargo.toml
//! turns off cargo's one-binary-per-file discovery).

// The shared helpers, one copy each (the suites `use crate::support_*`).
mod support_dist;
mod support_homog;
mod support_optics;
mod support_rot3;
mod support_total;
mod support_xform2;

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
#[path = "fit_estimators.rs"]
mod fit_estimators;
#[path = "fov_props.rs"]
mod fov_props;
#[path = "fpu_backend.rs"]
mod fpu_backend;
#[path = "fpu_sqrt.rs"]
mod fpu_sqrt;
#[path = "homog_errors.rs"]
mod homog_errors;
#[path = "homog_props_2d.rs"]
mod homog_props_2d;
#[path = "homog_props_3d.rs"]
mod homog_props_3d;
#[path = "homography_at_infinity.rs"]
mod homography_at_infinity;
#[path = "linalg_svd.rs"]
mod linalg_svd;
#[path = "phong_props.rs"]
mod phong_props;
#[path = "pinhole_props.rs"]
mod pinhole_props;
#[path = "remap.rs"]
mod remap;
#[path = "rotation2_props.rs"]
mod rotation2_props;
#[path = "rotation3_opencv.rs"]
mod rotation3_opencv;
#[path = "rotation3_props.rs"]
mod rotation3_props;
#[path = "rotation3_sweeps.rs"]
mod rotation3_sweeps;
#[path = "thin_lens_props.rs"]
mod thin_lens_props;
#[path = "total_batch.rs"]
mod total_batch;
#[path = "total_camera.rs"]
mod total_camera;
#[path = "total_classes.rs"]
mod total_classes;
#[path = "total_fit.rs"]
mod total_fit;
#[path = "total_homog.rs"]
mod total_homog;
#[path = "total_inventory.rs"]
mod total_inventory;
#[path = "total_lens_models.rs"]
mod total_lens_models;
#[path = "total_math.rs"]
mod total_math;
#[path = "total_random.rs"]
mod total_random;
#[path = "total_regressions.rs"]
mod total_regressions;
#[path = "total_remap.rs"]
mod total_remap;
#[path = "total_rotation.rs"]
mod total_rotation;
#[path = "total_shading.rs"]
mod total_shading;
#[path = "total_transform.rs"]
mod total_transform;
#[path = "transform2_contract.rs"]
mod transform2_contract;
#[path = "transform2_conversions.rs"]
mod transform2_conversions;
#[path = "transform2_validity.rs"]
mod transform2_validity;
#[path = "transform3_props.rs"]
mod transform3_props;

/// Every `core/tests/*.rs` file except this one is a module of this binary.
#[test]
fn every_suite_file_is_compiled() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let this = include_str!("suite.rs");
    let mut missing = Vec::new();
    for entry in std::fs::read_dir(&dir)
        .expect("core/tests is readable")
        .flatten()
    {
        let path = entry.path();
        let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        let declared = this.contains(&format!("#[path = \"{stem}.rs\"]\nmod {stem};"));
        if path.extension().is_some_and(|e| e == "rs") && stem != "suite" && !declared {
            missing.push(stem.to_string());
        }
    }
    missing.sort();
    assert!(
        missing.is_empty(),
        "core/tests files not declared in suite.rs: {missing:?}"
    );
}

//! Integration suites of `obscura-core`: rotations, the estimators, the scalar math and its FPU backend, shading, and the totality inventory and regressions.
//!
//! Each `core/tests/NAME.rs` listed here is a module of this binary
//! (`cargo test -p obscura-core --test suite_numerics NAME::` runs one). The 43 suites are three
//! binaries, not 43 (`autotests = false` in core/Cargo.toml): the core's generic code and
//! proptest's strategies are instantiated, optimised and linked once per group instead of once
//! per file, and three groups of similar size still compile side by side on two cores (one
//! binary for all 43 compiled last, mostly on one core). The files keep their paths (docs and
//! proptest's `*.proptest-regressions` name them); `every_suite_file_is_compiled` in
//! suite_numerics.rs fails on a file of core/tests that no group declares.

// The shared helpers, one copy each (the suites `use crate::support_*`).
mod support_optics;
mod support_rot3;
mod support_total;
mod support_xform2;

#[path = "fit_estimators.rs"]
mod fit_estimators;
#[path = "fpu_backend.rs"]
mod fpu_backend;
#[path = "fpu_sqrt.rs"]
mod fpu_sqrt;
#[path = "phong_props.rs"]
mod phong_props;
#[path = "rotation2_props.rs"]
mod rotation2_props;
#[path = "rotation3_opencv.rs"]
mod rotation3_opencv;
#[path = "rotation3_props.rs"]
mod rotation3_props;
#[path = "rotation3_sweeps.rs"]
mod rotation3_sweeps;
#[path = "total_fit.rs"]
mod total_fit;
#[path = "total_inventory.rs"]
mod total_inventory;
#[path = "total_math.rs"]
mod total_math;
#[path = "total_random.rs"]
mod total_random;
#[path = "total_regressions.rs"]
mod total_regressions;
#[path = "total_rotation.rs"]
mod total_rotation;
#[path = "total_shading.rs"]
mod total_shading;

/// Every `core/tests/*.rs` file except the three group files is a module of one of them.
#[test]
fn every_suite_file_is_compiled() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let groups = [
        include_str!("suite_geometry.rs"),
        include_str!("suite_camera.rs"),
        include_str!("suite_numerics.rs"),
    ];
    let mut missing = Vec::new();
    for entry in std::fs::read_dir(&dir)
        .expect("core/tests is readable")
        .flatten()
    {
        let path = entry.path();
        let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        let decl = format!("#[path = \"{stem}.rs\"]\nmod {stem};");
        let declared = groups.iter().filter(|g| g.contains(&decl)).count();
        if path.extension().is_some_and(|e| e == "rs")
            && !stem.starts_with("suite_")
            && declared != 1
        {
            missing.push(format!("{stem} (declared {declared} times)"));
        }
    }
    missing.sort();
    assert!(
        missing.is_empty(),
        "core/tests files not in exactly one group: {missing:?}"
    );
}

//! Integration suites of `obscura-core`: homogeneous points, lines and planes, the 2D and 3D transform hierarchies, their checked constructors and totality, and the small linear algebra under them.
//!
//! Each `core/tests/NAME.rs` listed here is a module of this binary
//! (`cargo test -p obscura-core --test suite_geometry NAME::` runs one). The 43 suites are three
//! binaries, not 43 (`autotests = false` in core/Cargo.toml): the core's generic code and
//! proptest's strategies are instantiated, optimised and linked once per group instead of once
//! per file, and three groups of similar size still compile side by side on two cores (one
//! binary for all 43 compiled last, mostly on one core). The files keep their paths (docs and
//! proptest's `*.proptest-regressions` name them); `every_suite_file_is_compiled` in
//! suite_numerics.rs fails on a file of core/tests that no group declares.

// The shared helpers, one copy each (the suites `use crate::support_*`).
mod support_homog;
mod support_rot3;
mod support_total;
mod support_xform2;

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
#[path = "total_classes.rs"]
mod total_classes;
#[path = "total_homog.rs"]
mod total_homog;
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

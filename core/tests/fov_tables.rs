//! The generated Rust tables of the field-of-view and small-angle checks equal the reference
//! JSON bit for bit.

mod support_optics;

use obscura_core::checks::{f32_cases, proj};

#[test]
fn focal_from_fov_tables_match_json() {
    check_table!(
        "proj",
        "FOCAL_FROM_FOV",
        proj::data::FOCAL_FROM_FOV,
        [fov, extent, focal]
    );
    check_table!(
        "proj",
        "FOCAL_FROM_FOV_F64",
        proj::data::FOCAL_FROM_FOV_F64,
        [fov, extent, focal]
    );
}

#[test]
fn fov_from_focal_table_matches_json() {
    check_table!(
        "proj",
        "FOV_FROM_FOCAL",
        proj::data::FOV_FROM_FOCAL,
        [focal, extent, fov]
    );
}

#[test]
fn angle_tables_match_json() {
    check_table!(
        "f32_cases",
        "ANGLE_PAIRS",
        f32_cases::data::ANGLE_PAIRS,
        [a, b, angle]
    );
    check_table!(
        "f32_cases",
        "SMALL_ANGLES",
        f32_cases::data::SMALL_ANGLES,
        [theta, one_minus_cos, one_minus_cos_over_sq]
    );
    check_table!(
        "f32_cases",
        "SMALL_ANGLES_F64",
        f32_cases::data::SMALL_ANGLES_F64,
        [theta, one_minus_cos, one_minus_cos_over_sq]
    );
}

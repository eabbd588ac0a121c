//! The generated Rust tables of the thin-lens checks equal the reference JSON bit for bit.

mod support_optics;

use obscura_core::checks::{f32_cases, proj};

#[test]
fn thin_lens_table_matches_json() {
    check_table!(
        "proj",
        "THIN_LENS",
        proj::data::THIN_LENS,
        [
            f,
            n,
            o,
            z,
            coc,
            image,
            magnification,
            blur,
            hyperfocal,
            near,
            far
        ]
    );
}

#[test]
fn image_distance_tables_match_json() {
    check_table!(
        "f32_cases",
        "IMAGE_DISTANCE_NEAR_F",
        f32_cases::data::IMAGE_DISTANCE_NEAR_F,
        [f, o, image]
    );
    check_table!(
        "f32_cases",
        "IMAGE_DISTANCE_NEAR_F_F64",
        f32_cases::data::IMAGE_DISTANCE_NEAR_F_F64,
        [f, o, image]
    );
}

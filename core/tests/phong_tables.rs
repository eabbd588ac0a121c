//! The generated Rust tables of the PHONG checks equal the reference JSON bit for bit.

mod support_optics;

use obscura_core::checks::phong::data;

#[test]
fn lobe_tables_match_json() {
    check_table!(
        "phong",
        "LOBE_ANGLE",
        data::LOBE_ANGLE,
        [angle, exponent, lobe]
    );
    check_table!("phong", "LOBE_COS", data::LOBE_COS, [cos, exponent, lobe]);
}

#[test]
fn reflect_table_matches_json() {
    check_table!("phong", "REFLECT", data::REFLECT, [v, n, s]);
}

#[test]
fn shade_table_matches_json() {
    check_table!(
        "phong",
        "SHADE",
        data::SHADE,
        [n, l, v, exponent, diffuse, lobe]
    );
}

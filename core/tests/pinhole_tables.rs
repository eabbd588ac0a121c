//! The generated Rust tables of the PROJ checks (pinhole part) equal the reference JSON bit
//! for bit, and every table of the JSON is covered by one of the `*_tables` tests.

mod support_optics;

use obscura_core::checks::proj::data;

#[test]
fn pinhole_project_table_matches_json() {
    check_table!(
        "proj",
        "PINHOLE_PROJECT",
        data::PINHOLE_PROJECT,
        [k, p, pixel, jac]
    );
}

#[test]
fn pinhole_rays_table_matches_json() {
    check_table!("proj", "PINHOLE_RAYS", data::PINHOLE_RAYS, [k, pixel, ray]);
}

/// The tables compared by `pinhole_tables`, `fov_tables`, `thin_lens_tables` and
/// `phong_tables`, and the JSON-only sweeps read by the property tests.
const KNOWN: [(&str, &[&str]); 4] = [
    (
        "proj",
        &[
            "PINHOLE_PROJECT",
            "PINHOLE_RAYS",
            "FOCAL_FROM_FOV",
            "FOCAL_FROM_FOV_F64",
            "FOV_FROM_FOCAL",
            "THIN_LENS",
        ],
    ),
    (
        "f32_cases",
        &[
            "IMAGE_DISTANCE_NEAR_F",
            "IMAGE_DISTANCE_NEAR_F_F64",
            "ANGLE_PAIRS",
            "SMALL_ANGLES",
            "SMALL_ANGLES_F64",
        ],
    ),
    ("phong", &["LOBE_ANGLE", "LOBE_COS", "REFLECT", "SHADE"]),
    (
        "sweeps",
        &[
            "SMALL_ANGLES_SWEEP",
            "ANGLE_SWEEP",
            "ANGLE_SWEEP_F64",
            "LOBE_SWEEP",
        ],
    ),
];

#[test]
fn every_json_table_is_known() {
    let groups = support_optics::refs()["groups"]
        .as_object()
        .expect("groups");
    let mut found: Vec<(String, String)> = groups
        .iter()
        .flat_map(|(g, v)| {
            v["tables"]
                .as_object()
                .expect("tables")
                .keys()
                .map(move |t| (g.clone(), t.clone()))
        })
        .collect();
    let mut known: Vec<(String, String)> = KNOWN
        .iter()
        .flat_map(|(g, ts)| ts.iter().map(move |t| (g.to_string(), t.to_string())))
        .collect();
    found.sort();
    known.sort();
    assert_eq!(found, known);
    // Shared tables hold float32 inputs only, so f32 and f64 see the same binary inputs.
    for (g, t) in &found {
        let table = support_optics::table(g, t);
        let shared = table["inputs_are_f32"].as_bool().expect("flag");
        assert_eq!(shared, !t.ends_with("_F64"), "{g}/{t}");
    }
}

//! The golden vectors embedded in the firmware (`obscura_checks::golden::data`, generated
//! by `calib-data/firmware/make_golden_table.py`) are exactly OpenCV's numbers in
//! `calib-data/opencv/distortion_golden.json`: every entry, bit for bit, at its source index,
//! and every undistortion taken from a pixel where OpenCV converged.

use obscura_checks::golden::{GoldenCase, Model, data};
use obscura_tests::firmware::workspace_root;
use obscura_tests::json::Json;

fn fixture() -> Json {
    let path = workspace_root().join("calib-data/opencv/distortion_golden.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Json::parse(&text).expect("the fixture is JSON")
}

/// The numbers of a JSON array, parsed from their text.
fn numbers(v: &Json) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn bits(xs: &[f64]) -> Vec<u64> {
    xs.iter().map(|x| x.to_bits()).collect()
}

fn same(what: &str, table: &[f64], json: &Json) {
    assert_eq!(bits(table), bits(&numbers(json)), "{what}: {table:?}");
}

fn model_name(m: Model) -> &'static str {
    match m {
        Model::OpenCv4 => "opencv4",
        Model::OpenCv5 => "opencv5",
        Model::OpenCv8 => "opencv8",
        Model::OpenCv12 => "opencv12",
        Model::KannalaBrandt4 => "kannala_brandt4",
    }
}

fn element<'a>(v: &'a Json, key: &str, index: u16) -> &'a Json {
    let arr = v.get(key).and_then(Json::as_array).expect(key);
    &arr[usize::from(index)]
}

fn check_case(case: &GoldenCase, src: &Json) {
    let name = case.name;
    assert_eq!(src.get("name").and_then(Json::as_str), Some(name));
    assert_eq!(
        src.get("model").and_then(Json::as_str),
        Some(model_name(case.model)),
        "{name}"
    );
    same(&format!("{name} K"), &case.k, src.get("K").expect("K"));
    same(
        &format!("{name} dist"),
        case.dist,
        src.get("dist").expect("dist"),
    );
    let pure = src.get("pure").expect("pure");
    let general = src.get("general").expect("general");
    let und = src.get("undistort").expect("undistort");
    same(
        &format!("{name} rvec"),
        &case.rvec,
        general.get("rvec").expect("rvec"),
    );
    same(
        &format!("{name} tvec"),
        &case.tvec,
        general.get("tvec").expect("tvec"),
    );
    assert!(!case.pure.is_empty() && !case.general.is_empty() && !case.undistort.is_empty());
    for (what, table, json) in [
        ("pure", case.pure, pure),
        ("general", case.general, general),
    ] {
        for p in table {
            let at = format!("{name} {what}[{}]", p.index);
            same(&at, &p.object, element(json, "object_points", p.index));
            same(&at, &p.pixel, element(json, "image_points", p.index));
        }
    }
    for u in case.undistort {
        let at = format!("{name} undistort[{}]", u.index);
        same(&at, &u.pixel, element(und, "pixels", u.index));
        same(&at, &u.normalized, element(und, "normalized", u.index));
        let residual = element(und, "opencv_residual_px", u.index)
            .as_f64()
            .expect("residual");
        assert!(
            residual < data::CONVERGED_PX,
            "{at}: OpenCV did not converge there ({residual:e} px)"
        );
    }
}

#[test]
fn embedded_golden_vectors_are_opencvs_numbers_bit_for_bit() {
    let doc = fixture();
    let mut seen = Vec::new();
    for case in &data::CASES {
        let (group, index) = case.source;
        let src = &doc.get(group).and_then(Json::as_array).expect(group)[usize::from(index)];
        check_case(case, src);
        seen.push((group, index));
    }
    let all = doc
        .get("opencv")
        .and_then(Json::as_array)
        .map_or(0, <[Json]>::len)
        + doc
            .get("fisheye")
            .and_then(Json::as_array)
            .map_or(0, <[Json]>::len);
    seen.sort_unstable();
    seen.dedup();
    assert_eq!(
        seen.len(),
        all,
        "every lens of the fixture is embedded once"
    );
}

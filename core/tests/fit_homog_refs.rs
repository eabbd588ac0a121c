//! The generated Rust tables (`checks::homog_fit::data`, `checks::xform2::data`) match the JSON
//! written by `calib-data/references/homog/homog_refs.py` exactly (bit for bit), so the checks
//! cannot drift from their references. Also re-derives two facts of the references by
//! independent arithmetic: the board images satisfy the true homography, and the HOMOG-3
//! homography has h₂₂ = 0.

use obscura_core::checks::homog_fit::data as h;
use obscura_core::checks::xform2::data as x;
use serde_json::Value;

fn json() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../calib-data/references/homog/homog_refs.json"
    );
    let text = std::fs::read_to_string(path).expect("homog_refs.json (run homog_refs.py)");
    serde_json::from_str(&text).expect("valid JSON")
}

fn floats(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(floats).collect(),
        // Floats are stored as shortest round-trip decimal strings: Rust's parser rounds
        // correctly, serde_json's default number parser need not.
        Value::String(t) => vec![
            t.parse::<f64>()
                .unwrap_or_else(|_| panic!("not a float: {t}")),
        ],
        other => panic!("not numeric: {other}"),
    }
}

fn same(name: &str, table: &[f64], v: &Value) {
    let reference = floats(v);
    assert_eq!(table.len(), reference.len(), "{name}: length");
    for (i, (a, b)) in table.iter().zip(&reference).enumerate() {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "{name}[{i}]: table {a:e} vs JSON {b:e}"
        );
    }
}

fn flat<const N: usize>(rows: &[[f64; N]]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

#[test]
fn homog_tables_match_json() {
    let j = json();
    same("BOARD_SRC", &flat(&h::BOARD_SRC), &j["homog1"]["src"]);
    same("BOARD_DST", &flat(&h::BOARD_DST), &j["homog1"]["dst"]);
    same("BOARD_H_TRUE", &h::BOARD_H_TRUE, &j["homog1"]["h_true"]);
    same(
        "BOARD_H_CANONICAL",
        &h::BOARD_H_CANONICAL,
        &j["homog1"]["h_true_canonical"],
    );
    same(
        "BOARD_COND_NORMALIZED",
        &[h::BOARD_COND_NORMALIZED],
        &j["homog1"]["cond_normalized_sigma1_over_sigma8"],
    );
    same(
        "BOARD_COND_RAW",
        &[h::BOARD_COND_RAW],
        &j["homog1"]["cond_raw_sigma1_over_sigma8"],
    );
    same(
        "OPENCV_4834_SRC",
        &flat(&h::OPENCV_4834_SRC),
        &j["homog3"]["src"],
    );
    same(
        "OPENCV_4834_DST",
        &flat(&h::OPENCV_4834_DST),
        &j["homog3"]["dst"],
    );
    same(
        "OPENCV_4834_H_EXACT",
        &h::OPENCV_4834_H_EXACT,
        &j["homog3"]["h_exact_maxabs"],
    );
    same(
        "OPENCV_4834_H_CANONICAL",
        &h::OPENCV_4834_H_CANONICAL,
        &j["homog3"]["h_canonical"],
    );
    same("MINIMAL_SRC", &flat(&h::MINIMAL_SRC), &j["minimal4"]["src"]);
    same("MINIMAL_DST", &flat(&h::MINIMAL_DST), &j["minimal4"]["dst"]);
    same(
        "MINIMAL_H_CANONICAL",
        &h::MINIMAL_H_CANONICAL,
        &j["minimal4"]["h_canonical"],
    );
    same(
        "MINIMAL_PROBE",
        &flat(&h::MINIMAL_PROBE),
        &Value::Array(vec![
            j["minimal4"]["probe"].clone(),
            j["minimal4"]["probe_image"].clone(),
        ]),
    );
    let cases = j["homog2"].as_array().unwrap();
    assert_eq!(cases.len(), h::DEGENERATE_CASES.len());
    for (case, e) in h::DEGENERATE_CASES.iter().zip(cases) {
        assert_eq!(case.name, e["name"].as_str().unwrap());
        same(case.name, &flat(case.src), &e["src"]);
        same(case.name, &flat(case.dst), &e["dst"]);
        assert_eq!(
            case.degenerate_f64,
            e["degenerate_f64"].as_bool().unwrap(),
            "{}",
            case.name
        );
        assert_eq!(
            case.degenerate_f32,
            e["degenerate_f32"].as_bool().unwrap(),
            "{}",
            case.name
        );
    }
    // The tables must exercise both outcomes in both precisions.
    for f in [
        |c: &h::DegenerateCase| c.degenerate_f64,
        |c: &h::DegenerateCase| c.degenerate_f32,
    ] {
        assert!(h::DEGENERATE_CASES.iter().any(f) && !h::DEGENERATE_CASES.iter().all(f));
    }
}

#[test]
fn xform_tables_match_json() {
    let j = json();
    let xf = &j["xform"];
    same("AFFINE_LINEAR", &x::AFFINE_LINEAR, &xf["affine_linear"]);
    same(
        "AFFINE_TRANSLATION",
        &x::AFFINE_TRANSLATION,
        &xf["affine_translation"],
    );
    same(
        "AFFINE_INVERSE_LINEAR",
        &x::AFFINE_INVERSE_LINEAR,
        &xf["affine_inverse_linear"],
    );
    same(
        "AFFINE_INVERSE_TRANSLATION",
        &x::AFFINE_INVERSE_TRANSLATION,
        &xf["affine_inverse_translation"],
    );
    same("HOMOGRAPHY", &x::HOMOGRAPHY, &xf["homography"]);
    same(
        "HOMOGRAPHY_INVERSE_CANONICAL",
        &x::HOMOGRAPHY_INVERSE_CANONICAL,
        &xf["homography_inverse_canonical"],
    );
    same(
        "ILL_RCOND_F64",
        &[x::ILL_RCOND_F64],
        &xf["ill_conditioned_rcond"]["f64"]["rcond_1"],
    );
    same(
        "ILL_RCOND_F32",
        &[x::ILL_RCOND_F32],
        &xf["ill_conditioned_rcond"]["f32"]["rcond_1"],
    );
    let r = &j["rotation"];
    same(
        "ANGLE_COS_SIN_F64",
        &flat(&x::ANGLE_COS_SIN_F64),
        &r["f64"]["angle_cos_sin"],
    );
    same(
        "ANGLE_COS_SIN_F32",
        &flat(&x::ANGLE_COS_SIN_F32),
        &r["f32"]["angle_cos_sin"],
    );
    same(
        "COS_SIN_ATAN2_F64",
        &flat(&x::COS_SIN_ATAN2_F64),
        &r["f64"]["cos_sin_atan2"],
    );
    same(
        "COS_SIN_ATAN2_F32",
        &flat(&x::COS_SIN_ATAN2_F32),
        &r["f32"]["cos_sin_atan2"],
    );
}

/// Independent re-derivation: the board images satisfy the exact H to f64 rounding, and the
/// opencv #4834 reference has h₂₂ = 0 and maps every source point onto its destination.
#[test]
fn references_are_consistent() {
    let hm = &h::BOARD_H_TRUE;
    for (s, d) in h::BOARD_SRC.iter().zip(&h::BOARD_DST) {
        let w = hm[6] * s[0] + hm[7] * s[1] + hm[8];
        let u = (hm[0] * s[0] + hm[1] * s[1] + hm[2]) / w;
        let v = (hm[3] * s[0] + hm[4] * s[1] + hm[5]) / w;
        assert!(
            (u - d[0]).abs() <= 4.0 * f64::EPSILON * 4096.0
                && (v - d[1]).abs() <= 4.0 * f64::EPSILON * 4096.0
        );
        // A patch of ≈ 65 × 45 px near pixel (3900, 2950).
        assert!(
            (3899.0..3966.0).contains(&d[0]) && (2940.0..2990.0).contains(&d[1]),
            "{d:?}"
        );
    }
    let e = &h::OPENCV_4834_H_EXACT;
    assert_eq!(e[8], 0.0);
    for (s, d) in h::OPENCV_4834_SRC.iter().zip(&h::OPENCV_4834_DST) {
        let w = e[6] * s[0] + e[7] * s[1] + e[8];
        assert_eq!((e[0] * s[0] + e[1] * s[1] + e[2]) / w, d[0]);
        assert_eq!((e[3] * s[0] + e[4] * s[1] + e[5]) / w, d[1]);
    }
    // Frobenius-normalised references have unit norm.
    for m in [
        &h::BOARD_H_CANONICAL,
        &h::OPENCV_4834_H_CANONICAL,
        &h::MINIMAL_H_CANONICAL,
        &x::HOMOGRAPHY_INVERSE_CANONICAL,
    ] {
        let n: f64 = m.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((n - 1.0).abs() <= 4.0 * f64::EPSILON);
    }
}

//! The HOMO reference tables compiled into the crate (`obscura_core::checks::homo::data`) are
//! exactly the values in `calib-data/references/homo/homo_refs.json`, both written by
//! `calib-data/references/homo/homo_refs.py`: same cases, same labels and check names, same
//! bit patterns. Regenerate both with the script; this test fails if either drifts.

use obscura_core::checks::homo::data;
use serde_json::Value;

const JSON: &str = include_str!("../../calib-data/references/homo/homo_refs.json");

fn json() -> Value {
    serde_json::from_str(JSON).expect("homo_refs.json parses")
}

/// The bit pattern of a JSON number entry {"value": "...", "bits": "0x..."}, checking that the
/// decimal spelling parses (correctly rounded) to the same bits.
fn bits(v: &Value) -> u64 {
    let hex = v["bits"].as_str().expect("bits is a string");
    let b = u64::from_str_radix(hex.trim_start_matches("0x"), 16).expect("hex bits");
    let decimal: f64 = v["value"]
        .as_str()
        .expect("value is a string")
        .parse()
        .expect("decimal");
    assert_eq!(
        decimal.to_bits(),
        b,
        "decimal {} disagrees with bits {hex}",
        v["value"]
    );
    b
}

fn bits_arr(v: &Value) -> Vec<u64> {
    v.as_array().expect("array").iter().map(bits).collect()
}

fn table_bits(a: &[f64]) -> Vec<u64> {
    a.iter().map(|x| x.to_bits()).collect()
}

fn names(v: &Value) -> Vec<String> {
    v.as_array()
        .expect("names")
        .iter()
        .map(|n| n.as_str().expect("name").to_owned())
        .collect()
}

fn cases<'a>(root: &'a Value, group: &str, precision: &str) -> Vec<&'a Value> {
    root[group]
        .as_array()
        .expect("group")
        .iter()
        .filter(|c| c["precision"] == precision)
        .collect()
}

/// f32 inputs must be exactly representable in f32 (the checks convert them with `from_f64`).
fn assert_f32_exact(values: &[f64]) {
    for &x in values {
        assert_eq!(f64::from(x as f32), x, "{x} is not an f32");
    }
}

#[test]
fn homo1_table_matches_json() {
    let root = json();
    for (precision, table) in [("f64", &data::HOMO1_F64[..]), ("f32", &data::HOMO1_F32[..])] {
        let cases = cases(&root, "homo1", precision);
        assert_eq!(cases.len(), table.len(), "{precision}");
        for (c, t) in cases.iter().zip(table) {
            assert_eq!(c["label"], t.label);
            assert_eq!(names(&c["names"]), t.names.to_vec());
            assert_eq!(bits_arr(&c["l1"]), table_bits(&t.l1), "{}", t.label);
            assert_eq!(bits_arr(&c["l2"]), table_bits(&t.l2), "{}", t.label);
            assert_eq!(
                bits_arr(&c["cross_hi"]),
                table_bits(&t.cross_hi),
                "{}",
                t.label
            );
            assert_eq!(
                bits_arr(&c["cross_lo"]),
                table_bits(&t.cross_lo),
                "{}",
                t.label
            );
            assert_eq!(c["finite"].as_bool(), Some(t.finite), "{}", t.label);
            assert_eq!(bits_arr(&c["point"]), table_bits(&t.point), "{}", t.label);
            if precision == "f32" {
                assert_f32_exact(&t.l1);
                assert_f32_exact(&t.l2);
            }
        }
    }
}

#[test]
fn homo2_table_matches_json() {
    let root = json();
    for (precision, table) in [
        ("f64", &data::HOMO2_NEAR_PARALLEL_F64[..]),
        ("f32", &data::HOMO2_NEAR_PARALLEL_F32[..]),
    ] {
        let cases = cases(&root, "homo2_near_parallel", precision);
        assert_eq!(cases.len(), table.len(), "{precision}");
        for (c, t) in cases.iter().zip(table) {
            assert_eq!(c["label"], t.label);
            assert_eq!(names(&c["names"]), t.names.to_vec());
            assert_eq!(bits(&c["dz"]), t.dz.to_bits(), "{}", t.label);
            assert_eq!(bits(&c["x"]), t.x.to_bits(), "{}", t.label);
            if precision == "f32" {
                assert_f32_exact(&[t.dz]);
            }
        }
    }
}

#[test]
fn homo4_tables_match_json() {
    let root = json();
    for (precision, table) in [
        ("f64", &data::HOMO4_LINES_F64[..]),
        ("f32", &data::HOMO4_LINES_F32[..]),
    ] {
        let cases = cases(&root, "homo4_lines", precision);
        assert_eq!(cases.len(), table.len(), "{precision}");
        for (c, t) in cases.iter().zip(table) {
            assert_eq!(c["label"], t.label);
            assert_eq!(names(&c["names"]), t.names.to_vec());
            assert_eq!(bits_arr(&c["line"]), table_bits(&t.line), "{}", t.label);
            assert_eq!(
                bits_arr(&c["normalized_hi"]),
                table_bits(&t.normalized_hi),
                "{}",
                t.label
            );
            assert_eq!(
                bits_arr(&c["normalized_lo"]),
                table_bits(&t.normalized_lo),
                "{}",
                t.label
            );
            if precision == "f32" {
                assert_f32_exact(&t.line);
            }
        }
    }
    for (precision, table) in [
        ("f64", &data::HOMO4_POINTS_F64[..]),
        ("f32", &data::HOMO4_POINTS_F32[..]),
    ] {
        let cases = cases(&root, "homo4_points", precision);
        assert_eq!(cases.len(), table.len(), "{precision}");
        for (c, t) in cases.iter().zip(table) {
            assert_eq!(c["label"], t.label);
            assert_eq!(c["name"], t.name);
            assert_eq!(bits_arr(&c["point"]), table_bits(&t.point), "{}", t.label);
            assert_eq!(c["finite"].as_bool(), Some(t.finite), "{}", t.label);
            assert_eq!(
                bits_arr(&c["euclidean"]),
                table_bits(&t.euclidean),
                "{}",
                t.label
            );
            if precision == "f32" {
                assert_f32_exact(&t.point);
            }
        }
    }
}

/// Spot checks of the references against closed forms, independent of the script: the public
/// HOMO-1 variant as stated in docs/hard-cases.md, x = −1/dz for HOMO-2, 0.6/0.8 for HOMO-4.
#[test]
fn references_agree_with_closed_forms() {
    let public = data::HOMO1_F64
        .iter()
        .find(|c| c.label.contains("(public)"))
        .expect("public HOMO-1 case");
    assert!((public.point[0] / -1.477_600_843_5e7 - 1.0).abs() < 1e-10);
    assert!((public.point[1] / 4.776_682_508_9e7 - 1.0).abs() < 1e-10);
    for c in data::HOMO2_NEAR_PARALLEL_F64
        .iter()
        .chain(&data::HOMO2_NEAR_PARALLEL_F32)
    {
        assert!((c.x * c.dz + 1.0).abs() < 4.0 * f64::EPSILON, "{}", c.label);
    }
    for c in data::HOMO4_LINES_F64.iter().chain(&data::HOMO4_LINES_F32) {
        assert!((c.normalized_hi[0] - 0.6).abs() < 1e-7 && (c.normalized_hi[1] - 0.8).abs() < 1e-7);
        // The low parts are below half an ulp of the high parts.
        for (hi, lo) in c.normalized_hi.iter().zip(&c.normalized_lo) {
            assert!(lo.abs() <= 0.5 * f64::EPSILON * hi.abs(), "{}", c.label);
        }
    }
}

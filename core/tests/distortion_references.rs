//! The reference tables the DIST and FISH checks embed (`core/src/checks/{dist,fish}/data.rs`)
//! match the JSON written by `calib-data/references/dist/make_references.py` bit for bit, so
//! the two can never drift apart. The JSON stores each value as its shortest round-trip
//! decimal string, parsed here with Rust's correctly rounded `str::parse::<f64>`.

use obscura_core::checks::{dist, fish};
use serde_json::Value;

/// Flattens the JSON values into (path, decimal string) pairs, paths as in the Rust `ALL`
/// tables (`NAME`, `NAME[i]`, `NAME[i][j]`).
fn flatten(path: String, v: &Value, out: &mut Vec<(String, String)>) {
    match v {
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                flatten(format!("{path}[{i}]"), item, out);
            }
        }
        Value::String(s) => out.push((path, s.clone())),
        other => panic!("{path}: expected a decimal string, found {other}"),
    }
}

fn check(json: &str, table: &[(&str, f64)], group: &str) {
    let doc: Value = serde_json::from_str(json).unwrap();
    assert_eq!(
        doc["mpmath_dps"], 50,
        "{group}: references must be 50-digit"
    );
    let Value::Object(values) = &doc["values"] else {
        panic!("{group}: no values");
    };
    let mut flat = Vec::new();
    for (name, v) in values {
        flatten(name.clone(), v, &mut flat);
    }
    assert_eq!(
        flat.len(),
        table.len(),
        "{group}: JSON and Rust table differ in size"
    );
    for (path, text) in &flat {
        let want: f64 = text.parse().unwrap();
        let got = table
            .iter()
            .find(|(p, _)| p == path)
            .unwrap_or_else(|| panic!("{group}: {path} missing from the Rust table"))
            .1;
        assert_eq!(
            got.to_bits(),
            want.to_bits(),
            "{group}: {path} = {got:e} in Rust, {text} in JSON"
        );
    }
}

#[test]
fn dist_table_matches_json() {
    check(
        include_str!("../../calib-data/references/dist/dist.json"),
        dist::data::ALL,
        "DIST",
    );
}

#[test]
fn fish_table_matches_json() {
    check(
        include_str!("../../calib-data/references/dist/fish.json"),
        fish::data::ALL,
        "FISH",
    );
}

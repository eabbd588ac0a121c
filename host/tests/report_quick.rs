//! `obscura report --quick` end to end (through the library entry point the binary calls): the
//! files exist and parse, and the report's structural claims hold on its own raw numbers —
//! f64 is more accurate than f32, more undistortion iterations never increase the error, every
//! Pareto front is non-empty and monotone, every knob has its table. Absolute times are not
//! checked (a shared machine's times are not reproducible).

use std::path::{Path, PathBuf};

use obscura::report::pareto::{is_monotone, pareto_front};
use obscura::report::{ReportOptions, run};
use serde_json::Value;

fn calib_data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../calib-data")
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

#[test]
fn quick_report_files_and_structural_claims() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("report");
    let options = ReportOptions {
        quick: true,
        out: out.clone(),
        calib_data: calib_data(),
    };
    let report = run(&options, |line| eprintln!("{line}")).expect("report runs");

    // Files exist and parse.
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).expect("json"))
            .expect("report.json parses");
    assert_eq!(json["quick"], Value::Bool(true));
    for f in &report.figures {
        let svg = std::fs::read_to_string(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(
            svg.contains("<svg") && svg.contains("</svg>"),
            "{f} is not an SVG document"
        );
        assert!(
            md.contains(&format!("]({f})")),
            "report.md does not embed {f}"
        );
    }
    for expected in [
        "residuals.svg",
        "distortion-opencv5.svg",
        "distortion-kb4.svg",
    ] {
        assert!(
            report.figures.iter().any(|f| f == expected),
            "missing {expected}"
        );
    }

    // Every knob of the spec has its table in report.md and report.json.
    let knobs = json["knobs"].as_array().expect("knobs");
    let ids: Vec<&str> = knobs.iter().filter_map(|k| k["id"].as_str()).collect();
    for id in [
        "backend-project",
        "backend-undistort",
        "backend-firmware-project",
        "backend-firmware-undistort",
        "undistort-cap",
        "undistort-tolerance",
        "model",
        "refine",
        "detect-hard",
        "views-noise",
        "lm-tolerance",
        "render",
    ] {
        assert!(
            ids.contains(&id),
            "knob {id} missing from report.json: {ids:?}"
        );
        assert!(
            md.contains(&format!("<a id=\"{id}\"></a>")),
            "knob {id} missing from report.md"
        );
    }
    for k in knobs {
        let rows = k["rows"].as_array().expect("rows");
        assert!(!rows.is_empty(), "{} has no rows", k["id"]);
        let title = k["title"].as_str().unwrap_or_default();
        assert!(
            md.contains(&format!("## {title}")),
            "no section for {title}"
        );
    }

    // f64 is more accurate than f32 (undistortion: a genuine round trip for both; projection:
    // f64 is the reference), for every model and every f32 backend.
    let backends = json["raw"]["backends"].as_array().expect("backends");
    let models: Vec<&str> = {
        let mut m: Vec<&str> = backends
            .iter()
            .filter_map(|b| b["model"].as_str())
            .collect();
        m.dedup();
        m
    };
    assert_eq!(models.len(), 5, "{models:?}");
    for model in models {
        let of = |scalar: &str, what: &str| {
            backends
                .iter()
                .find(|b| b["model"] == model && b["scalar"] == scalar)
                .map(|b| num(&b[what]["max"]))
                .unwrap_or_else(|| panic!("{model} {scalar} missing"))
        };
        let f64_undistort = of("f64/libm", "undistort");
        let f64_project = of("f64/libm", "project");
        for f32_like in ["f32/libm", "f32/fpu", "f32/micromath"] {
            assert!(
                f64_undistort < of(f32_like, "undistort"),
                "{model}: f64 undistortion {f64_undistort} not below {f32_like}"
            );
            assert!(
                f64_project < of(f32_like, "project"),
                "{model}: projection {f32_like}"
            );
        }
        assert!(
            f64_undistort < 1e-9,
            "{model}: f64 round trip {f64_undistort} px"
        );
    }

    // More undistortion iterations never increase the error (max and RMS), per series.
    let und = json["raw"]["undistort"].as_array().expect("undistort");
    let mut series: Vec<(String, String)> = und
        .iter()
        .map(|p| (p["model"].to_string(), p["scalar"].to_string()))
        .collect();
    series.dedup();
    assert!(series.len() >= 2, "{series:?}");
    for (m, s) in &series {
        let mut caps: Vec<(u64, f64, f64)> = und
            .iter()
            .filter(|p| &p["model"].to_string() == m && &p["scalar"].to_string() == s)
            .filter(|p| num(&p["tolerance_px"]) == 0.0)
            .map(|p| {
                (
                    p["max_iterations"].as_u64().unwrap_or(0),
                    num(&p["error"]["max"]),
                    num(&p["error"]["rms"]),
                )
            })
            .collect();
        caps.sort_by_key(|c| c.0);
        assert!(caps.len() >= 5, "{m} {s}: {caps:?}");
        for w in caps.windows(2) {
            assert!(
                w[1].1 <= w[0].1 && w[1].2 <= w[0].2,
                "{m} {s}: cap {} error {:?} above cap {} error {:?}",
                w[1].0,
                (w[1].1, w[1].2),
                w[0].0,
                (w[0].1, w[0].2)
            );
        }
        // The largest cap converges everywhere to well below a pixel.
        assert!(caps.last().is_some_and(|c| c.1 < 1e-2), "{m} {s}: {caps:?}");
    }

    // Each knob with an error measure has non-empty, monotone Pareto fronts per group, and
    // they are what pareto_front computes from the rows.
    for k in knobs.iter().filter(|k| k["id"] != "render") {
        let rows = k["rows"].as_array().expect("rows");
        let points: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| (num(&r["cost"]), num(&r["error"])))
            .collect();
        let fronts = k["fronts"].as_array().expect("fronts");
        assert!(!fronts.is_empty(), "{}: no fronts", k["id"]);
        for f in fronts {
            let idx: Vec<usize> = f["indices"]
                .as_array()
                .expect("indices")
                .iter()
                .filter_map(|i| i.as_u64().map(|i| i as usize))
                .collect();
            assert!(
                !idx.is_empty(),
                "{} group {}: empty Pareto front",
                k["id"],
                f["group"]
            );
            assert!(
                is_monotone(&points, &idx),
                "{} group {}: {idx:?}",
                k["id"],
                f["group"]
            );
            let members: Vec<usize> = (0..rows.len())
                .filter(|&i| rows[i]["group"] == f["group"])
                .collect();
            let sub: Vec<(f64, f64)> = members.iter().map(|&i| points[i]).collect();
            let expected: Vec<usize> = pareto_front(&sub).into_iter().map(|j| members[j]).collect();
            assert_eq!(idx, expected, "{} group {}", k["id"], f["group"]);
            let sweet = f["sweet_spot"].as_u64().map(|i| i as usize);
            assert!(
                sweet.is_some_and(|s| idx.contains(&s)),
                "{}: sweet spot off the front",
                k["id"]
            );
        }
    }

    // The calibration knob found the default scene's camera: the true model's fit is within
    // a pixel of the truth over the whole image, and the held-back views were evaluated.
    let m = json["raw"]["models"].as_array().expect("models");
    let opencv5 = m
        .iter()
        .find(|p| p["scene"] == "default" && p["model"] == "opencv5")
        .expect("default/opencv5");
    assert!(num(&opencv5["truth_error"]["rms"]) < 1.0, "{opencv5}");
    assert!(num(&opencv5["held_rms_px"]) < 0.1, "{opencv5}");
}

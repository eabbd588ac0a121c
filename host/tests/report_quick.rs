//! `obscura report --quick` end to end (through the library entry point the binary calls): the
//! files exist and parse, and the report's claims hold on its own raw numbers — the f64
//! undistortion round trip is more accurate than every f32 one, the f32 projection stays within
//! f32 rounding of the f64 reference, more undistortion iterations never increase the error,
//! every Pareto front is non-empty, monotone and exactly the non-dominated rows of its group
//! (checked against the definition, not the report's own function), the calibration of the
//! default scene recovers its camera to the accuracy measured, every knob has its table, the
//! twin-coverage section checks every parameter and grid pixel of its one photo set.
//! Absolute times are not checked (a shared machine's times are not reproducible).

use std::path::{Path, PathBuf};

use obscura::report::pareto::is_monotone;
use obscura::report::{ReportOptions, run};
use serde_json::Value;

/// Largest f32 projection error allowed against the f64 reference (px): 8 ulp of an f32
/// coordinate below 2048 px (ulp 2⁻¹² px there). The bundled cameras are at most 1280 px wide;
/// each projection rounds a handful of times (rotation, division, the distortion polynomial,
/// the affine step), and the measured maximum is 1.8e-4 px (≈ 1.5 ulp), so the bound has a
/// margin of ≈ 5× and fails for any f32 path that loses more than a few bits (an approximate
/// `sqrt`/`atan` would be ≈ 1e-3 relative). It applies to every backend that rounds correctly:
/// f32/libm and f32/fpu everywhere, f32/micromath on the polynomial (OpenCV) models; micromath's
/// `atan` makes its kb4 projection pixels off by design (README: "≈ 2 px off"), so that one is
/// only printed.
const F32_PROJECT_MAX_PX: f64 = 8.0 / 4096.0;

/// Bound on the RMS difference between the recovered and the true default camera over the
/// report's grid in `--quick` (px): measured 0.080 px (opencv5 from 6 training views; the full
/// report's 20 views give 0.051 px, README) with a margin of 1.5×. The quick run is seeded and
/// deterministic, so the margin only absorbs deliberate changes to the solver or detector (the
/// former bound, 1 px, was 12× the figure and could not catch a regression of the accuracy).
const QUICK_TRUTH_RMS_PX: f64 = 0.12;

/// Bound on the held-out views' reprojection RMS in `--quick` (px): measured 0.0088 px (the
/// rendered corners are exact to ≈ 0.01 px), with a margin of ≈ 2×.
const QUICK_HELD_RMS_PX: f64 = 0.02;

/// Whether `a` dominates `b` as the report's Pareto front defines it (cost and error both no
/// larger, one strictly smaller).
fn dominates(a: (f64, f64), b: (f64, f64)) -> bool {
    a.0 <= b.0 && a.1 <= b.1 && (a.0 < b.0 || a.1 < b.1)
}

/// A measured point the front may contain: both coordinates finite and non-negative (a failed
/// measurement is never optimal).
fn valid(p: (f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite() && p.0 >= 0.0 && p.1 >= 0.0
}

/// The Pareto front of the rows `members` by brute force from the definition: every valid row
/// that no other valid row dominates, the first of exact duplicates, sorted by cost.
fn brute_force_front(points: &[(f64, f64)], members: &[usize]) -> Vec<usize> {
    let candidates: Vec<usize> = members
        .iter()
        .copied()
        .filter(|&i| valid(points[i]))
        .collect();
    let mut front: Vec<usize> = candidates
        .iter()
        .copied()
        .filter(|&i| {
            !candidates
                .iter()
                .any(|&j| dominates(points[j], points[i]) || (j < i && points[j] == points[i]))
        })
        .collect();
    front.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
    front
}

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
        overwrite: obscura::atomic_write::Overwrite::Refuse,
    };
    let report = run(&options, |line| eprintln!("{line}")).expect("report runs");

    // Files exist and parse.
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).expect("json"))
            .expect("report.json parses");
    assert_eq!(json["quick"], Value::Bool(true));

    // The `report --json` summary names files that exist and every table of report.json.
    let summary = obscura::cli::report::summary_json(&report, &out);
    for key in ["report_md", "report_json"] {
        let p = summary[key].as_str().expect("a path");
        assert!(Path::new(p).is_file(), "{key}: {p} does not exist");
    }
    let tables = summary["tables"].as_array().expect("tables");
    assert_eq!(
        tables.len(),
        json["knobs"].as_array().map_or(0, Vec::len),
        "one summary entry per table of report.json"
    );
    for (t, k) in tables
        .iter()
        .zip(json["knobs"].as_array().into_iter().flatten())
    {
        assert_eq!(t["id"], k["id"]);
        assert_eq!(
            t["rows"].as_u64(),
            k["rows"].as_array().map(|r| r.len() as u64)
        );
        assert!(!t["verdict"].as_str().unwrap_or("").is_empty(), "{t}");
    }
    assert_eq!(
        summary["figures"].as_array().map(Vec::len),
        Some(report.figures.len())
    );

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
        "distortion-kannala_brandt4.svg",
        "uncertainty-default.svg",
    ] {
        assert!(
            report.figures.iter().any(|f| f == expected),
            "missing {expected}"
        );
    }

    // The projection-uncertainty map of the default scene's calibration: one σ per grid
    // cell, and where the calibration has corners σ is smaller than where it has none (the
    // map's point: it shows where views are missing).
    let maps = &report.uncertainty_maps;
    assert_eq!(maps.len(), 1, "--quick calibrates the default scene only");
    let m = &maps[0];
    assert_eq!((m.scene.as_str(), m.model.as_str()), ("default", "opencv5"));
    assert_eq!(m.sigma_px.len(), m.cols * m.rows);
    let cell = |p: [f64; 2]| {
        let c = (p[0] / m.image_size[0] as f64 * m.cols as f64).floor() as usize;
        let r = (p[1] / m.image_size[1] as f64 * m.rows as f64).floor() as usize;
        r.min(m.rows - 1) * m.cols + c.min(m.cols - 1)
    };
    let mut with_corners = vec![false; m.sigma_px.len()];
    for p in &m.corners {
        with_corners[cell(*p)] = true;
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (seen, unseen): (Vec<_>, Vec<_>) = m
        .sigma_px
        .iter()
        .zip(&with_corners)
        .filter_map(|(s, w)| s.map(|s| (s, *w)))
        .partition(|(_, w)| *w);
    assert!(!seen.is_empty() && !unseen.is_empty());
    let (seen, unseen) = (
        median(seen.into_iter().map(|(s, _)| s).collect()),
        median(unseen.into_iter().map(|(s, _)| s).collect()),
    );
    assert!(
        seen < unseen,
        "median σ {seen} px with corners, {unseen} px without"
    );
    assert!(md.contains("## Projection uncertainty per scene"));

    // The twin coverage (one photo set of noisy-lowlight in --quick): every twin calibrates,
    // every free parameter of the opencv5 calibration (skew fixed) and every grid pixel is
    // checked, the section's pooled cell is the points' own count, and the calibration it
    // checks is a good one (its actual projection error well below a pixel).
    let tc = &report.twin_coverage;
    assert_eq!(tc.points.len(), 1, "{tc:?}");
    let p = &tc.points[0];
    assert!(p.failure.is_none(), "{:?}", p.failure);
    assert_eq!(
        p.runs,
        [tc.settings.runs, tc.settings.runs],
        "every twin calibrates"
    );
    assert_eq!(p.boards, [tc.settings.views, tc.settings.views]);
    assert_eq!(p.parameters.len(), 9, "{:?}", p.parameters);
    for q in &p.parameters {
        let [lo, hi] = q.interval95;
        assert!(
            lo < hi && (lo <= q.actual && q.actual <= hi) == q.inside,
            "{q:?}"
        );
        assert!(q.actual.is_finite() && q.actual != 0.0, "{q:?}");
    }
    assert_eq!(p.pixels, 64 * 48, "every pixel of the 64×48 grid");
    assert_eq!(p.sigma_pixels, 64 * 48);
    assert!(p.actual_rms_px > 0.0 && p.actual_rms_px < 0.5, "{p:?}");
    let inside = p.parameters.iter().filter(|q| q.inside).count();
    assert!(
        md.contains("## Twin coverage")
            && md.contains(&format!("| **every parameter** | {inside}/9 = ")),
        "report.md has no twin-coverage table of {inside}/9"
    );
    assert!(json["twin_coverage"]["points"][0]["verdict"].is_string());
    assert_eq!(
        summary["twin_coverage"]["parameters"].as_f64(),
        Some(inside as f64 / 9.0)
    );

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

    // The f64 undistortion round trip is more accurate than every f32 one (a genuine round trip
    // for both), and the f32 projection is within f32 rounding of f64 (the reference, whose own
    // error is zero by construction and so is not compared), for every model and backend.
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
        for f32_like in ["f32/libm", "f32/fpu", "f32/micromath"] {
            assert!(
                f64_undistort < of(f32_like, "undistort"),
                "{model}: f64 undistortion {f64_undistort} not below {f32_like}"
            );
            let project = of(f32_like, "project");
            eprintln!("{model} {f32_like}: projection max {project:.3e} px vs f64");
            if f32_like == "f32/micromath" && model == "kannala_brandt4" {
                continue;
            }
            assert!(
                (0.0..=F32_PROJECT_MAX_PX).contains(&project),
                "{model}: {f32_like} projection error {project} px outside [0, {F32_PROJECT_MAX_PX}]"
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
    // each is exactly the non-dominated rows of its group (brute force from the definition).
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
            let expected = brute_force_front(&points, &members);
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
    // the measured accuracy (with its margin) of the truth over the whole image, and the
    // held-back views were evaluated.
    let m = json["raw"]["models"].as_array().expect("models");
    let opencv5 = m
        .iter()
        .find(|p| p["scene"] == "default" && p["model"] == "opencv5")
        .expect("default/opencv5");
    let truth_rms = num(&opencv5["truth_error"]["rms"]);
    let held_rms = num(&opencv5["held_rms_px"]);
    eprintln!(
        "default/opencv5: {truth_rms:.4} px RMS vs the true camera, held-out {held_rms:.4} px"
    );
    assert!(truth_rms < QUICK_TRUTH_RMS_PX, "{opencv5}");
    assert!(held_rms < QUICK_HELD_RMS_PX, "{opencv5}");
}

//! `corners.json` from another tool and partial boards, end to end: a minimal file (image,
//! image_size, corners; indices for partial boards) calibrates through `obscura calibrate`, to
//! OpenCV's camera for the same corners; partial views say so in the report; bad indices are
//! refused with the JSON path.

mod calibrate_common;

use std::path::{Path, PathBuf};
use std::process::Command;

use calibrate_common::{fixture, workspace};
use obscura::formats::corners_json::{CornersJsonError, parse_corners};
use serde_json::{Value, json};

const W: usize = 9;
const H: usize = 6;

fn obscura() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_obscura"));
    c.current_dir(workspace());
    c
}

/// The committed corners of the 13 OpenCV photos, read as plain JSON (not by the reader under
/// test): per image, its name, size and 54 row-major corners.
fn photo_corners() -> Vec<(String, Value, Vec<Value>)> {
    let text = std::fs::read_to_string(fixture("right_corners.json")).unwrap();
    let doc: Value = serde_json::from_str(&text).unwrap();
    doc["images"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["image"].as_str().unwrap().to_owned(),
                e["image_size"].clone(),
                e["corners"].as_array().unwrap().clone(),
            )
        })
        .collect()
}

/// A minimal file as another tool writes it: only board, image, image_size, corners — and,
/// for the views in `partial`, only the corners of columns `0..keep_cols` with their indices
/// shifted by `col_shift` columns (any consistent labelling is valid for one camera).
fn minimal_file(partial: &[usize], keep_cols: usize, col_shift: usize) -> String {
    let images: Vec<Value> = photo_corners()
        .into_iter()
        .enumerate()
        .map(|(k, (image, size, corners))| {
            if partial.contains(&k) {
                let (mut pts, mut idx) = (Vec::new(), Vec::new());
                for row in 0..H {
                    for col in 0..keep_cols {
                        pts.push(corners[row * W + col].clone());
                        idx.push(json!([row, col + col_shift]));
                    }
                }
                json!({"image": image, "image_size": size, "corners": pts, "indices": idx})
            } else {
                json!({"image": image, "image_size": size, "corners": corners})
            }
        })
        .collect();
    serde_json::to_string_pretty(&json!({"board": [W, H], "images": images})).unwrap()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn calibrate(file: &Path, json_out: bool) -> (Value, String) {
    let mut cmd = obscura();
    cmd.args(["calibrate", "--corners"]).arg(file).args([
        "--square",
        "1",
        "--keep-outliers",
        "--model",
        "opencv5",
    ]);
    if json_out {
        cmd.arg("--json");
    }
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let doc = if json_out {
        serde_json::from_str(&stdout).unwrap()
    } else {
        Value::Null
    };
    (doc, stdout)
}

/// OpenCV's `calibrateCamera` on the same 13 full boards (calib-data/calibrate/README.md).
fn opencv_intrinsics() -> [f64; 4] {
    let text = std::fs::read_to_string(fixture("opencv_right_opencv5.json")).unwrap();
    let doc: Value = serde_json::from_str(&text).unwrap();
    let k = &doc["camera_matrix"];
    let at = |r: usize, c: usize| k[r][c].as_f64().unwrap();
    [at(0, 0), at(1, 1), at(0, 2), at(1, 2)]
}

fn intrinsics(doc: &Value) -> [f64; 4] {
    ["fx", "fy", "cx", "cy"].map(|k| doc[k].as_f64().unwrap())
}

#[test]
fn minimal_file_from_another_tool_calibrates_to_opencvs_camera() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "other.json", &minimal_file(&[], W, 0));
    assert!(
        !std::fs::read_to_string(&file)
            .unwrap()
            .contains("corner_sigma")
    );
    let (doc, _) = calibrate(&file, true);
    // OpenCV solved with the corners rounded to float32: agreement to 1e-5 relative.
    for (name, (a, b)) in ["fx", "fy", "cx", "cy"]
        .iter()
        .zip(intrinsics(&doc).into_iter().zip(opencv_intrinsics()))
    {
        assert!((a - b).abs() <= 1e-5 * b, "{name}: {a} vs OpenCV {b}");
    }
    assert_eq!(doc["views"].as_array().unwrap().len(), 13);
}

#[test]
fn partial_views_use_exactly_their_corners_whatever_their_labelling() {
    let dir = tempfile::tempdir().unwrap();
    let partial = [1, 4, 7];
    let keep = 5; // of 9 columns: 30 of 54 corners
    let a = write(dir.path(), "a.json", &minimal_file(&partial, keep, 0));
    let b = write(
        dir.path(),
        "b.json",
        &minimal_file(&partial, keep, W - keep),
    );
    let (doc_a, _) = calibrate(&a, true);
    let (doc_b, _) = calibrate(&b, true);
    let views = doc_a["views"].as_array().unwrap();
    assert_eq!(views.len(), 13);
    for (k, v) in views.iter().enumerate() {
        let expected = if partial.contains(&k) {
            keep * H
        } else {
            W * H
        };
        assert_eq!(v["n_corners"].as_u64(), Some(expected as u64), "view {k}");
    }
    // A shift of the labelling is absorbed by the view's pose: the same camera.
    for (x, y) in intrinsics(&doc_a).into_iter().zip(intrinsics(&doc_b)) {
        assert!((x - y).abs() <= 1e-6 * y, "{x} vs {y}");
    }
    // Fewer corners, the same camera as OpenCV's from the full boards within 0.5 %.
    for (x, y) in intrinsics(&doc_a).into_iter().zip(opencv_intrinsics()) {
        assert!((x - y).abs() <= 5e-3 * y, "{x} vs {y}");
    }
    // The text report says which views are partial.
    let (_, text) = calibrate(&a, false);
    let lines: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("partial: 30 of 54 corners"))
        .collect();
    assert_eq!(lines.len(), 3, "{text}");
    for k in partial {
        let name = format!("right{:02}.jpg", k + 1);
        assert!(lines.iter().any(|l| l.contains(&name)), "{name}: {text}");
    }
}

/// The field of a reader error.
fn field_error(text: &str) -> (String, String) {
    match parse_corners(text, "bad.json".as_ref()) {
        Err(CornersJsonError::Field { field, problem, .. }) => (field, problem),
        other => panic!("expected a field error, got {other:?}"),
    }
}

const PARTIAL: &str = r#"{"board": [3, 2], "images": [
  {"image": "a.png", "image_size": [100, 80],
   "corners": [[10, 10], [20, 10], [20, 20]],
   "indices": [[0, 0], [0, 1], [1, 1]]}]}"#;

#[test]
fn bad_indices_are_refused_with_their_json_path() {
    assert!(parse_corners(PARTIAL, "ok.json".as_ref()).is_ok());
    let cases = [
        (
            PARTIAL.replace("[1, 1]]", "[2, 1]]"),
            "images[0].indices[2]",
            "(row 2, col 1) is outside the 3x2 board",
        ),
        (
            PARTIAL.replace("[0, 1], [1, 1]", "[0, 3], [1, 1]"),
            "images[0].indices[1]",
            "outside",
        ),
        (
            PARTIAL.replace("[1, 1]]", "[0, 0]]"),
            "images[0].indices[2]",
            "(row 0, col 0) appears twice (also images[0].indices[0])",
        ),
        (
            PARTIAL.replace(", [1, 1]]", "]"),
            "images[0].indices",
            "2 entries, expected 3",
        ),
        (
            PARTIAL.replace(",\n   \"indices\": [[0, 0], [0, 1], [1, 1]]", ""),
            "images[0].indices",
            "missing: required when a board has fewer than its 6 corners",
        ),
        (
            PARTIAL.replace("[1, 1]]", "[1, -1]]"),
            "images[0].indices[2][1]",
            "non-negative integer",
        ),
        (
            PARTIAL.replace("\"image_size\"", "\"partial\": false, \"image_size\""),
            "images[0].partial",
            "3 of 6 corners",
        ),
        (
            PARTIAL.replace("\"image_size\"", "\"found\": false, \"image_size\""),
            "images[0].corners",
            "not allowed when found is false",
        ),
        (
            PARTIAL
                .replace("[[10, 10], [20, 10], [20, 20]]", "[]")
                .replace("[[0, 0], [0, 1], [1, 1]]", "[]"),
            "images[0].corners",
            "no corners",
        ),
        (
            PARTIAL.replace("\"board\": [3, 2]", "\"board\": [3, 2], \"version\": 3"),
            "version",
            "not supported",
        ),
    ];
    for (text, field, problem) in cases {
        let (f, p) = field_error(&text);
        assert_eq!(f, field, "{p}");
        assert!(p.contains(problem), "{field}: {p}");
    }
    // More corners than the board has.
    let seven = r#"{"board": [3, 2], "images": [{"image": "a.png", "image_size": [100, 80],
      "corners": [[1, 1], [2, 1], [3, 1], [1, 2], [2, 2], [3, 2], [4, 4]]}]}"#;
    let (f, p) = field_error(seven);
    assert_eq!(f, "images[0].corners");
    assert!(p.contains("at most 6"), "{p}");
}

#[test]
fn full_board_indices_are_optional_and_any_order_reads_in_board_order() {
    let full = r#"{"board": [2, 2], "images": [{"image": "a.png", "image_size": [100, 80],
      "corners": [[10, 10], [20, 10], [10, 20], [20, 20]]}]}"#;
    let shuffled = r#"{"board": [2, 2], "images": [{"image": "a.png", "image_size": [100, 80],
      "corners": [[20, 20], [10, 10], [10, 20], [20, 10]],
      "indices": [[1, 1], [0, 0], [1, 0], [0, 1]]}]}"#;
    let a = parse_corners(full, "a".as_ref()).unwrap();
    let b = parse_corners(shuffled, "b".as_ref()).unwrap();
    assert_eq!(a, b);
    let text = obscura::formats::corners_json::to_json(&a);
    assert!(
        text.contains("\"indices\": [[0, 0], [0, 1], [1, 0], [1, 1]]"),
        "{text}"
    );
    assert!(!text.contains("\"partial\""), "{text}");
}

/// The list of images is capped while it is read (the limit of images per run), and a
/// `null` where a field's value should be is the wrong type, not an absent field.
#[test]
fn oversized_image_lists_and_null_fields_are_refused() {
    use obscura::formats::corners_json::MAX_ENTRIES;
    let entry = r#"{"image": "a.png", "found": false, "image_size": [4, 4]}"#;
    let many = |n: usize| {
        format!(
            r#"{{"board": [3, 2], "images": [{}]}}"#,
            vec![entry; n].join(",")
        )
    };
    let at_limit = parse_corners(&many(MAX_ENTRIES), "ok.json".as_ref()).unwrap();
    assert_eq!(at_limit.images.len(), MAX_ENTRIES);
    let (f, p) = field_error(&many(MAX_ENTRIES + 1));
    assert_eq!(f, "images");
    assert!(
        p.contains(&format!("more than {MAX_ENTRIES} entries")),
        "{p}"
    );
    let (f, p) = field_error(&PARTIAL.replace("\"image_size\"", "\"found\": null, \"image_size\""));
    assert_eq!(f, "images[0].found");
    assert!(p.contains("invalid type: null"), "{p}");
}

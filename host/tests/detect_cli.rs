//! `obscura detect` end to end, and the `corners.json` reader's error messages.

mod support;

use std::process::Command;

use obscura::detect::NotFound;
use obscura::formats::corners_json::{CornersJsonError, parse_corners, read_corners};

fn obscura() -> Command {
    Command::new(env!("CARGO_BIN_EXE_obscura"))
}

#[test]
fn detect_writes_every_image_in_order_and_goes_on_after_failures() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("zero.png");
    std::fs::write(&bad, b"").unwrap();
    let text = dir.path().join("readme.jpg");
    std::fs::write(&text, b"hello").unwrap();
    let photos = support::photos();
    let out = dir.path().join("corners.json");
    let args: Vec<std::path::PathBuf> = vec![
        photos[0].clone(),
        bad.clone(),
        photos[5].clone(),
        text.clone(),
    ];
    let run = obscura()
        .arg("detect")
        .args(&args)
        .args(["--board", "9x6", "--jobs", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stderr = String::from_utf8_lossy(&run.stderr);
    for a in &args {
        let line = stderr
            .lines()
            .find(|l| l.contains(&*a.display().to_string()))
            .unwrap_or_else(|| panic!("{stderr}"));
        assert!(line.starts_with('['), "{line}");
    }
    assert!(stderr.contains("found in 2 of 4 images"), "{stderr}");
    let file = read_corners(&out).unwrap();
    assert_eq!((file.board.cols(), file.board.rows()), (9, 6));
    assert_eq!(file.images.len(), 4);
    for (e, a) in file.images.iter().zip(&args) {
        assert_eq!(e.image, a.display().to_string());
    }
    assert!(
        file.images[0]
            .outcome
            .as_ref()
            .is_ok_and(|b| b.corners.len() == 54)
    );
    assert_eq!(file.images[0].image_size, Some([640, 480]));
    assert!(matches!(
        file.images[1].outcome,
        Err(NotFound::Unreadable(_))
    ));
    assert!(file.images[2].outcome.is_ok());
    assert!(matches!(
        file.images[3].outcome,
        Err(NotFound::Unreadable(_))
    ));
}

#[test]
fn detect_to_stdout_matches_library() {
    let photos = support::photos();
    let run = obscura()
        .args(["detect", "--board", "9x6", "--quiet"])
        .arg(&photos[1])
        .output()
        .unwrap();
    assert!(run.status.success());
    assert!(run.stderr.is_empty());
    let file = parse_corners(&String::from_utf8(run.stdout).unwrap(), "stdout".as_ref()).unwrap();
    let img = obscura::imageio::load_grey(&photos[1]).unwrap().image;
    let direct = obscura::detect::Detector::default()
        .detect(&img, obscura::detect::BoardSize::new(9, 6).unwrap())
        .unwrap();
    let from_json = file.images[0].outcome.as_ref().unwrap();
    for (a, b) in from_json.corners.iter().zip(&direct.corners) {
        assert_eq!(a.position, b.position);
        assert_eq!(a.status, b.status);
    }
}

#[test]
fn bad_arguments_fail_with_a_message() {
    let run = obscura()
        .args(["detect", "x.png", "--board", "9by6"])
        .output()
        .unwrap();
    assert!(!run.status.success());
    assert!(String::from_utf8_lossy(&run.stderr).contains("9by6"));
    let run = obscura()
        .args(["detect", "--board", "9x6"])
        .output()
        .unwrap();
    assert!(!run.status.success());
    let run = obscura()
        .args([
            "detect",
            // A readable image: with none readable the run stops at the inputs (exit 3).
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../calib-data/photos/opencv-right/right01.jpg"
            ),
            "--board",
            "9x6",
            "--out",
            "/nonexistent/dir/c.json",
        ])
        .output()
        .unwrap();
    assert!(!run.status.success());
    assert!(String::from_utf8_lossy(&run.stderr).contains("/nonexistent/dir/c.json"));
}

const GOOD: &str = r#"{
  "format": "obscura-corners", "version": 1, "board": [3, 2],
  "images": [
    {"image": "a.png", "found": true, "image_size": [100, 80],
     "corners": [[10, 10], [20, 10], [30, 10], [10, 20], [20, 20], [30, 20.5]],
     "corner_sigma": [0.01, 0.01, 0.01, 0.01, 0.01, 0.01],
     "corner_residual": [0.02, 0.02, 0.02, 0.02, 0.02, 0.02],
     "corner_status": ["ok", "ok", "ok", "ok", "asymmetric", "ok"]},
    {"image": "b.png", "found": false, "image_size": null, "reason": "unreadable", "message": "empty file"},
    {"image": "c.png", "found": false, "image_size": [100, 80], "reason": "partial_board", "found_corners": 4, "expected": 6}
  ]
}"#;

fn field_error(text: &str) -> (String, String) {
    match parse_corners(text, "bad.json".as_ref()) {
        Err(CornersJsonError::Field {
            file,
            field,
            problem,
        }) => {
            assert_eq!(file, std::path::PathBuf::from("bad.json"));
            (field, problem)
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn reader_accepts_the_schema() {
    let f = parse_corners(GOOD, "good.json".as_ref()).unwrap();
    assert_eq!(f.images.len(), 3);
    let b = f.images[0].outcome.as_ref().unwrap();
    assert_eq!(b.corners[5].position, [30.0, 20.5]);
    assert_eq!(
        f.images[2].outcome,
        Err(NotFound::PartialBoard {
            found: 4,
            expected: 6
        })
    );
    // Round trip through the writer.
    let again = parse_corners(
        &obscura::formats::corners_json::to_json(&f),
        "again.json".as_ref(),
    )
    .unwrap();
    assert_eq!(again, f);
}

#[test]
fn reader_names_file_field_and_problem() {
    let cases = [
        (
            GOOD.replace("\"version\": 1", "\"version\": 3"),
            "version",
            "not supported",
        ),
        (
            GOOD.replace("\"board\": [3, 2]", "\"board\": [3, 1]"),
            "board",
            "at least 2",
        ),
        (
            GOOD.replace("[30, 20.5]]", "[30]]"),
            "images[0].corners[5]",
            "invalid length 1, expected an array of length 2",
        ),
        (
            GOOD.replace("[30, 20.5]]", "[30, 80]]"),
            "images[0].corners[5][1]",
            "outside the image",
        ),
        (
            // Fewer corners than the board has, without their board indices.
            GOOD.replace("[[10, 10], ", "["),
            "images[0].indices",
            "missing: required when a board has fewer than its 6 corners",
        ),
        (
            GOOD.replace("\"asymmetric\"", "\"great\""),
            "images[0].corner_status[4]",
            "unknown status",
        ),
        (
            GOOD.replace("\"reason\": \"unreadable\"", "\"reason\": \"tired\""),
            "images[1].reason",
            "unknown reason",
        ),
        (
            GOOD.replace("\"found\": false,", ""),
            "images[1].found",
            "missing",
        ),
        (
            GOOD.replace(
                "\"image\": \"a.png\",",
                "\"image\": \"a.png\", \"colour\": 1,",
            ),
            "images[0].colour",
            "unknown field",
        ),
        (
            GOOD.replace("0.01, 0.01]", "0.01, -1]"),
            "images[0].corner_sigma[5]",
            "negative",
        ),
        (
            GOOD.replace("\"obscura-corners\"", "\"other\""),
            "format",
            "expected",
        ),
    ];
    for (text, field, problem) in cases {
        let (f, p) = field_error(&text);
        assert_eq!(f, field, "{p}");
        assert!(p.contains(problem), "{field}: {p}");
        let msg = parse_corners(&text, "bad.json".as_ref())
            .unwrap_err()
            .to_string();
        assert!(
            msg.starts_with("bad.json: ") && msg.contains(field),
            "{msg}"
        );
    }
    assert!(matches!(
        parse_corners("{ not json", "x.json".as_ref()),
        Err(CornersJsonError::Syntax { .. })
    ));
    let e = read_corners("/nonexistent/corners.json".as_ref()).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/corners.json"));
}

#[test]
fn min_corners_flag_has_the_documented_default_and_a_lower_bound() {
    for sub in ["detect", "calibrate"] {
        let help = obscura().args([sub, "--help"]).output().unwrap();
        let text = String::from_utf8_lossy(&help.stdout);
        let default = format!("[default: {}]", obscura::detect::DEFAULT_MIN_CORNERS);
        let line = text
            .lines()
            .find(|l| l.contains("--min-corners <N>"))
            .unwrap_or_else(|| panic!("{sub}: {text}"));
        assert!(line.contains(&default), "{sub}: {line}");
    }
    let photo = support::photos()[0].clone();
    let run = obscura()
        .arg("detect")
        .arg(&photo)
        .args(["--board", "9x6", "--min-corners", "3"])
        .output()
        .unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("--min-corners") && stderr.contains("at least 4"),
        "{stderr}"
    );
    // A full board is found whatever the threshold.
    let run = obscura()
        .arg("detect")
        .arg(&photo)
        .args(["--board", "9x6", "--min-corners", "54", "--quiet"])
        .output()
        .unwrap();
    assert!(run.status.success());
    let f = parse_corners(&String::from_utf8_lossy(&run.stdout), "out".as_ref()).unwrap();
    assert!(f.images[0].outcome.as_ref().is_ok_and(|b| b.is_full()));
}

//! The writers of `obscura::formats` write the bytes of the committed files: a committed
//! camera file (Obscura's JSON, OpenCV YAML, mrcal `.cameramodel`, as written by earlier
//! versions) read and written again is the same file, and `corners.json` has its documented
//! layout to the byte.

use std::path::{Path, PathBuf};

use obscura::detect::{BoardCorners, BoardIndex, BoardSize, Corner, NotFound, RefineStatus};
use obscura::formats::corners_json::{CornersFile, ImageEntry, parse_corners, to_json};
use obscura::formats::{camera_json, cameramodel, opencv_yaml};

fn seed(rel: &str) -> (PathBuf, String) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/seeds")
        .join(rel);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{rel}: {e}"));
    (path, text)
}

#[test]
fn committed_camera_files_are_rewritten_byte_for_byte() {
    for rel in ["camera_json/opencv5.json", "camera_json/kb4.json"] {
        let (_, text) = seed(rel);
        let cam = camera_json::parse_camera(&text).expect(rel);
        assert_eq!(camera_json::to_json(&cam), text, "{rel}");
    }
    for rel in [
        "opencv_yaml/obscura_opencv5.yaml",
        "opencv_yaml/obscura_kb4.yaml",
    ] {
        let (path, text) = seed(rel);
        let cam = opencv_yaml::parse_opencv_yaml(&text, &path).expect(rel);
        assert_eq!(opencv_yaml::to_yaml(&cam), text, "{rel}");
    }
    let rel = "cameramodel/obscura_opencv5.cameramodel";
    let (path, text) = seed(rel);
    let cam = cameramodel::parse_cameramodel(&text, &path).expect(rel);
    assert_eq!(cameramodel::to_cameramodel(&cam).expect(rel), text, "{rel}");
}

#[test]
fn corners_json_has_its_documented_layout() {
    let board = BoardSize::new(3, 2).expect("board");
    let corner = |x: f64, y: f64, status| Corner {
        position: [x, y],
        sigma: 0.025,
        residual: 1e-7,
        status,
    };
    let partial = BoardCorners::labelled(
        board,
        vec![
            (
                BoardIndex { row: 0, col: 1 },
                corner(20.0, 5.5, RefineStatus::Converged),
            ),
            (
                BoardIndex { row: 1, col: 2 },
                corner(30.25, 15.0, RefineStatus::Saturated),
            ),
        ],
    )
    .expect("partial board");
    let file = CornersFile {
        board,
        images: vec![
            ImageEntry {
                image: "a \"b\".png".into(),
                image_size: Some([64, 48]),
                outcome: Ok(partial),
            },
            ImageEntry {
                image: "c.png".into(),
                image_size: None,
                outcome: Err(NotFound::Unreadable("truncated".into())),
            },
            ImageEntry {
                image: "d.png".into(),
                image_size: Some([64, 48]),
                outcome: Err(NotFound::PartialBoard {
                    found: 4,
                    expected: 6,
                }),
            },
        ],
    };
    let expected = r#"{
  "format": "obscura-corners",
  "version": 2,
  "board": [3, 2],
  "images": [
    {
      "image": "a \"b\".png",
      "found": true,
      "partial": true,
      "image_size": [64, 48],
      "corners": [[20, 5.5], [30.25, 15]],
      "indices": [[0, 1], [1, 2]],
      "corner_sigma": [0.025, 0.025],
      "corner_residual": [0.0000001, 0.0000001],
      "corner_status": ["ok", "saturated"]
    },
    {
      "image": "c.png",
      "found": false,
      "image_size": null,
      "reason": "unreadable",
      "detail": "unreadable: truncated",
      "message": "truncated"
    },
    {
      "image": "d.png",
      "found": false,
      "image_size": [64, 48],
      "reason": "partial_board",
      "detail": "partial board: 4 of 6 corners",
      "found_corners": 4,
      "expected": 6
    }
  ]
}
"#;
    assert_eq!(to_json(&file), expected);
    assert_eq!(
        parse_corners(expected, "c.json".as_ref()).expect("reads back"),
        file
    );
    let empty = CornersFile {
        board,
        images: vec![],
    };
    assert_eq!(
        to_json(&empty),
        "{\n  \"format\": \"obscura-corners\",\n  \"version\": 2,\n  \"board\": [3, 2],\n  \"images\": []\n}\n"
    );
}

//! The committed OpenCV fixtures of calib-data/cameras/ are what cv2.FileStorage writes today:
//! `make_fixtures.py` is run into a temporary directory and every fresh file reads as the
//! committed one (same camera, same errors), and OpenCV's read-back (expected.json) is the
//! same. Needs /usr/bin/python3 with cv2 (feature `python-opencv`).

use std::path::{Path, PathBuf};
use std::process::Command;

use obscura::formats::opencv_xml::parse_opencv_xml_with;
use obscura::formats::opencv_yaml::parse_opencv_yaml_with;
use obscura_core::camera::distortion::LensModel;

fn committed() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../calib-data/cameras")
}

#[test]
fn fresh_cv2_files_read_as_the_committed_fixtures() {
    let dir = tempfile::tempdir().expect("tempdir");
    let python = std::env::var("OBSCURA_PYTHON").unwrap_or_else(|_| "/usr/bin/python3".into());
    let status = Command::new(&python)
        .arg(committed().join("make_fixtures.py"))
        .arg(dir.path())
        .status()
        .unwrap_or_else(|e| panic!("{python} with cv2 (python3-opencv) cannot be run: {e}"));
    assert!(status.success(), "make_fixtures.py failed");
    let read = |p: &Path, hint: Option<LensModel>| {
        let text = std::fs::read_to_string(p).expect("file");
        let r = if p.extension().is_some_and(|e| e == "xml") {
            parse_opencv_xml_with(&text, p, hint)
        } else {
            parse_opencv_yaml_with(&text, p, hint)
        };
        r.map(|mut c| {
            c.file = PathBuf::new();
            c
        })
        .map_err(|e| e.problem)
    };
    let mut n = 0;
    for entry in std::fs::read_dir(dir.path()).expect("dir") {
        let fresh = entry.expect("entry").path();
        let name = fresh.file_name().expect("name").to_owned();
        let old = committed().join(&name);
        if name == "expected.json" {
            let a: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&fresh).expect("fresh"))
                    .expect("json");
            let b: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&old).expect("committed"))
                    .expect("json");
            assert_eq!(a, b, "OpenCV reads back something else than committed");
            continue;
        }
        for hint in [
            None,
            Some(LensModel::KannalaBrandt4),
            Some(LensModel::OpenCv4),
        ] {
            assert_eq!(
                read(&fresh, hint),
                read(&old, hint),
                "{name:?} with {hint:?}"
            );
        }
        n += 1;
    }
    assert_eq!(n, 6, "fixtures");
}

//! The OpenCV camera-file readers on files OpenCV itself wrote (`cv2.FileStorage`, committed
//! under calib-data/cameras/ by `make_fixtures.py`), checked against what OpenCV reads back
//! from the same files (calib-data/cameras/expected.json):
//! * `K`/`D` key names and a file without image size read (the size then required where the
//!   camera is used, with an error saying so);
//! * 14 coefficients with τx = τy = 0 read as opencv12; non-zero τx, τy are an error naming
//!   them;
//! * an unnamed 4-coefficient file is an error asking for the model, and reads with a model
//!   hint (kb4 or opencv4), never silently as opencv4;
//! * FileStorage XML reads the same nodes (other elements, nested or long, skipped).

use std::path::{Path, PathBuf};

use obscura::formats::opencv_xml::{parse_opencv_xml, parse_opencv_xml_with};
use obscura::formats::opencv_yaml::{parse_opencv_yaml, parse_opencv_yaml_with, to_yaml};
use obscura_core::camera::distortion::LensModel;
use serde_json::Value;

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../calib-data/cameras")
}

fn text(name: &str) -> (String, PathBuf) {
    let p = dir().join(name);
    (std::fs::read_to_string(&p).expect("fixture"), p)
}

/// What OpenCV read back from `name`: the matrix `key`, flattened.
fn opencv_read(name: &str, key: &str) -> Vec<f64> {
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(dir().join("expected.json")).expect("json"))
            .expect("expected.json");
    doc[name][key]
        .as_array()
        .unwrap_or_else(|| panic!("{name}: {key}"))
        .iter()
        .flat_map(|row| {
            row.as_array()
                .expect("row")
                .iter()
                .map(|v| v.as_f64().expect("number"))
        })
        .collect()
}

/// (fx, fy, cx, cy, skew) from a flattened 3×3 matrix.
fn pinhole(k: &[f64]) -> [f64; 5] {
    [k[0], k[4], k[2], k[5], k[1]]
}

#[test]
fn k_and_d_without_image_size() {
    let (t, p) = text("opencv-kd-nosize.yaml");
    let e = parse_opencv_yaml(&t, &p).unwrap_err().to_string();
    assert!(
        e.contains("image_width: missing") && e.contains("image size is needed"),
        "{e}"
    );
    let cam = parse_opencv_yaml_with(&t, &p, None).expect("reads without a size");
    assert_eq!(cam.image_size, None);
    assert_eq!(cam.model, LensModel::OpenCv5);
    assert_eq!(
        cam.pinhole,
        pinhole(&opencv_read("opencv-kd-nosize.yaml", "K"))
    );
    assert_eq!(cam.distortion, opencv_read("opencv-kd-nosize.yaml", "D"));
    let file = cam.with_image_size(Some([640, 480])).expect("with a size");
    assert_eq!(file.image_size, [640, 480]);
}

#[test]
fn fourteen_coefficients_read_when_the_tilt_is_zero() {
    let (t, p) = text("opencv-14.yaml");
    let cam = parse_opencv_yaml(&t, &p).expect("14 with zero tilt");
    let d = opencv_read("opencv-14.yaml", "distortion_coefficients");
    assert_eq!(d.len(), 14);
    assert_eq!(cam.model, LensModel::OpenCv12);
    assert_eq!(cam.distortion, d[..12]);
    let (t, p) = text("opencv-14-tilted.yaml");
    let e = parse_opencv_yaml(&t, &p).unwrap_err().to_string();
    assert!(e.contains("τx = 0.001") && e.contains("τy = -0.002"), "{e}");
    // Extra zeros beyond a smaller model are dropped; non-zero ones are named.
    let (t, p) = text("opencv-14.yaml");
    let e = parse_opencv_yaml_with(&t, &p, Some(LensModel::OpenCv5)).unwrap_err();
    assert!(e.to_string().contains("k4 = 0.01"), "{e}");
}

#[test]
fn an_unnamed_four_coefficient_file_needs_the_model() {
    for (name, parse) in [
        (
            "fisheye-unnamed.yaml",
            parse_opencv_yaml_with as fn(&str, &Path, Option<LensModel>) -> _,
        ),
        ("fisheye-unnamed.xml", parse_opencv_xml_with),
    ] {
        let (t, p) = text(name);
        let e = parse(&t, &p, None).unwrap_err().to_string();
        assert!(
            e.contains("4 coefficients and no model name") && e.contains("--model kb4"),
            "{e}"
        );
        let d = opencv_read(name, "D");
        let kb4 = parse(&t, &p, Some(LensModel::KannalaBrandt4)).expect("kb4 hint");
        assert_eq!(
            (kb4.model, &kb4.distortion),
            (LensModel::KannalaBrandt4, &d)
        );
        assert_eq!(kb4.pinhole, pinhole(&opencv_read(name, "K")));
        let cv4 = parse(&t, &p, Some(LensModel::OpenCv4)).expect("opencv4 hint");
        assert_eq!(cv4.model, LensModel::OpenCv4);
    }
    // A hint that contradicts the file's own model name is refused.
    let (t, p) = text("opencv-14.yaml");
    let own = to_yaml(&parse_opencv_yaml(&t, &p).expect("reads"));
    let e = parse_opencv_yaml_with(&own, &p, Some(LensModel::KannalaBrandt4)).unwrap_err();
    assert!(
        e.to_string().contains("the file's lens model is opencv12"),
        "{e}"
    );
}

#[test]
fn filestorage_xml_reads_the_same_camera() {
    let (t, p) = text("opencv5.xml");
    let cam = parse_opencv_xml(&t, &p).expect("xml");
    assert_eq!(cam.model, LensModel::OpenCv5);
    assert_eq!(cam.image_size, [640, 480]);
    assert_eq!(
        cam.pinhole,
        pinhole(&opencv_read("opencv5.xml", "camera_matrix"))
    );
    assert_eq!(
        cam.distortion,
        opencv_read("opencv5.xml", "distortion_coefficients")
    );
    assert_eq!(cam.rms_px, Some(0.1586));
    // The same camera as YAML reads the same.
    let back = parse_opencv_yaml(&to_yaml(&cam), &p).expect("yaml");
    assert_eq!(back, cam);
    // Errors name the line and the element.
    let bad = t.replace("<cols>5</cols>", "<cols>6</cols>");
    let e = parse_opencv_xml(&bad, &p).unwrap_err().to_string();
    assert!(
        e.contains("distortion_coefficients: data: 5 numbers for a 1x6 matrix"),
        "{e}"
    );
    let e = parse_opencv_xml(&t.replace("</opencv_storage>", ""), &p).unwrap_err();
    assert!(e.to_string().contains("no </opencv_storage>"), "{e}");
}

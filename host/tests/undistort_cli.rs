//! `obscura undistort` and `obscura map` as a user runs them: outputs and the output camera,
//! bad inputs (exit 3, nothing written), existing outputs (exit 6), and the map formats read
//! back; the ROS `camera_info` format's round trip.

use std::path::Path;
use std::process::Command;

use obscura::formats::camera_json::{CameraFile, parse_camera, to_json};
use obscura::formats::ros_yaml::{parse_ros_yaml, to_ros_yaml};
use obscura_core::camera::distortion::LensModel;
use obscura_core::remap::{CompactMap, SourceNode, node_grid};

fn workspace() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn obscura(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_obscura"))
        .args(args)
        .current_dir(workspace())
        .output()
        .expect("run obscura")
}

/// The demo-like barrel camera of the bundled photos' size (640×480).
fn camera(size: [usize; 2]) -> CameraFile {
    CameraFile {
        model: LensModel::OpenCv5,
        image_size: size,
        pinhole: [537.8, 537.2, 327.2, 249.1, 0.0],
        distortion: vec![-0.296, 0.143, -5.9e-4, 4.5e-4, -0.0597],
        stddev: None,
        rms_px: None,
    }
}

#[test]
fn undistort_writes_images_and_the_output_camera_and_refuses_bad_input() {
    let tmp = tempfile::tempdir().unwrap();
    let s = |p: &Path| p.to_str().unwrap().to_owned();
    let cam = tmp.path().join("cam.json");
    std::fs::write(&cam, to_json(&camera([640, 480]))).unwrap();
    let out = tmp.path().join("out");
    let photo = "calib-data/photos/opencv-right/right01.jpg";
    let r = obscura(&[
        "undistort",
        photo,
        "--camera",
        &s(&cam),
        "--out",
        &s(&out),
        "--balance",
        "0.5",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let written = image::open(out.join("right01.jpg")).unwrap();
    assert_eq!((written.width(), written.height()), (640, 480));
    let target =
        parse_camera(&std::fs::read_to_string(out.join("undistorted_camera.json")).unwrap())
            .unwrap();
    assert_eq!(target.model, LensModel::Pinhole);
    assert!(target.distortion.is_empty());
    // Balance 0.5 lies between balance 0 (zoomed in: larger f) and 1 (zoomed out).
    let f_at = |b: &str| {
        let dir = tmp.path().join(format!("b{b}"));
        let r = obscura(&[
            "undistort",
            photo,
            "--camera",
            &s(&cam),
            "--out",
            &s(&dir),
            "--balance",
            b,
            "-q",
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        parse_camera(&std::fs::read_to_string(dir.join("undistorted_camera.json")).unwrap())
            .unwrap()
            .pinhole[0]
    };
    let (f0, f1) = (f_at("0"), f_at("1"));
    assert!(
        f0 > target.pinhole[0] && target.pinhole[0] > f1,
        "{f0} {} {f1}",
        target.pinhole[0]
    );
    // Again without --force: exit 6, the output untouched.
    let before = std::fs::read(out.join("right01.jpg")).unwrap();
    let r = obscura(&["undistort", photo, "--camera", &s(&cam), "--out", &s(&out)]);
    assert_eq!(
        r.status.code(),
        Some(6),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    assert_eq!(std::fs::read(out.join("right01.jpg")).unwrap(), before);
    // A camera for another image size: exit 3 naming both sizes, nothing written.
    let other = tmp.path().join("other.json");
    std::fs::write(&other, to_json(&camera([1280, 960]))).unwrap();
    let out2 = tmp.path().join("out2");
    let r = obscura(&[
        "undistort",
        photo,
        "--camera",
        &s(&other),
        "--out",
        &s(&out2),
    ]);
    assert_eq!(r.status.code(), Some(3));
    let msg = String::from_utf8_lossy(&r.stderr);
    assert!(msg.contains("640x480") && msg.contains("1280x960"), "{msg}");
    assert_eq!(std::fs::read_dir(&out2).map(|d| d.count()).unwrap_or(0), 0);
    // Options out of range: exit 2.
    for bad in [["--balance", "1.5"], ["--size", "10"], ["--fov", "190"]] {
        let r = obscura(&[
            "undistort",
            photo,
            "--camera",
            &s(&cam),
            "--out",
            &s(&out2),
            bad[0],
            bad[1],
        ]);
        assert_eq!(
            r.status.code(),
            Some(2),
            "{bad:?}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
    }
    // A camera file that is not one: exit 3.
    let r = obscura(&["undistort", photo, "--camera", photo, "--out", &s(&out2)]);
    assert_eq!(
        r.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
}

#[test]
fn map_formats_hold_the_nodes_and_state_their_error() {
    let tmp = tempfile::tempdir().unwrap();
    let s = |p: &Path| p.to_str().unwrap().to_owned();
    let cam = tmp.path().join("cam.json");
    std::fs::write(&cam, to_json(&camera([640, 480]))).unwrap();
    let bin = tmp.path().join("map.bin");
    let r = obscura(&[
        "map",
        "--camera",
        &s(&cam),
        "--step",
        "16",
        "--format",
        "bin",
        "--out",
        &s(&bin),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(
        stderr.contains("worst") && stderr.contains("RMS"),
        "{stderr}"
    );
    let b = std::fs::read(&bin).unwrap();
    assert_eq!(&b[..8], b"OBSCMAP1");
    let word = |i: usize| u32::from_le_bytes(b[8 + 4 * i..12 + 4 * i].try_into().unwrap());
    let (w, h, k, n) = (word(0), word(1), word(2), word(3));
    assert_eq!((w, h, k), (640, 480, 4));
    assert_eq!(node_grid(w, h, k).map(|(c, r)| c * r), Some(n));
    let nodes: Vec<SourceNode> = b[24..]
        .chunks_exact(8)
        .map(|c| SourceNode {
            u: i32::from_le_bytes(c[..4].try_into().unwrap()),
            v: i32::from_le_bytes(c[4..].try_into().unwrap()),
        })
        .collect();
    assert_eq!(nodes.len(), n as usize);
    let map = CompactMap::try_new(&nodes, w, h, k).unwrap();
    assert_eq!(map.nodes().len(), n as usize);
    // The centre node of a camera whose new K is the balance-0 one maps near the source
    // centre; every node has a source for this barrel lens.
    assert!(nodes.iter().all(|n| n.is_some()));
    for format in ["c", "rust"] {
        let path = tmp.path().join(format!("map.{format}"));
        let r = obscura(&[
            "map",
            "--camera",
            &s(&cam),
            "--step",
            "16",
            "--format",
            format,
            "--out",
            &s(&path),
        ]);
        assert!(r.status.success());
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("interpolation error"), "{format}");
        let first = nodes[0];
        assert!(
            text.contains(&format!("{}", first.u)),
            "{format}: node 0 missing"
        );
    }
    let r = obscura(&[
        "map",
        "--camera",
        &s(&cam),
        "--step",
        "12",
        "--format",
        "c",
        "--out",
        &s(&tmp.path().join("x.h")),
    ]);
    assert_eq!(r.status.code(), Some(2));
}

#[test]
fn ros_camera_info_round_trips_bit_for_bit() {
    for c in [
        camera([640, 480]),
        CameraFile {
            model: LensModel::KannalaBrandt4,
            image_size: [800, 503],
            pinhole: [290.050152, 289.392837, 399.938345, 273.885669, 0.0],
            distortion: vec![0.1, -0.02, 1e-3, -1e-17],
            stddev: None,
            rms_px: None,
        },
        CameraFile {
            model: LensModel::OpenCv8,
            image_size: [1, 1],
            pinhole: [1e-3, 1e6, -5.0, 0.0, 0.25],
            distortion: vec![0.1, -0.2, 0.0, 1e-300, 3.0, -4.0, 5.0, 6.5],
            stddev: None,
            rms_px: None,
        },
    ] {
        let text = to_ros_yaml(&c, "cam");
        let back = parse_ros_yaml(&text, "x.yaml".as_ref()).unwrap();
        assert_eq!(back, c, "{text}");
    }
    // Bad files: each names the line and key.
    let good = to_ros_yaml(&camera([640, 480]), "cam");
    for (bad, key) in [
        (good.replace("plumb_bob", "plumb"), "distortion_model"),
        (
            good.replace("image_width: 640", "image_width: 0"),
            "image_width",
        ),
        (
            good.replace("cols: 5", "cols: 4"),
            "distortion_coefficients",
        ),
        (
            good.replace("camera_name: cam\n", "camera_name: cam\nextra: 1\n"),
            "extra",
        ),
        (
            good.replace("0.0, 0.0, 1.0]\ndistortion", "0.0, 0.0, 2.0]\ndistortion"),
            "camera_matrix",
        ),
    ] {
        let e = parse_ros_yaml(&bad, "x.yaml".as_ref())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("x.yaml:") && e.contains(key), "{key}: {e}");
    }
}

#[test]
fn calibrate_writes_ros_camera_info_that_reads_back_as_its_camera() {
    let tmp = tempfile::tempdir().unwrap();
    let s = |p: &Path| p.to_str().unwrap().to_owned();
    let (json, ros) = (tmp.path().join("c.json"), tmp.path().join("ost.yaml"));
    let r = obscura(&[
        "calibrate",
        "--corners",
        "calib-data/calibrate/right_corners.json",
        "--square",
        "1",
        "--out",
        &s(&json),
        "--ros-yaml",
        &s(&ros),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let from_json = parse_camera(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let from_ros = obscura::formats::ros_yaml::read_ros_yaml(&ros).unwrap();
    assert_eq!(from_ros.model, from_json.model);
    assert_eq!(from_ros.pinhole, from_json.pinhole);
    assert_eq!(from_ros.distortion, from_json.distortion);
    // A model ROS cannot name is a usage error.
    let r = obscura(&[
        "calibrate",
        "--corners",
        "calib-data/calibrate/right_corners.json",
        "--square",
        "1",
        "--model",
        "opencv12",
        "--ros-yaml",
        &s(&tmp.path().join("x.yaml")),
    ]);
    assert_eq!(
        r.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    assert!(!tmp.path().join("x.yaml").exists());
}

#[test]
fn an_opencv_file_without_size_or_model_reads_with_the_images_size_and_a_model_hint() {
    let tmp = tempfile::tempdir().unwrap();
    let s = |p: &Path| p.to_str().unwrap().to_owned();
    let yaml = tmp.path().join("fisheye.yaml");
    // cv::fisheye's output as a user often saves it: K and D, no size, no model name.
    std::fs::write(
        &yaml,
        "%YAML:1.0\n---\nK: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 300., 0., 319.5, 0., 300., 239.5, 0., 0., 1. ]\n\
         D: !!opencv-matrix\n   rows: 4\n   cols: 1\n   dt: d\n   data: [ 0.05, -0.01, 0.002, -0.0003 ]\n",
    )
    .unwrap();
    let photo = "calib-data/photos/opencv-right/right01.jpg";
    let out = tmp.path().join("out");
    let r = obscura(&[
        "undistort",
        photo,
        "--camera",
        &s(&yaml),
        "--out",
        &s(&out),
        "--fov",
        "90",
    ]);
    assert_eq!(
        r.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let msg = String::from_utf8_lossy(&r.stderr);
    assert!(msg.contains("model"), "{msg}");
    let r = obscura(&[
        "undistort",
        photo,
        "--camera",
        &s(&yaml),
        "--camera-model",
        "kb4",
        "--out",
        &s(&out),
        "--fov",
        "90",
        "-q",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(out.join("right01.jpg").exists());
}

//! The outputs of a calibration: the --json document, Obscura's camera file (with its reader),
//! OpenCV FileStorage YAML (loaded by cv2.FileStorage) and mrcal's .cameramodel (loaded by
//! mrcal.cameramodel).

mod calibrate_common;

use calibrate_common::{floats, python_has};
use obscura::calibrate::synthetic::{Scene, SceneOptions};
use obscura::calibrate::{CalibrationOptions, calibrate, output};
use obscura::formats::camera_json::{CameraFile, parse_camera, to_json};
use obscura::formats::{cameramodel, opencv_yaml};
use obscura_core::camera::distortion::LensModel;
use serde_json::Value;

fn calibration(model: LensModel) -> obscura::calibrate::Calibration {
    let s = Scene::generate(&SceneOptions {
        model,
        views: 10,
        noise_px: 0.2,
        ..SceneOptions::default()
    })
    .unwrap();
    calibrate(
        &s.observations,
        &CalibrationOptions {
            model,
            ..CalibrationOptions::default()
        },
    )
    .unwrap()
}

#[test]
fn json_document_has_the_required_fields() {
    let cal = calibration(LensModel::OpenCv5);
    let doc: Value = serde_json::from_str(&output::to_json(&cal)).unwrap();
    assert_eq!(doc["model"], "opencv5");
    assert_eq!(doc["image_size"], serde_json::json!([1280, 960]));
    for (k, v) in [
        ("fx", cal.fx()),
        ("fy", cal.fy()),
        ("cx", cal.cx()),
        ("cy", cal.cy()),
        ("skew", cal.skew()),
    ] {
        assert_eq!(doc[k].as_f64(), Some(v), "{k}");
        assert!(doc["stddev"][k].as_f64().is_some(), "stddev.{k}");
    }
    assert_eq!(floats(&doc["distortion"]), cal.distortion());
    assert_eq!(
        floats(&doc["stddev"]["distortion"]),
        cal.distortion_stddev()
    );
    assert_eq!(doc["rms_px"].as_f64(), Some(cal.rms_px));
    let views = doc["views"].as_array().unwrap();
    assert_eq!(views.len(), 10);
    for (v, r) in views.iter().zip(&cal.views) {
        assert_eq!(v["image"], r.image.as_str());
        assert_eq!(v["rms_px"].as_f64(), Some(r.rms_px));
        assert_eq!(floats(&v["rvec"]), r.rvec);
        assert_eq!(floats(&v["tvec"]), r.tvec);
        assert_eq!(v["n_corners"], 54);
    }
    assert!(doc["outliers"].as_array().unwrap().is_empty());
    assert_eq!(doc["skew"], 0.0);
    assert_eq!(doc["stddev"]["skew"], 0.0);
    assert!(doc["solver"]["status"].is_string());
    assert!(doc["correlation"]["max_abs_fx_tz"].as_f64().unwrap() < 1.0);
    let text = output::to_text(&cal);
    assert!(text.contains("RMS") && text.contains("fx ="));
}

#[test]
fn camera_file_round_trips_and_rejects_bad_input() {
    for model in [
        LensModel::OpenCv5,
        LensModel::OpenCv12,
        LensModel::KannalaBrandt4,
    ] {
        let cal = calibration(model);
        let cam = CameraFile::from_calibration(&cal);
        let text = to_json(&cam);
        let back = parse_camera(&text).unwrap();
        assert_eq!(back, cam, "{model}: exact round trip");
        assert!(back.pinhole().is_ok() && back.distortion().is_ok());
        let bad = [
            text.replace("\"fx\"", "\"focal\""),
            text.replace("\"obscura-camera\"", "\"other\""),
            text.replacen(&format!("{}", cam.pinhole[0]), "-1.0", 1),
            text.replace("\"version\": 1", "\"version\": 2"),
        ];
        for b in &bad {
            assert!(parse_camera(b).is_err(), "accepted: {b}");
        }
    }
    let mut cam = CameraFile::from_calibration(&calibration(LensModel::OpenCv5));
    cam.distortion.pop();
    let e = parse_camera(&to_json(&cam)).unwrap_err();
    assert!(e.to_string().contains("distortion"), "{e}");
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("obscura-calibrate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
#[cfg_attr(
    not(feature = "python-opencv"),
    ignore = "needs /usr/bin/python3 with cv2 (python3-opencv): tests/run-all.sh installs it and runs this test (feature python-opencv)"
)]
fn opencv_yaml_loads_in_cv2_filestorage() {
    assert!(python_has("cv2"), "/usr/bin/python3 with cv2 is required");
    for model in [
        LensModel::OpenCv5,
        LensModel::OpenCv8,
        LensModel::KannalaBrandt4,
    ] {
        let cal = calibration(model);
        let cam = CameraFile::from_calibration(&cal);
        let path = temp(&format!("{model}.yaml"));
        std::fs::write(&path, opencv_yaml::to_yaml(&cam)).unwrap();
        let script = format!(
            "import cv2, json\nfs = cv2.FileStorage({:?}, cv2.FILE_STORAGE_READ)\n\
             k = fs.getNode('camera_matrix').mat(); d = fs.getNode('distortion_coefficients').mat()\n\
             print(json.dumps({{'k': k.tolist(), 'd': d.ravel().tolist(), 'shape': list(d.shape), \
             'w': int(fs.getNode('image_width').real()), 'model': fs.getNode('distortion_model').string()}}))",
            path.display().to_string()
        );
        let out = std::process::Command::new("/usr/bin/python3")
            .args(["-c", &script])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        let k = &v["k"];
        assert_eq!(k[0][0].as_f64(), Some(cal.fx()));
        assert_eq!(k[1][1].as_f64(), Some(cal.fy()));
        assert_eq!(k[0][2].as_f64(), Some(cal.cx()));
        assert_eq!(k[1][2].as_f64(), Some(cal.cy()));
        assert_eq!(k[2][2].as_f64(), Some(1.0));
        assert_eq!(
            floats(&v["d"]),
            cal.distortion(),
            "{model}: coefficients read back exactly"
        );
        assert_eq!(v["w"], 1280);
        let fisheye = model == LensModel::KannalaBrandt4;
        assert_eq!(v["model"], if fisheye { "fisheye" } else { "opencv" });
        let n = cal.distortion().len() as u64;
        assert_eq!(
            v["shape"],
            if fisheye {
                serde_json::json!([n, 1])
            } else {
                serde_json::json!([1, n])
            }
        );
    }
}

/// The four models mrcal shares with Obscura.
const MRCAL_MODELS: [LensModel; 4] = [
    LensModel::OpenCv4,
    LensModel::OpenCv5,
    LensModel::OpenCv8,
    LensModel::OpenCv12,
];

#[test]
fn mrcal_cameramodel_text_has_the_extrinsics_and_refuses_kb4() {
    let kb = CameraFile::from_calibration(&calibration(LensModel::KannalaBrandt4));
    assert!(
        cameramodel::to_cameramodel(&kb).is_err(),
        "mrcal has no kb4"
    );
    for model in MRCAL_MODELS {
        let cam = CameraFile::from_calibration(&calibration(model));
        let text = cameramodel::to_cameramodel(&cam).unwrap();
        assert!(text.contains("'extrinsics'") && text.contains("'rt_cam_ref'"));
    }
}

#[test]
#[cfg_attr(
    not(feature = "mrcal"),
    ignore = "needs the mrcal Python module (python3-mrcal): tests/run-all.sh installs it and runs this test (feature mrcal)"
)]
fn mrcal_cameramodel_loads_in_mrcal() {
    assert!(
        python_has("mrcal"),
        "/usr/bin/python3 with the mrcal module is required (Debian: python3-mrcal)"
    );
    for model in MRCAL_MODELS {
        let cal = calibration(model);
        let cam = CameraFile::from_calibration(&cal);
        let text = cameramodel::to_cameramodel(&cam).unwrap();
        let path = temp(&format!("{model}.cameramodel"));
        std::fs::write(&path, &text).unwrap();
        let script = format!(
            "import mrcal, json\nm = mrcal.cameramodel({:?})\nl, i = m.intrinsics()\n\
             print(json.dumps({{'lensmodel': l, 'intrinsics': list(map(float, i)), \
             'imagersize': list(map(int, m.imagersize()))}}))",
            path.display().to_string()
        );
        let out = std::process::Command::new("/usr/bin/python3")
            .args(["-c", &script])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{model}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        eprintln!("mrcal loaded {}: {}", v["lensmodel"], v["intrinsics"]);
        assert_eq!(v["lensmodel"], model.mrcal_name().unwrap());
        let mut expected = vec![cal.fx(), cal.fy(), cal.cx(), cal.cy()];
        expected.extend_from_slice(cal.distortion());
        assert_eq!(floats(&v["intrinsics"]), expected);
        assert_eq!(v["imagersize"], serde_json::json!([1280, 960]));
    }
}

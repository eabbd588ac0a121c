//! ROS `camera_info` YAML (`--ros-yaml`): the calibration file of ROS's
//! `camera_calibration_parsers` (`ost.yaml` of the ROS camera calibrator, loaded by
//! `camera_info_manager`).
//!
//! # Layout
//! ```text
//! image_width: 800
//! image_height: 503
//! camera_name: narrow_stereo
//! camera_matrix:            K, row-major
//!   rows: 3
//!   cols: 3
//!   data: [fx, skew, cx, 0, fy, cy, 0, 0, 1]
//! distortion_model: plumb_bob
//! distortion_coefficients:
//!   rows: 1
//!   cols: 5
//!   data: [k1, k2, p1, p2, k3]
//! rectification_matrix:     R (identity for a monocular camera)
//!   rows: 3
//!   cols: 3
//!   data: [...]
//! projection_matrix:        P = [K′ | 0] (the rectified camera)
//!   rows: 3
//!   cols: 4
//!   data: [...]
//! ```
//! Distortion models: `plumb_bob` (4 or 5 coefficients: Obscura's `opencv4` / `opencv5`),
//! `rational_polynomial` (8: `opencv8`), `equidistant` or `fisheye` (4: `kannala_brandt4`,
//! OpenCV's `cv::fisheye`). Pixel coordinates are OpenCV's, as Obscura's.
//!
//! The writer writes K and D, R = I and P = [K | 0] (a monocular camera), numbers in their
//! shortest round-trip form, so a file read back gives the same camera bit for bit. The reader
//! takes this layout as `camera_calibration_parsers` writes it (matrix data on one line or
//! several, comments after `#`), and refuses anything else with the file, line and key: a
//! missing or repeated key, a matrix whose `rows × cols` is not its data count or the shape
//! the key needs, an unknown distortion model or a coefficient count it does not have, and a
//! K whose bottom row is not (0, 0, 1) or whose lower-left entry is not 0.
//!
//! ```
//! use obscura::formats::ros_yaml::{parse_ros_yaml, to_ros_yaml};
//! use obscura::formats::camera_json::CameraFile;
//! use obscura_core::camera::distortion::LensModel;
//! let cam = CameraFile {
//!     model: LensModel::OpenCv5,
//!     image_size: [640, 480],
//!     pinhole: [537.8, 537.2, 327.2, 249.1, 0.0],
//!     distortion: vec![-0.296, 0.143, -5.9e-4, 4.5e-4, -0.0597],
//!     stddev: None,
//!     rms_px: None,
//! };
//! let text = to_ros_yaml(&cam, "left");
//! assert!(text.contains("distortion_model: plumb_bob"));
//! assert_eq!(parse_ros_yaml(&text, "ost.yaml".as_ref()).unwrap(), cam);
//! let bad = text.replace("cols: 5", "cols: 4");
//! let e = parse_ros_yaml(&bad, "ost.yaml".as_ref()).unwrap_err().to_string();
//! assert!(e.starts_with("ost.yaml:"), "{e}");
//! ```

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use obscura_core::camera::distortion::LensModel;

use super::camera_file::{CameraReadError, read_text, validated};
use super::camera_json::CameraFile;

type R<T> = Result<T, CameraReadError>;

/// The ROS name of a model and Obscura's models for it (by coefficient count).
const MODELS: [(&str, &[(usize, LensModel)]); 4] = [
    (
        "plumb_bob",
        &[(4, LensModel::OpenCv4), (5, LensModel::OpenCv5)],
    ),
    ("rational_polynomial", &[(8, LensModel::OpenCv8)]),
    ("equidistant", &[(4, LensModel::KannalaBrandt4)]),
    ("fisheye", &[(4, LensModel::KannalaBrandt4)]),
];

/// The ROS distortion model name of `model`, or `None` if ROS has none (`opencv12`, pinhole).
#[must_use]
pub fn ros_model_name(model: LensModel) -> Option<&'static str> {
    match model {
        LensModel::OpenCv4 | LensModel::OpenCv5 => Some("plumb_bob"),
        LensModel::OpenCv8 => Some("rational_polynomial"),
        LensModel::KannalaBrandt4 => Some("equidistant"),
        _ => None,
    }
}

/// A number in its shortest round-trip form (`{:?}` of f64: `537.8`, `-0.00059`, `1e-12`).
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn matrix(out: &mut String, key: &str, rows: usize, cols: usize, data: &[f64]) {
    let data: Vec<String> = data.iter().map(|&x| num(x)).collect();
    let _ = writeln!(
        out,
        "{key}:\n  rows: {rows}\n  cols: {cols}\n  data: [{}]",
        data.join(", ")
    );
}

/// Serialises `camera` as `camera_info` YAML named `camera_name`. A model ROS has no name
/// for (`opencv12`) is written as `rational_polynomial` with its first 8 coefficients only if
/// the others are zero; otherwise the caller must not ask (see [`ros_model_name`]): such a
/// model is written under its Obscura name, which ROS's parsers will not recognise.
#[must_use]
pub fn to_ros_yaml(camera: &CameraFile, camera_name: &str) -> String {
    let [fx, fy, cx, cy, skew] = camera.pinhole;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "image_width: {}\nimage_height: {}\ncamera_name: {camera_name}",
        camera.image_size[0], camera.image_size[1]
    );
    matrix(
        &mut s,
        "camera_matrix",
        3,
        3,
        &[fx, skew, cx, 0.0, fy, cy, 0.0, 0.0, 1.0],
    );
    let name = ros_model_name(camera.model).unwrap_or(camera.model.name());
    let _ = writeln!(s, "distortion_model: {name}");
    matrix(
        &mut s,
        "distortion_coefficients",
        1,
        camera.distortion.len(),
        &camera.distortion,
    );
    matrix(
        &mut s,
        "rectification_matrix",
        3,
        3,
        &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    );
    matrix(
        &mut s,
        "projection_matrix",
        3,
        4,
        &[fx, skew, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0],
    );
    s
}

/// Reads a `camera_info` YAML file.
///
/// # Errors
/// [`CameraReadError`] naming the file, the line and key, and the problem.
pub fn read_ros_yaml(path: &Path) -> R<CameraFile> {
    parse_ros_yaml(&read_text(path)?, path)
}

/// A value of the file: a scalar, or a matrix block.
#[derive(Debug)]
enum Value {
    Scalar(String),
    Matrix {
        rows: usize,
        cols: usize,
        data: Vec<f64>,
    },
}

/// `true` if `text` looks like a ROS `camera_info` file (it has a `camera_matrix:` key and no
/// OpenCV `%YAML` directive), for readers that choose the format by content.
#[must_use]
pub fn looks_like_ros(text: &str) -> bool {
    !text.trim_start().starts_with("%YAML")
        && text
            .lines()
            .any(|l| l.trim_start().starts_with("camera_matrix:"))
}

/// Parses `camera_info` YAML text; `file` names it in errors.
///
/// # Errors
/// As [`read_ros_yaml`].
pub fn parse_ros_yaml(text: &str, file: &Path) -> R<CameraFile> {
    let err = |line: usize, key: &str, problem: String| {
        CameraReadError::new(file, Some(line), key, problem)
    };
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").trim_end()))
        .filter(|(_, l)| !l.trim().is_empty())
        .collect();
    let mut values: BTreeMap<String, (usize, Value)> = BTreeMap::new();
    let mut k = 0;
    while let Some(&(line, l)) = lines.get(k) {
        k += 1;
        if l.starts_with(' ') || l.starts_with('\t') {
            return Err(err(line, "", "indented line outside a matrix block".into()));
        }
        let Some((key, rest)) = l.split_once(':') else {
            return Err(err(line, "", format!("expected `key: value`, found {l:?}")));
        };
        let (key, rest) = (key.trim(), rest.trim());
        let value = if rest.is_empty() {
            // A matrix block: rows, cols, data (its list may continue on further lines).
            let mut fields: BTreeMap<&str, (usize, String)> = BTreeMap::new();
            while let Some(&(l2, sub)) = lines.get(k) {
                if !sub.starts_with(' ') {
                    break;
                }
                k += 1;
                let Some((name, v)) = sub.trim().split_once(':') else {
                    return Err(err(
                        l2,
                        key,
                        format!("expected `name: value`, found {sub:?}"),
                    ));
                };
                let mut v = v.trim().to_owned();
                if name.trim() == "data" {
                    while !v.ends_with(']') {
                        let Some(&(_, more)) = lines.get(k) else {
                            return Err(err(l2, key, "data: unterminated list".into()));
                        };
                        k += 1;
                        v.push(' ');
                        v.push_str(more.trim());
                    }
                }
                if fields.insert(name.trim(), (l2, v)).is_some() {
                    return Err(err(l2, key, format!("{} given twice", name.trim())));
                }
            }
            let get = |name: &str| {
                fields
                    .get(name)
                    .ok_or_else(|| err(line, key, format!("missing {name}")))
            };
            let count = |name: &str| -> R<usize> {
                let (l2, v) = get(name)?;
                v.parse()
                    .map_err(|_| err(*l2, key, format!("{name}: expected a count, found {v:?}")))
            };
            let (rows, cols) = (count("rows")?, count("cols")?);
            let (l2, v) = get("data")?;
            let inner = v
                .strip_prefix('[')
                .and_then(|v| v.strip_suffix(']'))
                .ok_or_else(|| err(*l2, key, "data: expected [a, b, …]".into()))?;
            let data = inner
                .split(',')
                .map(str::trim)
                .filter(|t| !t.is_empty())
                .map(|t| {
                    t.parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| err(*l2, key, format!("data: {t:?} is not a finite number")))
                })
                .collect::<R<Vec<f64>>>()?;
            if rows.checked_mul(cols) != Some(data.len()) {
                return Err(err(
                    *l2,
                    key,
                    format!("{rows}×{cols} matrix with {} data entries", data.len()),
                ));
            }
            if let Some(extra) = fields
                .keys()
                .find(|n| !["rows", "cols", "data"].contains(n))
            {
                return Err(err(line, key, format!("unknown field {extra}")));
            }
            Value::Matrix { rows, cols, data }
        } else {
            Value::Scalar(rest.trim_matches(|c| c == '"' || c == '\'').to_owned())
        };
        if values.insert(key.to_owned(), (line, value)).is_some() {
            return Err(err(line, key, "given twice".into()));
        }
    }
    const KEYS: [&str; 8] = [
        "image_width",
        "image_height",
        "camera_name",
        "camera_matrix",
        "distortion_model",
        "distortion_coefficients",
        "rectification_matrix",
        "projection_matrix",
    ];
    if let Some((key, (line, _))) = values.iter().find(|(k, _)| !KEYS.contains(&k.as_str())) {
        return Err(err(*line, key, "unknown key".into()));
    }
    let whole = |key: &str, problem: String| CameraReadError::new(file, None, key, problem);
    let scalar = |key: &str| -> R<(usize, &str)> {
        match values.get(key) {
            Some((l, Value::Scalar(s))) => Ok((*l, s.as_str())),
            Some((l, Value::Matrix { .. })) => Err(err(*l, key, "expected a value".into())),
            None => Err(whole(key, "missing".into())),
        }
    };
    let size = |key: &str| -> R<usize> {
        let (l, s) = scalar(key)?;
        s.parse::<usize>()
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| err(l, key, format!("expected an integer ≥ 1, found {s:?}")))
    };
    let image_size = [size("image_width")?, size("image_height")?];
    let mat = |key: &str, shape: Option<(usize, usize)>| -> R<Option<(usize, Vec<f64>)>> {
        match values.get(key) {
            Some((l, Value::Matrix { rows, cols, data })) => {
                if let Some((r, c)) = shape
                    && (r, c) != (*rows, *cols)
                {
                    return Err(err(
                        *l,
                        key,
                        format!("expected {r}×{c}, found {rows}×{cols}"),
                    ));
                }
                Ok(Some((*l, data.clone())))
            }
            Some((l, Value::Scalar(_))) => Err(err(*l, key, "expected a matrix block".into())),
            None => Ok(None),
        }
    };
    let Some((kl, kd)) = mat("camera_matrix", Some((3, 3)))? else {
        return Err(whole("camera_matrix", "missing".into()));
    };
    if kd[3] != 0.0 || kd[6] != 0.0 || kd[7] != 0.0 || kd[8] != 1.0 {
        return Err(err(
            kl,
            "camera_matrix",
            "expected [fx, skew, cx, 0, fy, cy, 0, 0, 1]".into(),
        ));
    }
    let (ml, model_name) = scalar("distortion_model")?;
    let Some((dl, d)) = mat("distortion_coefficients", None)? else {
        return Err(whole("distortion_coefficients", "missing".into()));
    };
    if let Some((l, Value::Matrix { rows, cols, .. })) = values.get("distortion_coefficients")
        && *rows != 1
        && *cols != 1
    {
        return Err(err(
            *l,
            "distortion_coefficients",
            format!("expected a 1×n vector, found {rows}×{cols}"),
        ));
    }
    let Some((_, counts)) = MODELS.iter().find(|(n, _)| *n == model_name) else {
        let known: Vec<&str> = MODELS.iter().map(|(n, _)| *n).collect();
        return Err(err(
            ml,
            "distortion_model",
            format!("unknown model {model_name:?} (known: {})", known.join(", ")),
        ));
    };
    let Some(&(_, model)) = counts.iter().find(|(n, _)| *n == d.len()) else {
        let n: Vec<String> = counts.iter().map(|(n, _)| n.to_string()).collect();
        return Err(err(
            dl,
            "distortion_coefficients",
            format!(
                "{model_name} has {} coefficients, found {}",
                n.join(" or "),
                d.len()
            ),
        ));
    };
    mat("rectification_matrix", Some((3, 3)))?;
    mat("projection_matrix", Some((3, 4)))?;
    validated(
        file,
        model,
        image_size,
        [kd[0], kd[4], kd[2], kd[5], kd[1]],
        d,
        None,
    )
}

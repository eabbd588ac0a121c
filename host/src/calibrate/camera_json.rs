//! Obscura's camera file (`--out camera.json`): the intrinsics of one camera, with a strict
//! reader.
//!
//! # Schema (version 1)
//! ```text
//! {
//!   "format": "obscura-camera",       required, exactly this string
//!   "version": 1,                     required, exactly 1
//!   "model": "opencv5",               a lens model name of the core (LensModel::name), or kb4
//!   "image_size": [w, h],             pixels, integers ≥ 1
//!   "fx": …, "fy": …,                 pixels, positive
//!   "cx": …, "cy": …,                 pixels ((0, 0) = centre of the top-left pixel)
//!   "skew": …,                        pixels (K₀₁); 0 for OpenCV-compatible cameras
//!   "distortion": [ … ],              the model's coefficients in OpenCV order, exactly as many
//!   "stddev": { "fx", "fy", "cx", "cy", "skew", "distortion": [ … ] }   optional
//!   "rms_px": …                       optional: the calibration's reprojection RMS
//! }
//! ```
//! Every number is finite. The reader rejects unknown or missing fields, wrong counts and
//! invalid values with the field's name.
//!
//! ```
//! use obscura::calibrate::camera_json::{CameraFile, parse_camera, to_json};
//! use obscura_core::camera::distortion::LensModel;
//! let cam = CameraFile {
//!     model: LensModel::OpenCv5,
//!     image_size: [640, 480],
//!     pinhole: [537.8, 537.2, 327.2, 249.1, 0.0],
//!     distortion: vec![-0.296, 0.143, -5.9e-4, 4.5e-4, -0.0597],
//!     stddev: None,
//!     rms_px: Some(0.1586),
//! };
//! let back = parse_camera(&to_json(&cam)).unwrap();
//! assert_eq!(back, cam);
//! assert!(parse_camera(&to_json(&cam).replace("\"fx\"", "\"fz\"")).is_err());
//! ```

use obscura_core::Pinhole;
use obscura_core::camera::distortion::{AnyDistortion, LensModel};
use serde_json::{Map, Value, json};

use super::lens::parse_model;
use super::result::Calibration;

/// The value of `format`.
pub const FORMAT: &str = "obscura-camera";
/// The schema version.
pub const VERSION: u64 = 1;

/// A camera file's content.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraFile {
    /// The lens model.
    pub model: LensModel,
    /// `[width, height]`.
    pub image_size: [usize; 2],
    /// (fx, fy, cx, cy, skew).
    pub pinhole: [f64; 5],
    /// Coefficients, model order.
    pub distortion: Vec<f64>,
    /// Standard deviations (same layout: pinhole, then distortion), if known.
    pub stddev: Option<([f64; 5], Vec<f64>)>,
    /// The calibration's RMS, if known.
    pub rms_px: Option<f64>,
}

/// A camera file that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("camera file: {field}: {problem}")]
pub struct CameraJsonError {
    /// The field (JSON path).
    pub field: String,
    /// What is wrong.
    pub problem: String,
}

fn err<T>(field: &str, problem: impl Into<String>) -> Result<T, CameraJsonError> {
    Err(CameraJsonError {
        field: field.to_owned(),
        problem: problem.into(),
    })
}

impl CameraFile {
    /// The camera of a calibration.
    #[must_use]
    pub fn from_calibration(c: &Calibration) -> Self {
        let p5 = |v: &[f64]| {
            let mut a = [0.0; 5];
            for (d, s) in a.iter_mut().zip(v) {
                *d = *s;
            }
            a
        };
        Self {
            model: c.model,
            image_size: c.image_size,
            pinhole: p5(&c.intrinsics),
            distortion: c.distortion().to_vec(),
            stddev: Some((p5(&c.stddev), c.distortion_stddev().to_vec())),
            rms_px: Some(c.rms_px),
        }
    }

    /// The core's pinhole.
    ///
    /// # Errors
    /// As [`Pinhole::try_new`].
    pub fn pinhole(&self) -> obscura_core::Result<Pinhole<f64>> {
        Pinhole::try_from_params(self.pinhole)
    }

    /// The core's run-time distortion model.
    ///
    /// # Errors
    /// As [`AnyDistortion::try_new`].
    pub fn distortion(&self) -> obscura_core::Result<AnyDistortion<f64>> {
        AnyDistortion::try_new(self.model, &self.distortion)
    }
}

fn pinhole_object(p: &[f64; 5], distortion: &[f64]) -> Value {
    json!({
        "fx": p[0], "fy": p[1], "cx": p[2], "cy": p[3], "skew": p[4],
        "distortion": distortion,
    })
}

/// The file's JSON text (pretty-printed; numbers round-trip exactly).
#[must_use]
pub fn to_json(c: &CameraFile) -> String {
    let mut m = Map::new();
    m.insert("format".into(), json!(FORMAT));
    m.insert("version".into(), json!(VERSION));
    m.insert("model".into(), json!(c.model.name()));
    m.insert("image_size".into(), json!(c.image_size));
    if let Value::Object(p) = pinhole_object(&c.pinhole, &c.distortion) {
        for key in ["fx", "fy", "cx", "cy", "skew", "distortion"] {
            if let Some(v) = p.get(key) {
                m.insert(key.into(), v.clone());
            }
        }
    }
    if let Some((p, d)) = &c.stddev {
        m.insert("stddev".into(), pinhole_object(p, d));
    }
    if let Some(r) = c.rms_px {
        m.insert("rms_px".into(), json!(r));
    }
    let mut s = serde_json::to_string_pretty(&Value::Object(m)).unwrap_or_default();
    s.push('\n');
    s
}

fn number(m: &Map<String, Value>, key: &str, field: &str) -> Result<f64, CameraJsonError> {
    match m.get(key) {
        None => err(field, "missing"),
        Some(v) => match v.as_f64() {
            Some(x) if x.is_finite() => Ok(x),
            _ => err(field, "expected a finite number"),
        },
    }
}

fn numbers(
    m: &Map<String, Value>,
    key: &str,
    field: &str,
    n: usize,
) -> Result<Vec<f64>, CameraJsonError> {
    let Some(a) = m.get(key).and_then(Value::as_array) else {
        return err(field, "missing or not an array");
    };
    if a.len() != n {
        return err(field, format!("expected {n} entries, found {}", a.len()));
    }
    a.iter()
        .enumerate()
        .map(|(i, v)| match v.as_f64() {
            Some(x) if x.is_finite() => Ok(x),
            _ => err(&format!("{field}[{i}]"), "expected a finite number"),
        })
        .collect()
}

fn pinhole_of(
    m: &Map<String, Value>,
    prefix: &str,
    n: usize,
) -> Result<([f64; 5], Vec<f64>), CameraJsonError> {
    let f = |k: &str| {
        if prefix.is_empty() {
            k.to_owned()
        } else {
            format!("{prefix}.{k}")
        }
    };
    let mut p = [0.0; 5];
    for (i, key) in ["fx", "fy", "cx", "cy", "skew"].iter().enumerate() {
        p[i] = number(m, key, &f(key))?;
    }
    let d = numbers(m, "distortion", &f("distortion"), n)?;
    Ok((p, d))
}

/// Parses and validates a camera file.
///
/// # Errors
/// [`CameraJsonError`] naming the field and the problem.
pub fn parse_camera(text: &str) -> Result<CameraFile, CameraJsonError> {
    let root: Value = serde_json::from_str(text).map_err(|e| CameraJsonError {
        field: String::new(),
        problem: format!("not valid JSON: {e}"),
    })?;
    let Some(m) = root.as_object() else {
        return err("", "expected an object");
    };
    const ALLOWED: [&str; 13] = [
        "format",
        "version",
        "model",
        "image_size",
        "fx",
        "fy",
        "cx",
        "cy",
        "skew",
        "distortion",
        "stddev",
        "rms_px",
        "comment",
    ];
    if let Some(k) = m.keys().find(|k| !ALLOWED.contains(&k.as_str())) {
        return err(k, "unknown field");
    }
    if m.get("format").and_then(Value::as_str) != Some(FORMAT) {
        return err("format", format!("expected {FORMAT:?}"));
    }
    if m.get("version").and_then(Value::as_u64) != Some(VERSION) {
        return err("version", format!("expected {VERSION}"));
    }
    let Some(name) = m.get("model").and_then(Value::as_str) else {
        return err("model", "missing or not a string");
    };
    let model = parse_model(name).map_err(|e| CameraJsonError {
        field: "model".into(),
        problem: e.to_string(),
    })?;
    let size = m
        .get("image_size")
        .and_then(Value::as_array)
        .filter(|a| a.len() == 2)
        .and_then(|a| {
            let w = usize::try_from(a.first()?.as_u64()?).ok()?;
            let h = usize::try_from(a.get(1)?.as_u64()?).ok()?;
            (w >= 1 && h >= 1).then_some([w, h])
        });
    let Some(image_size) = size else {
        return err("image_size", "expected [w, h] with integers ≥ 1");
    };
    let n = model.n_distortion();
    let (pinhole, distortion) = pinhole_of(m, "", n)?;
    if !(pinhole[0] > 0.0 && pinhole[1] > 0.0) {
        return err("fx", "focal lengths must be positive");
    }
    let stddev = match m.get("stddev") {
        None => None,
        Some(Value::Object(s)) => Some(pinhole_of(s, "stddev", n)?),
        Some(_) => return err("stddev", "expected an object"),
    };
    let rms_px = match m.get("rms_px") {
        None => None,
        Some(_) => Some(number(m, "rms_px", "rms_px")?),
    };
    Ok(CameraFile {
        model,
        image_size,
        pinhole,
        distortion,
        stddev,
        rms_px,
    })
}

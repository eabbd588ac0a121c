//! Obscura's camera file (`--out camera.json`): the intrinsics of one camera, with a strict
//! reader.
//!
//! # Schema (version 1)
//! ```text
//! {
//!   "format": "obscura-camera",       required, exactly this string
//!   "version": 1,                     required, exactly 1
//!   "model": "opencv5",               a lens model name of the core (LensModel::name), or kb4;
//!                                     "pinhole" (no distortion) for an ideal camera
//!   "image_size": [w, h],             pixels, integers ≥ 1
//!   "fx": …, "fy": …,                 pixels, positive
//!   "cx": …, "cy": …,                 pixels ((0, 0) = centre of the top-left pixel)
//!   "skew": …,                        pixels (K₀₁); 0 for OpenCV-compatible cameras
//!   "distortion": [ … ],              the model's coefficients in OpenCV order, exactly as many
//!   "stddev": { "fx", "fy", "cx", "cy", "skew", "distortion": [ … ] }   optional
//!   "rms_px": …                       optional: the calibration's reprojection RMS
//! }
//! ```
//! Every number is finite (JSON has no other). The reader rejects unknown or missing fields
//! (also inside `stddev`), wrong counts and invalid values with the field's JSON path; a
//! `"comment"` of any value is accepted and ignored. The file is written with its keys in
//! alphabetical order (as `serde_json` wrote the map it was built from before).
//!
//! ```
//! use obscura::formats::camera_json::{CameraFile, parse_camera, to_json};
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
use serde::{Deserialize, Serialize};

use crate::calibrate::Calibration;
use crate::calibrate::lens::parse_model;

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

/// The file as written and read: the schema's fields in the order written — alphabetical,
/// the order of every camera file written so far (keep it: the bytes of committed files
/// depend on it).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Schema {
    /// Free text, ignored (never written).
    #[serde(default, skip_serializing)]
    #[allow(dead_code)]
    comment: Option<serde::de::IgnoredAny>,
    cx: f64,
    cy: f64,
    distortion: Vec<f64>,
    format: String,
    fx: f64,
    fy: f64,
    image_size: [usize; 2],
    model: String,
    /// Absent when unknown; present, it must be a number.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "present_number"
    )]
    rms_px: Option<f64>,
    skew: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    stddev: Option<StddevSchema>,
    version: u64,
}

/// `stddev`: the standard deviations, in the layout of the camera's own fields.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StddevSchema {
    cx: f64,
    cy: f64,
    distortion: Vec<f64>,
    fx: f64,
    fy: f64,
    skew: f64,
}

/// An optional field that, when present, is a number (not `null`).
fn present_number<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    f64::deserialize(d).map(Some)
}

/// The file's JSON text (pretty-printed; numbers round-trip exactly).
#[must_use]
pub fn to_json(c: &CameraFile) -> String {
    let [fx, fy, cx, cy, skew] = c.pinhole;
    let schema = Schema {
        comment: None,
        cx,
        cy,
        distortion: c.distortion.clone(),
        format: FORMAT.to_owned(),
        fx,
        fy,
        image_size: c.image_size,
        model: c.model.name().to_owned(),
        rms_px: c.rms_px,
        skew,
        stddev: c
            .stddev
            .as_ref()
            .map(|([fx, fy, cx, cy, skew], d)| StddevSchema {
                cx: *cx,
                cy: *cy,
                distortion: d.clone(),
                fx: *fx,
                fy: *fy,
                skew: *skew,
            }),
        version: VERSION,
    };
    let mut s = serde_json::to_string_pretty(&schema).unwrap_or_default();
    s.push('\n');
    s
}

/// Parses and validates a camera file.
///
/// # Errors
/// [`CameraJsonError`] naming the field (a JSON path) and the problem.
pub fn parse_camera(text: &str) -> Result<CameraFile, CameraJsonError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let schema: Schema = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let field = e.path().to_string();
        CameraJsonError {
            field: if field == "." { String::new() } else { field },
            problem: e.into_inner().to_string(),
        }
    })?;
    de.end().map_err(|e| CameraJsonError {
        field: String::new(),
        problem: format!("trailing characters: {e}"),
    })?;
    if schema.format != FORMAT {
        return err("format", format!("expected {FORMAT:?}"));
    }
    if schema.version != VERSION {
        return err("version", format!("expected {VERSION}"));
    }
    // A camera file may also hold an ideal pinhole (`obscura undistort`'s output camera),
    // which is not a model to calibrate.
    let model = if schema.model == LensModel::Pinhole.name() {
        LensModel::Pinhole
    } else {
        parse_model(&schema.model).map_err(|e| CameraJsonError {
            field: "model".into(),
            problem: e.to_string(),
        })?
    };
    let [w, h] = schema.image_size;
    if !(w >= 1 && h >= 1) {
        return err("image_size", "expected [w, h] with integers ≥ 1");
    }
    let n = model.n_distortion();
    let count = |field: &str, d: &[f64]| {
        if d.len() == n {
            Ok(())
        } else {
            err(field, format!("expected {n} entries, found {}", d.len()))
        }
    };
    count("distortion", &schema.distortion)?;
    if !(schema.fx > 0.0 && schema.fy > 0.0) {
        return err("fx", "focal lengths must be positive");
    }
    let stddev = match schema.stddev {
        None => None,
        Some(s) => {
            count("stddev.distortion", &s.distortion)?;
            Some(([s.fx, s.fy, s.cx, s.cy, s.skew], s.distortion))
        }
    };
    Ok(CameraFile {
        model,
        image_size: schema.image_size,
        pinhole: [schema.fx, schema.fy, schema.cx, schema.cy, schema.skew],
        distortion: schema.distortion,
        stddev,
        rms_px: schema.rms_px,
    })
}

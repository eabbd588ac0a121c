//! Reading mrcal's `.cameramodel`: the Python dict literal `mrcal-calibrate-cameras` writes.
//!
//! ```text
//! {
//!     'lensmodel':  'LENSMODEL_OPENCV5',
//!     # intrinsics are fx,fy,cx,cy,distortion0,distortion1,....
//!     'intrinsics': [ 537.7601592, 537.2157514, 327.173568, …, -0.05973955673,],
//!     'valid_intrinsics_region': [ … ],
//!     'extrinsics': [ 0, 0, 0, 0, 0, 0,],
//!     'imagersize': [ 640, 480,],
//!     'optimization_inputs': b'…',            base-85, ignored
//! }
//! ```
//!
//! Only `lensmodel`, `intrinsics` and `imagersize` are read: each key is looked up as the
//! quoted `'key':`, which cannot occur inside the base-85 payload (its alphabet has no quote),
//! and its value is a quoted string or a flat `[ … ]` list of numbers (a trailing comma and
//! `#` comments allowed). The OpenCV models' intrinsics are `fx, fy, cx, cy` and the
//! coefficients in OpenCV's order; mrcal has no skew.

use std::path::Path;

use obscura_core::camera::distortion::LensModel;

use super::error::XcheckError;
use crate::calibrate::camera_json::CameraFile;

fn parse_err(file: &Path, message: impl Into<String>) -> XcheckError {
    XcheckError::Parse {
        file: file.to_path_buf(),
        message: message.into(),
    }
}

/// The text after `'key':`.
fn value_of<'a>(text: &'a str, key: &str, file: &Path) -> Result<&'a str, XcheckError> {
    let pat = format!("'{key}':");
    let at = text
        .find(&pat)
        .ok_or_else(|| parse_err(file, format!("no '{key}' field")))?;
    Ok(text[at + pat.len()..].trim_start())
}

fn string_field(text: &str, key: &str, file: &Path) -> Result<String, XcheckError> {
    let v = value_of(text, key, file)?;
    let rest = v
        .strip_prefix('\'')
        .ok_or_else(|| parse_err(file, format!("'{key}' is not a quoted string")))?;
    let end = rest
        .find('\'')
        .ok_or_else(|| parse_err(file, format!("'{key}': unterminated string")))?;
    Ok(rest[..end].to_owned())
}

fn list_field(text: &str, key: &str, file: &Path) -> Result<Vec<f64>, XcheckError> {
    let v = value_of(text, key, file)?;
    let rest = v
        .strip_prefix('[')
        .ok_or_else(|| parse_err(file, format!("'{key}' is not a list")))?;
    let end = rest
        .find(']')
        .ok_or_else(|| parse_err(file, format!("'{key}': unterminated list")))?;
    let body: String = rest[..end]
        .lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join(" ");
    body.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .enumerate()
        .map(|(i, s)| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    parse_err(file, format!("'{key}'[{i}]: {s:?} is not a finite number"))
                })
        })
        .collect()
}

/// The camera of a `.cameramodel` text (module docs); `file` names it in errors.
///
/// # Errors
/// [`XcheckError::Parse`] for a missing or malformed field, an unknown lens model, or an
/// intrinsics list of the wrong length for the model.
///
/// ```
/// use obscura::xcheck::cameramodel::parse_cameramodel;
/// let text = "{\n 'lensmodel':  'LENSMODEL_OPENCV4',\n # fx,fy,cx,cy,…\n \
///             'intrinsics': [ 500, 501, 319.5, 239.5, -0.1, 0.01, 0, 0,],\n \
///             'imagersize': [ 640, 480,],\n}\n";
/// let cam = parse_cameramodel(text, "camera-0.cameramodel".as_ref()).unwrap();
/// assert_eq!(cam.pinhole, [500.0, 501.0, 319.5, 239.5, 0.0]);
/// assert_eq!(cam.distortion, [-0.1, 0.01, 0.0, 0.0]);
/// assert_eq!(cam.image_size, [640, 480]);
/// ```
pub fn parse_cameramodel(text: &str, file: &Path) -> Result<CameraFile, XcheckError> {
    let name = string_field(text, "lensmodel", file)?;
    let model = LensModel::from_name(&name)
        .ok()
        .filter(|m| m.mrcal_name() == Some(name.as_str()))
        .ok_or_else(|| parse_err(file, format!("lens model {name} is not one Obscura fits")))?;
    let intrinsics = list_field(text, "intrinsics", file)?;
    let n = 4 + model.n_distortion();
    if intrinsics.len() != n {
        return Err(parse_err(
            file,
            format!(
                "'intrinsics' has {} values, {name} has {n}",
                intrinsics.len()
            ),
        ));
    }
    let size = list_field(text, "imagersize", file)?;
    let image_size = match size.as_slice() {
        [w, h] if *w >= 1.0 && *h >= 1.0 && w.fract() == 0.0 && h.fract() == 0.0 => {
            [*w as usize, *h as usize]
        }
        _ => return Err(parse_err(file, "'imagersize' is not [width, height]")),
    };
    Ok(CameraFile {
        model,
        image_size,
        pinhole: [
            intrinsics[0],
            intrinsics[1],
            intrinsics[2],
            intrinsics[3],
            0.0,
        ],
        distortion: intrinsics[4..].to_vec(),
        stddev: None,
        rms_px: None,
    })
}

/// Reads a `.cameramodel` file.
///
/// # Errors
/// [`XcheckError::Io`], or as [`parse_cameramodel`].
pub fn read_cameramodel(path: &Path) -> Result<CameraFile, XcheckError> {
    let text = std::fs::read_to_string(path).map_err(XcheckError::io(path))?;
    parse_cameramodel(&text, path)
}

//! OpenCV `FileStorage` YAML (`--opencv-yaml`): `%YAML:1.0`, `camera_matrix` and
//! `distortion_coefficients` as `!!opencv-matrix` (what `cv2.FileStorage(path,
//! cv2.FILE_STORAGE_READ).getNode("camera_matrix").mat()` reads), plus the image size, the
//! model name and the RMS.
//!
//! The OpenCV models write their 4, 5, 8 or 12 coefficients as a 1×N row (OpenCV's order, as
//! `calibrateCamera` returns them); kb4 writes `cv::fisheye`'s 4×1 `D` and `distortion_model:
//! fisheye`. K₀₁ holds the skew (0 unless it was freed; `cv::projectPoints` ignores it, and
//! `cv::fisheye` expects α·fx there).

use std::fmt::Write as _;

use obscura_core::camera::distortion::LensModel;

use super::camera_json::CameraFile;

/// A number as OpenCV writes doubles (17 significant digits, so it reads back exactly).
fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.17e}")
    } else {
        ".nan".to_owned()
    }
}

fn matrix(s: &mut String, name: &str, rows: usize, cols: usize, data: &[f64]) {
    let _ = writeln!(s, "{name}: !!opencv-matrix");
    let _ = writeln!(s, "   rows: {rows}");
    let _ = writeln!(s, "   cols: {cols}");
    let _ = writeln!(s, "   dt: d");
    let list: Vec<String> = data.iter().map(|&v| num(v)).collect();
    let _ = writeln!(s, "   data: [ {} ]", list.join(", "));
}

/// The YAML text of a camera (module docs).
///
/// ```
/// use obscura::calibrate::camera_json::CameraFile;
/// use obscura::calibrate::opencv_yaml::to_yaml;
/// use obscura_core::camera::distortion::LensModel;
/// let cam = CameraFile {
///     model: LensModel::OpenCv5,
///     image_size: [640, 480],
///     pinhole: [537.8, 537.2, 327.2, 249.1, 0.0],
///     distortion: vec![-0.296, 0.143, -5.9e-4, 4.5e-4, -0.0597],
///     stddev: None,
///     rms_px: None,
/// };
/// let y = to_yaml(&cam);
/// assert!(y.starts_with("%YAML:1.0\n---\n"));
/// assert!(y.contains("camera_matrix: !!opencv-matrix") && y.contains("cols: 5"));
/// ```
#[must_use]
pub fn to_yaml(c: &CameraFile) -> String {
    let [fx, fy, cx, cy, skew] = c.pinhole;
    let mut s = String::from("%YAML:1.0\n---\n");
    let _ = writeln!(s, "image_width: {}", c.image_size[0]);
    let _ = writeln!(s, "image_height: {}", c.image_size[1]);
    let fisheye = c.model == LensModel::KannalaBrandt4;
    let _ = writeln!(
        s,
        "distortion_model: {}",
        if fisheye { "fisheye" } else { "opencv" }
    );
    let _ = writeln!(s, "obscura_model: {}", c.model.name());
    matrix(
        &mut s,
        "camera_matrix",
        3,
        3,
        &[fx, skew, cx, 0.0, fy, cy, 0.0, 0.0, 1.0],
    );
    let n = c.distortion.len();
    let (rows, cols) = if fisheye { (n, 1) } else { (1, n) };
    matrix(&mut s, "distortion_coefficients", rows, cols, &c.distortion);
    if let Some(r) = c.rms_px {
        let _ = writeln!(s, "avg_reprojection_error: {}", num(r));
    }
    s
}

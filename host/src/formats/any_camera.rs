//! Reading a camera from any camera file Obscura reads, the format chosen by the file name and,
//! for YAML, by content: `.json` is Obscura's camera file ([`super::camera_json`]),
//! `.cameramodel` mrcal's ([`super::cameramodel`]), `.yaml`/`.yml` a ROS `camera_info` file
//! ([`super::ros_yaml`]) when it has a `camera_matrix:` block and no `%YAML` directive, and
//! OpenCV `FileStorage` YAML ([`super::opencv_yaml`]) otherwise, `.xml` OpenCV `FileStorage`
//! XML ([`super::opencv_xml`]). For the OpenCV files, [`read_camera_with`] passes a lens-model
//! hint (a 4-coefficient file that names no model needs one) and an image size for files
//! without one.

use std::path::Path;

use super::camera_file::{CameraReadError, read_text};
use super::camera_json::{CameraFile, parse_camera};
use obscura_core::camera::distortion::LensModel;

use super::{cameramodel, opencv_xml, opencv_yaml, ros_yaml};

/// The formats [`read_camera`] tells apart, for messages.
pub const EXTENSIONS: &str =
    ".json (Obscura), .cameramodel (mrcal), .yaml/.yml (OpenCV FileStorage or ROS camera_info)";

/// Reads the camera of `path` (module docs), without hints.
///
/// # Errors
/// As [`read_camera_with`].
pub fn read_camera(path: &Path) -> Result<CameraFile, CameraReadError> {
    read_camera_with(path, None, None)
}

/// Reads the camera of `path` (module docs); `model` and `image_size` are used by the OpenCV
/// readers only: the model of a file that names none, the size of a file without one.
///
/// # Errors
/// [`CameraReadError`] naming the file, the line or field and the problem; an unknown file
/// extension is one too.
pub fn read_camera_with(
    path: &Path,
    model: Option<LensModel>,
    image_size: Option<[usize; 2]>,
) -> Result<CameraFile, CameraReadError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("json") => {
            let text = read_text(path)?;
            parse_camera(&text).map_err(|e| CameraReadError::new(path, None, &e.field, e.problem))
        }
        Some("cameramodel") => cameramodel::read_cameramodel(path),
        Some("yaml" | "yml") => {
            let text = read_text(path)?;
            if ros_yaml::looks_like_ros(&text) {
                ros_yaml::parse_ros_yaml(&text, path)
            } else {
                opencv_yaml::parse_opencv_yaml_with(&text, path, model)?.with_image_size(image_size)
            }
        }
        Some("xml") => opencv_xml::read_opencv_xml_with(path, model)?.with_image_size(image_size),
        _ => Err(CameraReadError::new(
            path,
            None,
            "",
            format!("unknown camera file type; expected {EXTENSIONS}"),
        )),
    }
}

//! From output pixels to source pixels: the output camera's ray of a pixel, projected by the
//! calibrated camera (distortion included, exactly, in f64).

use obscura_core::linalg::{Point2, Point3};
use obscura_core::remap::SourceMapping;

use super::target::Target;
use crate::scene::SceneCamera;

/// The mapping of an undistortion: output pixel (x, y) → its ray
/// `projection.ray_from_plane(((x − cx)/fx, (y − cy)/fy))` → the calibrated camera's pixel of
/// that ray (rays at or beyond 90° only through a fisheye; the pinhole models have none there).
#[derive(Clone, Copy, Debug)]
pub struct OutputToSource {
    /// The calibrated (distorted) camera.
    pub camera: SceneCamera,
    /// The output camera.
    pub target: Target,
    /// Rows of the output before the first row given to [`SourceMapping::source_pixel`] (a
    /// strip of the output remapped on its own starts at its row 0).
    pub row_offset: f64,
}

impl SourceMapping<f64> for OutputToSource {
    fn source_pixel(&self, x: f64, y: f64) -> obscura_core::Result<Point2<f64>> {
        let t = &self.target;
        let plane = Point2::new((x - t.cx) / t.fx, (y + self.row_offset - t.cy) / t.fy);
        let ray = t.projection.ray_from_plane(&plane);
        self.camera.project(&Point3::from(ray))
    }
}

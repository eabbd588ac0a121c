//! From output pixels to source pixels: the output camera's ray of a pixel, projected by the
//! calibrated camera (distortion included, exactly, in f64).

use obscura_core::camera::batch::PointStatus;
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

impl OutputToSource {
    /// The output camera's ray of pixel (x, y) of this mapping's strip.
    fn ray(&self, x: f64, y: f64) -> Point3<f64> {
        let t = &self.target;
        let plane = Point2::new((x - t.cx) / t.fx, (y + self.row_offset - t.cy) / t.fy);
        Point3::from(t.projection.ray_from_plane(&plane))
    }
}

impl SourceMapping<f64> for OutputToSource {
    fn source_pixel(&self, x: f64, y: f64) -> obscura_core::Result<Point2<f64>> {
        self.camera.project(&self.ray(x, y))
    }
}

impl OutputToSource {
    /// The source positions of output row `y` (of this mapping's strip), through the batch
    /// projection: `pixels[x]` and `valid[x]` for x in 0..W — the same numbers as
    /// [`SourceMapping::source_pixel`] per pixel. `rays` and `status` are scratch of W entries.
    pub fn source_row(
        &self,
        y: usize,
        rays: &mut [Point3<f64>],
        pixels: &mut [Point2<f64>],
        status: &mut [PointStatus],
    ) {
        for (x, r) in rays.iter_mut().enumerate() {
            *r = self.ray(x as f64, y as f64);
        }
        if self.camera.project_points(rays, pixels, status).is_err() {
            status.fill(PointStatus::NotFinite);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::undistort::Projection;
    use obscura_core::{AnyDistortion, LensModel, Pinhole};

    /// The batch row path gives the per-pixel positions bit for bit for a radial lens, and for
    /// a fisheye seen through an equidistant output beyond 90° within the batch's documented
    /// arctangent bound ((3κ+4) ulp of the offset: far below 1e-9 px here).
    #[test]
    fn rows_through_the_batch_equal_pixels_one_by_one() {
        let cases = [
            (
                LensModel::OpenCv5,
                vec![-0.25, 0.08, 1e-3, -5e-4, -0.01],
                Projection::Pinhole,
                300.0,
            ),
            (
                LensModel::KannalaBrandt4,
                vec![0.05, -0.01, 0.002, -3e-4],
                Projection::Equidistant,
                60.0,
            ),
        ];
        for (model, d, projection, f) in cases {
            let camera = SceneCamera::new(
                Pinhole::try_new(250.0, 251.0, 160.3, 120.1, 0.0).unwrap(),
                AnyDistortion::try_new(model, &d).unwrap(),
            );
            let target = Target {
                projection,
                width: 320,
                height: 240,
                fx: f,
                fy: f,
                cx: 159.5,
                cy: 119.5,
            };
            let m = OutputToSource {
                camera,
                target,
                row_offset: 7.0,
            };
            let mut rays = vec![Point3::origin(); 320];
            let mut px = vec![Point2::origin(); 320];
            let mut st = vec![PointStatus::Valid; 320];
            let mut valid = 0;
            for y in (0..240).step_by(13) {
                m.source_row(y, &mut rays, &mut px, &mut st);
                for x in 0..320 {
                    let one = m.source_pixel(x as f64, y as f64);
                    assert_eq!(
                        st[x] == PointStatus::Valid,
                        one.is_ok(),
                        "{model:?} ({x}, {y})"
                    );
                    if let Ok(p) = one {
                        if model == LensModel::KannalaBrandt4 {
                            let d = (p.x - px[x].x).hypot(p.y - px[x].y);
                            assert!(d < 1e-9, "({x}, {y}): {d} px");
                        } else {
                            assert_eq!(
                                (p.x.to_bits(), p.y.to_bits()),
                                (px[x].x.to_bits(), px[x].y.to_bits()),
                                "{model:?} ({x}, {y})"
                            );
                        }
                        valid += 1;
                    }
                }
            }
            assert!(valid > 1000, "{model:?}: {valid}");
        }
    }
}

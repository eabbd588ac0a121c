//! Where each output pixel's value comes from in the source image.

use crate::camera::distortion::Distortion;
use crate::camera::model::Camera;
use crate::camera::pinhole::Pinhole;
use crate::error::Result;
use crate::linalg::{Point2, Point3};
use crate::math::Real;

/// A map from output pixels to source pixels.
pub trait SourceMapping<S: Real> {
    /// The source position (px) of output pixel (x, y).
    ///
    /// # Errors
    /// Whatever keeps the pixel without a source: [`crate::Error::OutsideValidRegion`],
    /// [`crate::Error::BehindCamera`], [`crate::Error::NotFinite`].
    fn source_pixel(&self, x: S, y: S) -> Result<Point2<S>>;
}

/// Undistortion: the output is the ideal pinhole `target` (K′) seeing what the distorted
/// `camera` (K·D) saw from the same centre and orientation.
///
/// Output pixel (x, y) has the normalised ray m = K′⁻¹·(x, y, 1), and its source is
/// K·D(m): the camera's forward projection of the ray (Z = 1). Domain: every m the distortion
/// accepts; outside its valid region (beyond the radius where a radial model folds) the pixel
/// has no source.
/// `N` is the distortion's coefficient count (inferred from `D` by [`Undistort::new`]).
#[derive(Clone, Copy, Debug)]
pub struct Undistort<S: Real, D, const N: usize> {
    /// The distorted camera whose image is the source.
    pub camera: Camera<S, D>,
    /// The ideal pinhole of the output.
    pub target: Pinhole<S>,
}

impl<S: Real, D: Distortion<S, N>, const N: usize> Undistort<S, D, N> {
    /// The mapping from `target` back into `camera`.
    #[must_use]
    pub const fn new(camera: Camera<S, D>, target: Pinhole<S>) -> Self {
        Self { camera, target }
    }
}

impl<S: Real, D: Distortion<S, N>, const N: usize> SourceMapping<S> for Undistort<S, D, N> {
    #[inline]
    fn source_pixel(&self, x: S, y: S) -> Result<Point2<S>> {
        let m = self.target.normalized_from_pixel(&Point2::new(x, y))?;
        self.camera.project(&Point3::new(m.x, m.y, S::ONE))
    }
}

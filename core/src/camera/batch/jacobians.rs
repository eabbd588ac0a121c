//! Batch world projection with the Jacobians of every parameter.
//!
//! The per-point [`Camera::project_world_with_jacobians`] spends most of its time on the pose:
//! R(r) = exp(r) and the right Jacobian J_r(r) of SO(3), computed again for every point. The
//! batch computes both once and then runs, per point, exactly the remaining operations of the
//! per-point method (R·P, ∂(R P)/∂r = −R·[P]ₓ·J_r, the camera's Jacobians and the chain rule),
//! so every output matrix is bit for bit the per-point one.

use crate::camera::distortion::Distortion;
use crate::camera::model::{Camera, ProjectionJacobians};
use crate::camera::world_projection::WorldProjectionJacobians;
use crate::error::{Error, Result};
use crate::linalg::{Matrix3, Point2, Point3, SMatrix, Vector3, all_finite, skew};
use crate::math::Real;
use crate::rotation::Rotation3;

use super::status::{BatchSummary, PointStatus};

/// The output slot of a failed point: every entry NaN.
fn nan_jacobians<S: Real, const N: usize>() -> WorldProjectionJacobians<S, N> {
    let n = S::NAN;
    WorldProjectionJacobians {
        pixel: Point2::new(n, n),
        camera_point: Point3::new(n, n, n),
        d_rvec: SMatrix::repeat(n),
        d_tvec: SMatrix::repeat(n),
        d_local_rotation: SMatrix::repeat(n),
        d_world_point: SMatrix::repeat(n),
        d_pinhole: SMatrix::repeat(n),
        d_distortion: SMatrix::repeat(n),
    }
}

impl<S: Real, D> Camera<S, D> {
    /// [`Camera::project_world_with_jacobians`] for every point of `points` at the pose
    /// (`rvec`, `tvec`): `out[i]` and `status[i]` are the per-point result bit for bit (every
    /// field NaN where it fails).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if the slices differ in length; [`Error::NotFinite`] for a
    /// non-finite `rvec` or `tvec` (nothing is written).
    ///
    /// ```
    /// use obscura_core::camera::batch::PointStatus;
    /// use obscura_core::linalg::{Point3, Vector3};
    /// use obscura_core::{Camera, OpenCv5, Pinhole, WorldProjectionJacobians};
    /// let cam = Camera::new(
    ///     Pinhole::try_new(800.0_f64, 800.0, 640.0, 480.0, 0.0).unwrap(),
    ///     OpenCv5::try_new([-0.2, 0.05, 1e-3, -2e-4, 0.0]).unwrap(),
    /// );
    /// let (r, t) = (Vector3::new(0.1, -0.2, 0.05), Vector3::new(0.0, 0.0, 2.0));
    /// let points = [Point3::new(0.1, 0.2, 0.0); 3];
    /// let one = cam.project_world_with_jacobians(&r, &t, &points[0]).unwrap();
    /// let mut out = [one; 3];
    /// let mut status = [PointStatus::Valid; 3];
    /// cam.project_world_points_with_jacobians(&r, &t, &points, &mut out, &mut status).unwrap();
    /// assert_eq!(out[2], one);
    /// ```
    pub fn project_world_points_with_jacobians<const N: usize>(
        &self,
        rvec: &Vector3<S>,
        tvec: &Vector3<S>,
        points: &[Point3<S>],
        out: &mut [WorldProjectionJacobians<S, N>],
        status: &mut [PointStatus],
    ) -> Result<BatchSummary>
    where
        D: Distortion<S, N>,
    {
        if out.len() != points.len() || status.len() != points.len() {
            return Err(Error::LengthMismatch);
        }
        if !(rvec.iter().all(|v| v.is_finite()) && tvec.iter().all(|v| v.is_finite())) {
            return Err(Error::NotFinite);
        }
        let rotation = Rotation3::exp(rvec);
        let jr = Rotation3::right_jacobian(rvec);
        let r: &Matrix3<S> = rotation.matrix();
        let mut failed = 0;
        for ((p, o), s) in points.iter().zip(out.iter_mut()).zip(status.iter_mut()) {
            let result = self.world_jacobians_at(&rotation, r, &jr, tvec, p);
            *s = PointStatus::of(&result);
            failed += usize::from(result.is_err());
            *o = result.unwrap_or_else(|_| nan_jacobians());
        }
        Ok(BatchSummary::tally(status, failed))
    }

    /// The per-point body of [`Camera::project_world_with_jacobians`] with R and J_r given.
    #[inline]
    fn world_jacobians_at<const N: usize>(
        &self,
        rotation: &Rotation3<S>,
        r: &Matrix3<S>,
        jr: &Matrix3<S>,
        tvec: &Vector3<S>,
        p: &Point3<S>,
    ) -> Result<WorldProjectionJacobians<S, N>>
    where
        D: Distortion<S, N>,
    {
        let rotated = rotation.rotate(&p.coords);
        let d_rotated_d_r = -(r * skew(&p.coords) * jr);
        let camera_point = Point3::from(rotated + tvec);
        let j: ProjectionJacobians<S, N> = self.project_with_jacobians(&camera_point)?;
        let d_local = -(r * skew(&p.coords));
        let (d_rvec, d_local_rotation, d_world_point) = (
            j.d_point * d_rotated_d_r,
            j.d_point * d_local,
            j.d_point * r,
        );
        if !(all_finite(&d_rvec) && all_finite(&d_local_rotation) && all_finite(&d_world_point)) {
            return Err(Error::NotFinite);
        }
        Ok(WorldProjectionJacobians {
            pixel: j.pixel,
            camera_point,
            d_rvec,
            d_tvec: j.d_point,
            d_local_rotation,
            d_world_point,
            d_pinhole: j.d_pinhole,
            d_distortion: j.d_distortion,
        })
    }
}

//! The full projection pipeline, world point → pose → camera frame → distorted → pixel, with
//! the analytic Jacobians a calibrator's least-squares solver uses.
//!
//! ```text
//! P_c = R(r)·P_w + t      (r the rotation vector, OpenCV's rvec; t its tvec)
//! u   = K·D(P_c,x/P_c,z, P_c,y/P_c,z)
//!
//! ∂u/∂r   = ∂u/∂P_c · ∂(R(r)P_w)/∂r        (Rotation3::exp_jacobian, stable at θ → 0 and π)
//! ∂u/∂t   = ∂u/∂P_c
//! ∂u/∂P_w = ∂u/∂P_c · R
//! ```
//!
//! For a solver that updates rotations multiplicatively, R ← R·exp(δ), the Jacobian with
//! respect to δ at δ = 0 is ∂u/∂P_c · (−R·\[P_w\]ₓ): [`WorldProjectionJacobians::d_local_rotation`].

use crate::camera::distortion::Distortion;
use crate::camera::model::{Camera, N_PINHOLE, ProjectionJacobians};
use crate::error::{Error, Result};
use crate::linalg::{Matrix3, Point2, Point3, SMatrix, Vector3, all_finite, skew};
use crate::math::Real;
use crate::rotation::Rotation3;
use crate::transform3::Rigid3;

/// A pixel projected from the world with the Jacobians of every parameter of the pipeline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldProjectionJacobians<S: Real, const N: usize> {
    /// The pixel u.
    pub pixel: Point2<S>,
    /// The point in the camera frame, P_c = R·P_w + t.
    pub camera_point: Point3<S>,
    /// ∂u/∂r for the rotation vector r (2×3).
    pub d_rvec: SMatrix<S, 2, 3>,
    /// ∂u/∂t (2×3), equal to ∂u/∂P_c.
    pub d_tvec: SMatrix<S, 2, 3>,
    /// ∂u/∂δ for a right perturbation R·exp(δ) at δ = 0 (2×3).
    pub d_local_rotation: SMatrix<S, 2, 3>,
    /// ∂u/∂P_w (2×3).
    pub d_world_point: SMatrix<S, 2, 3>,
    /// ∂u/∂(fx, fy, cx, cy, skew) (2×5).
    pub d_pinhole: SMatrix<S, 2, N_PINHOLE>,
    /// ∂u/∂k, distortion coefficients in the model's order (2×N).
    pub d_distortion: SMatrix<S, 2, N>,
}

impl<S: Real, D> Camera<S, D> {
    /// The pixel of a world point seen from the pose `camera_from_world`.
    ///
    /// # Errors
    /// As [`Camera::project`] for the camera-frame point.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::linalg::{Point3, Vector3};
    /// use obscura_core::{Camera, OpenCv5, Pinhole, Rigid3, Rotation3};
    /// let cam = Camera::new(
    ///     Pinhole::try_new(800.0_f64, 800.0, 640.0, 480.0, 0.0).unwrap(),
    ///     OpenCv5::try_new([-0.2, 0.05, 0.0, 0.0, 0.0]).unwrap(),
    /// );
    /// // The world origin two metres in front of the camera lands on the principal point.
    /// let pose = Rigid3::new(Rotation3::identity(), Vector3::new(0.0, 0.0, 2.0));
    /// let px = cam.project_world(&pose, &Point3::origin()).unwrap();
    /// assert_eq!((px.x, px.y), (640.0, 480.0));
    /// ```
    #[inline]
    pub fn project_world<const N: usize>(
        &self,
        camera_from_world: &Rigid3<S>,
        p: &Point3<S>,
    ) -> Result<Point2<S>>
    where
        D: Distortion<S, N>,
    {
        self.project(&camera_from_world.transform_point(p))
    }

    /// [`project_world`](Self::project_world) for the pose (r, t) in OpenCV's rvec/tvec
    /// convention, with the Jacobians of every parameter (see the module docs for the chain).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite r, t or point, or when a Jacobian overflows;
    /// otherwise as [`Camera::project_with_jacobians`].
    pub fn project_world_with_jacobians<const N: usize>(
        &self,
        rvec: &Vector3<S>,
        tvec: &Vector3<S>,
        p: &Point3<S>,
    ) -> Result<WorldProjectionJacobians<S, N>>
    where
        D: Distortion<S, N>,
    {
        if !(rvec.iter().all(|v| v.is_finite()) && tvec.iter().all(|v| v.is_finite())) {
            return Err(Error::NotFinite);
        }
        let (rotation, rotated, d_rotated_d_r) = Rotation3::exp_with_jacobian(rvec, &p.coords);
        let camera_point = Point3::from(rotated + tvec);
        let j: ProjectionJacobians<S, N> = self.project_with_jacobians(&camera_point)?;
        let r: &Matrix3<S> = rotation.matrix();
        let d_local = -(r * skew(&p.coords));
        let (d_rvec, d_local_rotation, d_world_point) = (
            j.d_point * d_rotated_d_r,
            j.d_point * d_local,
            j.d_point * r,
        );
        // The chain-rule products overflow for a point far from the origin seen at a tiny
        // depth (|P_w|·f/Z beyond MAX), even when every factor is finite.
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

/// The pose of [`Camera::project_world_with_jacobians`] as a [`Rigid3`] (R(r), t).
///
/// # Errors
/// [`Error::NotFinite`] for non-finite input.
pub fn pose_from_rvec_tvec<S: Real>(rvec: &Vector3<S>, tvec: &Vector3<S>) -> Result<Rigid3<S>> {
    if !(rvec.iter().all(|v| v.is_finite()) && tvec.iter().all(|v| v.is_finite())) {
        return Err(Error::NotFinite);
    }
    Ok(Rigid3::new(Rotation3::exp(rvec), *tvec))
}

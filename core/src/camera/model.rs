//! [`Camera`]: pinhole intrinsics and a lens distortion model, from camera-frame points to
//! pixels and back, with the analytic Jacobians a calibrator needs.
//!
//! ```text
//! P = (X, Y, Z)  ──►  x = (X/Z, Y/Z)  ──►  x_d = D(x; k)  ──►  u = K·(x_d, 1)
//! camera frame        normalised          distorted           pixel
//! ```
//!
//! Valid domain: Z > 0 and x inside the distortion model's valid region. Outside it, projection
//! is an explicit [`Error::BehindCamera`] or [`Error::OutsideValidRegion`], never a pixel.

use crate::camera::distortion::{Distortion, UndistortOptions, Undistorted};
use crate::camera::pinhole::Pinhole;
use crate::error::{Error, Result};
use crate::linalg::{Matrix2, Point2, Point3, SMatrix, Vector3, try_normalize};
use crate::math::Real;

/// Number of pinhole intrinsics in the Jacobians: (fx, fy, cx, cy, skew).
pub const N_PINHOLE: usize = 5;

/// A camera: pinhole intrinsics `K` and a distortion model `D` with `N` coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera<S: Real, D> {
    /// The intrinsics K.
    pub pinhole: Pinhole<S>,
    /// The lens distortion D.
    pub distortion: D,
}

/// A projected pixel with its Jacobians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProjectionJacobians<S: Real, const N: usize> {
    /// The pixel u.
    pub pixel: Point2<S>,
    /// The distorted normalised point x_d (before K).
    pub distorted: Point2<S>,
    /// ∂u/∂P for the camera-frame point P (2×3).
    pub d_point: SMatrix<S, 2, 3>,
    /// ∂u/∂(fx, fy, cx, cy, skew) (2×5).
    pub d_pinhole: SMatrix<S, 2, N_PINHOLE>,
    /// ∂u/∂k for the distortion coefficients in the model's order (2×N).
    pub d_distortion: SMatrix<S, 2, N>,
}

/// The normalised point (X/Z, Y/Z).
///
/// # Errors
/// [`Error::NotFinite`] for non-finite input or overflowing quotients, [`Error::BehindCamera`]
/// for Z ≤ 0.
#[inline]
pub fn normalized<S: Real>(p: &Point3<S>) -> Result<Point2<S>> {
    if !(p.z > S::ZERO) {
        return Err(if p.z.is_nan() {
            Error::NotFinite
        } else {
            Error::BehindCamera
        });
    }
    let iz = p.z.recip();
    let (x, y) = (p.x * iz, p.y * iz);
    if !(x.is_finite() && y.is_finite() && iz.is_finite()) {
        return Err(Error::NotFinite);
    }
    Ok(Point2::new(x, y))
}

/// The normalised point (X/Z, Y/Z) and its Jacobian ∂x/∂P = [[1/Z, 0, −X/Z²], [0, 1/Z, −Y/Z²]].
///
/// # Errors
/// [`Error::NotFinite`] for non-finite input or overflowing quotients, [`Error::BehindCamera`]
/// for Z ≤ 0.
#[inline]
pub fn normalized_with_jacobian<S: Real>(p: &Point3<S>) -> Result<(Point2<S>, SMatrix<S, 2, 3>)> {
    if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
        return Err(Error::NotFinite);
    }
    if !(p.z > S::ZERO) {
        return Err(Error::BehindCamera);
    }
    let iz = p.z.recip();
    let (x, y) = (p.x * iz, p.y * iz);
    if !(x.is_finite() && y.is_finite() && iz.is_finite()) {
        return Err(Error::NotFinite);
    }
    let o = S::ZERO;
    let j = SMatrix::<S, 2, 3>::from_row_slice(&[iz, o, -x * iz, o, iz, -y * iz]);
    if !j.iter().all(|v| v.is_finite()) {
        return Err(Error::NotFinite);
    }
    Ok((Point2::new(x, y), j))
}

impl<S: Real, D> Camera<S, D> {
    /// A camera from its intrinsics and distortion.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::model::Camera;
    /// use obscura_core::{OpenCv5, Pinhole};
    /// use obscura_core::linalg::Point3;
    /// let k = Pinhole::try_new(800.0_f64, 800.0, 640.0, 480.0, 0.0).unwrap();
    /// let d = OpenCv5::try_new([-0.2, 0.05, 0.0, 0.0, 0.0]).unwrap();
    /// let cam = Camera::new(k, d);
    /// let px = cam.project(&Point3::new(0.0, 0.0, 2.0)).unwrap();
    /// assert_eq!((px.x, px.y), (640.0, 480.0));
    /// ```
    #[must_use]
    pub const fn new(pinhole: Pinhole<S>, distortion: D) -> Self {
        Self {
            pinhole,
            distortion,
        }
    }

    /// The pixel of a camera-frame point: u = K·D(X/Z, Y/Z).
    ///
    /// # Errors
    /// [`Error::BehindCamera`] for Z ≤ 0, [`Error::OutsideValidRegion`] outside the distortion's
    /// valid region, [`Error::NotFinite`] for non-finite input or an overflowing result.
    #[inline]
    pub fn project<const N: usize>(&self, p: &Point3<S>) -> Result<Point2<S>>
    where
        D: Distortion<S, N>,
    {
        // X/Z, Y/Z without a finiteness check of their own: every distortion model rejects a
        // non-finite normalised point (Error::NotFinite) before using it.
        if !(p.z > S::ZERO) {
            return Err(if p.z.is_nan() {
                Error::NotFinite
            } else {
                Error::BehindCamera
            });
        }
        let iz = p.z.recip();
        let x = Point2::new(p.x * iz, p.y * iz);
        let xd = self.distortion.distort(&x)?;
        self.pinhole.pixel_from_normalized(&xd)
    }

    /// [`project`](Self::project) and its Jacobians with respect to the point, the pinhole
    /// intrinsics and the distortion coefficients, by the chain rule through the three stages:
    ///
    /// ```text
    /// ∂u/∂P = K₂·J_x·∂x/∂P     ∂u/∂k = K₂·J_k     ∂u/∂(fx, fy, cx, cy, s) at x_d
    /// ```
    ///
    /// with K₂ = [[fx, s], [0, fy]] and J_x, J_k the distortion's Jacobians.
    ///
    /// # Errors
    /// As [`project`](Self::project).
    pub fn project_with_jacobians<const N: usize>(
        &self,
        p: &Point3<S>,
    ) -> Result<ProjectionJacobians<S, N>>
    where
        D: Distortion<S, N>,
    {
        let (x, dx_dp) = normalized_with_jacobian(p)?;
        let d = self.distortion.distort_with_jacobians(&x)?;
        let pixel = self.pinhole.pixel_from_normalized(&d.point)?;
        let k2: Matrix2<S> = self.pinhole.d_pixel_d_normalized();
        let d_point = k2 * d.d_point * dx_dp;
        let d_distortion = k2 * d.d_coefficients;
        let d_pinhole = self.pinhole.d_pixel_d_params(&d.point);
        if !(d_point.iter().all(|v| v.is_finite()) && d_distortion.iter().all(|v| v.is_finite())) {
            return Err(Error::NotFinite);
        }
        Ok(ProjectionJacobians {
            pixel,
            distorted: d.point,
            d_point,
            d_pinhole,
            d_distortion,
        })
    }

    /// The undistorted normalised point of a pixel: x = D⁻¹(K⁻¹u), with the undistortion's
    /// iteration count and residual.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite pixel, [`Error::OutsideValidRegion`] when the pixel
    /// has no preimage inside the valid region, [`Error::NotConverged`] when the iteration cap is
    /// hit, and the other errors of the model's [`Distortion::undistort`] ([`Error::BehindCamera`]
    /// for a fisheye pixel whose ray is at 90° or more).
    #[inline]
    pub fn undistort_pixel<const N: usize>(
        &self,
        pixel: &Point2<S>,
        options: &UndistortOptions<S>,
    ) -> Result<Undistorted<S>>
    where
        D: Distortion<S, N>,
    {
        let xd = self.pinhole.normalized_from_pixel(pixel)?;
        self.distortion.undistort(&xd, options)
    }

    /// The unit ray of a pixel, direction of (x, y, 1) for the undistorted normalised point x.
    ///
    /// # Errors
    /// As [`undistort_pixel`](Self::undistort_pixel).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::model::Camera;
    /// use obscura_core::linalg::{Point2, Point3};
    /// use obscura_core::{OpenCv5, Pinhole, UndistortOptions};
    /// let cam = Camera::new(
    ///     Pinhole::try_new(800.0_f64, 800.0, 640.0, 480.0, 0.0).unwrap(),
    ///     OpenCv5::try_new([-0.2, 0.05, 1e-3, -2e-4, 0.0]).unwrap(),
    /// );
    /// let ray = cam.unproject(&Point2::new(100.0, 50.0), &UndistortOptions::default()).unwrap();
    /// let back = cam.project(&Point3::from(ray)).unwrap();
    /// assert!((back.x - 100.0).abs() < 1e-9 && (back.y - 50.0).abs() < 1e-9);
    /// ```
    pub fn unproject<const N: usize>(
        &self,
        pixel: &Point2<S>,
        options: &UndistortOptions<S>,
    ) -> Result<Vector3<S>>
    where
        D: Distortion<S, N>,
    {
        let u = self.undistort_pixel(pixel, options)?;
        try_normalize(&Vector3::new(u.point.x, u.point.y, S::ONE))
    }
}

//! No distortion: the ideal pinhole, x_d = x.

use core::marker::PhantomData;

use super::Distortion;
use super::jacobians::DistortionJacobians;
use super::model::LensModel;
use super::region::ValidRegion;
use super::undistort::{UndistortOptions, Undistorted};
use crate::error::{Error, Result};
use crate::linalg::{Matrix2, Point2, SMatrix};
use crate::math::Real;

/// The identity distortion (model [`LensModel::Pinhole`], no coefficients, valid everywhere).
///
/// ```
/// use obscura_core::camera::distortion::{Distortion, NoDistortion, UndistortOptions};
/// use obscura_core::linalg::Point2;
/// let d = NoDistortion::<f32>::new();
/// let p = Point2::new(3.0, -4.0);
/// assert_eq!(d.distort(&p).unwrap(), p);
/// assert_eq!(d.undistort(&p, &UndistortOptions::default()).unwrap().point, p);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct NoDistortion<S> {
    _scalar: PhantomData<S>,
}

impl<S: Real> NoDistortion<S> {
    /// The identity distortion.
    ///
    /// ```
    /// use obscura_core::camera::distortion::{Distortion, NoDistortion};
    /// assert_eq!(NoDistortion::<f64>::new().coefficients(), []);
    /// ```
    #[inline]
    #[must_use]
    pub const fn new() -> Self {
        Self {
            _scalar: PhantomData,
        }
    }
}

#[inline]
fn finite<S: Real>(p: &Point2<S>) -> Result<Point2<S>> {
    if p.x.is_finite() && p.y.is_finite() {
        Ok(*p)
    } else {
        Err(Error::NotFinite)
    }
}

impl<S: Real> Distortion<S, 0> for NoDistortion<S> {
    const MODEL: LensModel = LensModel::Pinhole;

    #[inline]
    fn coefficients(&self) -> [S; 0] {
        []
    }
    #[inline]
    fn valid_region(&self) -> ValidRegion<S> {
        ValidRegion::UNBOUNDED
    }
    #[inline]
    fn is_valid(&self, point: &Point2<S>) -> bool {
        point.x.is_finite() && point.y.is_finite()
    }
    #[inline]
    fn distort(&self, point: &Point2<S>) -> Result<Point2<S>> {
        finite(point)
    }
    #[inline]
    fn distort_with_jacobians(&self, point: &Point2<S>) -> Result<DistortionJacobians<S, 0>> {
        Ok(DistortionJacobians {
            point: finite(point)?,
            d_point: Matrix2::identity(),
            d_coefficients: SMatrix::<S, 2, 0>::zeros(),
        })
    }
    #[inline]
    fn undistort(
        &self,
        distorted: &Point2<S>,
        options: &UndistortOptions<S>,
    ) -> Result<Undistorted<S>> {
        let _ = options;
        Ok(Undistorted {
            point: finite(distorted)?,
            iterations: 0,
            residual: S::ZERO,
        })
    }
}

//! A distortion model chosen at run time (from a file or a command line), dispatching to the
//! concrete models of the table in [`super::model`].

use super::Distortion;
use super::jacobians::DistortionJacobians;
use super::kannala_brandt::KannalaBrandt4;
use super::model::{LensModel, MAX_DISTORTION_COEFFICIENTS};
use super::none::NoDistortion;
use super::opencv::{OpenCv4, OpenCv5, OpenCv8, OpenCv12};
use super::region::ValidRegion;
use super::undistort::{UndistortOptions, Undistorted};
use crate::error::{Error, Result};
use crate::linalg::{Point2, SMatrix};
use crate::math::Real;

/// Any model of [`LensModel`] with its coefficients.
///
/// Jacobians with respect to the coefficients come as a 2×[`MAX_DISTORTION_COEFFICIENTS`]
/// matrix whose first [`LensModel::n_distortion`] columns are the model's and the rest zero.
///
/// ```
/// use obscura_core::camera::distortion::{AnyDistortion, LensModel, UndistortOptions};
/// use obscura_core::linalg::Point2;
/// let model = LensModel::from_name("opencv8").unwrap();
/// let d = AnyDistortion::try_new(model, &[0.1_f64, 0.01, 0.0, 0.0, 0.0, 0.05, 0.0, 0.0]).unwrap();
/// assert_eq!(d.model(), LensModel::OpenCv8);
/// let xd = d.distort(&Point2::new(0.3, 0.2)).unwrap();
/// let x = d.undistort(&xd, &UndistortOptions::default()).unwrap().point;
/// assert!((x.x - 0.3).abs() < 1e-14 && (x.y - 0.2).abs() < 1e-14);
/// assert!(AnyDistortion::try_new(model, &[0.1_f64; 5]).is_err()); // wrong count
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum AnyDistortion<S: Real> {
    /// [`LensModel::Pinhole`].
    Pinhole(NoDistortion<S>),
    /// [`LensModel::OpenCv4`].
    OpenCv4(OpenCv4<S>),
    /// [`LensModel::OpenCv5`].
    OpenCv5(OpenCv5<S>),
    /// [`LensModel::OpenCv8`].
    OpenCv8(OpenCv8<S>),
    /// [`LensModel::OpenCv12`].
    OpenCv12(OpenCv12<S>),
    /// [`LensModel::KannalaBrandt4`].
    KannalaBrandt4(KannalaBrandt4<S>),
}

/// Applies `$body` to the concrete model inside `$self`, bound to `$d`.
macro_rules! dispatch {
    ($self:expr, $d:ident => $body:expr) => {
        match $self {
            AnyDistortion::Pinhole($d) => $body,
            AnyDistortion::OpenCv4($d) => $body,
            AnyDistortion::OpenCv5($d) => $body,
            AnyDistortion::OpenCv8($d) => $body,
            AnyDistortion::OpenCv12($d) => $body,
            AnyDistortion::KannalaBrandt4($d) => $body,
        }
    };
}

/// Widens a model's Jacobians to the common 2×12 shape.
fn widen<S: Real, const N: usize>(
    j: DistortionJacobians<S, N>,
) -> DistortionJacobians<S, MAX_DISTORTION_COEFFICIENTS> {
    let mut d = SMatrix::<S, 2, MAX_DISTORTION_COEFFICIENTS>::zeros();
    for (mut dst, src) in d.column_iter_mut().zip(j.d_coefficients.column_iter()) {
        dst.copy_from(&src);
    }
    DistortionJacobians {
        point: j.point,
        d_point: j.d_point,
        d_coefficients: d,
    }
}

impl<S: Real> AnyDistortion<S> {
    /// The model `model` with `coefficients` (exactly [`LensModel::n_distortion`] of them, in
    /// the model's order).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a wrong count and as the model's own constructor.
    ///
    /// ```
    /// use obscura_core::camera::distortion::{AnyDistortion, LensModel};
    /// let d = AnyDistortion::try_new(LensModel::KannalaBrandt4, &[0.1_f32, 0.0, 0.0, 0.0]).unwrap();
    /// assert_eq!(d.model().name(), "kannala_brandt4");
    /// assert!(AnyDistortion::<f32>::try_new(LensModel::Pinhole, &[]).is_ok());
    /// ```
    pub fn try_new(model: LensModel, coefficients: &[S]) -> Result<Self> {
        if coefficients.len() != model.n_distortion() {
            return Err(Error::InvalidParameter);
        }
        Ok(match model {
            LensModel::Pinhole => Self::Pinhole(NoDistortion::new()),
            LensModel::OpenCv4 => Self::OpenCv4(OpenCv4::try_from_slice(coefficients)?),
            LensModel::OpenCv5 => Self::OpenCv5(OpenCv5::try_from_slice(coefficients)?),
            LensModel::OpenCv8 => Self::OpenCv8(OpenCv8::try_from_slice(coefficients)?),
            LensModel::OpenCv12 => Self::OpenCv12(OpenCv12::try_from_slice(coefficients)?),
            LensModel::KannalaBrandt4 => {
                Self::KannalaBrandt4(KannalaBrandt4::try_from_slice(coefficients)?)
            }
        })
    }

    /// The model.
    #[must_use]
    pub fn model(&self) -> LensModel {
        match self {
            Self::Pinhole(_) => LensModel::Pinhole,
            Self::OpenCv4(_) => LensModel::OpenCv4,
            Self::OpenCv5(_) => LensModel::OpenCv5,
            Self::OpenCv8(_) => LensModel::OpenCv8,
            Self::OpenCv12(_) => LensModel::OpenCv12,
            Self::KannalaBrandt4(_) => LensModel::KannalaBrandt4,
        }
    }

    /// The coefficients in the model's order (as many as the model has).
    #[must_use]
    pub fn coefficients(&self) -> heapless::Vec<S, MAX_DISTORTION_COEFFICIENTS> {
        let mut v = heapless::Vec::new();
        dispatch!(self, d => {
            for x in d.coefficients() {
                // Cannot fail: no model has more than MAX_DISTORTION_COEFFICIENTS.
                let _ = v.push(x);
            }
        });
        v
    }

    /// See [`Distortion::valid_region`].
    #[must_use]
    pub fn valid_region(&self) -> ValidRegion<S> {
        dispatch!(self, d => d.valid_region())
    }

    /// See [`Distortion::is_valid`].
    #[must_use]
    pub fn is_valid(&self, point: &Point2<S>) -> bool {
        dispatch!(self, d => d.is_valid(point))
    }

    /// See [`Distortion::distort`].
    ///
    /// # Errors
    /// As the model's [`Distortion::distort`].
    pub fn distort(&self, point: &Point2<S>) -> Result<Point2<S>> {
        dispatch!(self, d => d.distort(point))
    }

    /// See [`Distortion::distort_with_jacobians`]; the coefficient Jacobian is padded with
    /// zero columns to [`MAX_DISTORTION_COEFFICIENTS`].
    ///
    /// # Errors
    /// As the model's [`Distortion::distort_with_jacobians`].
    pub fn distort_with_jacobians(
        &self,
        point: &Point2<S>,
    ) -> Result<DistortionJacobians<S, MAX_DISTORTION_COEFFICIENTS>> {
        dispatch!(self, d => d.distort_with_jacobians(point).map(widen))
    }

    /// See [`Distortion::undistort`].
    ///
    /// # Errors
    /// As the model's [`Distortion::undistort`].
    pub fn undistort(
        &self,
        distorted: &Point2<S>,
        options: &UndistortOptions<S>,
    ) -> Result<Undistorted<S>> {
        dispatch!(self, d => d.undistort(distorted, options))
    }
}

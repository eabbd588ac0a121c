//! [`Homog3`]: a point of projective 3-space, (x̃, ỹ, z̃, w̃) ↦ (x̃/w̃, ỹ/w̃, z̃/w̃).

use super::kernels;
use crate::error::{Error, Result};
use crate::linalg::{Point3, Vector3, Vector4};
use crate::math::Real;

/// A homogeneous 3D point (x̃, ỹ, z̃, w̃), defined up to a non-zero scale; w̃ = 0 is a point at
/// infinity (a direction).
///
/// Every value of the type is accepted by the constructors; the fallible operations reject
/// non-finite coordinates ([`Error::NotFinite`]) and the zero vector, which is no point at all
/// ([`Error::ZeroVector`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Homog3<S: Real> {
    /// (x̃, ỹ, z̃, w̃).
    pub coords: Vector4<S>,
}

impl<S: Real> Homog3<S> {
    /// The point (x̃, ỹ, z̃, w̃).
    ///
    /// ```
    /// use obscura_core::Homog3;
    /// let p = Homog3::new(2.0_f64, 4.0, 6.0, 2.0).try_to_point().unwrap();
    /// assert!((p.x - 1.0).abs() < 1e-15 && (p.z - 3.0).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn new(x: S, y: S, z: S, w: S) -> Self {
        Self {
            coords: Vector4::new(x, y, z, w),
        }
    }

    /// The finite point (x, y, z, 1).
    ///
    /// ```
    /// use obscura_core::Homog3;
    /// use obscura_core::linalg::Point3;
    /// let p = Homog3::from_point(&Point3::new(1.0_f32, 2.0, 3.0));
    /// assert_eq!(p.coords.w, 1.0);
    /// ```
    #[inline]
    #[must_use]
    pub fn from_point(p: &Point3<S>) -> Self {
        Self::new(p.x, p.y, p.z, S::ONE)
    }

    /// The point at infinity in the given direction: (dx, dy, dz, 0). It is also the point at
    /// infinity of the opposite direction.
    ///
    /// ```
    /// use obscura_core::Homog3;
    /// use obscura_core::linalg::Vector3;
    /// let d = Homog3::at_infinity(&Vector3::new(0.0_f64, 0.0, 1.0));
    /// assert!(d.is_at_infinity() && d.try_to_point().is_err());
    /// ```
    #[inline]
    #[must_use]
    pub fn at_infinity(direction: &Vector3<S>) -> Self {
        Self::new(direction.x, direction.y, direction.z, S::ZERO)
    }

    #[inline]
    pub(crate) fn from_array([x, y, z, w]: [S; 4]) -> Self {
        Self::new(x, y, z, w)
    }

    #[inline]
    pub(crate) fn to_array(self) -> [S; 4] {
        [self.coords.x, self.coords.y, self.coords.z, self.coords.w]
    }

    /// `true` when w̃ is exactly zero (a point at infinity; also true for the zero vector).
    #[inline]
    #[must_use]
    pub fn is_at_infinity(&self) -> bool {
        self.coords.w == S::ZERO
    }

    /// The Euclidean point (x̃/w̃, ỹ/w̃, z̃/w̃), each coordinate one correctly rounded division.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite coordinate; [`Error::ZeroVector`] for the zero
    /// vector; [`Error::AtInfinity`] for w̃ = 0 and when a division overflows (the point is
    /// farther than the largest finite value). Never returns a non-finite point.
    ///
    /// ```
    /// use obscura_core::{Error, Homog3};
    /// assert_eq!(Homog3::new(1.0_f32, 2.0, 3.0, 1e-39).try_to_point(), Err(Error::AtInfinity));
    /// ```
    pub fn try_to_point(&self) -> Result<Point3<S>> {
        let [x, y, z, w] = self.to_array();
        kernels::checked_max_abs(&[x, y, z, w])?;
        if w == S::ZERO {
            return Err(Error::AtInfinity);
        }
        let (ex, ey, ez) = (x / w, y / w, z / w);
        if ex.is_finite() && ey.is_finite() && ez.is_finite() {
            Ok(Point3::new(ex, ey, ez))
        } else {
            Err(Error::AtInfinity)
        }
    }

    /// The same point scaled to unit Euclidean norm (sign kept), scaled by a power of two first
    /// so that squaring neither overflows nor underflows.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite coordinate, [`Error::ZeroVector`] for zero.
    ///
    /// ```
    /// use obscura_core::Homog3;
    /// let p = Homog3::new(0.0_f64, 3e-300, 0.0, 4e-300).try_normalized().unwrap();
    /// assert!((p.coords.y - 0.6).abs() < 1e-15 && (p.coords.w - 0.8).abs() < 1e-15);
    /// ```
    pub fn try_normalized(&self) -> Result<Self> {
        Ok(Self::from_array(kernels::unit(self.to_array())?))
    }

    /// `true` when both are the same projective point: the sine of the angle between the
    /// homogeneous vectors is at most `tol` (any non-zero scale, either sign). `false` if either
    /// is non-finite or zero.
    ///
    /// ```
    /// use obscura_core::Homog3;
    /// let p = Homog3::new(1.0_f64, 2.0, 3.0, 1.0);
    /// assert!(p.is_same_point(&Homog3::new(-2.0, -4.0, -6.0, -2.0), 1e-15));
    /// ```
    #[must_use]
    pub fn is_same_point(&self, other: &Self, tol: S) -> bool {
        kernels::same_up_to_scale(self.to_array(), other.to_array(), tol)
    }
}

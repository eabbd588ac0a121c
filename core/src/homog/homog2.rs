//! [`Homog2`]: a point of the projective plane, (x̃, ỹ, w̃) ↦ (x̃/w̃, ỹ/w̃).

use super::conditioning::Conditioned;
use super::kernels::{self, CrossKernel};
use super::line2::Line2;
use crate::error::{Error, Result};
use crate::linalg::{Point2, Vector3};
use crate::math::Real;

/// A homogeneous 2D point (x̃, ỹ, w̃), defined up to a non-zero scale. w̃ = 0 is a point at
/// infinity (the direction (x̃, ỹ)).
///
/// Every value of the type is accepted by the constructors; the fallible operations reject
/// non-finite coordinates ([`Error::NotFinite`]) and the zero vector, which is no point at all
/// ([`Error::ZeroVector`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Homog2<S: Real> {
    /// (x̃, ỹ, w̃).
    pub coords: Vector3<S>,
}

impl<S: Real> Homog2<S> {
    /// The point (x̃, ỹ, w̃).
    ///
    /// ```
    /// use obscura_core::Homog2;
    /// let p = Homog2::new(2.0_f64, 4.0, 2.0);
    /// let e = p.try_to_point().unwrap();
    /// assert!((e.x - 1.0).abs() < 1e-15 && (e.y - 2.0).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn new(x: S, y: S, w: S) -> Self {
        Self {
            coords: Vector3::new(x, y, w),
        }
    }

    /// The finite point (x, y, 1).
    ///
    /// ```
    /// use obscura_core::Homog2;
    /// use obscura_core::linalg::Point2;
    /// let p = Homog2::from_point(&Point2::new(3.0_f32, -1.0));
    /// assert_eq!(p.coords.z, 1.0);
    /// ```
    #[inline]
    #[must_use]
    pub fn from_point(p: &Point2<S>) -> Self {
        Self::new(p.x, p.y, S::ONE)
    }

    /// The point at infinity in the direction (dx, dy): (dx, dy, 0). It is also the point at
    /// infinity of the opposite direction (projective points are defined up to sign).
    ///
    /// ```
    /// use obscura_core::Homog2;
    /// let d = Homog2::at_infinity(1.0_f64, 2.0);
    /// assert!(d.is_at_infinity());
    /// assert!(d.try_to_point().is_err());
    /// ```
    #[inline]
    #[must_use]
    pub fn at_infinity(dx: S, dy: S) -> Self {
        Self::new(dx, dy, S::ZERO)
    }

    /// The coordinates as an array [x̃, ỹ, w̃].
    #[inline]
    #[must_use]
    pub(crate) fn to_array(self) -> [S; 3] {
        [self.coords.x, self.coords.y, self.coords.z]
    }

    /// `true` when w̃ is exactly zero (a point at infinity; also true for the zero vector, which
    /// is no point). No tolerance: a tiny w̃ is a valid far point, see
    /// [`try_to_point`](Self::try_to_point) for when it is too far to represent.
    #[inline]
    #[must_use]
    pub fn is_at_infinity(&self) -> bool {
        self.coords.z == S::ZERO
    }

    /// The Euclidean point (x̃/w̃, ỹ/w̃). Each coordinate is one correctly rounded division.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a NaN or infinite coordinate; [`Error::ZeroVector`] for (0, 0, 0);
    /// [`Error::AtInfinity`] for w̃ = 0, and when the division overflows (the point is farther
    /// than the largest finite value, e.g. f32 (1, 2, 1e-39)). Never returns a non-finite point.
    ///
    /// ```
    /// use obscura_core::{Error, Homog2};
    /// assert_eq!(Homog2::new(1.0_f32, 2.0, 1e-39).try_to_point(), Err(Error::AtInfinity));
    /// let p = Homog2::new(1.0_f64, 2.0, 1e-39).try_to_point().unwrap();
    /// assert!((p.x / 1e39 - 1.0).abs() < 1e-15);
    /// ```
    pub fn try_to_point(&self) -> Result<Point2<S>> {
        let [x, y, w] = self.to_array();
        kernels::checked_max_abs(&[x, y, w])?;
        if w == S::ZERO {
            return Err(Error::AtInfinity);
        }
        let (ex, ey) = (x / w, y / w);
        if ex.is_finite() && ey.is_finite() {
            Ok(Point2::new(ex, ey))
        } else {
            Err(Error::AtInfinity)
        }
    }

    /// The same point scaled to unit Euclidean norm, x̃² + ỹ² + w̃² = 1 (the sign is kept).
    /// Scaled by a power of two first, so that squaring neither overflows nor underflows.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite coordinate, [`Error::ZeroVector`] for (0, 0, 0).
    ///
    /// ```
    /// use obscura_core::Homog2;
    /// let p = Homog2::new(3e30_f32, 0.0, 4e30).try_normalized().unwrap();
    /// assert!((p.coords.x - 0.6).abs() < 1e-6 && (p.coords.z - 0.8).abs() < 1e-6);
    /// ```
    pub fn try_normalized(&self) -> Result<Self> {
        let [x, y, w] = kernels::unit(self.to_array())?;
        Ok(Self::new(x, y, w))
    }

    /// The line through two points, l = p × q, each component by a compensated 2×2
    /// determinant (≈ 1.5 ulp however close the points are). The inputs are first scaled by
    /// powers of two (exactly) if their magnitudes are extreme, so the line is p × q up to a
    /// positive power-of-two factor. Two points at infinity give the line at infinity.
    ///
    /// The orientation follows the cross product: for finite points (with w̃ = 1) the normal
    /// (a, b) is the direction q − p rotated by +90° (from the x axis towards the y axis).
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::ZeroVector`] for a zero input, [`Error::Degenerate`] when
    /// the points coincide to working precision: every component of p × q is at most 4ε times
    /// the sum of the magnitudes of its two products (componentwise and scale-invariant; no 0/0
    /// is ever formed; see the [module docs](crate::homog)). Use
    /// [`join_conditioned`](Self::join_conditioned) to learn how close to that the points are.
    ///
    /// ```
    /// use obscura_core::Homog2;
    /// let p = Homog2::new(0.0_f64, 1.0, 1.0);
    /// let q = Homog2::new(1.0_f64, 1.0, 1.0);
    /// let l = p.join(&q).unwrap(); // y = 1
    /// assert!(l.contains(&p, 1e-15) && l.contains(&q, 1e-15));
    /// assert!(p.join(&p).is_err());
    /// ```
    pub fn join(&self, other: &Self) -> Result<Line2<S>> {
        let (r, _, _) = kernels::wedge3(self.to_array(), other.to_array(), CrossKernel::Accurate)?;
        Ok(Line2::from_array(r))
    }

    /// [`join`](Self::join) with the sine of the angle between the homogeneous vectors,
    /// ‖p × q‖ / (‖p‖‖q‖), as a conditioning measure (see [`Conditioned`]).
    ///
    /// # Errors
    /// As [`join`](Self::join).
    ///
    /// ```
    /// use obscura_core::Homog2;
    /// let p = Homog2::new(1.0_f64, 2.0, 1.0);
    /// let q = Homog2::new(1.0 + 1e-12, 2.0, 1.0);
    /// let c = p.join_conditioned(&q).unwrap();
    /// assert!(c.sine < 1e-8 && c.is_ill_conditioned());
    /// ```
    pub fn join_conditioned(&self, other: &Self) -> Result<Conditioned<Line2<S>, S>> {
        let (r, u, v) = kernels::wedge3(self.to_array(), other.to_array(), CrossKernel::Accurate)?;
        Ok(Conditioned {
            value: Line2::from_array(r),
            sine: kernels::sine(&r, &u, &v),
        })
    }

    /// `true` when both are the same projective point: the sine of the angle between the
    /// homogeneous vectors is at most `tol` (any non-zero scale, either sign). `false` if either
    /// is non-finite or zero.
    ///
    /// ```
    /// use obscura_core::Homog2;
    /// let p = Homog2::new(1.0_f64, 2.0, 4.0);
    /// assert!(p.is_same_point(&Homog2::new(-0.5, -1.0, -2.0), 1e-15));
    /// assert!(!p.is_same_point(&Homog2::new(1.0, 2.0, 4.1), 1e-6));
    /// ```
    #[must_use]
    pub fn is_same_point(&self, other: &Self, tol: S) -> bool {
        kernels::same_up_to_scale(self.to_array(), other.to_array(), tol)
    }
}

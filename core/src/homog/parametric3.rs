//! [`ParametricLine3`]: the two-point parametric form r(t) = (1 − t)·p + t·q of a 3D line.

use super::homog3::Homog3;
use super::line3::Line3;
use crate::error::Result;
use crate::linalg::{Point3, Vector3};
use crate::math::Real;

/// A 3D line given by two finite points, r(t) = (1 − t)·p + t·q: r(0) = p, r(1) = q, and t
/// measures position along the segment. This is the form a line is usually *seeded* with;
/// [`Line3`] (Plücker coordinates) is the form for incidence and intersection, and does not keep
/// p, q or the parametrisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParametricLine3<S: Real> {
    /// r(0).
    pub p: Point3<S>,
    /// r(1).
    pub q: Point3<S>,
}

impl<S: Real> ParametricLine3<S> {
    /// The line through p (t = 0) and q (t = 1). Not checked: p = q describes a single point,
    /// which [`to_plucker`](Self::to_plucker) rejects.
    ///
    /// ```
    /// use obscura_core::homog::ParametricLine3;
    /// use obscura_core::linalg::Point3;
    /// let l = ParametricLine3::new(Point3::new(0.0_f64, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0));
    /// assert_eq!(l.point_at(0.25), Point3::new(0.5, 0.0, 0.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn new(p: Point3<S>, q: Point3<S>) -> Self {
        Self { p, q }
    }

    /// r(t) = (1 − t)·p + t·q, evaluated in that form: exactly p at t = 0 and exactly q at t = 1,
    /// with a rounding error of ≈ ε(|1 − t||p| + |t||q|) per coordinate elsewhere. Finite for
    /// finite inputs unless the result overflows (huge t).
    ///
    /// ```
    /// use obscura_core::homog::ParametricLine3;
    /// use obscura_core::linalg::Point3;
    /// let l = ParametricLine3::new(Point3::new(0.1_f32, 0.2, 0.3), Point3::new(-1.0, 4.0, 9.0));
    /// assert_eq!(l.point_at(1.0), l.q);
    /// assert_eq!(l.point_at(0.0), l.p);
    /// ```
    #[inline]
    #[must_use]
    pub fn point_at(&self, t: S) -> Point3<S> {
        let s = S::ONE - t;
        Point3::new(
            s * self.p.x + t * self.q.x,
            s * self.p.y + t * self.q.y,
            s * self.p.z + t * self.q.z,
        )
    }

    /// The direction q − p (dr/dt).
    #[inline]
    #[must_use]
    pub fn direction(&self) -> Vector3<S> {
        self.q - self.p
    }

    /// The Plücker form: `Line3::through(p, q)`, i.e. d = q − p, m = p × q (compensated).
    ///
    /// # Errors
    /// As [`Line3::through`]: [`Error::NotFinite`](crate::Error::NotFinite), and
    /// [`Error::Degenerate`](crate::Error::Degenerate) when p and q coincide to working
    /// precision.
    ///
    /// ```
    /// use obscura_core::homog::ParametricLine3;
    /// use obscura_core::linalg::Point3;
    /// let seed = ParametricLine3::new(Point3::new(1.0_f64, 0.0, 0.0), Point3::new(1.0, 1.0, 0.0));
    /// let l = seed.to_plucker().unwrap();
    /// assert!((l.distance_to(&Point3::origin()).unwrap() - 1.0).abs() < 1e-15);
    /// ```
    pub fn to_plucker(&self) -> Result<Line3<S>> {
        Line3::through(&Homog3::from_point(&self.p), &Homog3::from_point(&self.q))
    }

    /// A parametric form of a finite line: p is its point closest to the origin and q = p + d̂,
    /// so t is the arc length along the (oriented) direction.
    ///
    /// # Errors
    /// As [`Line3::closest_point_to_origin`]: [`Error::AtInfinity`](crate::Error::AtInfinity)
    /// for a line at infinity, [`Error::ZeroVector`](crate::Error::ZeroVector),
    /// [`Error::NotFinite`](crate::Error::NotFinite).
    ///
    /// ```
    /// use obscura_core::Line3;
    /// use obscura_core::homog::ParametricLine3;
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let (p, d) = (Point3::new(3.0_f64, 1.0, 0.0), Vector3::new(0.0, 0.0, 2.0));
    /// let l = Line3::from_point_direction(&p, &d).unwrap();
    /// let seed = ParametricLine3::from_line(&l).unwrap();
    /// assert!((seed.point_at(2.0) - Point3::new(3.0, 1.0, 2.0)).norm() < 1e-15);
    /// ```
    pub fn from_line(line: &Line3<S>) -> Result<Self> {
        let p = line.closest_point_to_origin()?;
        let d = line.try_normalized()?.direction;
        Ok(Self { p, q: p + d })
    }
}

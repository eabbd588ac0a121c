//! [`Line3`]: a line of projective 3-space in Plücker coordinates (4 degrees of freedom).

use super::homog3::Homog3;
use super::kernels::{self, AccurateNorm};
use super::plane3::Plane3;
use crate::error::{Error, Result};
use crate::linalg::{Point3, Vector3};
use crate::math::Real;

/// A 3D line in Plücker coordinates (d, m): direction d and moment m = p × d for any point p on
/// the line, with the Plücker constraint d·m = 0. Defined up to a non-zero scale; d = 0 is a
/// line at infinity.
///
/// Six homogeneous coordinates with one constraint: 4 degrees of freedom. For a finite line,
/// after [`try_normalized`](Self::try_normalized) (‖d‖ = 1), ‖m‖ is the distance of the line
/// from the origin and d × m is the point of the line closest to the origin. A line at
/// infinity (d = 0, m ≠ 0) is the line at infinity of the planes with normal m.
///
/// Plücker coordinates do not keep the two points a line was made from; for the parametric
/// form r(t) = (1 − t)p + tq use [`ParametricLine3`](super::ParametricLine3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line3<S: Real> {
    /// Direction d.
    pub direction: Vector3<S>,
    /// Moment m = p × d.
    pub moment: Vector3<S>,
}

impl<S: Real> Line3<S> {
    /// The line with the given Plücker coordinates, without checking the constraint d·m = 0
    /// (precondition: it holds up to rounding, see [`plucker_residual`](Self::plucker_residual)).
    /// Operations on coordinates that violate it compute with them as given.
    ///
    /// ```
    /// use obscura_core::Line3;
    /// use obscura_core::linalg::Vector3;
    /// // The x axis shifted to y = 1: direction (1, 0, 0), moment (0, 1, 0) × (1, 0, 0).
    /// let (d, m) = (Vector3::new(1.0_f64, 0.0, 0.0), Vector3::new(0.0, 0.0, -1.0));
    /// let l = Line3::from_plucker_unchecked(d, m);
    /// assert_eq!(l.plucker_residual(), 0.0);
    /// ```
    #[inline]
    #[must_use]
    pub fn from_plucker_unchecked(direction: Vector3<S>, moment: Vector3<S>) -> Self {
        Self { direction, moment }
    }

    /// The line with the given Plücker coordinates, checked: finite, not all zero, and
    /// |d·m| ≤ tol·‖d‖‖m‖ (see [`plucker_residual`](Self::plucker_residual)).
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::ZeroVector`] when d = m = 0, [`Error::InvalidParameter`]
    /// when the Plücker constraint is violated by more than `tol`.
    ///
    /// ```
    /// use obscura_core::{Error, Line3};
    /// use obscura_core::linalg::Vector3;
    /// let d = Vector3::new(1.0_f64, 0.0, 0.0);
    /// assert!(Line3::try_from_plucker(d, Vector3::new(0.0, 2.0, 3.0), 1e-12).is_ok());
    /// let bad = Line3::try_from_plucker(d, Vector3::new(1.0, 0.0, 0.0), 1e-12);
    /// assert_eq!(bad, Err(Error::InvalidParameter));
    /// ```
    pub fn try_from_plucker(direction: Vector3<S>, moment: Vector3<S>, tol: S) -> Result<Self> {
        let line = Self { direction, moment };
        kernels::checked_max_abs(&line.to_array())?;
        if line.plucker_residual() <= tol {
            Ok(line)
        } else {
            Err(Error::InvalidParameter)
        }
    }

    #[inline]
    fn from_parts([dx, dy, dz]: [S; 3], [mx, my, mz]: [S; 3]) -> Self {
        Self {
            direction: Vector3::new(dx, dy, dz),
            moment: Vector3::new(mx, my, mz),
        }
    }

    #[inline]
    pub(crate) fn to_array(self) -> [S; 6] {
        let (d, m) = (&self.direction, &self.moment);
        [d.x, d.y, d.z, m.x, m.y, m.z]
    }

    /// The line through two homogeneous points: d = w_p·q̃ − w_q·p̃ and m = p̃ × q̃ (the 2×2
    /// minors of [p; q], each compensated). For finite points with w = 1 that is d = q − p,
    /// m = p × q. A finite point and a point at infinity give the line through the point in
    /// that direction; two points at infinity give a line at infinity. The inputs are scaled by
    /// powers of two (exactly) when their magnitudes are extreme, so the coordinates are those
    /// above up to a positive power-of-two factor.
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::ZeroVector`] for a zero input, [`Error::Degenerate`] when
    /// the points coincide to working precision (every minor at most 4ε times the sum of the
    /// magnitudes of its two products; see the [module docs](crate::homog)).
    ///
    /// ```
    /// use obscura_core::{Homog3, Line3};
    /// let p = Homog3::new(1.0_f64, 0.0, 0.0, 1.0);
    /// let q = Homog3::new(1.0_f64, 2.0, 0.0, 1.0);
    /// let l = Line3::through(&p, &q).unwrap();
    /// assert_eq!((l.direction.y, l.moment.z), (2.0, 2.0));
    /// assert!(l.contains(&p, 1e-15) && l.contains(&q, 1e-15));
    /// assert!(Line3::through(&p, &p).is_err());
    /// ```
    pub fn through(p: &Homog3<S>, q: &Homog3<S>) -> Result<Self> {
        let (p, q) = kernels::scaled_pair(p.to_array(), q.to_array(), 2)?;
        let (d, m, bd, bm) = kernels::plucker_of_points(p, q);
        let [dx, dy, dz] = d;
        let [mx, my, mz] = m;
        let [ax, ay, az] = bd;
        let [bx, by, bz] = bm;
        if kernels::negligible(&[dx, dy, dz, mx, my, mz], &[ax, ay, az, bx, by, bz]) {
            return Err(Error::Degenerate);
        }
        Ok(Self::from_parts(d, m))
    }

    /// The line through a point with a direction: (d, p × d), the moment by compensated
    /// products. The direction is scaled by a power of two first (its length is irrelevant).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for non-finite input or when the moment overflows (|p| near the
    /// largest finite value), [`Error::ZeroVector`] for a zero direction.
    ///
    /// ```
    /// use obscura_core::Line3;
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let (p, d) = (Point3::new(0.0_f64, 0.0, 1.0), Vector3::new(1.0, 0.0, 0.0));
    /// let l = Line3::from_point_direction(&p, &d).unwrap();
    /// assert!((l.distance_to(&Point3::origin()).unwrap() - 1.0).abs() < 1e-15);
    /// ```
    pub fn from_point_direction(p: &Point3<S>, direction: &Vector3<S>) -> Result<Self> {
        let pt = [p.x, p.y, p.z];
        if !pt.iter().all(|x| x.is_finite()) {
            return Err(Error::NotFinite);
        }
        let dir = [direction.x, direction.y, direction.z];
        let m = kernels::checked_max_abs(&dir)?;
        let d = kernels::scale_by_exponent_of(dir, m);
        let moment = kernels::cross_accurate(pt, d);
        if !moment.iter().all(|x| x.is_finite()) {
            return Err(Error::NotFinite);
        }
        Ok(Self::from_parts(d, moment))
    }

    /// `true` for a line at infinity: d = 0 exactly and m ≠ 0.
    #[inline]
    #[must_use]
    pub fn is_at_infinity(&self) -> bool {
        let d = &self.direction;
        let m = &self.moment;
        d.x == S::ZERO
            && d.y == S::ZERO
            && d.z == S::ZERO
            && (m.x != S::ZERO || m.y != S::ZERO || m.z != S::ZERO)
    }

    /// The same line scaled to a unit direction, (d, m)/‖d‖ (orientation kept): then ‖m‖ is
    /// the distance from the origin. Scaled by a power of two first, so nothing overflows or
    /// underflows in the norm.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for non-finite coordinates or when ‖m‖/‖d‖ overflows,
    /// [`Error::AtInfinity`] for a line at infinity, [`Error::ZeroVector`] for d = m = 0.
    ///
    /// ```
    /// use obscura_core::Line3;
    /// use obscura_core::linalg::Vector3;
    /// let (d, m) = (Vector3::new(0.0_f64, 0.0, 2.0), Vector3::new(6.0, 0.0, 0.0));
    /// let l = Line3::from_plucker_unchecked(d, m);
    /// let n = l.try_normalized().unwrap();
    /// assert_eq!((n.direction.z, n.moment.x), (1.0, 3.0));
    /// ```
    pub fn try_normalized(&self) -> Result<Self> {
        let (d, m) = self.unit_parts()?;
        Ok(Self::from_parts(d, m))
    }

    /// (d̂, m/‖d‖) with the checks of [`try_normalized`](Self::try_normalized).
    fn unit_parts(&self) -> Result<([S; 3], [S; 3])> {
        let [dx, dy, dz, mx, my, mz] = self.to_array();
        kernels::checked_max_abs(&[dx, dy, dz, mx, my, mz])?;
        let md = kernels::max_abs(&[dx, dy, dz]);
        if md == S::ZERO {
            return Err(Error::AtInfinity);
        }
        let [dx, dy, dz, mx, my, mz] = kernels::scale_by_exponent_of([dx, dy, dz, mx, my, mz], md);
        let n = AccurateNorm::of(&[dx, dy, dz]);
        let d = [dx, dy, dz].map(|x| n.divide(x));
        let m = [mx, my, mz].map(|x| n.divide(x));
        if m.iter().all(|x| x.is_finite()) {
            Ok((d, m))
        } else {
            Err(Error::NotFinite)
        }
    }

    /// How far the coordinates are from satisfying the Plücker constraint, relatively:
    /// |d·m| / (‖d‖‖m‖) ∈ [0, 1] (compensated dot product on power-of-two-scaled parts). 0 when
    /// d or m is zero (lines through the origin, lines at infinity); NaN for non-finite input.
    /// Lines built by this module have a residual of a few ε.
    ///
    /// ```
    /// use obscura_core::{Homog3, Line3};
    /// let (p, q) = (Homog3::new(0.1_f64, 0.2, 0.3, 1.0), Homog3::new(-3.0, 0.7, 1.1, 1.0));
    /// let l = Line3::through(&p, &q).unwrap();
    /// assert!(l.plucker_residual() < 4.0 * f64::EPSILON);
    /// ```
    #[must_use]
    pub fn plucker_residual(&self) -> S {
        let [dx, dy, dz, mx, my, mz] = self.to_array();
        if !self.to_array().iter().all(|x| x.is_finite()) {
            return S::NAN;
        }
        let md = kernels::max_abs(&[dx, dy, dz]);
        let mm = kernels::max_abs(&[mx, my, mz]);
        if md == S::ZERO || mm == S::ZERO {
            return S::ZERO;
        }
        let d = kernels::scale_by_exponent_of([dx, dy, dz], md);
        let m = kernels::scale_by_exponent_of([mx, my, mz], mm);
        kernels::dot2(d, m).abs() / (kernels::norm(&d) * kernels::norm(&m))
    }

    /// The point of the line closest to the origin, d × m / ‖d‖² (computed on the normalised
    /// line as d̂ × m̂ with compensated products).
    ///
    /// # Errors
    /// As [`try_normalized`](Self::try_normalized); also [`Error::NotFinite`] if the point
    /// overflows.
    ///
    /// ```
    /// use obscura_core::Line3;
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let (p, d) = (Point3::new(5.0_f64, 2.0, 0.0), Vector3::new(1.0, 0.0, 0.0));
    /// let l = Line3::from_point_direction(&p, &d).unwrap();
    /// let p = l.closest_point_to_origin().unwrap();
    /// assert!(p.x.abs() < 1e-15 && (p.y - 2.0).abs() < 1e-15);
    /// ```
    pub fn closest_point_to_origin(&self) -> Result<Point3<S>> {
        let (d, m) = self.unit_parts()?;
        let [x, y, z] = kernels::cross_accurate(d, m);
        finite_point(x, y, z)
    }

    /// The moment of the unit-direction line about `p`, m̂ − p × d̂ (compensated), and d̂.
    fn moment_about(&self, p: &Point3<S>) -> Result<([S; 3], [S; 3])> {
        if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
            return Err(Error::NotFinite);
        }
        let (d, m) = self.unit_parts()?;
        let [dx, dy, dz] = d;
        let [mx, my, mz] = m;
        let (x, y, z) = (p.x, p.y, p.z);
        let mp = [
            kernels::dot2([S::ONE, -y, z], [mx, dz, dy]),
            kernels::dot2([S::ONE, -z, x], [my, dx, dz]),
            kernels::dot2([S::ONE, -x, y], [mz, dy, dx]),
        ];
        if mp.iter().all(|v| v.is_finite()) {
            Ok((d, mp))
        } else {
            Err(Error::NotFinite)
        }
    }

    /// The point of the line closest to `p`: p + d̂ × (m̂ − p × d̂), i.e. the foot of the
    /// perpendicular, computed relative to p so that it stays accurate far from the origin.
    ///
    /// # Errors
    /// As [`try_normalized`](Self::try_normalized); [`Error::NotFinite`] for a non-finite point
    /// or an overflowing result.
    ///
    /// ```
    /// use obscura_core::Line3;
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let z = Vector3::new(0.0_f64, 0.0, 1.0);
    /// let l = Line3::from_point_direction(&Point3::origin(), &z).unwrap();
    /// let f = l.closest_point(&Point3::new(3.0, 4.0, 7.0)).unwrap();
    /// assert!(f.x.abs() < 1e-15 && f.y.abs() < 1e-15 && (f.z - 7.0).abs() < 1e-15);
    /// ```
    pub fn closest_point(&self, p: &Point3<S>) -> Result<Point3<S>> {
        let (d, mp) = self.moment_about(p)?;
        let [ox, oy, oz] = kernels::cross_accurate(d, mp);
        finite_point(p.x + ox, p.y + oy, p.z + oz)
    }

    /// The distance of a point from the line, ‖m̂ − p × d̂‖ (the norm of the moment about p).
    ///
    /// # Errors
    /// As [`closest_point`](Self::closest_point).
    ///
    /// ```
    /// use obscura_core::Line3;
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let z = Vector3::new(0.0_f64, 0.0, 1.0);
    /// let l = Line3::from_point_direction(&Point3::origin(), &z).unwrap();
    /// assert!((l.distance_to(&Point3::new(3.0, 4.0, 7.0)).unwrap() - 5.0).abs() < 1e-15);
    /// ```
    pub fn distance_to(&self, p: &Point3<S>) -> Result<S> {
        let (_, mp) = self.moment_about(p)?;
        let d = kernels::norm(&mp);
        if d.is_finite() {
            Ok(d)
        } else {
            Err(Error::NotFinite)
        }
    }

    /// `true` when the homogeneous point X = (x̃, w) lies on the line to within `tol`,
    /// relatively: the incidence residual (w·m − x̃ × d, x̃·m), zero exactly for points of the
    /// line (including its point at infinity, x̃ ∥ d, w = 0), has norm ≤ tol·‖(d, m)‖‖X‖.
    /// Compensated; `false` for non-finite or zero input.
    ///
    /// ```
    /// use obscura_core::{Homog3, Line3};
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let (p, d) = (Point3::new(1.0_f64, 1.0, 0.0), Vector3::new(0.0, 0.0, 1.0));
    /// let l = Line3::from_point_direction(&p, &d).unwrap();
    /// assert!(l.contains(&Homog3::new(2.0, 2.0, 10.0, 2.0), 1e-15));
    /// assert!(l.contains(&Homog3::new(0.0, 0.0, 1.0, 0.0), 1e-15)); // its point at infinity
    /// assert!(!l.contains(&Homog3::new(1.0, 1.1, 0.0, 1.0), 1e-6));
    /// ```
    #[must_use]
    pub fn contains(&self, p: &Homog3<S>, tol: S) -> bool {
        let (Ok(l), Ok(x)) = (
            kernels::rescale(self.to_array()),
            kernels::rescale(p.to_array()),
        ) else {
            return false;
        };
        let [dx, dy, dz, mx, my, mz] = l;
        let [x, y, z, w] = x;
        let residual = [
            kernels::dot2([w, -y, z], [mx, dz, dy]),
            kernels::dot2([w, -z, x], [my, dx, dz]),
            kernels::dot2([w, -x, y], [mz, dy, dx]),
            kernels::dot2([x, y, z], [mx, my, mz]),
        ];
        kernels::norm(&residual) <= tol * kernels::norm(&l) * kernels::norm(&[x, y, z, w])
    }

    /// The point where the line meets a plane (n, δ): X = (n × m − δ·d, n·d), every component
    /// a compensated 3-term dot product, so a nearly parallel line still gives an accurate,
    /// finite point (direction (1, 0, 1e-17) from (0, 0, 1) against z = 0: x = −1e17).
    /// A line parallel to the plane gives its point at infinity (w = 0). The result stays
    /// homogeneous; dehomogenise with [`Homog3::try_to_point`].
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::ZeroVector`] for a zero line or plane,
    /// [`Error::Degenerate`] when the line lies in the plane (X is zero to working precision,
    /// componentwise).
    ///
    /// ```
    /// use obscura_core::{Error, Line3, Plane3};
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let z0 = Plane3::new(0.0_f64, 0.0, 1.0, 0.0);
    /// let up = Point3::new(0.0, 0.0, 1.0);
    /// let l = Line3::from_point_direction(&up, &Vector3::new(1.0, 0.0, 1e-17)).unwrap();
    /// let x = l.meet_plane(&z0).unwrap().try_to_point().unwrap();
    /// assert!((x.x / -1e17 - 1.0).abs() < 1e-15);
    /// let x = Vector3::new(1.0, 0.0, 0.0);
    /// let parallel = Line3::from_point_direction(&up, &x).unwrap();
    /// assert!(parallel.meet_plane(&z0).unwrap().is_at_infinity());
    /// let inside = Line3::from_point_direction(&Point3::origin(), &x).unwrap();
    /// assert_eq!(inside.meet_plane(&z0), Err(Error::Degenerate));
    /// ```
    pub fn meet_plane(&self, plane: &Plane3<S>) -> Result<Homog3<S>> {
        let (l, pl) = kernels::scaled_pair(self.to_array(), plane.to_array(), 2)?;
        let (x, bound) = line_plane_meet(l, pl);
        if kernels::negligible(&x, &bound) {
            return Err(Error::Degenerate);
        }
        Ok(Homog3::from_array(x))
    }

    /// `true` when both are the same line up to a non-zero scale (either sign): the sine of the
    /// angle between the Plücker 6-vectors is at most `tol`.
    ///
    /// ```
    /// use obscura_core::{Homog3, Line3};
    /// let p = Homog3::new(0.0_f64, 1.0, 2.0, 1.0);
    /// let q = Homog3::new(3.0_f64, 1.0, 0.0, 1.0);
    /// let a = Line3::through(&p, &q).unwrap();
    /// let b = Line3::through(&q, &p).unwrap(); // opposite orientation
    /// assert!(a.is_same_line(&b, 1e-15));
    /// ```
    #[must_use]
    pub fn is_same_line(&self, other: &Self, tol: S) -> bool {
        kernels::same_up_to_scale(self.to_array(), other.to_array(), tol)
    }
}

/// The meet (n × m − δ·d, n·d) of a scaled line and a scaled plane with its componentwise
/// bounds ([`Line3::meet_plane`]).
#[inline]
fn line_plane_meet<S: Real>(l: [S; 6], pl: [S; 4]) -> ([S; 4], [S; 4]) {
    let [dx, dy, dz, mx, my, mz] = l;
    let [nx, ny, nz, delta] = pl;
    let x = [
        kernels::dot2([ny, -nz, -delta], [mz, my, dx]),
        kernels::dot2([nz, -nx, -delta], [mx, mz, dy]),
        kernels::dot2([nx, -ny, -delta], [my, mx, dz]),
        kernels::dot2([nx, ny, nz], [dx, dy, dz]),
    ];
    let [adx, ady, adz, amx, amy, amz] = l.map(Real::abs);
    let [anx, any, anz, ad] = pl.map(Real::abs);
    let bound = [
        any * amz + anz * amy + ad * adx,
        anz * amx + anx * amz + ad * ady,
        anx * amy + any * amx + ad * adz,
        anx * adx + any * ady + anz * adz,
    ];
    (x, bound)
}

/// A point, or [`Error::NotFinite`] if a coordinate overflowed.
#[inline]
fn finite_point<S: Real>(x: S, y: S, z: S) -> Result<Point3<S>> {
    if x.is_finite() && y.is_finite() && z.is_finite() {
        Ok(Point3::new(x, y, z))
    } else {
        Err(Error::NotFinite)
    }
}

//! [`Plane3`]: a plane of projective 3-space, ax + by + cz + d·w = 0.

use super::conditioning::Conditioned;
use super::homog3::Homog3;
use super::kernels::{self, AccurateNorm};
use super::line3::Line3;
use crate::error::{Error, Result};
use crate::linalg::{Point3, Vector3, Vector4};
use crate::math::Real;
use crate::math::compensated::diff_of_products;

/// A homogeneous plane (a, b, c, d): the points with a·x̃ + b·ỹ + c·z̃ + d·w̃ = 0. (0, 0, 0, d)
/// is the plane at infinity.
///
/// Defined up to a non-zero scale. The *normal form* has a unit normal n = (a, b, c); then the
/// plane is {x : n·x = δ} with δ = −d the signed distance of the plane from the origin along
/// n. The *spherical form* (θ, φ, δ) writes the unit normal with the polar angle θ ∈ [0, π]
/// from the +z axis and the azimuth φ ∈ [−π, π] from the +x axis towards +y:
///
/// ```text
/// n = (sin θ cos φ, sin θ sin φ, cos θ)
/// ```
///
/// The sign of (a, b, c, d) orients the plane (n points to its positive side); the normal and
/// spherical forms keep it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane3<S: Real> {
    /// (a, b, c, d).
    pub coords: Vector4<S>,
}

impl<S: Real> Plane3<S> {
    /// The plane (a, b, c, d).
    ///
    /// ```
    /// use obscura_core::Plane3;
    /// use obscura_core::linalg::Point3;
    /// let z1 = Plane3::new(0.0_f64, 0.0, 1.0, -1.0); // z = 1
    /// assert!((z1.signed_distance(&Point3::new(4.0, 5.0, 3.0)).unwrap() - 2.0).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn new(a: S, b: S, c: S, d: S) -> Self {
        Self {
            coords: Vector4::new(a, b, c, d),
        }
    }

    #[inline]
    pub(crate) fn from_array([a, b, c, d]: [S; 4]) -> Self {
        Self::new(a, b, c, d)
    }

    #[inline]
    pub(crate) fn to_array(self) -> [S; 4] {
        [self.coords.x, self.coords.y, self.coords.z, self.coords.w]
    }

    /// The plane at infinity (0, 0, 0, 1), on which every point at infinity lies.
    ///
    /// ```
    /// use obscura_core::{Homog3, Plane3};
    /// use obscura_core::linalg::Vector3;
    /// let p = Plane3::<f64>::at_infinity();
    /// assert!(p.is_at_infinity());
    /// assert!(p.contains(&Homog3::at_infinity(&Vector3::new(1.0, 2.0, 3.0)), 0.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn at_infinity() -> Self {
        Self::new(S::ZERO, S::ZERO, S::ZERO, S::ONE)
    }

    /// `true` for the plane at infinity: a = b = c = 0 exactly and d ≠ 0.
    #[inline]
    #[must_use]
    pub fn is_at_infinity(&self) -> bool {
        let [a, b, c, d] = self.to_array();
        a == S::ZERO && b == S::ZERO && c == S::ZERO && d != S::ZERO
    }

    /// The plane n·x = δ for a normal `n` of any non-zero length (it is normalised) and signed
    /// distance `δ` along n̂: (n̂, −δ).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for non-finite input, [`Error::ZeroVector`] for n = 0.
    ///
    /// ```
    /// use obscura_core::Plane3;
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let n = Vector3::new(0.0_f64, 0.0, 5.0);
    /// let p = Plane3::from_normal_distance(&n, 2.0).unwrap(); // z = 2
    /// assert!((p.signed_distance(&Point3::origin()).unwrap() + 2.0).abs() < 1e-15);
    /// ```
    pub fn from_normal_distance(n: &Vector3<S>, distance: S) -> Result<Self> {
        if !distance.is_finite() {
            return Err(Error::NotFinite);
        }
        let [a, b, c] = kernels::unit([n.x, n.y, n.z])?;
        Ok(Self::new(a, b, c, -distance))
    }

    /// The plane with unit normal n = (sin θ cos φ, sin θ sin φ, cos θ) (θ polar angle from +z,
    /// φ azimuth from +x towards +y, radians) at signed distance δ: n·x = δ.
    ///
    /// Defined for all finite angles; non-finite inputs give non-finite coefficients, which the
    /// fallible operations reject with [`Error::NotFinite`].
    ///
    /// ```
    /// use obscura_core::Plane3;
    /// let p = Plane3::from_spherical(1.0_f64, -2.0, 0.5);
    /// let (theta, phi, d) = p.try_to_spherical().unwrap();
    /// assert!((theta - 1.0).abs() < 1e-15 && (phi + 2.0).abs() < 1e-15);
    /// assert!((d - 0.5).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn from_spherical(theta: S, phi: S, distance: S) -> Self {
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        Self::new(st * cp, st * sp, ct, -distance)
    }

    /// The plane through three homogeneous points: the 4-vector orthogonal to all three (their
    /// generalised cross product), computed as the compensated Plücker line p ∧ q joined with r.
    /// For finite points the normal is (q − p) × (r − p) (right-handed: counter-clockwise p, q, r
    /// seen from the side the normal points to). Points at infinity are allowed (a finite point
    /// and two directions give the plane through the point spanned by them). The inputs are
    /// scaled by powers of two (exactly) when extreme.
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::ZeroVector`] for a zero input, [`Error::Degenerate`] when
    /// the points are collinear or coincide to working precision (each coefficient within 4ε of
    /// the sum of the magnitudes of its six triple products).
    ///
    /// ```
    /// use obscura_core::{Error, Homog3, Plane3};
    /// let o = Homog3::new(0.0_f64, 0.0, 0.0, 1.0);
    /// let x = Homog3::new(1.0_f64, 0.0, 0.0, 1.0);
    /// let y = Homog3::new(0.0_f64, 1.0, 0.0, 1.0);
    /// let p = Plane3::through_points(&o, &x, &y).unwrap();
    /// assert_eq!((p.coords.x, p.coords.y, p.coords.z, p.coords.w), (0.0, 0.0, 1.0, 0.0));
    /// let xx = Homog3::new(2.0_f64, 0.0, 0.0, 1.0);
    /// assert_eq!(Plane3::through_points(&o, &x, &xx), Err(Error::Degenerate));
    /// ```
    pub fn through_points(p: &Homog3<S>, q: &Homog3<S>, r: &Homog3<S>) -> Result<Self> {
        let (w, _) = kernels::triple_wedge(p.to_array(), q.to_array(), r.to_array())?;
        Ok(Self::from_array(w))
    }

    /// [`through_points`](Self::through_points) with the generalised sine
    /// ‖p ∧ q ∧ r‖ / (‖p‖‖q‖‖r‖) of the homogeneous points as a conditioning measure (see
    /// [`Conditioned`]): small for nearly collinear points.
    ///
    /// # Errors
    /// As [`through_points`](Self::through_points).
    ///
    /// ```
    /// use obscura_core::{Homog3, Plane3};
    /// let o = Homog3::new(0.0_f64, 0.0, 0.0, 1.0);
    /// let a = Homog3::new(1.0_f64, 1.0, 1.0, 1.0);
    /// let b = Homog3::new(2.0_f64, 2.0, 2.0 + 1e-9, 1.0);
    /// let p = Plane3::through_points_conditioned(&o, &a, &b).unwrap();
    /// assert!(p.is_ill_conditioned());
    /// ```
    pub fn through_points_conditioned(
        p: &Homog3<S>,
        q: &Homog3<S>,
        r: &Homog3<S>,
    ) -> Result<Conditioned<Self, S>> {
        let (w, [p, q, r]) = kernels::triple_wedge(p.to_array(), q.to_array(), r.to_array())?;
        let sine =
            ((kernels::norm(&w) / kernels::norm(&p)) / kernels::norm(&q)) / kernels::norm(&r);
        Ok(Conditioned {
            value: Self::from_array(w),
            sine,
        })
    }

    /// The plane containing a line (d, m) and a point X = (x̃, w): (w·m + d × x̃, −x̃·m), each
    /// coefficient a compensated dot product. The orientation matches
    /// [`through_points`](Self::through_points) for the line `Line3::through(p, q)`.
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::ZeroVector`] for a zero line or point,
    /// [`Error::Degenerate`] when the point lies on the line (to working precision,
    /// componentwise).
    ///
    /// ```
    /// use obscura_core::{Homog3, Line3, Plane3};
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let z = Vector3::new(0.0_f64, 0.0, 1.0);
    /// let axis = Line3::from_point_direction(&Point3::origin(), &z).unwrap();
    /// let x1 = Homog3::new(1.0, 0.0, 0.0, 1.0);
    /// let p = Plane3::through_line_point(&axis, &x1).unwrap(); // y = 0
    /// assert!(p.is_same_plane(&Plane3::new(0.0, 1.0, 0.0, 0.0), 1e-15));
    /// ```
    pub fn through_line_point(line: &Line3<S>, point: &Homog3<S>) -> Result<Self> {
        let (l, r) = kernels::scaled_pair(line.to_array(), point.to_array(), 2)?;
        let (plane, bound) = line_point_join(l, r);
        if kernels::negligible(&plane, &bound) {
            return Err(Error::Degenerate);
        }
        Ok(Self::from_array(plane))
    }

    /// Unit normal with the checks of the metric operations: the coefficients scaled by the
    /// power of two of max(|a|, |b|, |c|) and the norm of the scaled normal (in [1, 2√3)).
    fn scaled_with_norm(&self) -> Result<([S; 4], AccurateNorm<S>)> {
        let v = self.to_array();
        kernels::checked_max_abs(&v)?;
        let [a, b, c, _] = v;
        let m = kernels::max_abs(&[a, b, c]);
        if m == S::ZERO {
            return Err(Error::AtInfinity);
        }
        let v = kernels::scale_by_exponent_of(v, m);
        let [a, b, c, d] = v;
        if !d.is_finite() {
            // |d| / ‖n‖ overflows: the plane is farther than MAX from the origin.
            return Err(Error::NotFinite);
        }
        Ok((v, AccurateNorm::of(&[a, b, c])))
    }

    /// The normal form: (a, b, c, d)/‖(a, b, c)‖ with a unit normal, orientation kept; scaled by
    /// a power of two first, so nothing overflows or underflows, with a compensated norm (≈ 1 ulp
    /// per coefficient).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for non-finite coefficients or when d/‖n‖ overflows;
    /// [`Error::AtInfinity`] for the plane at infinity (0, 0, 0, d ≠ 0); [`Error::ZeroVector`]
    /// for all zeros.
    ///
    /// ```
    /// use obscura_core::{Error, Plane3};
    /// let p = Plane3::new(3e20_f32, 0.0, 4e20, 1.0).try_normalized().unwrap();
    /// assert!((p.coords.x - 0.6).abs() < 1e-7 && (p.coords.z - 0.8).abs() < 1e-7);
    /// assert_eq!(Plane3::new(0.0_f32, 0.0, 0.0, 2.0).try_normalized(), Err(Error::AtInfinity));
    /// ```
    pub fn try_normalized(&self) -> Result<Self> {
        let ([a, b, c, d], r) = self.scaled_with_norm()?;
        Ok(Self::new(
            r.divide(a),
            r.divide(b),
            r.divide(c),
            r.divide(d),
        ))
    }

    /// The unit normal n̂ and the signed distance δ of the plane from the origin, n̂·x = δ.
    ///
    /// # Errors
    /// As [`try_normalized`](Self::try_normalized).
    ///
    /// ```
    /// use obscura_core::Plane3;
    /// let (n, d) = Plane3::new(0.0_f64, 2.0, 0.0, -6.0).try_normal_distance().unwrap(); // y = 3
    /// assert_eq!((n.y, d), (1.0, 3.0));
    /// ```
    pub fn try_normal_distance(&self) -> Result<(Vector3<S>, S)> {
        let n = self.try_normalized()?;
        let [a, b, c, d] = n.to_array();
        Ok((Vector3::new(a, b, c), -d))
    }

    /// The spherical form (θ, φ, δ) of the normal (see the type docs): θ = atan2(√(n_x² + n_y²),
    /// n_z) ∈ [0, π] (accurate near the poles, unlike acos n_z), φ = atan2(n_y, n_x) ∈ [−π, π]
    /// (0 or ±π at the poles, where it is arbitrary), δ the signed distance. The inverse of
    /// [`from_spherical`](Self::from_spherical) for θ ∈ (0, π), φ ∈ (−π, π].
    ///
    /// # Errors
    /// As [`try_normalized`](Self::try_normalized).
    ///
    /// ```
    /// use obscura_core::Plane3;
    /// let p = Plane3::new(0.0_f64, 0.0, -1.0, 2.0); // z = 2 with the normal -z
    /// let (theta, phi, d) = p.try_to_spherical().unwrap();
    /// assert!((theta - core::f64::consts::PI).abs() < 1e-15 && phi == 0.0);
    /// assert!((d + 2.0).abs() < 1e-15);
    /// ```
    pub fn try_to_spherical(&self) -> Result<(S, S, S)> {
        let n = self.try_normalized()?;
        let [a, b, c, d] = n.to_array();
        Ok((a.hypot(b).atan2(c), b.atan2(a), -d))
    }

    /// The signed distance of a point from the plane, (n·x + d)/‖n‖: positive on the side the
    /// normal points to. The numerator is a compensated dot product.
    ///
    /// # Errors
    /// [`Error::AtInfinity`] for the plane at infinity, [`Error::ZeroVector`] for all zeros,
    /// [`Error::NotFinite`] for non-finite input or an overflowing distance.
    ///
    /// ```
    /// use obscura_core::Plane3;
    /// use obscura_core::linalg::Point3;
    /// let p = Plane3::new(1.0_f64, 2.0, 2.0, -3.0); // distance 1 from the origin
    /// assert!((p.signed_distance(&Point3::origin()).unwrap() + 1.0).abs() < 1e-15);
    /// ```
    pub fn signed_distance(&self, p: &Point3<S>) -> Result<S> {
        if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
            return Err(Error::NotFinite);
        }
        let (v, r) = self.scaled_with_norm()?;
        let d = r.divide(kernels::dot2(v, [p.x, p.y, p.z, S::ONE]));
        if d.is_finite() {
            Ok(d)
        } else {
            Err(Error::NotFinite)
        }
    }

    /// The signed distance of a homogeneous point from the plane, (π·X)/(w·‖n‖), without
    /// dehomogenising first.
    ///
    /// # Errors
    /// [`Error::AtInfinity`] for a point at infinity or one so far away that the distance
    /// overflows, and for the plane at infinity; [`Error::ZeroVector`] for a zero plane or
    /// point; [`Error::NotFinite`] for non-finite input.
    ///
    /// ```
    /// use obscura_core::{Homog3, Plane3};
    /// let p = Plane3::new(0.0_f64, 0.0, 1.0, 0.0);
    /// assert!((p.distance_homog(&Homog3::new(1.0, 1.0, 8.0, 2.0)).unwrap() - 4.0).abs() < 1e-15);
    /// ```
    pub fn distance_homog(&self, p: &Homog3<S>) -> Result<S> {
        let (v, r) = self.scaled_with_norm()?;
        let x = kernels::rescale(p.to_array())?;
        let [_, _, _, w] = x;
        if w == S::ZERO {
            return Err(Error::AtInfinity);
        }
        let d = r.divide_times(kernels::dot2(v, x), w);
        if d.is_finite() {
            Ok(d)
        } else {
            Err(Error::AtInfinity)
        }
    }

    /// `true` when the point lies on the plane to within `tol`, relatively:
    /// |π·X| ≤ tol·‖π‖‖X‖ (compensated, scale-invariant). `false` for non-finite or zero input.
    ///
    /// ```
    /// use obscura_core::{Homog3, Plane3};
    /// let p = Plane3::new(1.0_f64, 1.0, 1.0, -1.0);
    /// assert!(p.contains(&Homog3::new(1.0, 0.0, 0.0, 1.0), 1e-15));
    /// ```
    #[must_use]
    pub fn contains(&self, p: &Homog3<S>, tol: S) -> bool {
        kernels::incident(self.to_array(), p.to_array(), tol)
    }

    /// The line where two planes meet, in Plücker coordinates: d = n₁ × n₂ and
    /// m = d₁·n₂ − d₂·n₁ (every component a compensated 2×2 minor; the constraint d·m = 0
    /// holds up to rounding). Parallel distinct planes meet in a line at infinity (d = 0).
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::ZeroVector`] for a zero plane, [`Error::Degenerate`] for
    /// coincident planes (every minor zero to working precision, componentwise).
    ///
    /// ```
    /// use obscura_core::{Error, Plane3};
    /// let z0 = Plane3::new(0.0_f64, 0.0, 1.0, 0.0);
    /// let y0 = Plane3::new(0.0_f64, 1.0, 0.0, 0.0);
    /// let x_axis = z0.meet(&y0).unwrap();
    /// assert_eq!((x_axis.direction.x.abs(), x_axis.moment.norm_squared()), (1.0, 0.0));
    /// let z1 = Plane3::new(0.0_f64, 0.0, 2.0, -2.0);
    /// assert!(z0.meet(&z1).unwrap().is_at_infinity());
    /// assert_eq!(z1.meet(&Plane3::new(0.0, 0.0, 1.0, -1.0)), Err(Error::Degenerate));
    /// ```
    pub fn meet(&self, other: &Self) -> Result<Line3<S>> {
        let (a, b) = kernels::scaled_pair(self.to_array(), other.to_array(), 2)?;
        let (d, m, bd, bm) = plane_meet(a, b);
        let [dx, dy, dz] = d;
        let [mx, my, mz] = m;
        let [bdx, bdy, bdz] = bd;
        let [bmx, bmy, bmz] = bm;
        if kernels::negligible(&[dx, dy, dz, mx, my, mz], &[bdx, bdy, bdz, bmx, bmy, bmz]) {
            return Err(Error::Degenerate);
        }
        Ok(Line3::from_plucker_unchecked(
            Vector3::new(dx, dy, dz),
            Vector3::new(mx, my, mz),
        ))
    }

    /// The point common to three planes: the 4-vector orthogonal to all three (the dual of
    /// [`through_points`](Self::through_points), same compensated kernel). Planes of which two
    /// are parallel meet at a point at infinity.
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::ZeroVector`] for a zero plane, [`Error::Degenerate`] when
    /// the three planes share a line (or coincide), to working precision.
    ///
    /// ```
    /// use obscura_core::{Error, Plane3};
    /// let x1 = Plane3::new(1.0_f64, 0.0, 0.0, -1.0);
    /// let y2 = Plane3::new(0.0_f64, 1.0, 0.0, -2.0);
    /// let z3 = Plane3::new(0.0_f64, 0.0, 1.0, -3.0);
    /// let p = Plane3::meet3(&x1, &y2, &z3).unwrap().try_to_point().unwrap();
    /// assert!((p - obscura_core::linalg::Point3::new(1.0, 2.0, 3.0)).norm() < 1e-15);
    /// // x = 0, y = 0 and x + y = 0 all contain the z axis.
    /// let (x0, y0) = (Plane3::new(1.0_f64, 0.0, 0.0, 0.0), Plane3::new(0.0, 1.0, 0.0, 0.0));
    /// let pencil = Plane3::new(1.0_f64, 1.0, 0.0, 0.0);
    /// assert_eq!(Plane3::meet3(&x0, &y0, &pencil), Err(Error::Degenerate));
    /// ```
    pub fn meet3(a: &Self, b: &Self, c: &Self) -> Result<Homog3<S>> {
        let (w, _) = kernels::triple_wedge(a.to_array(), b.to_array(), c.to_array())?;
        Ok(Homog3::from_array(w))
    }

    /// `true` when both are the same plane up to a non-zero scale (either sign): the sine of
    /// the angle between the coefficient vectors is at most `tol`.
    ///
    /// ```
    /// use obscura_core::Plane3;
    /// let p = Plane3::new(1.0_f64, 2.0, 3.0, 4.0);
    /// assert!(p.is_same_plane(&Plane3::new(-0.5, -1.0, -1.5, -2.0), 1e-15));
    /// ```
    #[must_use]
    pub fn is_same_plane(&self, other: &Self, tol: S) -> bool {
        kernels::same_up_to_scale(self.to_array(), other.to_array(), tol)
    }
}

/// The plane (w·m + d × x̃, −x̃·m) through a scaled line and a scaled point with its
/// componentwise bounds ([`Plane3::through_line_point`]).
#[inline]
fn line_point_join<S: Real>(l: [S; 6], r: [S; 4]) -> ([S; 4], [S; 4]) {
    let [dx, dy, dz, mx, my, mz] = l;
    let [rx, ry, rz, rw] = r;
    let plane = [
        kernels::dot2([rw, dy, -dz], [mx, rz, ry]),
        kernels::dot2([rw, dz, -dx], [my, rx, rz]),
        kernels::dot2([rw, dx, -dy], [mz, ry, rx]),
        -kernels::dot2([rx, ry, rz], [mx, my, mz]),
    ];
    let [adx, ady, adz, amx, amy, amz] = l.map(Real::abs);
    let [ax, ay, az, aw] = r.map(Real::abs);
    let bound = [
        aw * amx + ady * az + adz * ay,
        aw * amy + adz * ax + adx * az,
        aw * amz + adx * ay + ady * ax,
        ax * amx + ay * amy + az * amz,
    ];
    (plane, bound)
}

/// The Plücker coordinates (n₁ × n₂, d₁n₂ − d₂n₁) of the meet of two scaled planes and their
/// componentwise bounds ([`Plane3::meet`]).
#[inline]
#[allow(clippy::type_complexity)]
fn plane_meet<S: Real>(a: [S; 4], b: [S; 4]) -> ([S; 3], [S; 3], [S; 3], [S; 3]) {
    let [ax, ay, az, ad] = a;
    let [bx, by, bz, bd] = b;
    let n1 = [ax, ay, az];
    let n2 = [bx, by, bz];
    let d = kernels::cross_accurate(n1, n2);
    let bdir = kernels::cross_bound(n1, n2);
    let m = [
        diff_of_products(ad, bx, bd, ax),
        diff_of_products(ad, by, bd, ay),
        diff_of_products(ad, bz, bd, az),
    ];
    let (aad, abd) = (ad.abs(), bd.abs());
    let bm = [
        aad * bx.abs() + abd * ax.abs(),
        aad * by.abs() + abd * ay.abs(),
        aad * bz.abs() + abd * az.abs(),
    ];
    (d, m, bdir, bm)
}

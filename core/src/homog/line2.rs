//! [`Line2`]: a line of the projective plane, ax + by + c·w = 0.

use super::conditioning::Conditioned;
use super::homog2::Homog2;
use super::kernels::{self, AccurateNorm, CrossKernel};
use crate::error::{Error, Result};
use crate::linalg::{Point2, Vector2, Vector3};
use crate::math::Real;

/// A homogeneous 2D line (a, b, c): the points with a·x̃ + b·ỹ + c·w̃ = 0. (0, 0, c) is the line
/// at infinity.
///
/// Defined up to a non-zero scale. The *normal form* has a unit normal, a² + b² = 1; then the
/// line is {x : n·x = d} with n = (a, b) and d = −c the signed distance of the line from the
/// origin along n. The *polar form* (θ, d) writes n = (cos θ, sin θ): x cos θ + y sin θ = d.
/// The sign of (a, b, c) orients the line (n points to its positive side); the normal and polar
/// forms keep it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line2<S: Real> {
    /// (a, b, c).
    pub coords: Vector3<S>,
}

impl<S: Real> Line2<S> {
    /// The line (a, b, c).
    ///
    /// ```
    /// use obscura_core::Line2;
    /// use obscura_core::linalg::Point2;
    /// let l = Line2::new(1.0_f64, 1.0, -2.0); // x + y = 2
    /// assert!(l.signed_distance(&Point2::new(1.0, 1.0)).unwrap().abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn new(a: S, b: S, c: S) -> Self {
        Self {
            coords: Vector3::new(a, b, c),
        }
    }

    #[inline]
    pub(crate) fn from_array([a, b, c]: [S; 3]) -> Self {
        Self::new(a, b, c)
    }

    #[inline]
    pub(crate) fn to_array(self) -> [S; 3] {
        [self.coords.x, self.coords.y, self.coords.z]
    }

    /// The line at infinity (0, 0, 1): the line on which every point at infinity lies.
    ///
    /// ```
    /// use obscura_core::{Homog2, Line2};
    /// let l = Line2::<f64>::at_infinity();
    /// assert!(l.is_at_infinity());
    /// assert!(l.contains(&Homog2::at_infinity(3.0, -1.0), 0.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn at_infinity() -> Self {
        Self::new(S::ZERO, S::ZERO, S::ONE)
    }

    /// `true` for the line at infinity: a = b = 0 exactly and c ≠ 0.
    #[inline]
    #[must_use]
    pub fn is_at_infinity(&self) -> bool {
        self.coords.x == S::ZERO && self.coords.y == S::ZERO && self.coords.z != S::ZERO
    }

    /// The line x cos θ + y sin θ = d, i.e. (cos θ, sin θ, −d): unit normal at angle θ
    /// (radians, from the x axis towards the y axis) and signed distance d from the origin.
    ///
    /// Defined for every finite θ and d; non-finite inputs give non-finite coefficients, which
    /// the fallible operations reject with [`Error::NotFinite`].
    ///
    /// ```
    /// use obscura_core::Line2;
    /// let l = Line2::from_polar(0.5_f64, 2.0);
    /// let (theta, d) = l.try_to_polar().unwrap();
    /// assert!((theta - 0.5).abs() < 1e-15 && (d - 2.0).abs() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn from_polar(theta: S, d: S) -> Self {
        let (s, c) = theta.sin_cos();
        Self::new(c, s, -d)
    }

    /// The line n·x = d for a normal `n` of any non-zero length (it is normalised) and signed
    /// distance `d` along n̂: (n̂ₓ, n̂ᵧ, −d).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite input, [`Error::ZeroVector`] for n = 0.
    ///
    /// ```
    /// use obscura_core::Line2;
    /// use obscura_core::linalg::{Point2, Vector2};
    /// let l = Line2::from_normal_distance(&Vector2::new(0.0_f64, 2.0), 3.0).unwrap(); // y = 3
    /// assert!((l.signed_distance(&Point2::new(7.0, 5.0)).unwrap() - 2.0).abs() < 1e-15);
    /// ```
    pub fn from_normal_distance(n: &Vector2<S>, d: S) -> Result<Self> {
        if !d.is_finite() {
            return Err(Error::NotFinite);
        }
        let [a, b] = kernels::unit([n.x, n.y])?;
        Ok(Self::new(a, b, -d))
    }

    /// The coefficients scaled by the power of two of max(|a|, |b|) and the accurate norm of
    /// the scaled (a, b), with the checks every metric operation needs.
    fn scaled_with_norm(&self) -> Result<([S; 3], AccurateNorm<S>)> {
        let [a, b, c] = self.to_array();
        kernels::checked_max_abs(&[a, b, c])?;
        let m = a.abs().max(b.abs());
        if m == S::ZERO {
            return Err(Error::AtInfinity);
        }
        let [a, b, c] = kernels::scale_by_exponent_of([a, b, c], m);
        if !c.is_finite() {
            // |c| / max(|a|, |b|) overflows: the line is farther than MAX from the origin.
            return Err(Error::NotFinite);
        }
        // One of |a|, |b| is in [1, 2): the sum of squares is in [1, 8], no overflow.
        Ok(([a, b, c], AccurateNorm::of(&[a, b])))
    }

    /// The normal form: (a, b, c)/√(a² + b²), with a² + b² = 1 and the orientation kept.
    ///
    /// Scaled by the power of two of max(|a|, |b|) first (exact), so nothing overflows or
    /// underflows: (3e20, 4e20, 1) → (0.6, 0.8, 2e-21) in f32, (3e-25, 4e-25, 1e-25) →
    /// (0.6, 0.8, 0.2). The norm is compensated (error-free squares and a corrected square
    /// root), so each coefficient is within ≈ 1 ulp of the exact value.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite coefficient or when c/√(a² + b²) overflows;
    /// [`Error::AtInfinity`] for the line at infinity (0, 0, c ≠ 0); [`Error::ZeroVector`] for
    /// (0, 0, 0).
    ///
    /// ```
    /// use obscura_core::{Error, Line2};
    /// let l = Line2::new(3e20_f32, 4e20, 1.0).try_normalized().unwrap();
    /// assert!((l.coords.x - 0.6).abs() < 1e-7 && (l.coords.y - 0.8).abs() < 1e-7);
    /// assert!((l.coords.z / 2e-21 - 1.0).abs() < 1e-6);
    /// assert_eq!(Line2::new(0.0_f32, 0.0, 1.0).try_normalized(), Err(Error::AtInfinity));
    /// ```
    pub fn try_normalized(&self) -> Result<Self> {
        let ([a, b, c], r) = self.scaled_with_norm()?;
        Ok(Self::new(r.divide(a), r.divide(b), r.divide(c)))
    }

    /// The unit normal n̂ and the signed distance d of the line from the origin, n̂·x = d.
    ///
    /// # Errors
    /// As [`try_normalized`](Self::try_normalized).
    ///
    /// ```
    /// use obscura_core::Line2;
    /// let (n, d) = Line2::new(0.0_f64, -2.0, 4.0).try_normal_distance().unwrap(); // y = 2
    /// assert_eq!((n.x, n.y, d), (0.0, -1.0, -2.0));
    /// ```
    pub fn try_normal_distance(&self) -> Result<(Vector2<S>, S)> {
        let n = self.try_normalized()?;
        Ok((Vector2::new(n.coords.x, n.coords.y), -n.coords.z))
    }

    /// The polar form (θ, d) with x cos θ + y sin θ = d: θ = atan2(b, a) ∈ [−π, π] and
    /// d = −c/√(a² + b²).
    /// The inverse of [`from_polar`](Self::from_polar) for θ ∈ (−π, π].
    ///
    /// # Errors
    /// As [`try_normalized`](Self::try_normalized).
    ///
    /// ```
    /// use obscura_core::Line2;
    /// let (theta, d) = Line2::new(0.0_f64, 1.0, -2.0).try_to_polar().unwrap(); // y = 2
    /// assert!((theta - core::f64::consts::FRAC_PI_2).abs() < 1e-15 && (d - 2.0).abs() < 1e-15);
    /// ```
    pub fn try_to_polar(&self) -> Result<(S, S)> {
        let n = self.try_normalized()?;
        Ok((n.coords.y.atan2(n.coords.x), -n.coords.z))
    }

    /// The intersection of two lines, p = l × m, each component by a compensated 2×2
    /// determinant: ≈ 1.5 ulp of the exact l × m however nearly parallel the lines are (the
    /// plain product's relative error grows like ε/δ for lines δ radians apart). The inputs
    /// are scaled by powers of two (exactly) if their magnitudes are extreme, so the result is
    /// l × m up to a positive power-of-two factor.
    ///
    /// Parallel distinct lines meet at their common point at infinity: w̃ = 0, exactly when the
    /// coefficients are exactly parallel (small integers, say). The result stays homogeneous;
    /// dehomogenise with [`Homog2::try_to_point`].
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::ZeroVector`] for (0, 0, 0), [`Error::Degenerate`] for
    /// coincident lines: every component of l × m is at most 4ε times the sum of the
    /// magnitudes of its two products (componentwise, scale-invariant, no 0/0).
    ///
    /// ```
    /// use obscura_core::{Error, Line2};
    /// let x1 = Line2::new(1.0_f64, 0.0, -1.0); // x = 1
    /// let y2 = Line2::new(0.0_f64, 1.0, -2.0); // y = 2
    /// let p = x1.meet(&y2).unwrap().try_to_point().unwrap();
    /// assert!((p.x - 1.0).abs() < 1e-15 && (p.y - 2.0).abs() < 1e-15);
    /// // Parallel lines meet at infinity; coincident ones have no single meet.
    /// let parallel = Line2::new(1.0_f64, 2.0, 3.0).meet(&Line2::new(2.0, 4.0, 7.0)).unwrap();
    /// assert_eq!(parallel.coords.z, 0.0);
    /// let same = Line2::new(1.0_f64, 2.0, 3.0).meet(&Line2::new(2.0, 4.0, 6.0));
    /// assert_eq!(same, Err(Error::Degenerate));
    /// ```
    pub fn meet(&self, other: &Self) -> Result<Homog2<S>> {
        let (r, _, _) = kernels::wedge3(self.to_array(), other.to_array(), CrossKernel::Accurate)?;
        let [x, y, w] = r;
        Ok(Homog2::new(x, y, w))
    }

    /// [`meet`](Self::meet) with the sine of the angle between the homogeneous line vectors,
    /// ‖l × m‖ / (‖l‖‖m‖) (see [`Conditioned`]).
    ///
    /// # Errors
    /// As [`meet`](Self::meet).
    ///
    /// ```
    /// use obscura_core::Line2;
    /// let l = Line2::new(1.0_f64, 0.0, 0.0);
    /// let m = Line2::new(0.0_f64, 1.0, 0.0);
    /// let c = l.meet_conditioned(&m).unwrap();
    /// assert!((c.sine - 1.0).abs() < 1e-15 && !c.is_ill_conditioned());
    /// ```
    pub fn meet_conditioned(&self, other: &Self) -> Result<Conditioned<Homog2<S>, S>> {
        let (r, u, v) = kernels::wedge3(self.to_array(), other.to_array(), CrossKernel::Accurate)?;
        let [x, y, w] = r;
        Ok(Conditioned {
            value: Homog2::new(x, y, w),
            sine: kernels::sine(&r, &u, &v),
        })
    }

    /// [`meet`](Self::meet) with the *uncompensated* cross product (each component a·d − b·c
    /// with two rounded products): the same checks and scaling, ≈ 4× cheaper without a
    /// hardware FMA, but each component has an absolute error up to ≈ ε(|ad| + |bc|), so for
    /// nearly parallel lines w̃ has a relative error up to ≈ ε/δ (backward stable only). Kept
    /// for benchmarks and to show the difference; prefer [`meet`](Self::meet).
    ///
    /// # Errors
    /// As [`meet`](Self::meet).
    ///
    /// ```
    /// use obscura_core::Line2;
    /// let p = Line2::new(1.0_f64, 0.0, -1.0).meet_plain(&Line2::new(0.0, 1.0, -2.0)).unwrap();
    /// assert_eq!((p.coords.x, p.coords.y, p.coords.z), (1.0, 2.0, 1.0));
    /// ```
    pub fn meet_plain(&self, other: &Self) -> Result<Homog2<S>> {
        let (r, _, _) = kernels::wedge3(self.to_array(), other.to_array(), CrossKernel::Plain)?;
        let [x, y, w] = r;
        Ok(Homog2::new(x, y, w))
    }

    /// The signed distance of a point from the line, (a·x + b·y + c)/√(a² + b²): positive on
    /// the side the normal (a, b) points to. The numerator is a compensated dot product, so
    /// the sign is right even for points very close to the line.
    ///
    /// # Errors
    /// [`Error::AtInfinity`] for the line at infinity; [`Error::ZeroVector`] for (0, 0, 0);
    /// [`Error::NotFinite`] for non-finite input or when the distance overflows.
    ///
    /// ```
    /// use obscura_core::Line2;
    /// use obscura_core::linalg::Point2;
    /// let l = Line2::new(3.0_f64, 4.0, -5.0); // distance 1 from the origin
    /// let d = l.signed_distance(&Point2::new(0.0, 0.0)).unwrap();
    /// assert!((d + 1.0).abs() < 1e-15);
    /// ```
    pub fn signed_distance(&self, p: &Point2<S>) -> Result<S> {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(Error::NotFinite);
        }
        let (l, r) = self.scaled_with_norm()?;
        let d = r.divide(kernels::dot2(l, [p.x, p.y, S::ONE]));
        if d.is_finite() {
            Ok(d)
        } else {
            Err(Error::NotFinite)
        }
    }

    /// The signed distance of a homogeneous point (x̃, ỹ, w̃) from the line: the distance of
    /// its Euclidean point, computed as (l·p̃)/(w̃·√(a² + b²)) without dehomogenising first.
    ///
    /// # Errors
    /// [`Error::AtInfinity`] for a point at infinity (w̃ = 0), or so far away that the distance
    /// overflows, and for the line at infinity; [`Error::ZeroVector`] for a zero line or point;
    /// [`Error::NotFinite`] for non-finite input.
    ///
    /// ```
    /// use obscura_core::{Homog2, Line2};
    /// let l = Line2::new(0.0_f64, 1.0, 0.0); // y = 0
    /// let d = l.distance_homog(&Homog2::new(2.0, 6.0, 2.0)).unwrap();
    /// assert!((d - 3.0).abs() < 1e-15);
    /// ```
    pub fn distance_homog(&self, p: &Homog2<S>) -> Result<S> {
        let (l, r) = self.scaled_with_norm()?;
        let p = kernels::rescale(p.to_array())?;
        let [_, _, w] = p;
        if w == S::ZERO {
            return Err(Error::AtInfinity);
        }
        // w ≠ 0 and r ≥ 1, so the denominator does not underflow to zero.
        let d = r.divide_times(kernels::dot2(l, p), w);
        if d.is_finite() {
            Ok(d)
        } else {
            Err(Error::AtInfinity)
        }
    }

    /// `true` when the point lies on the line to within `tol`, relatively:
    /// |l·p| ≤ tol·‖l‖‖p‖ (scale-invariant; the dot product is compensated). `tol` of a few ε
    /// accepts points computed by this module (a meet lies on both lines within ≈ 2ε). `false`
    /// for non-finite or zero input.
    ///
    /// ```
    /// use obscura_core::{Homog2, Line2};
    /// let l = Line2::new(1.0_f64, -1.0, 0.0); // y = x
    /// assert!(l.contains(&Homog2::new(2.0, 2.0, 1.0), 1e-15));
    /// assert!(!l.contains(&Homog2::new(2.0, 2.1, 1.0), 1e-6));
    /// ```
    #[must_use]
    pub fn contains(&self, p: &Homog2<S>, tol: S) -> bool {
        kernels::incident(self.to_array(), p.to_array(), tol)
    }

    /// `true` when both are the same line up to a non-zero scale (either sign, so orientation
    /// is ignored): the sine of the angle between the coefficient vectors is at most `tol`.
    ///
    /// ```
    /// use obscura_core::Line2;
    /// let l = Line2::new(1.0_f64, 2.0, 3.0);
    /// assert!(l.is_same_line(&Line2::new(-2.0, -4.0, -6.0), 1e-15));
    /// ```
    #[must_use]
    pub fn is_same_line(&self, other: &Self, tol: S) -> bool {
        kernels::same_up_to_scale(self.to_array(), other.to_array(), tol)
    }
}

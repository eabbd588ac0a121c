//! [`Projective3`]: a projective map of 3-space, defined up to scale.

use crate::error::{Error, Result};
use crate::homog::{Homog3, Plane3};
use crate::linalg::{
    Matrix4, Point3, RCOND_FACTOR, Vector4, adjugate_det4, all_finite, equilibrated_adjugate, norm,
    normalized_det,
};
use crate::math::{Real, c};
use crate::transform_class::TransformClass;
use crate::transform3::Transform3;

/// A projective transform of 3-space: an invertible 4×4 matrix defined up to scale (15 DOF),
/// stored normalised.
///
/// **Normalisation.** The stored H has unit Frobenius norm and its entry of largest magnitude
/// is positive (ties: the first in column-major order), so equal transforms compare equal and
/// nothing is ever divided by h₃₃ (which may be 0). Singularity is decided scale-invariantly:
/// |det(H/max|hᵢⱼ|)| ≤ 1e3·ε is singular (hard-cases XFORM-3), so 1e-14·I in f32 — whose
/// determinant 1e-56 is below the smallest f32 — is a valid transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projective3<S: Real> {
    matrix: Matrix4<S>,
}

impl<S: Real> Default for Projective3<S> {
    /// The identity.
    fn default() -> Self {
        Self::identity()
    }
}

/// m/‖m‖_F with the largest-magnitude entry made positive. A zero or non-finite matrix (which
/// no valid transform produces) is returned unchanged. A finite matrix whose Frobenius norm
/// overflows (entries near `MAX`) is divided by its largest entry first, so it still gets a
/// unit-norm representative; so does one whose norm is below `MIN_POSITIVE/ε`, where the
/// rounding of the norm is limited by the subnormal range.
pub(crate) fn normalize_projective<S: Real>(m: &Matrix4<S>) -> Matrix4<S> {
    let mut n = norm(m);
    let original = *m;
    let mut m = *m;
    let extreme = n == S::INFINITY || (n > S::ZERO && n < S::MIN_POSITIVE / S::EPSILON);
    if extreme && all_finite(&m) {
        let a = crate::linalg::max_abs(&m);
        m = m.map(|x| x / a);
        n = norm(&m);
    }
    if !(n > S::ZERO) || !n.is_finite() {
        return original;
    }
    let mut lead = S::ZERO;
    for &x in m.iter() {
        if x.abs() > lead.abs() {
            lead = x;
        }
    }
    let n = if lead < S::ZERO { -n } else { n };
    m.map(|x| x / n)
}

/// `true` when the normalised determinant of `m` is clear of the singularity threshold.
#[inline]
fn is_invertible<S: Real>(m: &Matrix4<S>) -> bool {
    normalized_det(m).abs() > c::<S>(RCOND_FACTOR) * S::EPSILON
}

impl<S: Real> Projective3<S> {
    /// The projective transform x̃ ↦ M·x̃ (M is normalised; any non-zero scale of M gives the
    /// same transform).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite entry; [`Error::Singular`] if
    /// |det(M/max|mᵢⱼ|)| ≤ 1e3·ε (scale-invariant; includes the zero matrix).
    ///
    /// ```
    /// use obscura_core::{Error, Projective3, Transform3};
    /// use obscura_core::linalg::Matrix4;
    /// let tiny = Projective3::try_from_matrix(&(Matrix4::<f32>::identity() * 1e-14))?;
    /// assert_eq!(tiny.matrix(), Matrix4::identity() * 0.5);
    /// let singular = Matrix4::new(
    ///     1.0, 2.0, 3.0, 4.0, 2.0, 4.0, 6.0, 8.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0f64,
    /// );
    /// assert_eq!(Projective3::try_from_matrix(&singular), Err(Error::Singular));
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn try_from_matrix(m: &Matrix4<S>) -> Result<Self> {
        if !all_finite(m) {
            return Err(Error::NotFinite);
        }
        if !is_invertible(m) {
            return Err(Error::Singular);
        }
        Ok(Self::from_matrix_normalizing(m))
    }

    /// Normalises without the singularity test (for products and widenings of invertible
    /// transforms).
    #[inline]
    pub(crate) fn from_matrix_normalizing(m: &Matrix4<S>) -> Self {
        Self {
            matrix: normalize_projective(m),
        }
    }

    /// The identity (stored as I/2, the unit-Frobenius-norm representative).
    ///
    /// ```
    /// use obscura_core::Projective3;
    /// use obscura_core::linalg::Matrix4;
    /// assert_eq!(*Projective3::<f64>::identity().as_matrix(), Matrix4::identity() * 0.5);
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self {
            matrix: Matrix4::identity() * S::HALF,
        }
    }

    /// The stored (normalised) matrix.
    #[inline]
    #[must_use]
    pub const fn as_matrix(&self) -> &Matrix4<S> {
        &self.matrix
    }

    /// `self ∘ rhs`: the normalised product H₁H₂.
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self::from_matrix_normalizing(&(self.matrix * rhs.matrix))
    }

    /// Maps a Euclidean point: x̃' = H·(p, 1), then the division by w̃'. The point is reported
    /// at infinity when |w̃'| ≤ 64ε·‖h₄‖₁‖x̃‖∞, h₄ the last row (w̃' is then rounding noise of the
    /// operands, as for [`Homography2`](crate::Homography2); the factor is measured on fitted
    /// matrices, see `homog::kernels::AT_INFINITY_FACTOR`).
    ///
    /// # Errors
    /// [`Error::AtInfinity`] when the point maps onto the plane at infinity (w̃' = 0 to
    /// rounding); [`Error::NotFinite`] for a non-finite input or an overflowing quotient.
    ///
    /// ```
    /// use obscura_core::{Error, Projective3};
    /// use obscura_core::linalg::{Matrix4, Point3};
    /// // w' = x: the plane x = 0 goes to infinity.
    /// let mut m = Matrix4::<f64>::identity();
    /// m[(3, 0)] = 1.0;
    /// m[(3, 3)] = 0.0;
    /// m[(0, 3)] = 1.0;
    /// let h = Projective3::try_from_matrix(&m)?;
    /// assert_eq!(h.try_transform_point(&Point3::new(0.0, 1.0, 2.0)), Err(Error::AtInfinity));
    /// let p = h.try_transform_point(&Point3::new(2.0, 1.0, 2.0))?;
    /// assert!((p - Point3::new(1.5, 0.5, 1.0)).amax() < 1e-15);
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn try_transform_point(&self, p: &Point3<S>) -> Result<Point3<S>> {
        if !all_finite(&p.coords) {
            return Err(Error::NotFinite);
        }
        let x = Vector4::new(p.x, p.y, p.z, S::ONE);
        let h = &self.matrix;
        let y = h * x;
        let (mut row_norm, mut point_norm) = (S::ZERO, S::ZERO);
        for j in 0..4 {
            row_norm += h[(3, j)].abs();
            point_norm = point_norm.max(x[j].abs());
        }
        if !y.w.is_finite()
            || crate::homog::kernels::at_infinity_after_rounding(y.w, row_norm * point_norm)
        {
            return Err(Error::AtInfinity);
        }
        let q = Point3::new(y.x / y.w, y.y / y.w, y.z / y.w);
        if !all_finite(&q.coords) {
            return Err(Error::NotFinite);
        }
        Ok(q)
    }
}

impl<S: Real> Transform3<S> for Projective3<S> {
    const CLASS: TransformClass = TransformClass::Projective;

    #[inline]
    fn identity() -> Self {
        Self::identity()
    }

    /// The normalised matrix (unit Frobenius norm, largest entry positive).
    #[inline]
    fn matrix(&self) -> Matrix4<S> {
        self.matrix
    }

    #[inline]
    fn compose(&self, rhs: &Self) -> Self {
        Self::compose(self, rhs)
    }

    /// H⁻¹ ∝ adj(H), normalised: no division by the determinant.
    ///
    /// # Errors
    /// [`Error::Singular`] if the stored matrix fails the scale-invariant singularity test
    /// (possible only for products of nearly singular transforms).
    fn try_inverse(&self) -> Result<Self> {
        if !is_invertible(&self.matrix) {
            return Err(Error::Singular);
        }
        // The adjugate of the equilibrated matrix: bit for bit adj(H) up to a power of two
        // (removed by the normalisation) unless adj(H) would underflow.
        let adj = equilibrated_adjugate(&self.matrix);
        if !all_finite(&adj) {
            return Err(Error::NotFinite);
        }
        Ok(Self::from_matrix_normalizing(&adj))
    }

    /// H·x̃ (no normalisation).
    #[inline]
    fn apply_homog(&self, p: &Homog3<S>) -> Homog3<S> {
        let y = self.matrix * p.coords;
        Homog3::new(y.x, y.y, y.z, y.w)
    }

    /// See [`Projective3::try_transform_point`].
    #[inline]
    fn try_apply_point(&self, p: &Point3<S>) -> Result<Point3<S>> {
        self.try_transform_point(p)
    }

    /// sign(det H)·adj(H)ᵀπ, a positive multiple of H⁻ᵀπ (cofactor matrix, no division):
    /// π'·(Hx̃) = |det H|·(π·x̃).
    #[inline]
    fn apply_plane(&self, p: &Plane3<S>) -> Plane3<S> {
        let (adj, det) = adjugate_det4(&self.matrix);
        let y = adj.tr_mul(&p.coords);
        let y = if det < S::ZERO { -y } else { y };
        Plane3::new(y.x, y.y, y.z, y.w)
    }
}

//! [`Homography2`]: a projective map of the plane, defined up to scale.
//!
//! ## Representation
//!
//! H and λH (λ ≠ 0) are the same map, so the matrix is stored in one canonical form: unit
//! Frobenius norm and det H > 0 (the sign of λ fixed by the determinant, which for a 3×3
//! matrix changes sign with λ). It is never normalised by dividing by h₂₂: h₂₂ = 0 is an
//! ordinary homography that sends the origin to infinity (hard-cases HOMOG-3, opencv #4834).
//!
//! ## Singularity test
//!
//! A homography is singular when det H = 0. The raw determinant scales with λ³ (1e-14·I has
//! det 1e-42, a subnormal in f32) and, worse, with the units of both planes: a board in mm
//! imaged in pixels near (3900, 2950) has det(H/max|hᵢⱼ|) ≈ 1e-12 although the map is perfectly
//! regular. The test here is `|det(D_r·H·D_c)| ≤ RCOND_FACTOR·ε` for the diagonal scalings
//! D_r, D_c that bring every entry to at most 1 and make the determinant largest
//! (equilibration). By the duality of the assignment problem, that largest determinant is
//! det H / max_σ |h₀σ₀·h₁σ₁·h₂σ₂|, the determinant over the largest of its six permutation
//! products, which is what is computed. It is invariant to λ and to any diagonal scaling on
//! either side — a change of units in either plane, diag(k, k, 1), exactly — and it is 0
//! exactly when det H = 0. (Scaling every row and then every column once is not enough: for
//! [[0.75R·2⁻¹⁶, (0.36, 0)ᵀ], [0, 0, 1]] in f32, a regular map in badly scaled units, one
//! pass leaves a determinant of 3e-5 and calls it singular; that pass is kept, before the
//! products, only to keep them in range.) The threshold is well above the rounding of the
//! six products (≈ 40ε).
//!
//! ## Inverse and lines
//!
//! H⁻¹ ∝ adj(H) and H⁻ᵀ ∝ cof(H) = adj(H)ᵀ: no division, so no scale can underflow or
//! overflow a determinant (hard-cases XFORM-3). Minors are products of two entries of the
//! unit-norm matrix, so they stay normal numbers while every non-zero entry is above
//! ≈ √MIN_POSITIVE (1e-19 in f32, 1e-154 in f64) relative to the largest.

use crate::error::{Error, Result};
use crate::homog::{Homog2, Line2};
use crate::linalg::{Matrix3, Point2, RCOND_FACTOR, det3, equilibrated_adjugate, max_abs, norm};
use crate::math::compensated::dot3;
use crate::math::{Real, c};
use crate::transform_class::TransformClass;
use crate::transform2::{Transform2, cofactor3, dehomogenize};

/// A homography (projective transform) of the plane: an invertible 3×3 matrix defined up to
/// scale (8 DOF), stored normalised.
///
/// Invariant (checked by [`Homography2::try_from_matrix`]): finite entries, unit Frobenius
/// norm, det > 0, not singular by the equilibrated test of the module docs.
///
/// Points map by H, lines by H⁻ᵀ (through the cofactor matrix), so incidence is kept:
///
/// ```
/// use obscura_core::{Homography2, Transform2};
/// use obscura_core::homog::{Homog2, Line2};
/// use obscura_core::linalg::Matrix3;
/// let h = Homography2::try_from_matrix(&Matrix3::new(
///     1.0_f64, 0.2, 3.0,
///     -0.1, 0.9, 1.0,
///     0.01, 0.02, 1.0,
/// )).unwrap();
/// let line = Line2::new(1.0, -1.0, 0.5); // x − y + 0.5 = 0 …
/// let point = Homog2::new(1.0, 1.5, 1.0); // … passes through (1, 1.5)
/// let (l, p) = (h.apply_line(&line).coords, h.apply_homog(&point).coords);
/// assert!(l.dot(&p).abs() < 1e-14 * l.norm() * p.norm());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Homography2<S: Real> {
    matrix: Matrix3<S>,
}

#[cfg(feature = "defmt")]
impl<S: Real> defmt::Format for Homography2<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Homography2 {{ matrix (column-major): {} }}",
            self.matrix.as_slice()
        );
    }
}

impl<S: Real> Default for Homography2<S> {
    #[inline]
    fn default() -> Self {
        <Self as Transform2<S>>::identity()
    }
}

/// The determinant of `m` after its best diagonal scaling: det(m) / max_σ |∏ᵢ m_{i,σ(i)}|,
/// the largest of the six products along a permutation (see the module docs). 0 exactly
/// when det m = 0 (or when every permutation product underflows), NaN for non-finite input;
/// its magnitude is at most 6.
///
/// The ratio does not change under diagonal scaling, so the matrix is first scaled, each row
/// and then each column to a largest entry of 1, only to keep the products in range: the
/// largest permutation product underflows only if it needs an entry below ≈ 2⁻⁴⁰ of that
/// scaled matrix in f32 (2⁻³⁴⁰ in f64), three such entries making a product below the
/// smallest normal number. Rounding: one per scaled entry, two per product and five in the
/// sum, so the absolute error is below ≈ 40ε. Constant indices only (no bounds check, so no
/// panic path in firmware).
#[must_use]
pub(crate) fn equilibrated_det<S: Real>(m: &Matrix3<S>) -> S {
    if !max_abs(m).is_finite() {
        return S::NAN;
    }
    let mut e = *m;
    for i in 0..3 {
        let a = e[(i, 0)].abs().max(e[(i, 1)].abs()).max(e[(i, 2)].abs());
        if a == S::ZERO {
            return S::ZERO;
        }
        for j in 0..3 {
            e[(i, j)] /= a;
        }
    }
    for j in 0..3 {
        let a = e[(0, j)].abs().max(e[(1, j)].abs()).max(e[(2, j)].abs());
        if a == S::ZERO {
            return S::ZERO;
        }
        for i in 0..3 {
            e[(i, j)] /= a;
        }
    }
    let x = |i: usize, j: usize| e[(i, j)];
    // The six permutation products: even (sign +1), then odd.
    let products = [
        x(0, 0) * x(1, 1) * x(2, 2),
        x(0, 1) * x(1, 2) * x(2, 0),
        x(0, 2) * x(1, 0) * x(2, 1),
        -(x(0, 0) * x(1, 2) * x(2, 1)),
        -(x(0, 1) * x(1, 0) * x(2, 2)),
        -(x(0, 2) * x(1, 1) * x(2, 0)),
    ];
    let largest = products.iter().fold(S::ZERO, |acc, p| acc.max(p.abs()));
    if largest == S::ZERO {
        return S::ZERO;
    }
    products.iter().fold(S::ZERO, |acc, &p| acc + p) / largest
}

/// `true` if `m` is singular by the equilibrated test (or not finite).
#[inline]
fn is_singular<S: Real>(m: &Matrix3<S>) -> bool {
    !(equilibrated_det(m).abs() > c::<S>(RCOND_FACTOR) * S::EPSILON)
}

/// `m/‖m‖_F` with the sign making det ≥ 0; `None` for a zero or non-finite matrix.
///
/// A finite matrix whose Frobenius norm overflows (entries near `MAX`) or is so small that
/// its rounding is limited by the subnormal range (below `MIN_POSITIVE/ε`) is divided by its
/// largest entry first (one rounding per entry), so it still gets a representative of unit
/// norm to a few ε. The sign is decided by det(u) when that is clear of its rounding error
/// (16ε for a unit-norm matrix), and otherwise by the equilibrated determinant, whose sign is
/// that of det m even when det(u) underflows (a regular map in badly scaled units).
#[inline]
fn canonical<S: Real>(m: &Matrix3<S>) -> Option<Matrix3<S>> {
    let mut n = norm(m);
    let mut m = *m;
    if n == S::INFINITY || (n > S::ZERO && n < S::MIN_POSITIVE / S::EPSILON) {
        let a = max_abs(&m);
        if !a.is_finite() {
            return None;
        }
        m = m.map(|x| x / a);
        n = norm(&m);
    }
    if !(n > S::ZERO) || !n.is_finite() {
        return None;
    }
    let u = m.map(|x| x / n);
    let mut d = det3(&u);
    if !(d.abs() > c::<S>(SIGN_CLEAR_ULPS) * S::EPSILON) {
        d = equilibrated_det(&u);
    }
    Some(if d < S::ZERO { -u } else { u })
}

/// det(u) of a unit-Frobenius-norm 3×3 matrix carries an absolute rounding error below ≈ 6ε
/// (six products of entries ≤ 1, each term of the expansion rounded a few times): beyond 16ε
/// its sign is certain.
const SIGN_CLEAR_ULPS: f64 = 16.0;

impl<S: Real> Homography2<S> {
    /// The homography x̃ ↦ Mx̃ for any non-singular `m`, at any scale (stored normalised).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite entry; [`Error::Singular`] if m is singular by the
    /// scale- and units-invariant test of the module docs (the zero matrix included), or if its
    /// unit-norm form is (entries spanning more than the exponent range of `S`, whose smallest
    /// underflow when divided by the norm: f32 diag(1, 1e-30, 1e-30)).
    ///
    /// ```
    /// use obscura_core::{Error, Homography2, Transform2};
    /// use obscura_core::linalg::{Matrix3, Point2};
    /// // h22 = 0: the origin maps to infinity, every other point is fine (hard-cases HOMOG-3).
    /// let h = Homography2::try_from_matrix(&Matrix3::new(
    ///     1.0_f64, 0.0, 0.0,
    ///     0.0, 1.0, 1.0,
    ///     1.0, 1.0, 0.0,
    /// )).unwrap();
    /// assert_eq!(h.try_apply_point(&Point2::new(0.0, 0.0)), Err(Error::AtInfinity));
    /// let p = h.try_apply_point(&Point2::new(1.0, 0.0)).unwrap();
    /// assert!((p.x - 1.0).abs() < 1e-15 && (p.y - 1.0).abs() < 1e-15);
    /// let singular = Matrix3::new(1.0_f32, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0);
    /// assert_eq!(Homography2::try_from_matrix(&singular), Err(Error::Singular));
    /// ```
    pub fn try_from_matrix(m: &Matrix3<S>) -> Result<Self> {
        if !max_abs(m).is_finite() {
            return Err(Error::NotFinite);
        }
        if is_singular(m) {
            return Err(Error::Singular);
        }
        // Max-abs scaling first so that the Frobenius norm of tiny or huge matrices (1e-120·I)
        // is computed without under- or overflow; `norm` does the same internally.
        let matrix = canonical(m).ok_or(Error::Singular)?;
        // Entries spanning more than the exponent range underflow in the unit-norm form; if
        // that leaves it singular, the map has no representative in `S`.
        if is_singular(&matrix) {
            return Err(Error::Singular);
        }
        Ok(Self { matrix })
    }

    /// Normalises a matrix the caller knows to be non-singular and finite (a widening from an
    /// affine class). Falls back to the raw matrix only if it is zero, which no caller passes.
    #[inline]
    pub(crate) fn from_matrix_unchecked(m: &Matrix3<S>) -> Self {
        Self {
            matrix: canonical(m).unwrap_or(*m),
        }
    }

    /// h₂₀ = h₂₁ = 0: the map is affine (parallel lines stay parallel), exactly.
    ///
    /// ```
    /// use obscura_core::{Homography2, Translation2};
    /// assert!(Homography2::from(Translation2::new(1.0_f64, 2.0)).is_affine());
    /// ```
    #[inline]
    #[must_use]
    pub fn is_affine(&self) -> bool {
        self.matrix[(2, 0)] == S::ZERO && self.matrix[(2, 1)] == S::ZERO
    }

    /// `self ∘ rhs`: H₁H₂, renormalised. The product of two unit-norm matrices cannot overflow;
    /// if it vanishes entirely in floating point (factors numerically singular against each
    /// other), the zero matrix is kept and [`Transform2::try_compose`] reports
    /// [`Error::Singular`].
    ///
    /// ```
    /// use obscura_core::{Homography2, Transform2};
    /// use obscura_core::linalg::{Matrix3, Point2};
    /// let a = Homography2::try_from_matrix(&Matrix3::new(1.0_f64, 0.0, 1.0, 0.0, 2.0, 0.0, 0.1, 0.0, 1.0)).unwrap();
    /// let b = Homography2::try_from_matrix(&Matrix3::new(0.5_f64, 0.1, 0.0, 0.0, 1.0, -1.0, 0.0, 0.2, 1.0)).unwrap();
    /// let p = Point2::new(0.3, 0.4);
    /// let ab = a.compose(&b).try_apply_point(&p).unwrap();
    /// let a_b = a.try_apply_point(&b.try_apply_point(&p).unwrap()).unwrap();
    /// assert!((ab - a_b).norm() < 1e-14);
    /// ```
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self::from_matrix_unchecked(&(self.matrix * rhs.matrix))
    }
}

impl<S: Real> Transform2<S> for Homography2<S> {
    const CLASS: TransformClass = TransformClass::Projective;

    /// I/√3.
    fn identity() -> Self {
        Self::from_matrix_unchecked(&Matrix3::identity())
    }

    /// The stored matrix: unit Frobenius norm, det > 0.
    #[inline]
    fn matrix(&self) -> Matrix3<S> {
        self.matrix
    }

    #[inline]
    fn compose(&self, rhs: &Self) -> Self {
        self.compose(rhs)
    }

    /// adj(H), renormalised: no division (hard-cases XFORM-3).
    ///
    /// # Errors
    /// [`Error::Singular`] if the stored matrix is singular by the equilibrated test (only for
    /// an unchecked product of near-singular factors), or if the inverse is not representable
    /// as a regular unit-norm matrix (entries spanning more than the exponent range of `S`).
    ///
    /// ```
    /// use obscura_core::{Homography2, Transform2};
    /// use obscura_core::linalg::Matrix3;
    /// // det(1e-14·I) = 1e-42 is subnormal in f32; the inverse is still ∝ I.
    /// let h = Homography2::try_from_matrix(&(Matrix3::<f32>::identity() * 1e-14)).unwrap();
    /// let inv = h.try_inverse().unwrap().matrix();
    /// let inv = inv / inv[(0, 0)];
    /// assert!((inv - Matrix3::identity()).abs().max() <= 4.0 * f32::EPSILON);
    /// ```
    fn try_inverse(&self) -> Result<Self> {
        if is_singular(&self.matrix) {
            return Err(Error::Singular);
        }
        // The adjugate of the equilibrated matrix: bit for bit adj(H) up to a power of two
        // (removed by the normalisation) unless adj(H) would underflow.
        // A regular H whose entries span more than the exponent range can have an inverse
        // whose unit-norm form loses entries to underflow and is singular (det 0, no valid
        // homography): reported as such rather than returned.
        match canonical(&equilibrated_adjugate(&self.matrix)) {
            Some(matrix) if !is_singular(&matrix) => Ok(Self { matrix }),
            _ => Err(Error::Singular),
        }
    }

    /// Hx̃ (plain products; the result is defined up to scale).
    fn apply_homog(&self, p: &Homog2<S>) -> Homog2<S> {
        let v = self.matrix * p.coords;
        Homog2::new(v.x, v.y, v.z)
    }

    /// (x̃/w̃, ỹ/w̃) of H·(x, y, 1), each row evaluated with a compensated dot product (as if in
    /// twice the precision), so w̃ is accurate even when it nearly cancels.
    ///
    /// # Errors
    /// [`Error::AtInfinity`] if w̃ = 0 or |w̃| ≤ 64ε·‖h₃‖₁‖x̃‖∞ (w̃ is then rounding noise of its
    /// operands, e.g. a fitted H whose exact h₃₃ is 0 has h₃₃ ≈ 1e-16): the point lies on the line
    /// that H sends to infinity, to working precision (never ±∞, NaN or a coordinate of ~1/ε,
    /// hard-cases HOMOG-3); [`Error::NotFinite`] if a quotient overflows or the point is not
    /// finite.
    fn try_apply_point(&self, p: &Point2<S>) -> Result<Point2<S>> {
        let x = [p.x, p.y, S::ONE];
        let m = &self.matrix;
        let row = |i: usize| [m[(i, 0)], m[(i, 1)], m[(i, 2)]];
        let row_norm = (0..3).fold(S::ZERO, |sum, j| sum + m[(2, j)].abs());
        let point_norm = x.iter().fold(S::ZERO, |max, v| max.max(v.abs()));
        let w = dot3(row(2), x);
        dehomogenize(dot3(row(0), x), dot3(row(1), x), w, row_norm * point_norm)
    }

    /// cof(H)·l ∝ H⁻ᵀl, without a division.
    fn apply_line(&self, l: &Line2<S>) -> Line2<S> {
        let v = cofactor3(&self.matrix) * l.coords;
        Line2::new(v.x, v.y, v.z)
    }

    /// The product, validated as [`Homography2::try_from_matrix`] validates.
    fn try_compose(&self, rhs: &Self) -> Result<Self> {
        Self::try_from_matrix(&(self.matrix * rhs.matrix))
    }
}

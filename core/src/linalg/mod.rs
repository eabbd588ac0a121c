//! Fixed-size linear algebra on nalgebra's storage, generic over [`Real`].
//!
//! nalgebra provides the matrix and vector types and their arithmetic; the kernels here add what
//! camera geometry needs and nalgebra cannot offer for an arbitrary [`Real`] backend: norms that
//! neither overflow nor underflow, determinants and adjugates (inverse up to scale without a
//! division), scale-invariant singularity tests, reciprocal condition numbers, a streaming QR
//! ([`qr`]) and a Jacobi SVD ([`svd`]). `Real` deliberately does not imply nalgebra's
//! `RealField`, so nalgebra's own `norm()` or decompositions, which would bypass the crate's
//! math backend, do not compile inside the crate.
//!
//! Matrices are indexed `m[(row, col)]` as in mathematics; nalgebra stores them column-major.

pub mod qr;
pub mod svd;

use crate::error::{Error, Result};
use crate::math::{Real, c};

pub use nalgebra::{
    Matrix2, Matrix3, Matrix4, Point2, Point3, SMatrix, SVector, Vector2, Vector3, Vector4,
};

/// Safety factor on machine epsilon for the singularity and conditioning tests: a matrix whose
/// normalised determinant or reciprocal condition number is below `RCOND_FACTOR · ε` has lost
/// all but ≈ 3 decimal digits of any solution computed from it (hard-cases XFORM-2/3).
pub const RCOND_FACTOR: f64 = 1.0e3;

/// Largest absolute entry; NaN if any entry is NaN.
#[inline]
#[must_use]
pub fn max_abs<S: Real, const R: usize, const C: usize>(m: &SMatrix<S, R, C>) -> S {
    let mut best = S::ZERO;
    for &x in m.iter() {
        if x.is_nan() {
            return S::NAN;
        }
        let a = x.abs();
        if a > best {
            best = a;
        }
    }
    best
}

/// `true` when every entry is finite.
#[inline]
#[must_use]
pub fn all_finite<S: Real, const R: usize, const C: usize>(m: &SMatrix<S, R, C>) -> bool {
    m.iter().all(|x| x.is_finite())
}

/// Euclidean (Frobenius) norm, scaled by the largest entry first so that squaring neither
/// overflows nor underflows: ‖m‖ = a·√Σ(mᵢ/a)², a = max|mᵢ|. NaN in, NaN out; ∞ in, ∞ out.
#[inline]
#[must_use]
pub fn norm<S: Real, const R: usize, const C: usize>(m: &SMatrix<S, R, C>) -> S {
    let a = max_abs(m);
    if !(a > S::ZERO) || !a.is_finite() {
        return a; // 0, NaN or ∞
    }
    let mut s = S::ZERO;
    for &x in m.iter() {
        s += (x / a).sq();
    }
    a * s.sqrt()
}

/// The unit vector along `v`.
///
/// # Errors
/// [`Error::NotFinite`] if an entry is NaN or ±∞, [`Error::ZeroVector`] if all entries are 0.
#[inline]
pub fn try_normalize<S: Real, const R: usize, const C: usize>(
    v: &SMatrix<S, R, C>,
) -> Result<SMatrix<S, R, C>> {
    let a = max_abs(v);
    if !a.is_finite() {
        return Err(Error::NotFinite);
    }
    if a == S::ZERO {
        return Err(Error::ZeroVector);
    }
    // Scale first (exactly representable quotient range [−1, 1]), then normalise.
    let scaled = v.map(|x| x / a);
    let n = norm(&scaled);
    Ok(scaled.map(|x| x / n))
}

/// `v` divided by its largest absolute entry (so the largest becomes ±1). Useful before
/// forming products of homogeneous quantities, which are defined only up to scale.
///
/// # Errors
/// As [`try_normalize`].
#[inline]
pub fn try_scale_max_abs<S: Real, const R: usize, const C: usize>(
    v: &SMatrix<S, R, C>,
) -> Result<SMatrix<S, R, C>> {
    let a = max_abs(v);
    if !a.is_finite() {
        return Err(Error::NotFinite);
    }
    if a == S::ZERO {
        return Err(Error::ZeroVector);
    }
    Ok(v.map(|x| x / a))
}

/// Determinant of a 2×2 matrix.
#[inline]
#[must_use]
pub fn det2<S: Real>(m: &Matrix2<S>) -> S {
    m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)]
}

/// Determinant of a 3×3 matrix (cofactor expansion along the first row).
#[inline]
#[must_use]
pub fn det3<S: Real>(m: &Matrix3<S>) -> S {
    m[(0, 0)] * (m[(1, 1)] * m[(2, 2)] - m[(1, 2)] * m[(2, 1)])
        - m[(0, 1)] * (m[(1, 0)] * m[(2, 2)] - m[(1, 2)] * m[(2, 0)])
        + m[(0, 2)] * (m[(1, 0)] * m[(2, 1)] - m[(1, 1)] * m[(2, 0)])
}

/// Adjugate of a 2×2 matrix: adj(M) = det(M)·M⁻¹.
#[inline]
#[must_use]
pub fn adjugate2<S: Real>(m: &Matrix2<S>) -> Matrix2<S> {
    Matrix2::new(m[(1, 1)], -m[(0, 1)], -m[(1, 0)], m[(0, 0)])
}

/// Adjugate of a 3×3 matrix: adj(M) = det(M)·M⁻¹, defined (and continuous) even for singular M.
#[must_use]
pub fn adjugate3<S: Real>(m: &Matrix3<S>) -> Matrix3<S> {
    let e = |r: usize, c: usize| m[(r, c)];
    let cof =
        |r0: usize, r1: usize, c0: usize, c1: usize| e(r0, c0) * e(r1, c1) - e(r0, c1) * e(r1, c0);
    // adj[i][j] = cofactor[j][i]
    Matrix3::new(
        cof(1, 2, 1, 2),
        -cof(0, 2, 1, 2),
        cof(0, 1, 1, 2),
        -cof(1, 2, 0, 2),
        cof(0, 2, 0, 2),
        -cof(0, 1, 0, 2),
        cof(1, 2, 0, 1),
        -cof(0, 2, 0, 1),
        cof(0, 1, 0, 1),
    )
}

/// Adjugate of a 4×4 matrix (by 2×2 sub-determinants of the row pairs), and the determinant.
#[must_use]
pub fn adjugate_det4<S: Real>(m: &Matrix4<S>) -> (Matrix4<S>, S) {
    let a = |r: usize, c: usize| m[(r, c)];
    // 2×2 minors of rows (0,1) and rows (2,3) over column pairs.
    let s0 = a(0, 0) * a(1, 1) - a(1, 0) * a(0, 1);
    let s1 = a(0, 0) * a(1, 2) - a(1, 0) * a(0, 2);
    let s2 = a(0, 0) * a(1, 3) - a(1, 0) * a(0, 3);
    let s3 = a(0, 1) * a(1, 2) - a(1, 1) * a(0, 2);
    let s4 = a(0, 1) * a(1, 3) - a(1, 1) * a(0, 3);
    let s5 = a(0, 2) * a(1, 3) - a(1, 2) * a(0, 3);
    let c5 = a(2, 2) * a(3, 3) - a(3, 2) * a(2, 3);
    let c4 = a(2, 1) * a(3, 3) - a(3, 1) * a(2, 3);
    let c3 = a(2, 1) * a(3, 2) - a(3, 1) * a(2, 2);
    let c2 = a(2, 0) * a(3, 3) - a(3, 0) * a(2, 3);
    let c1 = a(2, 0) * a(3, 2) - a(3, 0) * a(2, 2);
    let c0 = a(2, 0) * a(3, 1) - a(3, 0) * a(2, 1);
    let det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
    let adj = Matrix4::new(
        a(1, 1) * c5 - a(1, 2) * c4 + a(1, 3) * c3,
        -a(0, 1) * c5 + a(0, 2) * c4 - a(0, 3) * c3,
        a(3, 1) * s5 - a(3, 2) * s4 + a(3, 3) * s3,
        -a(2, 1) * s5 + a(2, 2) * s4 - a(2, 3) * s3,
        -a(1, 0) * c5 + a(1, 2) * c2 - a(1, 3) * c1,
        a(0, 0) * c5 - a(0, 2) * c2 + a(0, 3) * c1,
        -a(3, 0) * s5 + a(3, 2) * s2 - a(3, 3) * s1,
        a(2, 0) * s5 - a(2, 2) * s2 + a(2, 3) * s1,
        a(1, 0) * c4 - a(1, 1) * c2 + a(1, 3) * c0,
        -a(0, 0) * c4 + a(0, 1) * c2 - a(0, 3) * c0,
        a(3, 0) * s4 - a(3, 1) * s2 + a(3, 3) * s0,
        -a(2, 0) * s4 + a(2, 1) * s2 - a(2, 3) * s0,
        -a(1, 0) * c3 + a(1, 1) * c1 - a(1, 2) * c0,
        a(0, 0) * c3 - a(0, 1) * c1 + a(0, 2) * c0,
        -a(3, 0) * s3 + a(3, 1) * s1 - a(3, 2) * s0,
        a(2, 0) * s3 - a(2, 1) * s1 + a(2, 2) * s0,
    );
    (adj, det)
}

/// Determinant of a 4×4 matrix.
#[inline]
#[must_use]
pub fn det4<S: Real>(m: &Matrix4<S>) -> S {
    adjugate_det4(m).1
}

/// Induced 1-norm (largest absolute column sum).
#[must_use]
pub fn norm_1<S: Real, const N: usize>(m: &SMatrix<S, N, N>) -> S {
    let mut best = S::ZERO;
    for col in m.column_iter() {
        let mut s = S::ZERO;
        for &x in col.iter() {
            s += x.abs();
        }
        best = best.max(s);
    }
    best
}

/// The inverse of an N×N matrix (N = 2, 3, 4) computed as adj(M)/det(M) from a max-abs-scaled
/// copy, with its reciprocal 1-norm condition number rcond = 1/(‖M‖₁‖M⁻¹‖₁).
///
/// # Errors
/// [`Error::NotFinite`] for a non-finite entry, [`Error::Singular`] if the scaled determinant is
/// zero, [`Error::IllConditioned`] if rcond < [`RCOND_FACTOR`]·ε (the inverse would carry no
/// correct digits beyond ≈ 3).
pub fn try_inverse_with_rcond<S: Real, const N: usize>(
    m: &SMatrix<S, N, N>,
) -> Result<(SMatrix<S, N, N>, S)>
where
    SquareKernels: Adjugate<S, N>,
{
    let a = max_abs(m);
    if !a.is_finite() {
        return Err(Error::NotFinite);
    }
    if a == S::ZERO {
        return Err(Error::Singular);
    }
    let scaled = m.map(|x| x / a);
    let (adj, det) = SquareKernels::adjugate_det(&scaled);
    if det == S::ZERO || !det.is_finite() {
        return Err(Error::Singular);
    }
    let inv_scaled = adj.map(|x| x / det);
    let rcond = (norm_1(&scaled) * norm_1(&inv_scaled)).recip();
    if !(rcond >= c::<S>(RCOND_FACTOR) * S::EPSILON) {
        return Err(Error::IllConditioned);
    }
    // M⁻¹ = (M/a)⁻¹ / a
    let inv = inv_scaled.map(|x| x / a);
    if !all_finite(&inv) {
        return Err(Error::NotFinite);
    }
    Ok((inv, rcond))
}

/// [`try_inverse_with_rcond`] without the condition number.
///
/// # Errors
/// As [`try_inverse_with_rcond`].
#[inline]
pub fn try_inverse<S: Real, const N: usize>(m: &SMatrix<S, N, N>) -> Result<SMatrix<S, N, N>>
where
    SquareKernels: Adjugate<S, N>,
{
    try_inverse_with_rcond(m).map(|(inv, _)| inv)
}

/// A positive power-of-two multiple of adj(m), with its largest entry in [1, 2), computed on
/// the equilibrated matrix e = D_r·m·D_c (D_r, D_c powers of two scaling every row, then every
/// column, to a largest entry in [1, 2); exact) and scaled back exactly:
/// adj(m) = det(D_r)·det(D_c)·D_c·adj(e)·D_r.
///
/// The minors of e are products of entries of comparable size, so they do not underflow where
/// those of m would (a regular homography whose entries span 10⁻⁴⁵ to 1 in f32 lost whole rows
/// of its adjugate to underflow); every product of a minor carries the same power-of-two factor,
/// so for a matrix without such underflow the result is bit for bit adj(m) times a power of two.
/// A matrix with a zero row or column (singular) gives `adj(m)` unscaled. Finite input.
pub(crate) fn equilibrated_adjugate<S: Real, const N: usize>(
    m: &SMatrix<S, N, N>,
) -> SMatrix<S, N, N>
where
    SquareKernels: Adjugate<S, N>,
{
    use crate::homog::kernels::{exponent, mul_pow2};
    let mut e = *m;
    let mut row_shift = [0i32; N];
    let mut col_shift = [0i32; N];
    for (i, shift) in row_shift.iter_mut().enumerate() {
        let a = e.row(i).iter().fold(S::ZERO, |acc, x| acc.max(x.abs()));
        if !(a > S::ZERO) {
            return SquareKernels::adjugate_det(m).0;
        }
        *shift = -exponent(a);
        for x in e.row_mut(i).iter_mut() {
            *x = mul_pow2(*x, *shift);
        }
    }
    for (j, shift) in col_shift.iter_mut().enumerate() {
        let a = e.column(j).iter().fold(S::ZERO, |acc, x| acc.max(x.abs()));
        if !(a > S::ZERO) {
            return SquareKernels::adjugate_det(m).0;
        }
        *shift = -exponent(a);
        for x in e.column_mut(j).iter_mut() {
            *x = mul_pow2(*x, *shift);
        }
    }
    let adj = SquareKernels::adjugate_det(&e).0;
    // adj(m) ∝ D_c·adj(e)·D_r: entry (i, j) carries 2^(col_shift[i] + row_shift[j]).
    let mut top = i32::MIN;
    for i in 0..N {
        for j in 0..N {
            let x = adj[(i, j)];
            if x != S::ZERO {
                top = top.max(exponent(x) + col_shift[i] + row_shift[j]);
            }
        }
    }
    if top == i32::MIN {
        return adj;
    }
    SMatrix::from_fn(|i, j| mul_pow2(adj[(i, j)], col_shift[i] + row_shift[j] - top))
}

/// The determinant of `m / max|mᵢⱼ|`: a scale-invariant measure of singularity for matrices
/// defined up to scale (homographies). 0 for the zero matrix, NaN for non-finite input.
#[must_use]
pub fn normalized_det<S: Real, const N: usize>(m: &SMatrix<S, N, N>) -> S
where
    SquareKernels: Adjugate<S, N>,
{
    let a = max_abs(m);
    if !a.is_finite() {
        return S::NAN;
    }
    if a == S::ZERO {
        return S::ZERO;
    }
    SquareKernels::adjugate_det(&m.map(|x| x / a)).1
}

/// Dispatch of the adjugate kernels by size (implemented for 2, 3 and 4).
pub trait Adjugate<S: Real, const N: usize> {
    /// (adj(M), det(M)).
    fn adjugate_det(m: &SMatrix<S, N, N>) -> (SMatrix<S, N, N>, S);
}

/// Carrier type for [`Adjugate`] implementations.
#[derive(Debug, Clone, Copy)]
pub struct SquareKernels;

impl<S: Real> Adjugate<S, 2> for SquareKernels {
    #[inline]
    fn adjugate_det(m: &Matrix2<S>) -> (Matrix2<S>, S) {
        (adjugate2(m), det2(m))
    }
}
impl<S: Real> Adjugate<S, 3> for SquareKernels {
    #[inline]
    fn adjugate_det(m: &Matrix3<S>) -> (Matrix3<S>, S) {
        (adjugate3(m), det3(m))
    }
}
impl<S: Real> Adjugate<S, 4> for SquareKernels {
    #[inline]
    fn adjugate_det(m: &Matrix4<S>) -> (Matrix4<S>, S) {
        adjugate_det4(m)
    }
}

/// The skew-symmetric matrix \[v\]ₓ with \[v\]ₓ·u = v × u.
#[inline]
#[must_use]
pub fn skew<S: Real>(v: &Vector3<S>) -> Matrix3<S> {
    Matrix3::new(S::ZERO, -v.z, v.y, v.z, S::ZERO, -v.x, -v.y, v.x, S::ZERO)
}

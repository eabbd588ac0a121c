//! Validation and re-orthonormalisation of rotation matrices: [`Rotation3::try_from_matrix`],
//! [`Rotation3::try_nearest_rotation`] (projection onto SO(3)), [`Rotation3::renormalize`].
//!
//! | operation                 | input                       | method                         |
//! |---------------------------|-----------------------------|--------------------------------|
//! | `try_from_matrix(m, tol)` | m claimed to be a rotation  | check det > 0, ‖mᵀm − I‖_F ≤ tol, then project |
//! | `try_nearest_rotation(m)` | any matrix with det > 0     | scaled Newton iteration for the polar factor |
//! | `renormalize()`           | a drifted `Rotation3`       | Newton–Schulz steps (no inverse, no sqrt) |
//!
//! All three return the *polar factor* U·Vᵀ of m = UΣVᵀ (the nearest orthonormal matrix in the
//! Frobenius norm), not a Gram–Schmidt result, which is biased toward the first column.

use crate::error::{Error, Result};
use crate::linalg::{Matrix3, all_finite, det3, max_abs, norm, normalized_det, try_inverse};
use crate::math::{Real, c};
use crate::rotation::Rotation3;

/// Default orthonormality tolerance of [`Rotation3::try_from_matrix_default`] for 53-bit
/// scalars (f64): ‖mᵀm − I‖_F ≤ 1e-6 (hard-cases ROT-9). Matrices read from text files with
/// 7–9 significant digits pass; anything that is not a rotation by intent fails.
pub const ORTHONORMAL_TOL_F64: f64 = 1.0e-6;

/// Default orthonormality tolerance for 24-bit scalars (f32): 1e-3 (hard-cases ROT-9), ≈ 8400 ε,
/// which leaves room for matrices composed or read in single precision.
pub const ORTHONORMAL_TOL_F32: f64 = 1.0e-3;

/// Below this multiple of ε the orthonormality defect ‖RᵀR − I‖_F is rounding noise: a matrix
/// rounded from an exact rotation has a defect of at most ≈ 3.5 ε (9 entries, ½ ulp each), so
/// 8 ε means "nothing to correct" and [`Rotation3::renormalize`] returns the matrix unchanged.
const DEFECT_FLOOR: f64 = 8.0;

/// Newton–Schulz steps allowed in [`Rotation3::renormalize`]. Each step maps a defect δ to
/// ≈ 0.75 δ² (quadratic convergence), so 4 steps take a defect of 0.1 (far beyond any drift) to
/// below 1e-16.
const RENORMALIZE_MAX_STEPS: usize = 4;

/// Iteration cap of the scaled Newton polar iteration. With Higham's Frobenius scaling it
/// converges in ≤ 9 iterations for condition numbers up to 1e16; the cap only stops
/// pathological input from looping.
const POLAR_MAX_ITERATIONS: usize = 20;

/// Relative step size below which the Newton polar iteration stops scaling: scaling speeds up
/// the start but must be switched off near convergence to keep it quadratic (Higham, *Functions
/// of Matrices*, §8.6).
const POLAR_UNSCALED_BELOW: f64 = 1.0e-2;

/// The default orthonormality tolerance for `S`: [`ORTHONORMAL_TOL_F64`] for scalars with more
/// than 24 significand bits, [`ORTHONORMAL_TOL_F32`] otherwise.
///
/// ```
/// use obscura_core::rotation::default_orthonormal_tol;
/// assert_eq!(default_orthonormal_tol::<f64>(), 1e-6);
/// assert_eq!(default_orthonormal_tol::<f32>(), 1e-3);
/// ```
#[inline]
#[must_use]
pub fn default_orthonormal_tol<S: Real>() -> S {
    if S::MANTISSA_DIGITS > 24 {
        c::<S>(ORTHONORMAL_TOL_F64)
    } else {
        c::<S>(ORTHONORMAL_TOL_F32)
    }
}

/// ‖mᵀm − I‖_F, the orthonormality defect of a matrix (0 for an exact rotation or reflection).
///
/// ```
/// use obscura_core::rotation::orthonormality_defect;
/// use obscura_core::linalg::Matrix3;
/// assert_eq!(orthonormality_defect(&Matrix3::<f64>::identity()), 0.0);
/// assert!((orthonormality_defect(&(Matrix3::<f64>::identity() * 2.0)) - 27f64.sqrt()).abs() < 1e-14);
/// ```
#[must_use]
pub fn orthonormality_defect<S: Real>(m: &Matrix3<S>) -> S {
    norm(&gram_minus_identity(m))
}

/// E = mᵀm − I. The diagonal Σₖ mₖᵢ² − 1 is formed as a sum then one subtraction, exact by
/// Sterbenz when the sum is within a factor 2 of 1 (the only case where E is small).
#[inline]
fn gram_minus_identity<S: Real>(m: &Matrix3<S>) -> Matrix3<S> {
    let mut e = m.tr_mul(m);
    for i in 0..3 {
        e[(i, i)] -= S::ONE;
    }
    e
}

/// One Newton–Schulz step towards the polar factor: X ← X(3I − XᵀX)/2, written X − ½·X·E with
/// E = XᵀX − I so that the correction, not the matrix, carries the rounding. It keeps the
/// singular vectors and maps each singular value σ = 1 + e to 1 − 1.5e² + O(e³); it converges
/// for σ ∈ (0, √3).
#[inline]
fn newton_schulz_step<S: Real>(x: &Matrix3<S>, e: &Matrix3<S>) -> Matrix3<S> {
    x - (x * e) * S::HALF
}

impl<S: Real> Rotation3<S> {
    /// Checks that `m` is a rotation within `tol` and returns it re-orthonormalised.
    ///
    /// Requirements: every entry finite, det m > 0 and ‖mᵀm − I‖_F ≤ tol. The stored matrix is
    /// the polar factor of m (the nearest rotation), which equals m bit for bit when m is
    /// already orthonormal to the rounding level (`DEFECT_FLOOR`·ε).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a NaN or infinite entry; [`Error::NotARotation`] for a
    /// reflection or singular matrix (det ≤ 0, hard-cases ROT-9), for a defect above `tol`,
    /// and for a negative or NaN `tol`; the errors of [`Rotation3::try_nearest_rotation`] if a
    /// large `tol` admitted an ill-conditioned matrix.
    ///
    /// ```
    /// use obscura_core::{Error, Rotation3};
    /// use obscura_core::linalg::Matrix3;
    /// let c = 0.6f64;
    /// let s = 0.8f64;
    /// let m = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    /// assert!(Rotation3::try_from_matrix(&m, 1e-9).is_ok());
    /// let reflection = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0);
    /// assert_eq!(Rotation3::try_from_matrix(&reflection, 1e-6), Err(Error::NotARotation));
    /// ```
    pub fn try_from_matrix(m: &Matrix3<S>, tol: S) -> Result<Self> {
        if !all_finite(m) {
            return Err(Error::NotFinite);
        }
        if !(tol >= S::ZERO) || !(det3(m) > S::ZERO) {
            return Err(Error::NotARotation);
        }
        let defect = orthonormality_defect(m);
        if !(defect <= tol) {
            return Err(Error::NotARotation);
        }
        if defect <= c::<S>(DEFECT_FLOOR) * S::EPSILON {
            return Ok(Self::from_matrix_unchecked(*m));
        }
        Self::try_nearest_rotation(m)
    }

    /// [`Rotation3::try_from_matrix`] with [`default_orthonormal_tol`] (1e-6 in f64, 1e-3 in
    /// f32).
    ///
    /// # Errors
    /// As [`Rotation3::try_from_matrix`].
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Matrix3;
    /// let almost = Matrix3::new(1.0, 2e-4, 0.0, -2e-4, 1.0, 0.0, 0.0, 0.0, 1.0f32);
    /// // Defect ‖mᵀm − I‖_F ≈ 5.7e-8, far inside the f32 default of 1e-3.
    /// assert!(Rotation3::try_from_matrix_default(&almost).is_ok());
    /// ```
    pub fn try_from_matrix_default(m: &Matrix3<S>) -> Result<Self> {
        Self::try_from_matrix(m, default_orthonormal_tol())
    }

    /// The rotation nearest to `m` in the Frobenius norm: the orthogonal polar factor U·Vᵀ of
    /// m = UΣVᵀ (an explicit projection onto SO(3), for matrices that are known not to be
    /// rotations — estimates, averages, drifted products).
    ///
    /// Method: m is scaled by its largest entry, then X ← ½(γX + X⁻ᵀ/γ) (Newton's iteration
    /// for the polar factor, with Higham's scaling γ = (‖X⁻¹‖_F/‖X‖_F)^½ while the steps are
    /// large), until a step is below √ε, plus one more step (quadratic convergence takes it to
    /// the rounding level); at most `POLAR_MAX_ITERATIONS`.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite entry; [`Error::NotARotation`] if det m < 0 (the
    /// nearest orthonormal matrix is a reflection: it is never silently turned into a
    /// rotation, hard-cases ROT-9); [`Error::Singular`] if det m = 0 or m is singular to
    /// working precision (scale-invariant test: |det(m/max|mᵢⱼ|)| ≤ 1e3·ε);
    /// [`Error::IllConditioned`] when an inverse in the iteration is too ill-conditioned;
    /// [`Error::NotConverged`] if the cap is reached.
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::{Matrix3, Vector3};
    /// let r = Rotation3::exp(&Vector3::new(0.3, -0.1, 0.7));
    /// let noisy = r.matrix() * 1.5 + Matrix3::from_element(1e-3);
    /// let p = Rotation3::try_nearest_rotation(&noisy)?;
    /// assert!(p.angle_to(&r) < 2e-3);
    /// assert!(obscura_core::rotation::orthonormality_defect(p.matrix()) < 1e-14);
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn try_nearest_rotation(m: &Matrix3<S>) -> Result<Self> {
        if !all_finite(m) {
            return Err(Error::NotFinite);
        }
        let nd = normalized_det(m);
        if nd < S::ZERO {
            return Err(Error::NotARotation);
        }
        if !(nd > c::<S>(crate::linalg::RCOND_FACTOR) * S::EPSILON) {
            return Err(Error::Singular);
        }
        let scale = max_abs(m);
        let mut x = m.map(|v| v / scale);
        let sqrt_eps = S::EPSILON.sqrt();
        let mut scaling = true;
        let mut last_pass = false;
        for _ in 0..POLAR_MAX_ITERATIONS {
            let inv_t = try_inverse(&x)?.transpose();
            let gamma = if scaling {
                (norm(&inv_t) / norm(&x)).sqrt()
            } else {
                S::ONE
            };
            let next = (x * gamma + inv_t / gamma) * S::HALF;
            let step = norm(&(next - x)) / norm(&next);
            x = next;
            if last_pass {
                return Self::finish_polar(&x);
            }
            if step <= c::<S>(POLAR_UNSCALED_BELOW) {
                scaling = false;
            }
            if step <= sqrt_eps {
                last_pass = true;
            }
        }
        Err(Error::NotConverged)
    }

    /// The final check of the polar iteration: finite, orientation kept, defect at rounding
    /// level (then one Newton–Schulz polish, which costs nothing when already clean).
    fn finish_polar(x: &Matrix3<S>) -> Result<Self> {
        if !all_finite(x) {
            return Err(Error::NotFinite);
        }
        if !(det3(x) > S::ZERO) || !(orthonormality_defect(x) <= S::EPSILON.sqrt()) {
            return Err(Error::NotConverged);
        }
        Ok(Self::from_matrix_unchecked(*x).renormalize())
    }

    /// ‖RᵀR − I‖_F of the stored matrix: the drift accumulated by products (a few ε after
    /// construction; see the type's renormalisation policy).
    #[inline]
    #[must_use]
    pub fn orthonormality_defect(&self) -> S {
        orthonormality_defect(self.matrix())
    }

    /// Removes the orthonormality drift of long chains of products: returns the polar factor of
    /// the stored matrix (the nearest rotation), computed by at most `RENORMALIZE_MAX_STEPS`
    /// Newton–Schulz steps X ← X − ½X(XᵀX − I) (two 3×3 products each, no inverse, no square
    /// root), stopping as soon as the defect is below 8ε. Returns `self` unchanged, bit for
    /// bit, when there is nothing to correct.
    ///
    /// This is the library's renormalisation policy for [`Rotation3`] (and the rotation parts
    /// of `Rigid3` and `Similarity3`): call it at least every
    /// [`Rotation3::RENORMALIZE_INTERVAL`] products.
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let step = Rotation3::<f32>::exp(&Vector3::new(3.7e-3, 1e-3, -2e-3));
    /// let mut r = Rotation3::identity();
    /// for i in 1..=100_000 {
    ///     r = r * step;
    ///     if i % Rotation3::<f32>::RENORMALIZE_INTERVAL == 0 {
    ///         r = r.renormalize();
    ///     }
    /// }
    /// assert!(r.renormalize().orthonormality_defect() <= 1e-6);
    /// ```
    #[must_use]
    pub fn renormalize(&self) -> Self {
        let floor = c::<S>(DEFECT_FLOOR) * S::EPSILON;
        let mut x = *self.matrix();
        for _ in 0..RENORMALIZE_MAX_STEPS {
            let e = gram_minus_identity(&x);
            let defect = norm(&e);
            if !(defect > floor) {
                break;
            }
            x = newton_schulz_step(&x, &e);
        }
        Self::from_matrix_unchecked(x)
    }
}

impl<S: Real> TryFrom<Matrix3<S>> for Rotation3<S> {
    type Error = Error;
    /// [`Rotation3::try_from_matrix_default`].
    fn try_from(m: Matrix3<S>) -> Result<Self> {
        Self::try_from_matrix_default(&m)
    }
}

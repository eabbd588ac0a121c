//! One-sided Jacobi SVD (Hestenes) of a small square matrix.
//!
//! Jacobi SVD is the most accurate SVD for small matrices (it computes small singular values to
//! high *relative* accuracy, which the null-space fits of the DLT rely on), needs no workspace
//! beyond the matrix, and is generic over the crate's [`Real`]. It orthogonalises the columns of
//! A by plane rotations, A·V = U·Σ; the singular values are the final column norms.
//!
//! A pair of columns is rotated only while both are significant: a column whose squared norm is
//! at most (ε·‖A‖_F)² is zero to working precision (a rank-deficient A, such as the design
//! matrix of an exactly determined homography, has one), and the rotation it would receive has
//! an angle of at most ε·σ₁/σ_p, below the inherent perturbation of the null vector. Without this
//! rule such a column decays to subnormal dust and keeps triggering rotations until the sweep
//! cap.
//!
//! Cost: O(N³) per sweep, typically 6–10 sweeps for N = 9 in f64, fewer in f32.

use crate::linalg::{SMatrix, max_abs, norm};
use crate::math::{Real, c};

/// Upper bound on Jacobi sweeps. Quadratic convergence makes ≈ 10 enough in f64 for N ≤ 16;
/// the cap only guards against non-finite input looping forever.
pub const MAX_SWEEPS: usize = 40;

/// Singular values (descending), the right singular vectors as the columns of `v` (same order),
/// and whether the sweeps met the orthogonality tolerance.
#[derive(Clone, Copy, Debug)]
pub struct Svd<S: Real, const N: usize> {
    /// σ₁ ≥ σ₂ ≥ … ≥ σ_N ≥ 0.
    pub singular_values: [S; N],
    /// Right singular vectors: column i belongs to `singular_values[i]`.
    pub v: SMatrix<S, N, N>,
    /// `false` if [`MAX_SWEEPS`] was reached (only for non-finite or pathological input).
    pub converged: bool,
}

impl<S: Real, const N: usize> Svd<S, N> {
    /// σ_min / σ_max (0 for a rank-deficient or zero matrix, and for N = 0).
    #[must_use]
    pub fn inverse_condition(&self) -> S {
        match (self.singular_values.first(), self.singular_values.last()) {
            (Some(&hi), Some(&lo)) if hi > S::ZERO => lo / hi,
            _ => S::ZERO,
        }
    }

    /// The right singular vector of the smallest singular value (a unit vector; the empty
    /// vector for N = 0).
    #[must_use]
    pub fn null_vector(&self) -> nalgebra::SVector<S, N> {
        // Element by element: nalgebra's `column(..).into_owned()` goes through an allocator
        // that asserts the iterator length, and that assertion survives optimisation on the
        // Cortex-M targets (a reachable panic; see firmware-sim's `nopanic` proof).
        match N.checked_sub(1) {
            Some(last) => nalgebra::SVector::from_fn(|i, _| self.v[(i, last)]),
            None => nalgebra::SVector::zeros(),
        }
    }
}

/// The SVD of `a` (N×N, N ≥ 1). Non-finite input yields non-finite output with
/// `converged = false`; it never loops forever.
#[must_use]
pub fn svd_jacobi<S: Real, const N: usize>(a: &SMatrix<S, N, N>) -> Svd<S, N> {
    let scale = max_abs(a);
    let mut v = SMatrix::<S, N, N>::identity();
    if !scale.is_finite() || scale == S::ZERO {
        return Svd {
            singular_values: [if scale.is_finite() { S::ZERO } else { S::NAN }; N],
            v,
            converged: scale.is_finite(),
        };
    }
    // Work on A/scale so column norms cannot overflow or underflow.
    let mut u = a.map(|x| x / scale);
    // ‖A‖_F is invariant under the column rotations; (ε‖A‖_F)² marks a numerically zero column.
    let negligible = (S::EPSILON * norm(&u)).sq();
    let tol = S::EPSILON * c::<S>(N as f64);
    let mut converged = false;
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..N {
            for q in (p + 1)..N {
                let (mut alpha, mut beta, mut gamma) = (S::ZERO, S::ZERO, S::ZERO);
                for i in 0..N {
                    let (x, y) = (u[(i, p)], u[(i, q)]);
                    alpha += x * x;
                    beta += y * y;
                    gamma += x * y;
                }
                // √α·√β rather than √(αβ): the product of two small squared norms underflows.
                let significant = alpha > negligible
                    && beta > negligible
                    && gamma.abs() > tol * alpha.sqrt() * beta.sqrt();
                if !significant {
                    continue;
                }
                rotated = true;
                // Rotation angle that zeroes the (p, q) entry of UᵀU.
                let zeta = (beta - alpha) / (S::TWO * gamma);
                let t = if zeta.abs() > S::EPSILON.sqrt().recip() {
                    // 1 + ζ² would lose ζ entirely; tan ≈ 1/(2ζ).
                    (S::TWO * zeta).recip()
                } else {
                    S::ONE.copysign(zeta) / (zeta.abs() + (S::ONE + zeta * zeta).sqrt())
                };
                let cs = (S::ONE + t * t).sqrt().recip();
                let sn = cs * t;
                for i in 0..N {
                    let (x, y) = (u[(i, p)], u[(i, q)]);
                    u[(i, p)] = cs * x - sn * y;
                    u[(i, q)] = sn * x + cs * y;
                    let (x, y) = (v[(i, p)], v[(i, q)]);
                    v[(i, p)] = cs * x - sn * y;
                    v[(i, q)] = sn * x + cs * y;
                }
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }
    // Column norms are the singular values; sort descending with V's columns.
    let mut sigma = [S::ZERO; N];
    for (j, s) in sigma.iter_mut().enumerate() {
        *s = norm(&nalgebra::SVector::<S, N>::from_fn(|i, _| u[(i, j)])) * scale;
    }
    // Selection sort: N is small and this keeps V's columns paired.
    for i in 0..N {
        let mut best = i;
        for j in (i + 1)..N {
            if sigma[j] > sigma[best] {
                best = j;
            }
        }
        if best != i {
            sigma.swap(i, best);
            v.swap_columns(i, best);
        }
    }
    Svd {
        singular_values: sigma,
        v,
        converged,
    }
}

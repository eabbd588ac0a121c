//! One-sided Jacobi SVD for the DLT null vector, with a negligible-column test.
//!
//! The same algorithm as [`crate::linalg::svd::svd_jacobi`] plus one stopping rule that the DLT
//! needs: the design matrix of an exactly determined homography (four correspondences) has rank
//! 8, so one column of A·V decays towards zero. The relative test
//! |γ| ≤ tol·√(αβ) then never holds for that column (its entries become rounding dust, then
//! subnormal), and the sweeps run to their cap without reporting convergence. Here a pair is
//! also skipped when one column's squared norm is at most (ε·‖A‖_F)²: such a column is zero to
//! working precision, and the rotation it would receive has an angle ≤ ε·σ₁/σ_p, no larger than
//! the inherent perturbation of the null vector, so skipping it changes nothing measurable.
//!
//! (A workaround inside `fit` until `linalg::svd` carries the same test; see the report.)

use crate::linalg::svd::{MAX_SWEEPS, Svd};
use crate::linalg::{SMatrix, max_abs, norm};
use crate::math::{Real, c};

/// The SVD of `a` (N×N): singular values descending, right singular vectors as the columns of
/// `v`, `converged` as in [`crate::linalg::svd::svd_jacobi`].
#[must_use]
pub(crate) fn svd_jacobi_rank_deficient<S: Real, const N: usize>(
    a: &SMatrix<S, N, N>,
) -> Svd<S, N> {
    let scale = max_abs(a);
    let mut v = SMatrix::<S, N, N>::identity();
    if !scale.is_finite() || scale == S::ZERO {
        return Svd {
            singular_values: [if scale.is_finite() { S::ZERO } else { S::NAN }; N],
            v,
            converged: scale.is_finite(),
        };
    }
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
                let significant = alpha > negligible
                    && beta > negligible
                    && gamma.abs() > tol * alpha.sqrt() * beta.sqrt();
                if !significant {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (S::TWO * gamma);
                let t = if zeta.abs() > S::EPSILON.sqrt().recip() {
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
    let mut sigma = [S::ZERO; N];
    for (j, s) in sigma.iter_mut().enumerate() {
        *s = norm(&u.column(j).into_owned()) * scale;
    }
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

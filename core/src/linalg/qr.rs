//! Streaming QR by Givens rotations: the triangular factor of a tall matrix without storing it.
//!
//! Rows of an m×N matrix A are pushed one at a time; the accumulator keeps only the N×N upper
//! triangular R with QᵀA = [R; 0]. R has the singular values and right singular vectors of A
//! (RᵀR = AᵀA without ever forming AᵀA, whose condition number is the square of A's — the reason
//! hard-cases HOMOG-1 forbids normal equations in f32). Memory is N² scalars whatever m is, so a
//! least-squares fit over any number of points runs in fixed-size arithmetic on a chip.

use crate::linalg::SMatrix;
use crate::math::Real;

/// Accumulates the R factor of the rows pushed so far.
#[derive(Clone, Copy, Debug)]
pub struct GivensQr<S: Real, const N: usize> {
    r: SMatrix<S, N, N>,
    rows: usize,
}

impl<S: Real, const N: usize> Default for GivensQr<S, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<S: Real, const N: usize> GivensQr<S, N> {
    /// An accumulator with no rows.
    #[must_use]
    pub fn new() -> Self {
        Self {
            r: SMatrix::zeros(),
            rows: 0,
        }
    }

    /// Number of rows pushed.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Rotates one row of A into R. Each rotation is computed with `hypot`, so rows with large or
    /// tiny entries neither overflow nor underflow. A row with a NaN poisons R (detected by the
    /// callers' finiteness checks).
    pub fn push_row(&mut self, row: [S; N]) {
        let mut row = row;
        for k in 0..N {
            let x = row[k];
            if x == S::ZERO {
                continue;
            }
            let rkk = self.r[(k, k)];
            let h = rkk.hypot(x);
            if !(h > S::ZERO) {
                continue;
            }
            let (cs, sn) = (rkk / h, x / h);
            self.r[(k, k)] = h;
            row[k] = S::ZERO;
            for j in (k + 1)..N {
                let rkj = self.r[(k, j)];
                let xj = row[j];
                self.r[(k, j)] = cs * rkj + sn * xj;
                row[j] = cs * xj - sn * rkj;
            }
        }
        self.rows += 1;
    }

    /// The upper triangular factor R (N×N).
    #[must_use]
    pub fn r(&self) -> &SMatrix<S, N, N> {
        &self.r
    }
}

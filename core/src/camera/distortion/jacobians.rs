//! The distorted point together with its Jacobians.

use crate::linalg::{Matrix2, Point2, SMatrix};
use crate::math::Real;

/// A distorted point with the Jacobians of the map x ↦ x_d = distort(x; k).
///
/// `d_point[(i, j)]` = ∂x_d,i/∂x_j (2×2) and `d_coefficients[(i, j)]` = ∂x_d,i/∂k_j (2×N), the
/// columns in the model's coefficient order (for OpenCV `k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4`,
/// the order of the distortion columns of `cv::projectPoints`' Jacobian). For a pixel
/// u = (fx·x_d + cx, fy·y_d + cy) multiply row 0 by fx and row 1 by fy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistortionJacobians<S: Real, const N: usize> {
    /// The distorted normalised point x_d.
    pub point: Point2<S>,
    /// ∂x_d/∂x.
    pub d_point: Matrix2<S>,
    /// ∂x_d/∂k.
    pub d_coefficients: SMatrix<S, 2, N>,
}

#[cfg(feature = "defmt")]
impl<S: Real, const N: usize> defmt::Format for DistortionJacobians<S, N> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "DistortionJacobians {{ point: {}, d_point: {}, d_coefficients: {} }}",
            self.point.coords.as_slice(),
            self.d_point.as_slice(),
            self.d_coefficients.as_slice()
        );
    }
}

/// A 2×N matrix from its columns given as `[row0, row1]` pairs; columns beyond the source are 0.
#[inline]
pub(crate) fn matrix_from_columns<S: Real, const N: usize, const M: usize>(
    columns: &[[S; 2]; M],
) -> SMatrix<S, 2, N> {
    let mut m = SMatrix::<S, 2, N>::zeros();
    for (mut dst, src) in m.column_iter_mut().zip(columns.iter()) {
        dst[0] = src[0];
        dst[1] = src[1];
    }
    m
}

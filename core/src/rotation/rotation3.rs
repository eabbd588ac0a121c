//! [`Rotation3`]: a rotation of 3-space as an orthonormal matrix with determinant +1.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

/// A rotation of 3-space: an orthonormal 3×3 matrix with determinant +1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation3<S: Real> {
    matrix: Matrix3<S>,
}

//! [`Homography2`]: a projective map of the plane, defined up to scale.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

/// A homography (projective transform) of the plane: an invertible 3×3 matrix defined up to
/// scale (8 DOF), stored normalised.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Homography2<S: Real> {
    matrix: Matrix3<S>,
}

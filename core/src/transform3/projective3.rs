//! [`Projective3`]: a projective map of 3-space, defined up to scale.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

/// A projective transform of 3-space: an invertible 4×4 matrix defined up to scale (15 DOF),
/// stored normalised.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projective3<S: Real> {
    matrix: Matrix4<S>,
}

//! [`Rotation2`]: a rotation of the plane.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

/// A rotation of the plane by an angle θ, stored as the unit complex number (cos θ, sin θ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation2<S: Real> {
    cos: S,
    sin: S,
}

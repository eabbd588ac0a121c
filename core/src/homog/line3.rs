//! [`Line3`]: a line of projective 3-space in Plücker coordinates (4 degrees of freedom).

use crate::linalg::Vector3;
use crate::math::Real;

/// A 3D line in Plücker coordinates (d, m): direction d and moment m = p × d for any point p on
/// the line, with the Plücker constraint d·m = 0. Defined up to a non-zero scale; d = 0 is a
/// line at infinity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line3<S: Real> {
    /// Direction d.
    pub direction: Vector3<S>,
    /// Moment m = p × d.
    pub moment: Vector3<S>,
}

//! [`Plane3`]: a plane of projective 3-space, ax + by + cz + d·w = 0.

use crate::linalg::Vector4;
use crate::math::Real;

/// A homogeneous plane (a, b, c, d): the points with a·x̃ + b·ỹ + c·z̃ + d·w̃ = 0. (0, 0, 0, d)
/// is the plane at infinity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane3<S: Real> {
    /// (a, b, c, d).
    pub coords: Vector4<S>,
}

impl<S: Real> Plane3<S> {
    /// The plane (a, b, c, d).
    #[inline]
    #[must_use]
    pub fn new(a: S, b: S, c: S, d: S) -> Self {
        Self {
            coords: Vector4::new(a, b, c, d),
        }
    }
}

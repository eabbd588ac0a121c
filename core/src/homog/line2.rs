//! [`Line2`]: a line of the projective plane, ax + by + c·w = 0.

use crate::linalg::Vector3;
use crate::math::Real;

/// A homogeneous 2D line (a, b, c): the points with a·x̃ + b·ỹ + c·w̃ = 0. (0, 0, c) is the line
/// at infinity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line2<S: Real> {
    /// (a, b, c).
    pub coords: Vector3<S>,
}

impl<S: Real> Line2<S> {
    /// The line (a, b, c).
    #[inline]
    #[must_use]
    pub fn new(a: S, b: S, c: S) -> Self {
        Self {
            coords: Vector3::new(a, b, c),
        }
    }
}

//! [`Homog2`]: a point of the projective plane, (x̃, ỹ, w̃) ↦ (x̃/w̃, ỹ/w̃).

use crate::linalg::{Point2, Vector3};
use crate::math::Real;

/// A homogeneous 2D point (x̃, ỹ, w̃), defined up to a non-zero scale. w̃ = 0 is a point at
/// infinity (the direction (x̃, ỹ)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Homog2<S: Real> {
    /// (x̃, ỹ, w̃).
    pub coords: Vector3<S>,
}

impl<S: Real> Homog2<S> {
    /// The point (x̃, ỹ, w̃).
    #[inline]
    #[must_use]
    pub fn new(x: S, y: S, w: S) -> Self {
        Self {
            coords: Vector3::new(x, y, w),
        }
    }

    /// The finite point (x, y, 1).
    #[inline]
    #[must_use]
    pub fn from_point(p: &Point2<S>) -> Self {
        Self::new(p.x, p.y, S::ONE)
    }
}

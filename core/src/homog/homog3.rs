//! [`Homog3`]: a point of projective 3-space, (x̃, ỹ, z̃, w̃) ↦ (x̃/w̃, ỹ/w̃, z̃/w̃).

use crate::linalg::{Point3, Vector4};
use crate::math::Real;

/// A homogeneous 3D point (x̃, ỹ, z̃, w̃), defined up to a non-zero scale; w̃ = 0 is a point at
/// infinity (a direction).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Homog3<S: Real> {
    /// (x̃, ỹ, z̃, w̃).
    pub coords: Vector4<S>,
}

impl<S: Real> Homog3<S> {
    /// The point (x̃, ỹ, z̃, w̃).
    #[inline]
    #[must_use]
    pub fn new(x: S, y: S, z: S, w: S) -> Self {
        Self {
            coords: Vector4::new(x, y, z, w),
        }
    }

    /// The finite point (x, y, z, 1).
    #[inline]
    #[must_use]
    pub fn from_point(p: &Point3<S>) -> Self {
        Self::new(p.x, p.y, p.z, S::ONE)
    }
}

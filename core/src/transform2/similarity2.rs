//! [`Similarity2`]: x ↦ sRx + t with s > 0.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

use crate::rotation::Rotation2;

/// A similarity of the plane, x ↦ sRx + t with s > 0 (4 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Similarity2<S: Real> {
    scale: S,
    rotation: Rotation2<S>,
    translation: Vector2<S>,
}

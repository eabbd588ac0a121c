//! [`Similarity3`]: x ↦ sRx + t with s > 0.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

use crate::rotation::Rotation3;

/// A similarity of 3-space, x ↦ sRx + t with s > 0 (7 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Similarity3<S: Real> {
    scale: S,
    rotation: Rotation3<S>,
    translation: Vector3<S>,
}

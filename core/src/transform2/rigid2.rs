//! [`Rigid2`]: x ↦ Rx + t.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

use crate::rotation::Rotation2;

/// A rigid (proper Euclidean) transform of the plane, x ↦ Rx + t (3 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid2<S: Real> {
    /// R.
    pub rotation: Rotation2<S>,
    /// t.
    pub translation: Vector2<S>,
}

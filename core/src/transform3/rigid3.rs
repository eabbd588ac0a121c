//! [`Rigid3`]: x ↦ Rx + t.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

use crate::rotation::Rotation3;

/// A rigid (proper Euclidean) transform of 3-space, x ↦ Rx + t (6 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid3<S: Real> {
    /// R.
    pub rotation: Rotation3<S>,
    /// t.
    pub translation: Vector3<S>,
}

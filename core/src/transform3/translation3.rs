//! [`Translation3`]: x ↦ x + t.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

/// A translation of 3-space, x ↦ x + t (3 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Translation3<S: Real> {
    /// t.
    pub vector: Vector3<S>,
}

//! [`Translation2`]: x ↦ x + t.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

/// A translation of the plane, x ↦ x + t (2 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Translation2<S: Real> {
    /// t.
    pub vector: Vector2<S>,
}

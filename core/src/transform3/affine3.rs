//! [`Affine3`]: x ↦ Ax + t with A invertible.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

/// An affine map of 3-space, x ↦ Ax + t with A invertible (12 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine3<S: Real> {
    linear: Matrix3<S>,
    translation: Vector3<S>,
}

//! [`Affine2`]: x ↦ Ax + t with A invertible.

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

/// An affine map of the plane, x ↦ Ax + t with A invertible (6 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine2<S: Real> {
    linear: Matrix2<S>,
    translation: Vector2<S>,
}

//! [`UnitQuaternion`]: a rotation as a unit quaternion (w, x, y, z).

#[allow(unused_imports)]
use crate::linalg::*;
use crate::math::Real;

/// A unit quaternion q = w + xi + yj + zk representing a rotation (q and −q are the same
/// rotation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitQuaternion<S: Real> {
    w: S,
    x: S,
    y: S,
    z: S,
}
